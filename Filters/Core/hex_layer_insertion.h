#pragma once
// Conformal hex meshes by inserting layers of hexes along a triangle surface into an existing
// hex mesh (after S. Shepherd's pillowing approach as used by the BioMesh3D paper: mark the
// hexes the surface cuts, flood fill the rest into two sides, give the cut hexes to one side,
// pull the sides apart along their quad interface, project the interface onto the surface and
// fill the gap with two layers of hexes).
#include <cstdint>
#include <vector>

#include "improve_mesh.h"
#include "progress.h"
#include "surface_mesh.h"
#include "volume_mesh.h"

namespace biomesh
{
/// Side 1 is the inside of a closed surface (by winding number, whatever its orientation) or,
/// for an open surface, the side its normals point away from; side 2 the other.
enum class HexSide
{
  Side1 = 1,
  Side2 = 2
};
enum class KeepSides
{
  Both = 0,
  Side1 = 1,
  Side2 = 2
};

/// How the materials of the input's hexes follow the surface.
enum class LayerMaterials
{
  /// side1_label / side2_label (or the input's material where negative).
  Labels = 0,
  /// For a multi-material grid (e.g. from a label image): each input material belongs to the
  /// side where most of its hexes lie; a hex on the other side of the surface takes the material
  /// of the nearest hex of its own side whose material belongs there (breadth-first over faces
  /// within the side). So the surface becomes the one interface between the two sides'
  /// materials.
  /// Input interfaces that this removes (their two materials now one) no longer hold their
  /// nodes; nodes on the interfaces that remain (between two materials of one side) slide
  /// within them in the improvement (their creases, junction curves and corners stay) and stay
  /// in the worst-cell pass. The side labels are not used.
  Regions = 1
};

/// Pinches: where two pieces of one side of a closed surface touch along an edge or at a
/// vertex (non-manifold edges with 4, 6, ... triangles; vertices whose triangles form several
/// fans joined across manifold edges: voxels touching along an edge or at a corner in a
/// stair-step surface), the hex interface keeps the band side (the side the cut hexes join)
/// connected through the pinch, and both of its passes through the pinch would be projected
/// onto it: hexes of zero width (issue 24's CT skull at 2 mm: 3 hexes stayed inverted). The
/// layers follow instead the boundary of the band side united with a tube of radius
/// kHexLayerNeckRadius x the mean interface edge length around every pinch (the points within
/// that radius of a non-manifold edge or vertex): a neck one cell wide. A surface node there lies
/// at exactly that radius from the pinch, on the other side of the surface, so within that radius
/// of the surface but off it (on_surface 2, LayerInsertionReport::neck_nodes and max_neck_offset).
/// Every other surface node lies on the surface. 0.5: a neck as wide as a cell, about as wide as
/// the column of cut hexes through the pinch, so the layer hexes there keep about the shape of the
/// others.
inline constexpr double kHexLayerNeckRadius = 0.5;

struct LayerInsertionParams
{
  /// Side the hexes cut by the surface join. Default Side1.
  HexSide intersected = HexSide::Side1;
  static constexpr ParamRange IntersectedSide = ranges::closed("IntersectedSide", 1, 2);
  /// Material of side-1 / side-2 hexes (and of their new layer); negative: keep the input's
  /// `material`. Defaults: side 1 becomes 1, side 2 keeps its material.
  int32_t side1_label = 1;
  int32_t side2_label = -1;
  /// Labels (default) or Regions (a multi-material grid; the side labels are not used).
  LayerMaterials materials = LayerMaterials::Labels;
  static constexpr ParamRange Materials = ranges::closed("Materials", 0, 1);
  /// Nodes of the input on an earlier inserted surface (the wrapper passes the input's
  /// OnSurface nodes): they stay where they are and stay marked in on_surface. One that the
  /// new interface would have to move (the surfaces closer than the grid resolves) is an
  /// error. Default none.
  std::vector<int64_t> earlier_surface_nodes;
  /// Which hexes the output keeps. Default both.
  KeepSides keep = KeepSides::Both;
  static constexpr ParamRange Keep = ranges::closed("Keep", 0, 2);
  /// Distance of each pulled-apart interface node from the surface, as a fraction of the local
  /// hex edge length. Default 0.35.
  double offset = 0.35;
  static constexpr ParamRange Offset = ranges::open("Offset", 0, 0.5);
  /// Untangle and shape-optimise the hexes around the new layers (new surface nodes slide on
  /// the surface; nodes on earlier interfaces stay put). Default true.
  bool improve = true;
  /// Improvement sweeps. Default 30 (20 left the worst hex of a decimated body surface at SJ
  /// 0.196, 30 at 0.213; the sweeps stop earlier once they converge).
  int iterations = 30;
  static constexpr ParamRange NumberOfIterations = ranges::closed("NumberOfIterations", 0, 1000);
  /// Worst-cell pass after the improvement: the nodes of hexes whose scaled Jacobian is below
  /// this move (surface nodes on the surface) to where the smallest scaled Jacobian of their
  /// hexes is largest; nodes that share no hex move at the same time, in colours, so the
  /// result does not depend on the thread count. Default 0.4; 0: off.
  double target_scaled_jacobian = 0.4;
  static constexpr ParamRange TargetScaledJacobian = ranges::closed("TargetScaledJacobian", 0, 1);
  /// The improvement covers the new layers and this many rings of hexes around them. Default 3.
  int rings = 3;
  static constexpr ParamRange Rings = ranges::closed("Rings", 0, 20);
  /// Refuse self-intersecting surfaces. Default true.
  bool check_intersections = true;

