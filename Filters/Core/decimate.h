#pragma once
// Topology-preserving quadric edge-collapse decimation of multi-material surfaces, after
// Garland and Heckbert ("Surface simplification using quadric error metrics", SIGGRAPH 1997),
// working on the whole non-manifold partition: sheets, junction curves and corners.
#include <array>
#include <cstdint>
#include <vector>

#include "progress.h"
#include "surface_mesh.h"
#include "surface_wedges.h"

namespace biomesh
{
/// Parameters of decimate().
struct DecimateParams
{
  /// Fraction of the triangles to remove. Default 0.9.
  double target_reduction = 0.9;
  static constexpr ParamRange TargetReduction = ranges::closed_open("TargetReduction", 0, 1);
  /// Largest allowed quadric error, as a distance (square root of the summed squared distances
  /// to the planes of the original faces merged into a vertex), in surface units; collapses
  /// beyond it are not made. 0 (default): twice the median input edge length (two voxels
  /// for stair-step surfaces; the sum over many planes overestimates the distance: measured
  /// Hausdorff distances stay near half a voxel). Negative: no bound.
  double max_error = 0.0;
  static constexpr ParamRange MaximumError = ranges::finite("MaximumError");
  /// No collapse may create a triangle with an angle below this (degrees), unless the
  /// triangles it replaces were already worse. Default 15.
  double min_angle = 15.0;
  static constexpr ParamRange MinimumAngle = ranges::closed_open("MinimumAngle", 0, 60);
  /// Longest edge a collapse may create, as a multiple of the median input edge (one voxel on
  /// stair-step surfaces); 0 (default): no bound. Large flat regions otherwise end as a few
  /// huge triangles, which TetGen must keep when the boundary is preserved (-Y) and which
  /// leave badly shaped tets under them.
  double max_edge = 0.0;
  static constexpr ParamRange MaximumEdge = ranges::at_least("MaximumEdge", 1).or_zero();
  /// Thickness sizing: no collapse may lengthen an edge beyond this multiple of the local
  /// thickness at its ends, the distance across the material layer to the nearest facing
  /// sheet (face_thickness(), surface_thickness.h; a vertex takes the thinnest of its input
  /// faces). A layer thinner than the triangles around it is otherwise bridged by flat tets:
  /// the tissue between the 160^3 torso's lungs and its top (slivers of 6 degrees that no
  /// improvement mends). 0 turns it off. Default 2.
  double thickness_factor = 2.0;
  static constexpr ParamRange ThicknessFactor =
    ranges::closed("ThicknessFactor", 0.5, 1e6).or_zero();
  /// Largest change of a face normal a collapse may cause, degrees (< 90 rejects flips).
  /// Default 60.
  double max_normal_change = 60.0;
  static constexpr ParamRange MaximumNormalChange =
    ranges::open_closed("MaximumNormalChange", 0, 180);
  /// Place sheet vertices so that the volume on either side of their sheet is unchanged
  /// (a linear constraint on the quadric optimum). Default true.
  bool preserve_volume = true;
  /// Keep the boundary of an open surface fixed (its vertices are corners). When false,
  /// boundary curves are simplified like junction curves. Default true.
  bool preserve_boundary = true;
  /// Refuse collapses whose new triangles would intersect other triangles. Default true.
  bool prevent_intersections = true;
  /// After the collapses, flip sheet edges where that raises the smaller angle of the two
  /// triangles (nearly flat pairs only, no new intersection). Default true.
  bool flip_edges = true;
  /// Tangential relaxation passes after decimation: sheet vertices slide towards the centroid
  /// of their neighbours and are projected back onto the input sheet, with edge flips in
  /// between, so that triangles get rounder (what TetGen's quality refinement needs). 0 turns
  /// it off. Default 3 (more passes measured no better).
  int relax_iterations = 3;
  static constexpr ParamRange RelaxIterations = ranges::at_least("RelaxIterations", 0);
  /// A last clean-up after the relaxation: triangles with an angle below this (degrees) get
  /// an edge flip, else a collapse of their shortest edge (new triangles still bounded by
  /// min_angle), then one more relaxation pass. Fewer thin triangles for TetGen to stand
  /// tets on (torso 128^3: triangles under 20 degrees 449 -> 51). 0 turns it off. Default 22.
  double finish_angle = 22.0;
  static constexpr ParamRange FinishAngle = ranges::closed_open("FinishAngle", 0, 60);
  /// Point ids that must stay (e.g. electrodes); they are never removed or moved.
  std::vector<int64_t> pinned;
  /// No collapse, flip or relaxation move may leave a material wedge (the angle of a
  /// material's sector between two faces around an edge, see surface_wedges.h) below
  /// `wedge.material_deg`, or a background sector below `wedge.background_deg`, unless the
  /// edges it changes were already thinner. Collapses otherwise fold 1-2 voxel structures flat
  /// (the real liver's label 84 and a vessel's exit ended at 0 degrees: TetGen then fails), and
  /// a material wedge bounds the dihedral angles of the tets in it. Default: WedgeFloor's
  /// 20 / 1 degrees.
  WedgeFloor wedge;
  /// Blocks decimated in parallel (then one pass over their seams): the faces are cut into
  /// this many slabs of about equal count across the axis of the box with the most voxels
  /// (voxel_spacing; the longest axis when it is unknown). 1: one block (the serial
  /// decimation). 0 (default): one block under 100,000 triangles, else two per 800,000
  /// triangles begun, at most 8 (an even count, for two or more cores). The result depends on the
  /// block count, never on the thread count.
  int blocks = 0;
  static constexpr ParamRange Blocks = ranges::closed("Blocks", 0, 64);
  /// The voxel spacing of the label image the surface was extracted from (after resampling),
  /// or zeros when unknown. The blocks are cut across the axis with the most voxels, not the
  /// longest in millimetres: across a CT's thick slices the seams left four times the serial
  /// decimation's triangles below min_angle. Set by the tet pipeline; the Decimate filter takes
  /// the `VoxelSpacing` field array the surface filters write. Default unknown.
  std::array<double, 3> voxel_spacing{ 0, 0, 0 };

