#pragma once
// Hexahedral meshing: hexes straight from a label grid, and conformal hex meshes by inserting
// layers of hexes along a triangle surface into an existing hex mesh (after S. Shepherd's
// pillowing approach as used by the BioMesh3D paper: mark the hexes the surface cuts, flood
// fill the rest into two sides, give the cut hexes to one side, pull the sides apart along
// their quad interface, project the interface onto the surface and fill the gap with two
// layers of hexes).
#include <array>
#include <cstdint>
#include <vector>

#include "label_volume.h"
#include "mesh_improvement.h"
#include "progress.h"
#include "surface_mesh.h"
#include "volume_mesh.h"

namespace biomesh
{
// ---- hexes from labels ------------------------------------------------------------------
struct HexFromLabelsParams
{
  /// Majority-vote downsampling factor (1 = one hex per voxel). Default 1.
  int resample = 1;
  /// The label that is not meshed (unless include_background). Default 0.
  int32_t background = 0;
  /// Labels to mesh; empty (default): every label but the background.
  std::vector<int32_t> keep;
  /// Mesh the background too (a box-filling mesh). Default false.
  bool include_background = false;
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
/// spacing adjusted to fit exactly), all with `label`.
VolumeMesh regular_hex_grid(
  const std::array<double, 3>& lo, const std::array<double, 3>& hi, double h, int32_t label = 0);

/// A closed, outward-oriented triangulated ellipsoid with optional bumps (radius scaled by
/// 1 + amplitude * sin(f x) sin(f y) sin(f z) on the unit sphere), from a subdivided
/// icosahedron (20 * 4^subdivisions triangles). `materials` = (outside, inside).
SurfaceMesh bumpy_ellipsoid(const std::array<double, 3>& centre, const std::array<double, 3>& radii,
  double amplitude = 0.0, double frequency = 3.0, int subdivisions = 4, int32_t inside = 1,
  int32_t outside = 0);

/// Closest-point, side and segment queries on a triangle surface (uniform grid of buckets).
/// Read-only after construction, so queries may run in parallel.
class TriangleLocator
{
public:
  explicit TriangleLocator(const SurfaceMesh& triangles);
  /// Closest surface point to x; the face it lies on in *face, the surface normal there in
  /// *normal (the face's, or the angle-weighted pseudo-normal at an edge or a vertex, so that
  /// dot(x - closest, normal) has the sign of the side x is on).
  std::array<double, 3> closest(const std::array<double, 3>& x, int64_t* face = nullptr,
    std::array<double, 3>* normal = nullptr) const;
  /// Does the closed segment ab touch the surface?
  bool segment_hits(const std::array<double, 3>& a, const std::array<double, 3>& b) const;
  /// Does a surface vertex lie in the box [lo, hi]?
  bool vertex_in_box(const std::array<double, 3>& lo, const std::array<double, 3>& hi) const;
  /// Generalised winding number at x (1 inside a closed outward surface, 0 outside, -1 inside
  /// an inward one; fractional for open surfaces). O(triangles).
  double winding_number(const std::array<double, 3>& x) const;
  const std::array<double, 3>& lower() const { return Lo; }
  const std::array<double, 3>& upper() const { return Hi; }

private:
  void cell_range(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
    std::array<int64_t, 3>& a, std::array<int64_t, 3>& b) const;
  const SurfaceMesh& S;
  std::array<double, 3> Lo{}, Hi{}, Origin{};
  double Cell = 1;
  std::array<int64_t, 3> N{ 1, 1, 1 };
  std::vector<int64_t> Off, Ids;
  std::vector<std::array<double, 3>> FaceNormal, VertexNormal;
  std::vector<std::pair<std::pair<int64_t, int64_t>, std::array<double, 3>>> EdgeNormal; // sorted
};

// ---- layer insertion ----------------------------------------------------------------------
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

struct LayerInsertionParams
{
  /// Side the hexes cut by the surface join. Default Side1.
  HexSide intersected = HexSide::Side1;
  /// Material of side-1 / side-2 hexes (and of their new layer); negative: keep the input's
  /// `material`. Defaults: side 1 becomes 1, side 2 keeps its material.
  int32_t side1_label = 1;
  int32_t side2_label = -1;
  /// Which hexes the output keeps. Default both.
  KeepSides keep = KeepSides::Both;
  /// Distance of each pulled-apart interface node from the surface, as a fraction of the local
  /// hex edge length. Default 0.35.
  double offset = 0.35;
  /// Untangle and shape-optimise the hexes around the new layers (new surface nodes slide on
  /// the surface; nodes on earlier interfaces stay put). Default true.
  bool improve = true;
  /// Improvement sweeps. Default 30 (20 left the worst hex of a decimated body surface at SJ
  /// 0.196, 30 at 0.213; the sweeps stop earlier once they converge).
  int iterations = 30;
  /// The improvement covers the new layers and this many rings of hexes around them. Default 3.
  int rings = 3;
  /// Refuse self-intersecting surfaces. Default true.
  bool check_intersections = true;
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
  bool closed_surface = false;
  int64_t inverted_before_improvement = 0;
  int64_t inverted_after = 0; ///< without improvement (with it, any is an error)
  ImproveReport improve;
  /// Wall time of the stages: checks, marking, sides (flood fill), manifold repair, layers,
  /// improvement.
  double seconds_check = 0, seconds_mark = 0, seconds_sides = 0, seconds_manifold = 0,
         seconds_layers = 0, seconds_improve = 0;
};

struct LayerInsertionResult
{
  VolumeMesh mesh;
  std::vector<uint8_t> side;       ///< per cell: 1 or 2
  std::vector<uint8_t> on_surface; ///< per point: 1 for the nodes on the surface
};

/// Inserts two layers of hexes along `surface` (triangles) into the hex mesh `hexes` and
/// returns the conformal result (every interior quad shared by two hexes, no hanging nodes).
/// Repeatable: nodes on interfaces between materials of the input stay where they are.
/// \throw InvalidInputError not hexes / not triangles, empty inputs, a surface outside the
/// grid, a self-intersecting surface (the faces named), a grid too coarse to resolve the
/// surface (the topology of the hex interface differs from the surface's, or hexes stay
/// inverted after improvement; the place named). Without improvement inverted hexes are only
/// counted (report->inverted_after).
LayerInsertionResult insert_hex_layers(const VolumeMesh& hexes, const SurfaceMesh& surface,
  const LayerInsertionParams& params = {}, LayerInsertionReport* report = nullptr,
  const ProgressFn& progress = {});

/// Volume of a (possibly non-planar) hexahedron in VTK order: the integral of the trilinear
/// map's Jacobian determinant, exact with 2x2x2 Gauss points (the determinant is of degree at
/// most 2 in each parameter).
double hex_volume(const double p[8][3]);
} // namespace biomesh
