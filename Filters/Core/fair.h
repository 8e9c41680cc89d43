#pragma once
// Fairing of multi-material surfaces: Taubin's lambda|mu low-pass filter (Taubin, "A signal
// processing approach to fair surface design", SIGGRAPH 1995) with equal or cotangent weights
// (Desbrun, Meyer, Schroeder, Barr, "Implicit fairing of irregular meshes using diffusion and
// curvature flow", SIGGRAPH 1999), applied to the whole partition at once: sheet vertices
// move with their sheet neighbours, junction-curve vertices along their curve, corners and
// pinned points stay.
#include <cstdint>
#include <functional>
#include <map>
#include <vector>

#include "progress.h"
#include "surface_mesh.h"
#include "surface_wedges.h"

namespace biomesh
{
enum class FairWeighting
{
  Uniform = 0,   ///< equal edge weights (umbrella operator)
  Cotangent = 1, ///< Desbrun's curvature-normal weights (cot a + cot b)/2, recomputed each step
};

/// Parameters of fair().
struct FairParams
{
  /// lambda|mu step pairs. Default 30.
  int iterations = 30;
  static constexpr ParamRange NumberOfIterations = ranges::at_least("NumberOfIterations", 0);
  /// Positive (shrinking) step factor lambda. Default 0.5.
  double lambda = 0.5;
  static constexpr ParamRange Lambda = ranges::open("Lambda", 0, 1);
  /// Pass-band frequency k_PB = 1/lambda + 1/mu (Taubin recommends 0.01-0.1); mu follows as
  /// 1 / (k_PB - 1/lambda). Default 0.1 (mu = -0.526).
  double pass_band = 0.1;
  static constexpr ParamRange PassBand = ranges::closed("PassBand", 0.001, 1);
  /// Explicit mu (< -lambda) overriding pass_band when non-zero. Default 0.
  double mu = 0.0;
  static constexpr ParamRange Mu = ranges::finite("Mu");
  FairWeighting weighting = FairWeighting::Uniform;
  static constexpr ParamRange Weighting = ranges::closed("Weighting", 0, 1);
  /// Move junction-curve vertices along their curves (1D smoothing). Default true.
  bool smooth_curves = true;
  /// Point ids that never move.
  std::vector<int64_t> pinned;
  /// Hold the stars of pinches: the vertices of every face around a pinch edge (four faces
  /// of one material pair: two voxels of a material touching only along that edge) stay where
  /// they are. Smoothing rounds a one-voxel column and closes its sectors at the pinch to the
  /// wedge floor, leaving tets there no room (the 11-tissue thorax's one-voxel ribs, diagonal
  /// chains of voxels: SJ 0.075 and 7 degrees at 0.7 x 0.7 x 2.5 mm, 128x128x111; held, 0.198
  /// and 18.7). The stars keep their four right-angled sectors. Default false: a surface for
  /// other uses (hex layer insertion, viewing) is better smooth there (the real CT skull's layers
  /// at 4 mm hexes folded with the stars held); the tet pipeline turns it on
  /// (TetPipelineParams::hold_pinches).
  bool hold_pinches = false;
  /// Labels that are copies of one material (the TetGen blocks' labels, tet_blocks.h): the
  /// material a label copies (empty: every label is its own). The bubble rule below then sees
  /// through the seams between copies: a thin tube cut by a seam is still one closed component
  /// of one material pair, kept where fairing would shrink it (the Thin phantom's one-voxel
  /// tube, cut by a seam and faired as two open pieces, went from 24 to 594 voxel volumes).
  std::function<int32_t(int32_t)> original_label;
  /// After smoothing, undo the moves of vertices whose triangles intersect others (growing the
  /// undone region until the surface is intersection free). Default true.
  bool prevent_intersections = true;
  /// With prevent_intersections: the same undoing for vertices at edges where a material's
  /// wedge (the angle of its sector between two faces, see surface_wedges.h) ends below
  /// `wedge.material_deg` (a background sector below `wedge.background_deg`), unless the input
  /// was already that thin there. Smoothing flattens 1-2 voxel structures into folds that TetGen
  /// fails on (the real liver's 2-voxel label 84 ended at 0.66 degrees), and a material wedge
  /// bounds the dihedral angles of the tets in it. Default: WedgeFloor's 20 / 1 degrees.
  WedgeFloor wedge;
  /// With prevent_intersections: the same undoing for the ends of chords (sheet edges between
  /// two junction-curve or corner vertices, which decimation cannot remove) that smoothing
  /// shortened below this fraction of their input length. Two junction curves one voxel apart
  /// otherwise slide together into needles (the real liver: 3e-4 voxel). Default 0.25.
  double min_chord = 0.25;
  static constexpr ParamRange MinimumChord = ranges::closed("MinimumChord", 0, 1);
  /// With prevent_intersections: the same undoing for the vertices of triangles whose three
  /// vertices are all junction-curve or corner vertices (decimation's relaxation cannot move
  /// them) and whose smallest angle the smoothing took below this many degrees (and below the
  /// input's). Smoothing a junction curve that turns around one voxel face pulls its middle
  /// vertex onto the chord between two corners: a cap of 0.00-0.03 degrees, whose tets were the
  /// worst of random label volumes (0.05 degrees). Default 10.
  double min_feature_face_angle = 10.0;
  static constexpr ParamRange MinimumFeatureFaceAngle =
    ranges::closed_open("MinimumFeatureFaceAngle", 0, 60);
  /// After smoothing, give every material back its volume: each material pair's sheet moves
  /// by one common offset along its normals (the minimum-norm offsets that balance all the
  /// materials' volumes at once). Taubin's filter is not volume-preserving: it inflated the
  /// 64^3 torso's 1080-voxel spine by 3.5 %. Default true.
  bool preserve_volumes = true;