  /// Throws InvalidInputError naming the property and its range for any value outside it
  /// (param_ranges.h).
  void validate() const;
};

/// What decimate() did.
struct DecimateReport
{
  int64_t input_faces = 0, output_faces = 0;
  int64_t collapses = 0;
  int64_t rejected_thickness = 0; ///< collapses refused by the thickness sizing
  int64_t flips = 0;
  /// Triangles still below min_angle after the clean-up (e.g. between corners that cannot move).
  int64_t small_angle_faces = 0;
  int64_t relaxed_moves = 0; ///< vertex moves made by the relaxation
  /// The finishing clean-up (finish_angle) was undone because it made the surface touch
  /// itself (seen where the input has distinct vertices at one position).
  bool finish_dropped = false;
  /// Sheet vertices with three faces removed by the finish.
  int64_t valence3_removed = 0;
  /// Candidate collapses refused, by reason.
  int64_t rejected_topology = 0, rejected_normal = 0, rejected_angle = 0, rejected_intersection = 0,
          rejected_length = 0, rejected_error = 0;
  int64_t rejected_wedge = 0; ///< collapses refused for a material wedge below the floor
  /// Intersections found in the result as a whole, each undone by redoing the decimation with
  /// the vertices there pinned (0 on nearly every input).
  int64_t redone_intersections = 0;
  double max_error_used = 0;
  /// The largest sheet offset the final volume restoration applied (0: none or dropped).
  double volume_offset = 0;
  /// Vertices the volume restoration held where its offsets folded or crossed the surface.
  int64_t volume_held_vertices = 0;
  /// Wall seconds by phase: setup (classification, quadrics, thickness, grid, heap), collapses,
  /// clean-up (flips, small angles, relaxation, finish), checks of the whole result for
  /// intersections (and the redos they cause), volume restoration.
  int blocks = 1; ///< the blocks decimated in parallel (1: serial)
  /// The axis (0 x, 1 y, 2 z) the blocks were cut across (-1: serial): the one with the most
  /// voxels across the surface's box (voxel_spacing), or the longest when the spacing is unknown.
  int block_axis = -1;
  double seconds_setup = 0, seconds_collapse = 0, seconds_cleanup = 0, seconds_check = 0,
         seconds_volume = 0;
};

/// Decimates a closed or open triangle surface with `materials` by edge collapses ordered by
/// quadric error. Vertices are classified as in classify_surface(): corners never move and
/// are never removed; curve vertices only collapse along their curve (onto a neighbour on the
/// curve or the midpoint between); sheet vertices collapse within their sheet, to the
/// (volume-preserving) quadric optimum. A collapse is refused when it would break the link
/// condition (change topology: no new non-manifold edge, genus and connectivity of every
/// sheet kept), merge two sheets or curves, flip or turn a face normal too far, create a
/// triangle below the minimum angle, create an intersection, or exceed the error bound.
/// Output: the surviving points (compacted, in their original order) and faces, `materials`
/// kept per face. Sequential (priority order), deterministic.
/// \throw InvalidInputError non-triangles, missing materials, bad parameters.
SurfaceMesh decimate(const SurfaceMesh& surface, const DecimateParams& params,
  DecimateReport* report = nullptr, const ProgressFn& progress = {});
} // namespace biomesh