  /// Throws InvalidInputError naming the property and its range for any value outside it
  /// (param_ranges.h).
  void validate() const;
};

struct LayerInsertionReport
{
  int64_t intersected = 0;      ///< hexes the surface cuts
  int64_t side1 = 0, side2 = 0; ///< input hexes on each side after assignment
  int64_t manifold_fixes =
    0; ///< hexes moved to the intersected side to make the interface manifold
  int64_t interface_quads = 0; ///< = new hexes per layer
  int64_t surface_nodes = 0;   ///< nodes put on the surface
  double max_projection = 0;   ///< largest interface-node move onto the surface / local edge length
  /// Interface nodes with a copy placed along the surface's normal instead of the interface's
  /// (which would have put it on the other side of the surface).
  int64_t redirected_copies = 0;
  bool closed_surface = false;
  int64_t relabelled = 0; ///< input hexes given their side's material (Regions)
  /// Pinches of a closed surface: non-manifold edges, and non-manifold vertices not on one.
  int64_t pinch_edges = 0, pinch_vertices = 0;
  double neck_radius = 0; ///< radius of the necks around them (0: no pinch), surface units
  /// Surface nodes on a neck (on_surface 2: off the surface, at neck_radius from a pinch) and
  /// the largest distance of one from the surface (<= neck_radius).
  int64_t neck_nodes = 0;
  double max_neck_offset = 0;
  int64_t inverted_before_improvement = 0;
  int64_t inverted_after = 0; ///< without improvement (with it, any is an error)
  /// The improvement's report. It runs on the hexes within `rings` of the layers, copied out
  /// with their nodes, so its node counts and qualities are those of these hexes.
  ImproveReport improve;
  int64_t worst_cell_moves = 0;   ///< node moves of the worst-cell pass
  double min_scaled_jacobian = 0; ///< over the hexes the improvement covered, at the end
  /// Wall time of the stages: checks, marking, sides (flood fill), manifold repair, layers,
  /// improvement, worst-cell pass.
  double seconds_check = 0, seconds_mark = 0, seconds_sides = 0, seconds_manifold = 0,
         seconds_layers = 0, seconds_improve = 0, seconds_worst_cells = 0;
};

struct LayerInsertionResult
{
  VolumeMesh mesh;
  std::vector<uint8_t> side; ///< per cell: 1 or 2
  /// Per point: 1 for the nodes on the surface (and the earlier_surface_nodes kept), 2 for the
  /// surface nodes on a neck around a pinch (kHexLayerNeckRadius: off the surface by at most
  /// report.neck_radius, at that distance from a non-manifold edge or vertex).
  std::vector<uint8_t> on_surface;
};

/// Inserts two layers of hexes along `surface` (triangles) into the hex mesh `hexes` and
/// returns the conformal result (every interior quad shared by two hexes, no hanging nodes).
/// Repeatable: with LayerMaterials::Labels, nodes on interfaces between materials of the
/// input stay where they are; with Regions, the interfaces the new surface replaces are
/// released and the others slide within themselves; earlier_surface_nodes stay in both.
/// \throw InvalidInputError not hexes / not triangles, empty inputs, a surface outside the
/// grid, a self-intersecting surface (the faces named), a grid too coarse to resolve the
/// surface (the topology of the hex interface differs from the surface's, or hexes stay
/// inverted after improvement; the place named). Without improvement inverted hexes are only
/// counted (report->inverted_after).
LayerInsertionResult insert_hex_layers(const VolumeMesh& hexes, const SurfaceMesh& surface,
  const LayerInsertionParams& params = {}, LayerInsertionReport* report = nullptr,
  const ProgressFn& progress = {});
} // namespace biomesh
