#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <tuple>

#include "cell_metrics.h"
#include "errors.h"
#include "phantom.h"
#include "test_helpers.h"
#include "tet_pipeline.h"
#include "tetrahedralize.h"

using namespace biomesh;

namespace
{
// A route that cannot keep the partition: surface nets on a random label volume leave folded edges
// (sectors under 1 degree) that the surface check refuses, before and after decimation.
TetPipelineParams breaking_params()
{
  TetPipelineParams p;
  p.extraction = SurfaceExtraction::SurfaceNets;
  p.improve = false;
  return p;
}

LabelVolume random_phantom()
{
  PhantomParams pp;
  pp.type = PhantomType::Random;
  pp.dims = { 32, 32, 32 };
  return make_phantom(pp);
}
} // namespace

// Where the asked route cannot give TetGen a surface with one label per region, the volume is
// meshed again by a safer route, with a warning naming the place; without the fallback the
// error is the located TopologyError.
TEST(TetPipeline, FallsBackToASaferRouteWhereTheSurfaceCannotBeMeshed)
{
  const LabelVolume v = random_phantom();
  TetPipelineParams p = breaking_params();
  p.fallback = false;
  EXPECT_THROW(mesh_labels(view_of(v), p), TopologyError);

  p.fallback = true;
  TetPipelineReport rep;
  const VolumeMesh m = mesh_labels(view_of(v), p, &rep);
  ASSERT_FALSE(rep.fallbacks.empty());
  bool warned = false;
  for (const std::string& w : rep.warnings)
    warned |= w.find("meshed again with") != std::string::npos;
  EXPECT_TRUE(warned);
  ASSERT_GT(m.cell_count(), 0);
  EXPECT_EQ(count_inverted(m), 0);
  // Every label of the volume survives, with its voxel volume (the default route keeps volumes
  // within 1 %).
  ASSERT_TRUE(rep.has_agreement);
  ASSERT_GE(rep.agreement.per_label.size(), 5u);
  for (const auto& kv : rep.agreement.per_label)
  {
    const int32_t label = kv.first;
    if (label == 0)
      continue;
    ASSERT_TRUE(rep.materials.count(label)) << label;
    const auto& mat = rep.materials.at(label);
    EXPECT_GT(mat.tets, 0) << label;
    EXPECT_NEAR(mat.tet_volume, mat.voxel_volume, 0.01 * mat.voxel_volume) << label;
  }
  EXPECT_GE(double(rep.agreement.agree) / double(rep.agreement.voxels), 0.99);
}

// The same route twice gives the same mesh (the fallback is deterministic).
TEST(TetPipeline, FallbackIsDeterministic)
{
  const LabelVolume v = random_phantom();
  const TetPipelineParams p = breaking_params();
  const VolumeMesh a = mesh_labels(view_of(v), p);
  const VolumeMesh b = mesh_labels(view_of(v), p);
  EXPECT_EQ(a.cells, b.cells);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.material, b.material);
}

namespace
{
// One-voxel columns of label 1 along a diagonal, inside a block of label 2 (background
// around): each column touches the next only along a z edge, a pinch. The 11-tissue thorax's
// ribs at a voxel across are such chains.
LabelVolume diagonal_rib(double h, double dz, int nz)
{
  LabelVolume v;
  v.dims = { 20, 20, nz };
  v.spacing = { h, h, dz };
  v.labels.assign(size_t(20 * 20 * nz), 0);
  auto at = [&](int i, int j, int k) -> int32_t&
  { return v.labels[size_t((k * 20 + j) * 20 + i)]; };
  for (int k = 1; k < nz - 1; ++k)
    for (int j = 1; j < 19; ++j)
      for (int i = 1; i < 19; ++i)
        at(i, j, k) = 2;
  for (int t = 3; t < 17; ++t)
    for (int k = 2; k < nz - 2; ++k)
      at(t, t, k) = 1;
  return v;
}

} // namespace

// A chain of one-voxel columns touching along edges keeps the quality floors with the
// defaults, on cubic voxels and on the thorax's 2.8 x 2.8 x 2.5 mm. (Without holding the
// pinches' stars these small chains keep them too; the thorax's ribs did not, see the corpus
// rows thorax_tall and thorax_paper_128 and ctest corpus.thorax_ribs_tet_floors.)
TEST(TetPipeline, DiagonalOneVoxelChainKeepsTheFloors)
{
  for (auto [h, dz, nz] : { std::tuple{ 1.0, 1.0, 8 }, std::tuple{ 2.8, 2.5, 16 } })
  {
    SCOPED_TRACE(::testing::Message() << h << " x " << h << " x " << dz);
    const VolumeMesh m = mesh_labels(view_of(diagonal_rib(h, dz, nz)), TetPipelineParams{});
    const test::SplitQuality q = test::split_quality(m, {});
    EXPECT_GE(q.sj_rest, 0.2);
    EXPECT_GE(q.dih_rest, 15.0);
  }
}
