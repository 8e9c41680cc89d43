// Property tests over random label volumes (issue 9): every pipeline stage either succeeds
// with its invariants intact or fails with a clear message. Seeded and reproducible; the
// number of seeds per kind is BIOMESH_PROPERTY_SEEDS (default 25, so 200 volumes per run);
// BIOMESH_PROPERTY_FIRST_SEED shifts the range (to replay a failing seed, set both).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <set>
#include <string>

#include "decimate.h"
#include "ellipsoid.h"
#include "errors.h"
#include "fair.h"
#include "fill_holes.h"
#include "hex_from_labels.h"
#include "hex_layer_insertion.h"
#include "improve_mesh.h"
#include "memory_budget.h"
#include "mesh_export.h"
#include "phantom.h"
#include "quality.h"
#include "remesh.h"
#include "stair_step_surface.h"
#include "surface_check.h"
#include "surface_edit.h"
#include "surface_features.h"
#include "surface_nets.h"
#include "surface_topology.h"
#include "test_helpers.h"
#include "tetrahedralize.h"

using namespace biomesh;
using namespace biomesh::test;

namespace
{
struct Rng
{
  uint64_t s;
  explicit Rng(uint64_t seed)
    : s(seed * 0x9E3779B97F4A7C15ull + 0x1234567ull)
  {
  }
  uint32_t next()
  {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    return uint32_t(s >> 16);
  }
  int range(int lo, int hi) { return lo + int(next() % uint32_t(hi - lo + 1)); }
};

enum Kind
{
  Blobs,
  ThinTubesAndSheets,
  IsolatedVoxels,
  DiagonalContacts,
  Checkerboard,
  ManyLabels,
  BorderLabels,
  Anisotropic,
  KindCount
};

const char* kind_name(int k)
{
  static const char* n[] = { "blobs", "thin tubes and sheets", "isolated voxels",
    "diagonal contacts", "checkerboard", "many labels", "border labels", "anisotropic spacing" };
  return n[k];
}

LabelVolume generate(int kind, uint32_t seed)
{
  Rng r(seed * 8u + uint32_t(kind));
  const int n = kind == ManyLabels ? r.range(5, 7) : r.range(7, 12);
  LabelVolume v = make_volume(n, n + r.range(-1, 1), n + r.range(-1, 1));
  auto at = [&](int64_t i, int64_t j, int64_t k) -> int32_t&
  { return v.labels[size_t(i + v.dims[0] * (j + v.dims[1] * k))]; };
  const int64_t nx = v.dims[0], ny = v.dims[1], nz = v.dims[2];
  switch (kind)
  {
    case Blobs:
    case Anisotropic:
    {
      const int balls = r.range(1, 5);
      for (int b = 0; b < balls; ++b)
      {
        const double cx = r.range(0, int(nx) - 1), cy = r.range(0, int(ny) - 1),
                     cz = r.range(0, int(nz) - 1);
        const double rad = 1.0 + r.range(0, 30) / 10.0;
        const int32_t l = r.range(1, 4);
        for (int64_t k = 0; k < nz; ++k)
          for (int64_t j = 0; j < ny; ++j)
            for (int64_t i = 0; i < nx; ++i)
              if ((i - cx) * (i - cx) + (j - cy) * (j - cy) + (k - cz) * (k - cz) <= rad * rad)
                at(i, j, k) = l;
      }
      if (kind == Anisotropic)
        v.spacing = { 0.3 + r.range(0, 10) / 10.0, 1.0, 1.0 + r.range(0, 20) / 10.0 };
      break;
    }
    case ThinTubesAndSheets:
    {
      const int count = r.range(1, 4);
      for (int c = 0; c < count; ++c)
      {
        const int32_t l = r.range(1, 3);
        const int axis = r.range(0, 2);
        const int64_t a = r.range(0, int(nx) - 1), b = r.range(0, int(ny) - 1),
                      z = r.range(0, int(nz) - 1);
        const bool sheet = r.range(0, 1) == 1;
        for (int64_t k = 0; k < nz; ++k)
          for (int64_t j = 0; j < ny; ++j)
            for (int64_t i = 0; i < nx; ++i)
            {
              const int64_t p[3] = { i, j, k };
              const int64_t u = p[(axis + 1) % 3], w = p[(axis + 2) % 3];
              const int64_t cu = axis == 0 ? b : a, cw = axis == 2 ? b : z;
              if (sheet ? u == cu : (u == cu && w == cw))
                at(i, j, k) = l;
            }
      }
      break;
    }
    case IsolatedVoxels:
    {
      const int count = r.range(1, 12);
      for (int c = 0; c < count; ++c)
        at(r.range(0, int(nx) - 1), r.range(0, int(ny) - 1), r.range(0, int(nz) - 1)) =
          r.range(1, 3);
      break;
    }
    case DiagonalContacts:
    {
      const int count = r.range(1, 6);
      for (int c = 0; c < count; ++c)
      {
        const int64_t i = r.range(0, int(nx) - 2), j = r.range(0, int(ny) - 2),
                      k = r.range(0, int(nz) - 2);
        const int32_t l = r.range(1, 2);
        at(i, j, k) = l;
        if (r.range(0, 1))
          at(i + 1, j + 1, k) = r.range(1, 2); // edge contact
        else
          at(i + 1, j + 1, k + 1) = r.range(1, 2); // corner contact
      }
      break;
    }
    case Checkerboard:
    {
      const int labels = r.range(2, 3);
      for (int64_t k = 0; k < nz; ++k)
        for (int64_t j = 0; j < ny; ++j)
          for (int64_t i = 0; i < nx; ++i)
            at(i, j, k) = int32_t((i + j + k) % labels) + (r.range(0, 9) == 0 ? 1 : 0);
      break;
    }
    case ManyLabels:
      for (auto& l : v.labels)
        l = r.range(0, 255);
      break;
    case BorderLabels:
      for (int64_t k = 0; k < nz; ++k)
        for (int64_t j = 0; j < ny; ++j)
          for (int64_t i = 0; i < nx; ++i)
          {
            if (i == 0 || i == nx - 1)
              at(i, j, k) = 1;
            else if (j == 0 || j == ny - 1)
              at(i, j, k) = 2;
            else if (k == 0 || k == nz - 1)
              at(i, j, k) = 3;
            else
              at(i, j, k) = r.range(0, 9) == 0 ? 4 : 0;
          }
      break;
  }
  return v;
}

int env_int(const char* name, int def)
{
  const char* s = std::getenv(name);
  return s && *s ? std::atoi(s) : def;
}

std::map<int32_t, double> voxel_volumes(const LabelVolume& v)
{
  std::map<int32_t, double> m;
  const double vv = v.spacing[0] * v.spacing[1] * v.spacing[2];
  for (int32_t l : v.labels)
    if (l != 0)
      m[l] += vv;
  return m;
}

// Runs every stage on one volume; returns the number of failed checks (gtest records them).
void check_volume(const LabelVolume& v, const std::string& tag)
{
  SCOPED_TRACE(tag);
  const auto want = voxel_volumes(v);
  SurfaceMesh stairs;
  try
  {
    stairs = stair_step_surface(v, {});
  }
  catch (const std::exception& e)
  {
    FAIL() << "stair-step failed: " << e.what();
  }
  if (want.empty())
  {
    EXPECT_EQ(stairs.face_count(), 0);
    return;
  }
  ASSERT_TRUE(surface_topology(stairs).closed_and_oriented());
  {
    std::vector<int32_t> labels;
    for (const auto& kv : want)
      labels.push_back(kv.first);
    const auto vols = material_volumes(stairs, labels);
    for (size_t i = 0; i < labels.size(); ++i)
      EXPECT_NEAR(vols[i], want.at(labels[i]), 1e-9 * want.at(labels[i]))
        << "stair-step volume of " << labels[i];
  }
  // Surface nets: a partition without intersections, same pairs.
  {
    const SurfaceMesh nets = surface_nets(v, {});
    EXPECT_TRUE(surface_topology(nets).closed_and_oriented()) << "surface nets";
    EXPECT_TRUE(find_intersections(nets).empty()) << "surface nets intersect";
    EXPECT_EQ(pairs_of(nets), pairs_of(stairs));
  }
  // Fair and decimate keep the partition and make no intersections.
  SurfaceMesh faired, decimated;
  try
  {
    faired = fair(stairs, {});
    EXPECT_TRUE(surface_topology(faired).closed_and_oriented()) << "fair";
    EXPECT_TRUE(find_intersections(faired).empty()) << "fair made intersections";
    DecimateParams dp;
    dp.target_reduction = 0.5;
    decimated = decimate(faired, dp);
    EXPECT_TRUE(surface_topology(decimated).closed_and_oriented()) << "decimate";
    EXPECT_TRUE(find_intersections(decimated).empty()) << "decimate made intersections";
    for (const auto& pr : pairs_of(faired))
      EXPECT_EQ(euler_characteristic(decimated, pr.first, pr.second),
        euler_characteristic(faired, pr.first, pr.second))
        << "sheet " << pr.first << "|" << pr.second;
    EXPECT_TRUE(check_surface(decimated).tetgen_ready());
  }
  catch (const InvalidInputError& e)
  {
    ADD_FAILURE() << "fair/decimate refused a valid partition: " << e.what();
  }
  // Tets from the stair-step surface: conforming, every voxel's label, exact volumes.
  VolumeMesh tets;
  try
  {
    tets = tetrahedralize(stairs, {});
  }
  catch (const std::exception& e)
  {
    FAIL() << "TetGen failed on a stair-step surface: " << e.what();
  }
  const TetMeshCheck c = check_tet_mesh(tets, v);
  EXPECT_EQ(c.non_positive, 0);
  EXPECT_EQ(c.overshared_faces, 0);
  EXPECT_EQ(c.bad_interface_faces, 0);
  EXPECT_EQ(c.bad_boundary_faces, 0);
  for (const auto& kv : want)
  {
    const auto it = c.volume.find(kv.first);
    ASSERT_NE(it, c.volume.end()) << "label " << kv.first << " lost";
    EXPECT_NEAR(it->second, kv.second, 1e-6 * kv.second) << "tet volume of label " << kv.first;
  }
  EXPECT_EQ(c.voxels_agree, c.voxels_checked);
  // Improvement: nothing inverted, materials and volumes kept.
  try
  {
    const VolumeMesh imp = improve_mesh(tets, {});
    EXPECT_EQ(count_inverted(imp), 0);
    EXPECT_EQ(imp.material.size(), size_t(imp.cell_count()));
    std::map<int32_t, double> vol;
    for (int64_t t = 0; t < imp.cell_count(); ++t)
    {
      const int64_t* q = imp.cells.data() + 4 * t;
      vol[imp.material[size_t(t)]] += tet_signed_volume(imp.points.data() + 3 * q[0],
        imp.points.data() + 3 * q[1], imp.points.data() + 3 * q[2], imp.points.data() + 3 * q[3]);
    }
    for (const auto& kv : want)
      EXPECT_NEAR(vol[kv.first], kv.second, 1e-6 * kv.second)
        << "improved volume of label " << kv.first;
  }
  catch (const InvalidInputError& e)
  {
    // Allowed only with a clear reason (e.g. every node fixed: nothing to improve).
    EXPECT_FALSE(std::string(e.what()).empty());
  }
  // Hexes from labels: one per non-background voxel, exact volumes.
  const VolumeMesh hex = hex_from_labels(v);
  int64_t fg = 0;
  for (int32_t l : v.labels)
    fg += l != 0;
  EXPECT_EQ(hex.cell_count(), fg);
  EXPECT_EQ(count_inverted(hex), 0);
}

void run_kind(int kind)
{
  const int seeds = env_int("BIOMESH_PROPERTY_SEEDS", 25);
  const int first = env_int("BIOMESH_PROPERTY_FIRST_SEED", 0);
  for (int s = first; s < first + seeds; ++s)
  {
    const LabelVolume v = generate(kind, uint32_t(s));
    const std::string tag = std::string(kind_name(kind)) + " seed " + std::to_string(s) + " (" +
                            std::to_string(v.dims[0]) + "x" + std::to_string(v.dims[1]) + "x" +
                            std::to_string(v.dims[2]) +
                            "; replay: BIOMESH_PROPERTY_FIRST_SEED=" + std::to_string(s) +
                            " BIOMESH_PROPERTY_SEEDS=1)";
    check_volume(v, tag);
    if (::testing::Test::HasFatalFailure())
      return;
  }
}
} // namespace

