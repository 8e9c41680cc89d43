#pragma once
// A segmented scan held as plain arrays: one integer label per voxel.
#include <array>
#include <cstdint>
#include <vector>

#include "param_ranges.h"
#include "progress.h"

namespace biomesh
{
/// Label volume on a regular grid. Voxel (i,j,k) has its centre at origin + (i,j,k)*spacing
/// (VTK's vtkImageData convention) and is the box of size `spacing` around that centre.
/// Labels are stored x fastest: index = i + nx*(j + ny*k).
struct LabelVolume
{
  std::array<int64_t, 3> dims{ 0, 0, 0 };
  std::array<double, 3> spacing{ 1, 1, 1 };
  std::array<double, 3> origin{ 0, 0, 0 };
  std::vector<int32_t> labels;

  int64_t voxel_count() const { return dims[0] * dims[1] * dims[2]; }
  int64_t index(int64_t i, int64_t j, int64_t k) const { return i + dims[0] * (j + dims[1] * k); }
  int32_t at(int64_t i, int64_t j, int64_t k) const { return labels[index(i, j, k)]; }
  double voxel_volume() const { return spacing[0] * spacing[1] * spacing[2]; }
};

/// A label volume whose labels (of any integer type T) live elsewhere, e.g. in a vtkDataArray:
/// the algorithms that take one avoid converting a scan to int32 first (for a 25 M-voxel
/// uint8 volume that copy costs more than the stair-step extraction itself).
template <typename T>
struct LabelView
{
  const T* labels = nullptr;
  std::array<int64_t, 3> dims{ 0, 0, 0 };
  std::array<double, 3> spacing{ 1, 1, 1 };
  std::array<double, 3> origin{ 0, 0, 0 };
  int64_t voxel_count() const { return dims[0] * dims[1] * dims[2]; }
};

/// View of a LabelVolume's own labels.
inline LabelView<int32_t> view_of(const LabelVolume& v)
{
  LabelView<int32_t> w;
  w.labels = v.labels.data();
  w.dims = v.dims;
  w.spacing = v.spacing;
  w.origin = v.origin;
  return w;
}

/// An int32 copy of a view.
template <typename T>
LabelVolume to_volume(const LabelView<T>& v);

/// Throws InvalidInputError unless dims are positive and spacing positive and finite.
void validate_geometry(const std::array<int64_t, 3>& dims, const std::array<double, 3>& spacing,
  const std::array<double, 3>& origin);

/// Throws InvalidInputError unless dims are positive, labels has one entry per voxel and the
/// spacing is positive and finite.
void validate(const LabelVolume& volume);

/// Sorted distinct labels with their voxel counts.
struct LabelCount
{
  int32_t label;
  int64_t voxels;
};
std::vector<LabelCount> label_histogram(const LabelVolume& volume);
/// The same on labels of any integer type read where they are (int8 ... int32).
template <typename T>
std::vector<LabelCount> label_histogram(const LabelView<T>& volume);

/// Replaces every label not in `keep` by `background` (keep empty: nothing changes).
void keep_labels(LabelVolume& volume, const std::vector<int32_t>& keep, int32_t background);

/// Parameters of resample_majority().
struct ResampleParams
{
  /// Integer reduction factor per axis (1 = no change). Default 1.
  int factor = 1;
  static constexpr ParamRange ResampleFactor = ranges::closed("ResampleFactor", 1, 64);
  /// Label that loses ties: on a tie the smallest non-background label among the tied ones
  /// wins, so thin structures are not eaten by the background. Default 0.
  int32_t background = 0;

  /// Throws InvalidInputError naming the property and its range for any value outside it
  /// (param_ranges.h).
  void validate() const;
};

/// Downsamples by an integer factor with a majority vote over each factor^3 block (blocks at
/// the upper borders may be partial). Output voxel I covers input voxels [f*I, f*I+f), its
/// centre is at origin + (f*I + (f-1)/2) * spacing and its spacing is f * spacing.
/// Multithreaded over output slices; deterministic.
LabelVolume resample_majority(
  const LabelVolume& volume, const ResampleParams& params, const ProgressFn& progress = {});
/// The same on a view (instantiated for int8, uint8, int16, uint16, int32 labels).
template <typename T>
LabelVolume resample_majority(
  const LabelView<T>& volume, const ResampleParams& params, const ProgressFn& progress = {});

/// Bytes the label array of a volume with these dimensions needs.
inline int64_t label_bytes(const std::array<int64_t, 3>& dims)
{
  return dims[0] * dims[1] * dims[2] * int64_t(sizeof(int32_t));
}
} // namespace biomesh
