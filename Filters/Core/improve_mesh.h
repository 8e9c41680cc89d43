#pragma once
// Volumetric mesh improvement for tetrahedra and hexahedra, in the spirit of the Mesquite
// toolkit (Brewer, Freitag Diachin, Knupp, Leurent, Melander, "The Mesquite Mesh Quality
// Improvement Toolkit", IMR 2003) and, for tets, with the topological operations of Klingner
// and Shewchuk ("Aggressive tetrahedral mesh improvement", IMR 2007).
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "cell_metrics.h" // tet_mean_ratio, hex_mean_ratio, count_inverted, ...
#include "param_ranges.h"
#include "progress.h"
#include "volume_mesh.h"

namespace biomesh
{
enum class ImproveMethod
{
  Laplacian = 0,      ///< each free node to the average of its edge neighbours (can invert!)
  SmartLaplacian = 1, ///< the Laplacian move only where the worst incident quality does not drop
  Untangle = 2,       ///< remove inverted elements (Knupp's untangling function)
  Shape = 3,          ///< minimise the inverse mean ratio (Knupp) over free nodes
  Full = 4,           ///< untangle, then shape optimisation interleaved with flips (tets)
};

/// What may happen to nodes on the boundary and on interfaces between materials.
enum class SurfaceNodes
{
  Fixed = 0, ///< never move
  Slide = 1, ///< move within the input surface (projected onto the triangles around them);
             ///< nodes on junction curves, creases (> `crease_angle`) and corners stay
};

/// Parameters of improve_mesh().
struct ImproveParams
{
  ImproveMethod method = ImproveMethod::Full;
  static constexpr ParamRange Method = ranges::closed("Method", 0, 4);
  /// Sweeps over the free nodes (Laplacian, smart Laplacian, shape), or the upper bound of
  /// sweeps for untangling. Default 20.
  int iterations = 20;
  static constexpr ParamRange NumberOfIterations = ranges::at_least("NumberOfIterations", 0);
  /// Tets only: interleave flips (2-3 face removal, edge removal: 3-2, 4-4 and up to 7
  /// tets around an edge) with the smoothing, keeping boundary and interface faces. Default true.
  bool topological = true;
  SurfaceNodes surface_nodes = SurfaceNodes::Slide;
  /// (named ...Range: a member SurfaceNodes would hide the enum.)
  static constexpr ParamRange SurfaceNodesRange = ranges::closed("SurfaceNodes", 0, 1);
  /// Surface nodes whose faces turn by more than this (degrees) are fixed in Slide mode.
  /// Default 10. A node sliding on a curved umbrella stays on the input triangles, but its
  /// faces then cut the umbrella's corners: at 25 degrees the default tet pipeline lost 2.1 %
  /// of a 24^3 ball's volume and 0.7 % of the 64^3 liver phantom's, at 10 degrees 0.4 % and
  /// 0.3 %, with the same worst tets (the envelope passes, `surface_envelope`, mend those).
  double crease_angle = 10.0;
  static constexpr ParamRange CreaseAngle = ranges::closed("CreaseAngle", 0, 90);
  /// Point ids that never move (e.g. electrodes).
  std::vector<int64_t> pinned;
  /// Point ids kept on an external surface (e.g. the nodes hex layer insertion put on a
  /// triangle surface): they move like free nodes, within the surface's tangent plane, and
  /// after every move `project` puts them back on the surface. Overrides the boundary /
  /// interface classification for these nodes (pinned still wins).
  std::vector<int64_t> projected;
  /// The projection for `projected` nodes: the surface point closest to x, and the surface
  /// normal there in *normal (may be left unset). Called from several threads at once.
  std::function<std::array<double, 3>(
    const std::array<double, 3>& x, std::array<double, 3>* normal)>
    project;
  /// Restrict the improvement to cells of these materials (others and their nodes stay).
  /// Empty (default): all.
  std::vector<int32_t> materials;
  /// Restrict to these cell ids (empty: all).
  std::vector<int64_t> cells;
  /// Stop the sweeps when the objective improves by less than this fraction. Default 1e-4.
  double tolerance = 1e-4;
  static constexpr ParamRange Tolerance = ranges::at_least("Tolerance", 0);
  /// Tets, Full method: how far (a length, in the mesh's units) the worst-cell passes may move
  /// a boundary or interface node off the input surface, in any direction, where sliding
  /// within the surface does not lift its cells above the quality bound. Junction-curve,
  /// crease and corner nodes move too (pinned and projected nodes never do); a node on the
  /// outer boundary moves out of the mesh only where no boundary face lies within four envelopes
  /// along its outward normal (else only into the mesh or along it). Cells stay valid,
  /// so interfaces stay conforming. 0 (default): nodes stay on the input surface. The tet
  /// pipeline sets it from the voxel size (TetPipelineParams::envelope).
  double surface_envelope = 0.0;
  static constexpr ParamRange SurfaceEnvelope = ranges::at_least("SurfaceEnvelope", 0);
  /// With surface_envelope: the moves off the surface change no material's volume by more than
  /// this fraction of it, summed over all of them (a move that would take a material's sum
  /// beyond it is refused; moves that bring it back are always allowed). Quality-driven moves
  /// alone grow small convex materials: +6.4 % for a 408-voxel organ of the 40^3 torso at a
  /// quarter-voxel envelope. Default 0.002 (0.2 %).
  double envelope_volume_budget = 0.002;
  static constexpr ParamRange EnvelopeVolumeBudget = ranges::closed("EnvelopeVolumeBudget", 0, 1);

  /// Throws InvalidInputError naming the property and its range for any value outside it
  /// (param_ranges.h).
  void validate() const;
};

/// Quality figures before and after.
struct ImproveReport
{
  int64_t free_nodes = 0, sliding_nodes = 0, fixed_nodes = 0;
  int64_t inverted_before = 0, inverted_after = 0;
  double min_quality_before = 0, min_quality_after = 0;   ///< mean ratio (1 = regular)
  double mean_quality_before = 0, mean_quality_after = 0; ///< mean ratio
  int sweeps = 0;
  int64_t moves = 0, flips23 = 0, edge_removals = 0;
  int64_t insertions = 0;         ///< nodes inserted (cavity insertions and edge splits)
  int64_t edge_splits = 0;        ///< of which interior edges split at tets with four surface nodes
  int64_t envelope_moves = 0;     ///< surface nodes moved off the input surface (envelope)
  double envelope_max_offset = 0; ///< the largest distance such a node ended from its input
  /// Wall seconds: smoothing sweeps, topology rounds (flips, insertions, splits), and the
  /// worst-cell rounds at the end (tets, Full method).
  double seconds_smoothing = 0, seconds_topology = 0, seconds_worst = 0;
  std::string note;
};

/// Improves node positions (and for tets, with `topological`, the connectivity) of a tet or
/// hex mesh. `Material` is unchanged; boundary and interface faces are kept (their nodes fixed
/// or sliding on them); pinned nodes never move. Guarantees: smart Laplacian and shape
/// optimisation never create an inverted element and never lower the minimum mean ratio of the
/// cells around a moved node; shape optimisation never raises the summed inverse mean ratio;
/// flips only replace tets by better ones. Free nodes are coloured so that nodes of one colour
/// share no cell and move in parallel; the result does not depend on the thread count.
/// \throw InvalidInputError empty mesh, unsupported cells, all nodes fixed, bad parameters.
VolumeMesh improve_mesh(const VolumeMesh& mesh, const ImproveParams& params,
  ImproveReport* report = nullptr, const ProgressFn& progress = {});
} // namespace biomesh