TEST(Properties, Blobs)
{
  run_kind(Blobs);
}
TEST(Properties, ThinTubesAndSheets)
{
  run_kind(ThinTubesAndSheets);
}
TEST(Properties, IsolatedVoxels)
{
  run_kind(IsolatedVoxels);
}
TEST(Properties, DiagonalContacts)
{
  run_kind(DiagonalContacts);
}
TEST(Properties, Checkerboard)
{
  run_kind(Checkerboard);
}
TEST(Properties, ManyLabels)
{
  run_kind(ManyLabels);
}
TEST(Properties, BorderLabels)
{
  run_kind(BorderLabels);
}
TEST(Properties, Anisotropic)
{
  run_kind(Anisotropic);
}

// The three named volumes of the issue: each meshes with the invariants intact (check_volume
// runs every stage) or fails with a clear message.
TEST(NamedVolumes, OneVoxelLabels200)
{
  // 200 labels, each a single voxel, scattered on a lattice (none touching another).
  LabelVolume v = make_volume(24, 24, 12);
  int32_t l = 1;
  for (int64_t k = 1; k < 12 && l <= 200; k += 2)
    for (int64_t j = 1; j < 24 && l <= 200; j += 3)
      for (int64_t i = 1; i < 24 && l <= 200; i += 3)
        v.labels[size_t(i + 24 * (j + 24 * k))] = l++;
  ASSERT_EQ(l, 201);
  check_volume(v, "200 one-voxel labels");
}

