#pragma once
// Hexes straight from a label grid (one per voxel, or per block of a majority-vote
// resampling), and regular box-filling hex grids.
#include <array>
#include <cstdint>
#include <vector>

#include "label_volume.h"
#include "progress.h"
#include "volume_mesh.h"

namespace biomesh
{
struct HexFromLabelsParams
{
  /// Majority-vote downsampling factor (1 = one hex per voxel). Default 1.
  int resample = 1;
  static constexpr ParamRange ResampleFactor = ResampleParams::ResampleFactor;
  /// The label that is not meshed (unless include_background). Default 0.
  int32_t background = 0;
  /// Labels to mesh; empty (default): every label but the background.
  std::vector<int32_t> keep;
  /// Mesh the background too (a box-filling mesh). Default false.
  bool include_background = false;

  /// Throws InvalidInputError naming the property and its range for any value outside it
  /// (param_ranges.h).
  void validate() const;
};

struct HexFromLabelsReport
{
  int64_t hexes = 0, nodes = 0;
  std::array<int64_t, 3> dims{ 0, 0, 0 }; ///< of the (resampled) grid
  std::array<double, 3> spacing{ 0, 0, 0 };
};

/// One hexahedron per (resampled) voxel of the kept labels, in VTK order, with nodes shared by
/// every hex that touches them (conformal across materials), `material` = the voxel's label.
/// Each hex is its voxel's box (spacing wide around the centre origin + index * spacing); with
/// resampling by F, the hex of block I spans origin + (F*I - 1/2) * spacing to origin +
/// (F*I + F - 1/2) * spacing per axis, exactly the input voxels it was voted from (the last,
/// partial block at an upper border is a full block, as resample_majority places it).
/// Memory: 64 bytes of connectivity + 4 of label per hex + 24 per node (about one node per
/// hex in solid regions), plus one bit per grid corner while building.
/// \throw InvalidInputError empty volume, nothing left to mesh, bad factor.
VolumeMesh hex_from_labels(const LabelVolume& labels, const HexFromLabelsParams& params = {},
  HexFromLabelsReport* report = nullptr, const ProgressFn& progress = {});

/// A box [lo, hi] filled with cubes of edge about h (the count per axis is rounded up, the
/// spacing adjusted to fit exactly), all with `label`. h must lie in kHexCellSize.
inline constexpr ParamRange kHexCellSize = ranges::above("CellSize", 0);
VolumeMesh regular_hex_grid(
  const std::array<double, 3>& lo, const std::array<double, 3>& hi, double h, int32_t label = 0);
} // namespace biomesh
