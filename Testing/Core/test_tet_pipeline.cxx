#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cell_metrics.h"
#include "errors.h"
#include "phantom.h"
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
