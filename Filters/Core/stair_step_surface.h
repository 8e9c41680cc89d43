#pragma once
// Label volume to the exact stair-step boundary surface of every material at once.
#include <array>
#include <cstdint>
#include <vector>

#include "label_volume.h"
#include "progress.h"
#include "surface_mesh.h"

namespace biomesh
{
/// Whether stair_step_surface() cuts the voxel faces into near-square pieces.
enum class SquareFaces : int
{
  Off = 0,
  On = 1,  ///< whenever the voxels are not isotropic (some edge is cut into 2 or more pieces)
  Auto = 2 ///< when the voxel faces' triangles have an angle below StairStepParams::auto_angle
};

/// Parameters of stair_step_surface().
struct StairStepParams
{
  /// Label treated as empty space; also the label assumed outside the volume. Default 0.
  int32_t background = 0;
  /// Labels to keep; every other label is merged into the background. Empty (default): all.
  std::vector<int32_t> keep;
  /// Integer resampling factor applied first, by majority vote (resample_majority). Default 1.
  int resample = 1;
  static constexpr ParamRange ResampleFactor = ResampleParams::ResampleFactor;
  /// Output triangles (true, default; each voxel face split along one diagonal) or quads.
  bool triangles = true;
  /// Anisotropic voxels: each voxel face is cut into near-square pieces, every edge along
  /// axis a into round(spacing[a] / smallest spacing) equal parts (split_anisotropic_faces()),
  /// so that the faces along a CT's coarse slice axis are not slivers (0.7 x 2.5 mm: 15.6
  /// degree triangles, which leave decimation no collapse that keeps its angle floor). The
  /// shape is unchanged: the new points lie exactly on the voxel edges and faces.
  /// Default Auto: cut only where the uncut faces would be thinner than the surface stages can
  /// mend (auto_angle). Measured (algorithms.md): at 0.7 x 0.7 x 2.5 mm cutting is what lets
  /// the decimation work within its angle floor, while at a liver CT's 0.62 x 0.62 x 1.33 mm
  /// (25 degree triangles, which the decimation coarsens well) cutting cost thin labels volume.
  SquareFaces square_faces = SquareFaces::Auto;
  static constexpr ParamRange SquareFacesMode = ranges::closed("SquareFaces", 0, 2);
  /// Auto cuts when the smaller angle of a voxel face's triangle, atan(short edge / long edge),
  /// is below this (degrees), i.e. when the longest spacing exceeds the smallest by more than
  /// 1 / tan(auto_angle). The tet pipeline passes its decimation's finishing angle (22: faces
  /// thinner than what the decimation's clean-up is there to remove; a ratio above 2.48).
  /// Default 22.
  double auto_angle = 22.0;

  /// Throws InvalidInputError naming the property and its range for any value outside it
  /// (param_ranges.h).
  void validate() const;
};

/// How many pieces square_faces cuts an edge along each axis into: round(spacing[a] /
/// smallest spacing), at least 1.
std::array<int, 3> square_face_pieces(const std::array<double, 3>& spacing);

/// The pieces stair_step_surface() cuts each axis's edges into under `params` (all 1: no cut).
std::array<int, 3> square_face_pieces(
  const StairStepParams& params, const std::array<double, 3>& spacing);

/// Cuts every face of an axis-aligned quad surface (a stair-step surface, verts_per_face 4)
/// into pieces[a] x pieces[b] quads, where a and b are the axes of its edges; points on an edge
/// are shared by every face around it. Exact: new coordinates are interpolated along one axis
/// at a time, so the pieces of an edge stay exactly on its line. Materials are copied.
SurfaceMesh split_anisotropic_faces(const SurfaceMesh& quads, const std::array<int, 3>& pieces);

/// Builds one surface holding every face between two voxels of different labels exactly once
/// (voxels outside the volume count as background), with merged points at voxel corners and
/// the labels of both sides on each face (see SurfaceMesh for the orientation convention).
/// The result partitions space: every material's boundary is closed and consistently
/// oriented. Edges are non-manifold where three or more materials meet, and also where voxels
/// of one material touch only along an edge (diagonal contact): points are never duplicated.
///
/// Memory: labels of the (resampled) volume plus ~1.6 bits per voxel corner for the point
/// index, plus the output. Time: linear in voxels, multithreaded over slices with
/// parallel_for; output order depends only on the input (not on the thread count).
///
/// \throw InvalidInputError for an invalid volume (see validate()).
SurfaceMesh stair_step_surface(
  const LabelVolume& volume, const StairStepParams& params, const ProgressFn& progress = {});

/// The same on labels of type T read in place (instantiated for int8, uint8, int16, uint16,
/// int32): no int32 copy of the scan unless labels are filtered (`keep`).
template <typename T>
SurfaceMesh stair_step_surface(
  const LabelView<T>& volume, const StairStepParams& params, const ProgressFn& progress = {});
} // namespace biomesh
