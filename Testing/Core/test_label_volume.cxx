#include <gtest/gtest.h>

#include "errors.h"
#include "label_volume.h"
#include "test_helpers.h"

using namespace biomesh;
using namespace biomesh::test;

TEST(LabelVolume, ValidateRejectsEmptyAndBadSpacing)
{
  LabelVolume v = make_volume(2, 2, 2);
  EXPECT_NO_THROW(validate(v));
  LabelVolume empty;
  EXPECT_THROW(validate(empty), InvalidInputError);
  v.spacing[1] = 0;
  EXPECT_THROW(validate(v), InvalidInputError);
  v.spacing[1] = 1;
  v.labels.pop_back();
  EXPECT_THROW(validate(v), InvalidInputError);
}

TEST(LabelVolume, HistogramCountsEveryVoxel)
{
  LabelVolume v = nested_balls(20, 8, 4);
  const auto h = label_histogram(v);
  const auto expect = voxel_counts(v);
  ASSERT_EQ(h.size(), expect.size());
  for (const auto& c : h)
    EXPECT_EQ(c.voxels, expect.at(c.label));
  // The same on uint8 labels read where they are.
  std::vector<uint8_t> u8(v.labels.begin(), v.labels.end());
  LabelView<uint8_t> w;
  w.labels = u8.data();
  w.dims = v.dims;
  w.spacing = v.spacing;
  w.origin = v.origin;
  const auto h8 = label_histogram(w);
  ASSERT_EQ(h8.size(), h.size());
  for (size_t i = 0; i < h.size(); ++i)
  {
    EXPECT_EQ(h8[i].label, h[i].label);
    EXPECT_EQ(h8[i].voxels, h[i].voxels);
  }
}

TEST(LabelVolume, KeepLabelsMergesOthersIntoBackground)
{
  LabelVolume v = three_at_corner();
  keep_labels(v, { 2 }, 0);
  const auto c = voxel_counts(v);
  EXPECT_EQ(c.count(1), 0u);
  EXPECT_EQ(c.count(3), 0u);
  EXPECT_EQ(c.at(2), 16);
}

TEST(Resample, MajorityVoteWithBackgroundLosingTies)
{
  LabelVolume v = make_volume(4, 2, 2);
  // Block 0 (x 0-1): five 1s and three 0s -> 1. Block 1 (x 2-3): four 2s, four 0s -> 2 (tie).
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
    {
      set(v, 0, j, k, 1);
      set(v, 3, j, k, 2);
    }
  set(v, 1, 0, 0, 1);
  ResampleParams p;
  p.factor = 2;
  const LabelVolume r = resample_majority(v, p);
  ASSERT_EQ(r.dims[0], 2);
  ASSERT_EQ(r.dims[1], 1);
  ASSERT_EQ(r.dims[2], 1);
  EXPECT_EQ(r.at(0, 0, 0), 1);
  EXPECT_EQ(r.at(1, 0, 0), 2);
  EXPECT_DOUBLE_EQ(r.spacing[0], 2.0);
  // New voxel centre = centre of the block.
  EXPECT_DOUBLE_EQ(r.origin[0], 0.5);
}

TEST(Resample, TieBetweenForegroundLabelsGoesToSmallest)
{
  LabelVolume v = make_volume(2, 1, 1);
  set(v, 0, 0, 0, 7);
  set(v, 1, 0, 0, 5);
  ResampleParams p;
  p.factor = 2;
  EXPECT_EQ(resample_majority(v, p).at(0, 0, 0), 5);
}

TEST(Resample, PartialBorderBlocksAndAnisotropicSpacing)
{
  LabelVolume v = make_volume(7, 5, 4, 3, { 0.5, 2.0, 1.5 }, { 10, 20, 30 });
  ResampleParams p;
  p.factor = 3;
  const LabelVolume r = resample_majority(v, p);
  EXPECT_EQ(r.dims[0], 3);
  EXPECT_EQ(r.dims[1], 2);
  EXPECT_EQ(r.dims[2], 2);
  EXPECT_DOUBLE_EQ(r.spacing[1], 6.0);
  EXPECT_DOUBLE_EQ(r.origin[2], 30 + 1.5);
  for (int32_t l : r.labels)
    EXPECT_EQ(l, 3);
}

TEST(Resample, FactorOneIsIdentityAndBadFactorsThrow)
{
  LabelVolume v = random_volume(9, 4, 3);
  ResampleParams p;
  EXPECT_EQ(resample_majority(v, p).labels, v.labels);
  p.factor = 0;
  EXPECT_THROW(resample_majority(v, p), InvalidInputError);
  p.factor = 65;
  EXPECT_THROW(resample_majority(v, p), InvalidInputError);
}