TEST(NamedVolumes, EveryLabelTouchesTheBorder)
{
  // Six labels, one per face slab, plus a diagonal bar from corner to corner.
  LabelVolume v = make_volume(16, 14, 12);
  for (int64_t k = 0; k < 12; ++k)
    for (int64_t j = 0; j < 14; ++j)
      for (int64_t i = 0; i < 16; ++i)
      {
        int32_t& x = v.labels[size_t(i + 16 * (j + 14 * k))];
        if (i == 0)
          x = 1;
        else if (i == 15)
          x = 2;
        else if (j == 0)
          x = 3;
        else if (j == 13)
          x = 4;
        else if (k == 0)
          x = 5;
        else if (k == 11)
          x = 6;
        else if (std::abs(double(i) / 15 - double(k) / 11) < 0.1)
          x = 7;
      }
  check_volume(v, "labels on the border");
}

TEST(NamedVolumes, Checkerboard32With3Labels)
{
  // The worst case for a partition: every voxel face is an interface and every edge a
  // junction of 4 faces. Stair-step + TetGen must mesh it exactly. (32^3: at 48^3 it took 43 s
  // of CI's 30 minutes for the same paths; Properties.Checkerboard runs random ones.)
  constexpr int64_t n = 32;
  LabelVolume v = make_volume(n, n, n);
  for (int64_t k = 0; k < n; ++k)
    for (int64_t j = 0; j < n; ++j)
      for (int64_t i = 0; i < n; ++i)
        v.labels[size_t(i + n * (j + n * k))] = int32_t((i + j + k) % 3);
  const SurfaceMesh s = stair_step_surface(v, {});
  ASSERT_TRUE(surface_topology(s).closed_and_oriented());
  std::printf("checkerboard 32^3: %lld triangles\n", (long long)s.face_count());
  // Surface nets on it stay a partition without intersections.
  const SurfaceMesh nets = surface_nets(v, {});
  EXPECT_TRUE(surface_topology(nets).closed_and_oriented());
  EXPECT_TRUE(find_intersections(nets).empty());
  TetrahedralizeParams tp;
  tp.time_limit = 240;
  try
  {
    const VolumeMesh tets = tetrahedralize(s, tp);
    const TetMeshCheck c = check_tet_mesh(tets, v);
    std::printf("checkerboard 32^3: %lld tets\n", (long long)tets.cell_count());
    EXPECT_EQ(c.non_positive, 0);
    EXPECT_EQ(c.overshared_faces, 0);
    EXPECT_EQ(c.bad_interface_faces, 0);
    EXPECT_EQ(c.voxels_agree, c.voxels_checked);
    const double vv = 1.0;
    EXPECT_NEAR(c.volume.at(1), double(std::count(v.labels.begin(), v.labels.end(), 1)) * vv,
      1e-6 * double(v.voxel_count()) / 3);
    EXPECT_NEAR(c.volume.at(2), double(std::count(v.labels.begin(), v.labels.end(), 2)) * vv,
      1e-6 * double(v.voxel_count()) / 3);
  }
  catch (const SolverError& e)
  {
    // Allowed: a clear message (e.g. the time limit), never a crash.
    EXPECT_NE(std::string(e.what()).find("TetGen"), std::string::npos) << e.what();
  }
}

