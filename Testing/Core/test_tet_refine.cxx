#include <gtest/gtest.h>

#include <map>

#include "errors.h"
#include "mesh_improvement.h"
#include "phantom.h"
#include "quality.h"
#include "stair_step_surface.h"
#include "tet_refine.h"
#include "tetrahedralize.h"
#include "test_helpers.h"

using namespace biomesh;
using namespace biomesh::test;

namespace
{
struct Torso
{
  LabelVolume v;
  VolumeMesh tets;
  Torso()
  {
    PhantomParams pp;
    pp.dims = { 24, 22, 20 };
    v = make_phantom(pp);
    tets = tetrahedralize(stair_step_surface(v, {}), {});
  }
};
const Torso& torso()
{
  static const Torso t;
  return t;
}

std::map<int32_t, double> volumes(const VolumeMesh& m)
{
  std::map<int32_t, double> r;
  for (int64_t t = 0; t < m.cell_count(); ++t)
  {
    const int64_t* q = m.cells.data() + 4 * t;
    r[m.material[size_t(t)]] += tet_signed_volume(m.points.data() + 3 * q[0], m.points.data() + 3 * q[1],
      m.points.data() + 3 * q[2], m.points.data() + 3 * q[3]);
  }
  return r;
}
} // namespace

TEST(RefineTet, MaterialRefinedConformingVolumesAndInterfacesKept)
{
  const Torso& T = torso();
  TetRefineParams p;
  p.materials = { 3 }; // the heart
  TetRefineReport rep;
  const VolumeMesh r = refine_tets(T.tets, p, &rep);
  std::printf("refine heart: %lld -> %lld tets, %lld marked, %lld bisections\n", (long long)rep.cells_in,
    (long long)rep.cells_out, (long long)rep.marked, (long long)rep.bisections);
  EXPECT_GT(rep.marked, 0);
  int64_t before3 = 0, after3 = 0;
  for (int32_t l : T.tets.material)
    before3 += l == 3;
  for (int32_t l : r.material)
    after3 += l == 3;
  EXPECT_GE(after3, 8 * before3) << "one level: every heart tet bisected three times";
  const TetMeshCheck c = check_tet_mesh(r, T.v);
  EXPECT_EQ(c.non_positive, 0);
  EXPECT_EQ(c.overshared_faces, 0) << "no face in three tets";
  EXPECT_EQ(c.bad_interface_faces, 0) << "interfaces stay on the voxel faces";
  EXPECT_EQ(c.bad_boundary_faces, 0);
  EXPECT_EQ(c.voxels_agree, c.voxels_checked);
  const auto v0 = volumes(T.tets), v1 = volumes(r);
  for (const auto& kv : v0)
    EXPECT_NEAR(v1.at(kv.first), kv.second, 1e-9 * kv.second) << "material " << kv.first;
  // Conforming: every face is in one or two tets, and a face in one tet lies on the outer
  // boundary (checked by check_tet_mesh's bad_boundary_faces); hanging nodes would leave a
  // face of one tet inside the mesh, which that check counts as a bad boundary face.
  // Deterministic.
  const VolumeMesh again = refine_tets(T.tets, p);
  EXPECT_EQ(again.cells, r.cells);
  EXPECT_EQ(again.points, r.points);
  // Quality does not collapse: longest-edge bisection keeps a bounded number of shapes.
  double minSJ = 1, minSJ0 = 1;
  for (const auto& m : mesh_quality(T.tets))
    minSJ0 = std::min(minSJ0, m.scaled_jacobian);
  for (const auto& m : mesh_quality(r))
    minSJ = std::min(minSJ, m.scaled_jacobian);
  std::printf("min scaled Jacobian %.4f -> %.4f\n", minSJ0, minSJ);
  EXPECT_GT(minSJ, 0.1 * minSJ0);
}

TEST(RefineTet, NearPointsLevelsMarksAndBadInput)
{
  const Torso& T = torso();
  TetRefineParams p;
  p.near = { { 12, 11, 10, 2.5 } };
  p.levels = 2;
  TetRefineReport rep;
  const VolumeMesh r = refine_tets(T.tets, p, &rep);
  EXPECT_GT(rep.cells_out, rep.cells_in + 40 * rep.marked);
  EXPECT_EQ(check_tet_mesh(r, T.v).overshared_faces, 0);
  EXPECT_EQ(count_inverted(r), 0);
  // Explicit marks.
  TetRefineParams m;
  m.marked.assign(size_t(T.tets.cell_count()), 0);
  m.marked[0] = 1;
  const VolumeMesh one = refine_tets(T.tets, m);
  EXPECT_GT(one.cell_count(), T.tets.cell_count());
  EXPECT_EQ(check_tet_mesh(one, T.v).bad_boundary_faces, 0);
  // Nothing marked or zero levels: unchanged.
  EXPECT_EQ(refine_tets(T.tets, {}).cells, T.tets.cells);
  // Bad input.
  TetRefineParams bad;
  bad.levels = 9;
  EXPECT_THROW(refine_tets(T.tets, bad), InvalidInputError);
  bad = {};
  bad.marked = { 1 };
  EXPECT_THROW(refine_tets(T.tets, bad), InvalidInputError);
  bad = {};
  bad.near = { { 0, 0, 0, -1 } };
  EXPECT_THROW(refine_tets(T.tets, bad), InvalidInputError);
  VolumeMesh hex;
  hex.verts_per_cell = 8;
  EXPECT_THROW(refine_tets(hex, {}), InvalidInputError);
  VolumeMesh broken = T.tets;
  broken.cells[0] = broken.point_count() + 5;
  EXPECT_THROW(refine_tets(broken, {}), InvalidInputError);
}
