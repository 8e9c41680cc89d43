// TetGen in blocks with shared seams (tet_blocks.h): the cut planner, and one conforming mesh
// from 1, 2 and 4 blocks with the quality and fidelity of the single run, seams no worse.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "cell_metrics.h"
#include "phantom.h"
#include "quality.h"
#include "test_helpers.h"
#include "tet_blocks.h"
#include "tet_pipeline.h"

using namespace biomesh;

namespace
{
using Face = std::array<int64_t, 3>;

Face sorted_face(int64_t a, int64_t b, int64_t c)
{
  Face f{ a, b, c };
  std::sort(f.begin(), f.end());
  return f;
}

// The tets around each face of the mesh.
std::map<Face, std::vector<int64_t>> tets_of_faces(const VolumeMesh& m)
{
  std::map<Face, std::vector<int64_t>> faces;
  for (int64_t t = 0; t < m.cell_count(); ++t)
  {
    const int64_t* c = m.cells.data() + 4 * t;
    faces[sorted_face(c[1], c[2], c[3])].push_back(t);
    faces[sorted_face(c[0], c[2], c[3])].push_back(t);
    faces[sorted_face(c[0], c[1], c[3])].push_back(t);
    faces[sorted_face(c[0], c[1], c[2])].push_back(t);
  }
  return faces;
}

double boundary_area(const VolumeMesh& m, const std::map<Face, std::vector<int64_t>>& faces)
{
  double area = 0;
  for (const auto& kv : faces)
    if (kv.second.size() == 1)
    {
      const double* a = m.points.data() + 3 * kv.first[0];
      const double* b = m.points.data() + 3 * kv.first[1];
      const double* c = m.points.data() + 3 * kv.first[2];
      const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
      const double w[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
      const double n[3] = { u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
        u[0] * w[1] - u[1] * w[0] };
      area += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    }
  return area;
}

int64_t duplicate_points(const VolumeMesh& m)
{
  std::set<std::array<double, 3>> seen;
  for (int64_t p = 0; p < m.point_count(); ++p)
    seen.insert(
      { m.points[size_t(3 * p)], m.points[size_t(3 * p + 1)], m.points[size_t(3 * p + 2)] });
  return m.point_count() - int64_t(seen.size());
}

LabelVolume torso(int n)
{
  PhantomParams pp;
  pp.type = PhantomType::Torso;
  pp.dims = { n, n, n };
  return make_phantom(pp);
}

TetPipelineParams recipe(int blocks, bool improveBlocks = false)
{
  TetPipelineParams p;
  p.blocks = blocks;
  p.improve_blocks = improveBlocks;
  return p;
}

} // namespace

// Block labels: each block's copy of a label is distinct, maps back, and the background stays.
TEST(TetBlocks, BlockLabelsMapBack)
{
  LabelVolume v = test::make_volume(6, 6, 40, 1);
  test::set(v, 0, 0, 0, 0);
  test::set(v, 1, 0, 0, 7);
  const BlockPartition part = plan_blocks(view_of(v), 3, 0);
  ASSERT_EQ(part.blocks(), 3);
  EXPECT_EQ(part.axis, 2);
  for (int b = 0; b < 3; ++b)
    for (const int32_t l : { 1, 7 })
    {
      const int32_t c = part.block_label(l, b);
      EXPECT_EQ(part.block_of_label(c), b);
      EXPECT_EQ(part.original_label(c), l);
    }
  EXPECT_EQ(part.block_label(0, 2), 0);
  EXPECT_EQ(part.block_of_label(0), -1);
  const LabelVolume copies = block_labels(view_of(v), part);
  for (int64_t k = 0; k < 40; ++k)
    EXPECT_EQ(copies.at(3, 3, k), part.block_label(1, part.block_of_slice(k)));
  EXPECT_EQ(copies.at(0, 0, 0), 0);
  // Thin volumes get fewer blocks (at least 4 slices each).
  const LabelVolume thin = test::make_volume(10, 10, 9, 1);
  EXPECT_EQ(plan_blocks(view_of(thin), 4, 0).blocks(), 2);
  EXPECT_THROW(plan_blocks(view_of(thin), 0, 0), InvalidInputError);
}

// The cut goes near the balanced plane, but not one or two voxels from an interface parallel
// to it (that would leave a thin layer between the seam and the interface).
TEST(TetBlocks, CutsAvoidInterfacesParallelToThem)
{
  LabelVolume v = test::make_volume(8, 8, 40, 1);
  for (int64_t k = 21; k < 40; ++k)
    for (int64_t j = 0; j < 8; ++j)
      for (int64_t i = 0; i < 8; ++i)
        test::set(v, i, j, k, 2);
  const BlockPartition part = plan_blocks(view_of(v), 2, 0);
  ASSERT_EQ(part.cuts.size(), 1u);
  // Balanced: before slice 20; the interface is before slice 21: the cut takes it.
  EXPECT_EQ(part.cuts[0], 21);
}

// One conforming mesh from 1, 2 and 4 blocks: no face in more than two tets, no duplicate node,
// the boundary area of the single run, every seam triangle shared by a tet of each block,
// the quality floors and volumes of the single run, and seam tets no worse than the floors.
TEST(TetBlocks, SeamsConformAndKeepTheFloors)
{
  const LabelVolume v = torso(48);
  TetPipelineReport rep1;
  const VolumeMesh one = mesh_labels(view_of(v), recipe(1), &rep1);
  const auto faces1 = tets_of_faces(one);
  const double area1 = boundary_area(one, faces1);
  // Two blocks improved as one mesh (the default), four block by block with the seam pass.
  for (const int nb : { 2, 4 })
  {
    SCOPED_TRACE("blocks " + std::to_string(nb));
    TetPipelineReport rep;
    const VolumeMesh m = mesh_labels(view_of(v), recipe(nb, nb == 4), &rep);
    ASSERT_EQ(rep.partition.blocks(), nb);
    ASSERT_GT(rep.blocks.seam_faces, 0);
    const auto faces = tets_of_faces(m);
    int64_t over = 0;
    for (const auto& kv : faces)
      over += kv.second.size() > 2;
    EXPECT_EQ(over, 0);
    EXPECT_EQ(duplicate_points(m), 0);
    EXPECT_EQ(count_inverted(m), 0);
    const double area = boundary_area(m, faces);
    EXPECT_NEAR(area, area1, 0.01 * area1);

    // The seam triangles (from the same surface the recipe meshed) and the tets of each block
    // before the improvement: each seam triangle is a face of one tet of each of its blocks.
    const LabelVolume copies = block_labels(view_of(v), rep.partition);
    TetPipelineParams q = recipe(nb);
    const BlockPartition part = rep.partition;
    q.fair_params.original_label = [part](int32_t l) { return part.original_label(l); };
    const SurfaceMesh s = surface_from_labels(view_of(copies), q);
    TetrahedralizeParams tp;
    tp.interior_edge_factor = resolve_policy(recipe(nb)).interior_edge_factor;
    BlockTetReport br;
    const VolumeMesh raw = tetrahedralize_blocks(s, tp, rep.partition, nullptr, &br);
    std::vector<int64_t> firstTet(size_t(nb) + 1, 0);
    for (int b = 0; b < nb; ++b)
      firstTet[size_t(b) + 1] = firstTet[size_t(b)] + br.block_tets[size_t(b)];
    ASSERT_EQ(firstTet[size_t(nb)], raw.cell_count());
    auto blockOfTet = [&](int64_t t)
    { return int(std::upper_bound(firstTet.begin(), firstTet.end(), t) - firstTet.begin()) - 1; };
    // Merged ids of the surface points: those a face uses, in order.
    std::vector<int64_t> merged(size_t(s.point_count()), -1);
    for (const int64_t id : s.faces)
      merged[size_t(id)] = 0;
    int64_t next = 0;
    for (int64_t& id : merged)
      if (id == 0)
        id = next++;
    const auto rawFaces = tets_of_faces(raw);
    std::vector<char> seamNode(size_t(next), 0);
    int64_t seams = 0, shared = 0;
    for (int64_t f = 0; f < s.face_count(); ++f)
    {
      const int32_t a = s.materials[size_t(2 * f)], b = s.materials[size_t(2 * f + 1)];
      const int ba = rep.partition.block_of_label(a), bb = rep.partition.block_of_label(b);
      if (ba < 0 || bb < 0 || ba == bb)
        continue;
      const int64_t* q = s.faces.data() + 3 * f;
      const Face key =
        sorted_face(merged[size_t(q[0])], merged[size_t(q[1])], merged[size_t(q[2])]);
      const auto it = rawFaces.find(key);
      const bool ok = it != rawFaces.end() && it->second.size() == 2 &&
                      std::set<int>{ blockOfTet(it->second[0]), blockOfTet(it->second[1]) } ==
                        std::set<int>{ ba, bb };
      seams += rep.partition.original_label(a) == rep.partition.original_label(b);
      shared += ok;
      for (int i = 0; i < 3; ++i)
        seamNode[size_t(key[size_t(i)])] = 1;
      EXPECT_TRUE(ok) << "face " << f << " between blocks " << ba << " and " << bb;
    }
    EXPECT_EQ(seams, br.seam_faces);
    EXPECT_EQ(seams, rep.blocks.seam_faces);
    EXPECT_GT(shared, 0);
    // The recipe's mesh is that one, improved (its first nodes are the same).
    ASSERT_GE(m.point_count(), next);

    // Quality floors, and no worse along the seams (tets with a node on a seam triangle).
    const test::SplitQuality sq = test::split_quality(m, seamNode);
    EXPECT_GT(sq.seam_tets, 0);
    EXPECT_GE(sq.sj_seam, 0.2);
    EXPECT_GE(sq.dih_seam, 15.0);
    EXPECT_GE(sq.sj_rest, 0.2);
    EXPECT_GE(sq.dih_rest, 15.0);
    // Volumes per material and voxel agreement as the single run.
    for (const auto& kv : rep.materials)
    {
      EXPECT_NEAR(kv.second.voxel_volume, rep1.materials.at(kv.first).voxel_volume,
        1e-9 * kv.second.voxel_volume);
      EXPECT_NEAR(kv.second.tet_volume, kv.second.voxel_volume, 0.01 * kv.second.voxel_volume)
        << "material " << kv.first;
    }
    ASSERT_TRUE(rep.has_agreement);
    EXPECT_GE(double(rep.agreement.agree) / double(rep.agreement.voxels), 0.99);
  }
}

// A thin tube cut by a seam keeps its volume: the fairing's bubble rule sees through the seam
// (FairParams::original_label). The Thin phantom's one-voxel tube (material 5, 24 voxels) crosses
// the cut; faired as two open pieces it grew to 594 voxel volumes.
TEST(TetBlocks, ThinTubeCutBySeamKeepsItsVolume)
{
  PhantomParams pp;
  pp.type = PhantomType::Thin;
  pp.dims = { 48, 48, 48 };
  const LabelVolume v = make_phantom(pp);
  TetPipelineReport rep;
  const VolumeMesh m = mesh_labels(view_of(v), recipe(2), &rep);
  ASSERT_EQ(rep.partition.blocks(), 2);
  EXPECT_EQ(count_inverted(m), 0);
  ASSERT_GE(rep.materials.size(), 7u);
  for (const auto& kv : rep.materials)
    EXPECT_NEAR(kv.second.tet_volume, kv.second.voxel_volume, 0.03 * kv.second.voxel_volume)
      << "material " << kv.first;
  const test::SplitQuality q = test::split_quality(m, {});
  EXPECT_GE(q.dih_rest, 15.0);
  EXPECT_GE(q.sj_rest, 0.2);
}

// The same block count gives the same mesh.
TEST(TetBlocks, Deterministic)
{
  const LabelVolume v = torso(40);
  const VolumeMesh a = mesh_labels(view_of(v), recipe(2));
  const VolumeMesh b = mesh_labels(view_of(v), recipe(2));
  EXPECT_EQ(a.cells, b.cells);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.material, b.material);
}

// A failing block names itself; electrodes are refused by the block meshing (the recipe then
// makes one run).
TEST(TetBlocks, ElectrodesTakeOneRun)
{
  const LabelVolume v = torso(32);
  TetPipelineParams p = recipe(2);
  p.improve = false;
  p.tet.electrodes = { { 16, 16, 16, 3, 2 } };
  TetPipelineReport rep;
  const VolumeMesh m = mesh_labels(view_of(v), p, &rep);
  EXPECT_EQ(rep.partition.blocks(), 1);
  EXPECT_GT(m.cell_count(), 0);
  const LabelVolume copies = block_labels(view_of(v), plan_blocks(view_of(v), 2, 0));
  const SurfaceMesh s = surface_from_labels(view_of(copies), recipe(2));
  EXPECT_THROW(tetrahedralize_blocks(s, p.tet, plan_blocks(view_of(v), 2, 0)), InvalidInputError);
}