  /// Throws InvalidInputError naming the property and its range for any value outside it, or
  /// for a mu (given or from the pass band) not below -lambda (param_ranges.h).
  void validate() const;
};

/// What fair() did.
struct FairReport
{
  int64_t sheet_vertices = 0, curve_vertices = 0, corners = 0, pinned = 0;
  int64_t pinch_held = 0; ///< vertices held by hold_pinches (pinch edges' ends and their rings)
  int64_t reverted_vertices = 0; ///< moves undone to avoid intersections and thin wedges
  int64_t thin_wedge_edges = 0; ///< edges whose wedges the smoothing made too thin (before undoing)
  int64_t short_chords = 0;     ///< chords it squeezed below min_chord (before undoing)
  int64_t flat_feature_faces = 0; ///< feature faces it flattened below min_feature_face_angle
  int reverted_rounds = 0;
  int64_t resmoothed_vertices = 0; ///< of those, smoothed again by plain averaging (no fold)
  int64_t ear_flips = 0;           ///< chords flipped so that no triangle has two curve edges
  /// Closed components of one material pair without junctions (e.g. a stray voxel) that the
  /// fairing would have shrunk to less than half their volume: kept as they were.
  int64_t kept_bubbles = 0;
  double mu = 0;
  /// The largest sheet offset preserve_volumes applied (surface units).
  double volume_offset = 0;
};

/// Volume each material encloses (a face adds to materials[2f], takes from materials[2f+1]).
std::map<int32_t, double> surface_material_volumes(const SurfaceMesh& s);

/// Moves the sheet vertices of each material pair by one common offset along their normals so
/// that every material gets back its `target` volume (minimum-norm offsets, two Newton rounds;
/// junction-curve vertices, corners and `pinned` stay). Returns the largest offset.
double restore_material_volumes(
  SurfaceMesh& s, const std::map<int32_t, double>& target, const std::vector<int64_t>& pinned = {});

/// mu for a given lambda and pass band.
double taubin_mu(double lambda, double pass_band);

/// Fairs a triangle surface with `materials`. Orientation and materials are kept; point
/// positions change, and where a triangle has two junction-curve edges (an "ear", common at
/// stair-step curve corners) its third edge is flipped first so that smoothing the curve cannot
/// fold it. Closed components of one material pair without junctions that Taubin's filter
/// would shrink to less than half their volume (a stray voxel becomes a flat speck otherwise)
/// keep their input shape (FairReport::kept_bubbles). Parallel over vertices with
/// double-buffered positions: the result does not depend on the thread count.
/// \throw InvalidInputError non-triangles, missing materials, bad parameters.
SurfaceMesh fair(const SurfaceMesh& surface, const FairParams& params, FairReport* report = nullptr,
  const ProgressFn& progress = {});
} // namespace biomesh
