#pragma once
// How well a tetrahedral mesh reproduces the segmentation it came from.
#include <cstdint>
#include <map>

#include "label_volume.h"
#include "volume_mesh.h"

namespace biomesh
{
/// Voxel-centre agreement between a tet mesh and a label volume.
struct LabelAgreement
{
  int64_t voxels = 0; ///< voxel centres tested (all of them)
  int64_t agree = 0;  ///< centres whose containing tet carries the voxel's label (background:
                      ///< centres in no tet)
  /// Per label: voxels of that label and how many of them agree.
  std::map<int32_t, std::pair<int64_t, int64_t>> per_label;
  /// Voxel volume per label (voxel count x voxel volume).
  std::map<int32_t, double> voxel_volume;

  double fraction() const { return voxels ? double(agree) / double(voxels) : 1.0; }
};

/// For every voxel centre, the label of the tet containing it (the smallest label when a
/// centre lies on a face shared by tets of two labels; `background` when in no tet) is
/// compared with the voxel's label. Tets are visited once and test the centres inside their
/// bounding box: O(tets x voxels per tet box). Deterministic.
LabelAgreement label_agreement(
  const VolumeMesh& mesh, const LabelVolume& volume, int32_t background = 0);
/// The same on labels of any integer type read where they are (int8, uint8, int16, uint16,
/// int32): a 25 M-voxel uint8 scan need not be copied to int32 first.
template <typename T>
LabelAgreement label_agreement(
  const VolumeMesh& mesh, const LabelView<T>& volume, int32_t background = 0);
} // namespace biomesh