TEST(MemoryBudget, EveryStageRefusesBeforeAllocatingBeyondTheLimit)
{
  PhantomParams pp;
  pp.dims = { 48, 48, 48 };
  const LabelVolume v = make_phantom(pp);
  const SurfaceMesh s = stair_step_surface(v, {});
  const VolumeMesh tets = tetrahedralize(s, {});
  const VolumeMesh hex = hex_from_labels(v);
  set_memory_limit_bytes(64 * 1024); // 64 KiB: everything below needs more
  auto expect_refused = [](const char* stage, const std::function<void()>& f)
  {
    try
    {
      f();
      ADD_FAILURE() << stage << " ran despite the limit";
    }
    catch (const MemoryLimitError& e)
    {
      const std::string m = e.what();
      EXPECT_NE(m.find("memory limit"), std::string::npos) << m;
      EXPECT_NE(m.find("MiB"), std::string::npos) << m;
    }
  };
  expect_refused("phantom", [&] { make_phantom(pp); });
  expect_refused("stair-step", [&] { stair_step_surface(v, {}); });
  ResampleParams rp;
  rp.factor = 1;
  expect_refused("resample", [&] { resample_majority(v, rp); });
  expect_refused("surface nets", [&] { surface_nets(v, {}); });
  expect_refused("fair", [&] { fair(s, {}); });
  expect_refused("decimate", [&] { decimate(s, {}); });
  expect_refused("check", [&] { check_surface(s); });
  RemeshParams rm;
  rm.target_edge = 2;
  expect_refused("remesh", [&] { remesh(s, rm); });
  expect_refused("improve", [&] { improve_mesh(tets, {}); });
  expect_refused("quality", [&] { mesh_quality(tets); });
  expect_refused("hex from labels", [&] { hex_from_labels(v); });
  expect_refused("layer insertion",
    [&] {
      insert_hex_layers(hex, bumpy_ellipsoid({ 24, 24, 24 }, { 10, 8, 7 }, 0, 3, 2, 1, 0), {});
    });
  expect_refused("fill holes", [&] { fill_holes(s, {}); });
  expect_refused("edit", [&] { merge_duplicate_points(s, 1e-6); });
  expect_refused("ellipsoid", [&] { bumpy_ellipsoid({ 0, 0, 0 }, { 1, 1, 1 }, 0, 3, 6); });
  set_memory_limit_bytes(0);
  EXPECT_GT(memory_limit_bytes(), int64_t(1) << 30) << "the default: 90 % of RAM";
  EXPECT_NO_THROW(stair_step_surface(v, {}));
}

// Inputs the fuzz targets found crashing (Testing/Fuzz/regressions holds the raw files); each
// must now be refused with InvalidInputError or handled.
TEST(FuzzRegressions, RefusedWithMessagesInsteadOfCrashing)
{
  // Node ids past the end: quality, inversion count, improvement and the writers read out of
  // bounds before.
  VolumeMesh m;
  m.points = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  m.cells = { 0, 1, 2, 7 };
  m.material = { 1 };
  EXPECT_THROW(mesh_quality(m), InvalidInputError);
  EXPECT_THROW(count_inverted(m), InvalidInputError);
  EXPECT_THROW(improve_mesh(m, {}), InvalidInputError);
  EXPECT_THROW(write_gmsh(m, "/tmp/biomesh_fuzz_regression.msh"), InvalidInputError);
  EXPECT_THROW(write_abaqus(m, "/tmp/biomesh_fuzz_regression.inp"), InvalidInputError);
  EXPECT_THROW(material_surface(m, 1), InvalidInputError);
  // Overlapping tets (a face in three tets) and repeated nodes: edge removal read past its ring.
  VolumeMesh o;
  o.points = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 2, 0, 0, 3 };
  o.cells = { 0, 1, 2, 3, 0, 1, 2, 4, 0, 1, 2, 5 };
  o.material = { 1, 1, 1 };
  EXPECT_THROW(improve_mesh(o, {}), InvalidInputError);
  o.cells = { 0, 1, 1, 3 };
  o.material = { 1 };
  EXPECT_THROW(improve_mesh(o, {}), InvalidInputError);
  // A triangle repeating a point: fairing's ear flips looked up an edge from a point to itself.
  SurfaceMesh s;
  s.points = { 0, 0, 0, 1, 0, 0, 0, 1, 0 };
  s.faces = { 0, 1, 1, 0, 1, 2 };
  s.materials = { 0, 1, 0, 1 };
  EXPECT_THROW(fair(s, {}), InvalidInputError);
  // Ids out of range in the classification.
  s.faces = { 0, 1, 5 };
  s.materials = { 0, 1 };
  EXPECT_THROW(classify_surface(s), InvalidInputError);
  // Coincident points: the decimation grid's cell size was 0 (inf cells).
  SurfaceMesh c;
  c.points = { 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0 };
  c.faces = { 0, 1, 2, 0, 2, 3, 0, 3, 1, 1, 3, 2 };
  c.materials = { 0, 1, 0, 1, 0, 1, 0, 1 };
  try
  {
    DecimateParams dp;
    dp.target_reduction = 0.5;
    (void)decimate(c, dp);
  }
  catch (const InvalidInputError&)
  {
  }
}
