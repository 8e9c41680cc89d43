// Hex layer insertion's private header: shared by hex_layer_insertion.cxx and
// hex_worst_cell.cxx (the worst-cell pass after the improvement). Not installed.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "mesh_adjacency.h"
#include "triangle_geometry.h"
#include "triangle_locator.h"
#include "volume_mesh.h"

namespace biomesh
{
namespace hex_layers
{
using geom::V3;
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();
// VTK hex faces, outward for positive cells.
inline const int kHexFace[6][4] = { { 0, 4, 7, 3 }, { 1, 2, 6, 5 }, { 0, 1, 5, 4 }, { 3, 7, 6, 2 },
  { 0, 3, 2, 1 }, { 4, 5, 6, 7 } };
inline const int kHexEdge[12][2] = { { 0, 1 }, { 1, 2 }, { 2, 3 }, { 3, 0 }, { 4, 5 }, { 5, 6 },
  { 6, 7 }, { 7, 4 }, { 0, 4 }, { 1, 5 }, { 2, 6 }, { 3, 7 } };

using geom::point;

// A projection onto the surface the hex layers follow: the point closest to x and the
// surface normal there in *normal (when not null). Called from several threads at once.
using ProjectFn = std::function<V3(const V3& x, V3* normal)>;

// The pinches of a closed surface: its non-manifold edges (more than two triangles) as
// segments, and its non-manifold vertices (more than one fan of triangles joined across
// manifold edges) that are not on such an edge as points: where two pieces of one side touch
// along a voxel edge or at a corner (hex_layer_pinches.cxx). The hex interface keeps the band
// side connected through a pinch (resolved_topology), so both passes of the interface through
// the pinch would land on it: the layers follow instead the band side united with the tubes
// of `radius` around the pinches (a neck of width 2 radius; see `neck_projection`): a capsule
// (the points within `radius`) around an edge, a ball around a vertex. Measured: without the
// caps (a cylinder only; the neck closes at the edge's ends) the skull at 4 mm, whose pinch
// edges are about one cell long, ended with 4 hexes inverted 39 mm away from any pinch (the
// untangling took rescue rounds and ran another course), and with half-length caps too; with
// full caps two prisms touching along an edge, at one of 18 placements tried, ended at min
// scaled Jacobian 0.288 (0.400 without necks): the caps bulge out of flat faces ending there.
struct Pinches
{
  std::vector<V3> a, b; // segment ends (a == b: a vertex)
  int64_t edges = 0, vertices = 0;
  double radius = 0;
  bool empty() const { return a.empty(); }
  // The distance of x from the nearest pinch if within `reach` (else infinity); in *at the
  // point of that pinch's tube boundary in x's direction (at `radius` from the pinch), in
  // *normal that direction.
  double nearest(const V3& x, double reach, V3* at = nullptr, V3* normal = nullptr) const;
  // Buckets of the features (cube cells of side Cell), built by `finish`.
  void finish(double r);

private:
  double Cell = 1;
  std::vector<std::pair<std::array<int64_t, 3>, int64_t>> Buckets; // sorted (cell, feature)
};

// The pinches of `s` (empty for a surface without any).
Pinches find_pinches(const SurfaceMesh& s);

// One use of an edge by a triangle: its ends (a < b) and the face.
struct EdgeUse
{
  int64_t a, b, f;
  bool operator<(const EdgeUse& o) const
  {
    return a != o.a ? a < o.a : b != o.b ? b < o.b : f < o.f;
  }
};
// Every edge use of the triangles of `s`, sorted: the uses of one edge are consecutive.
std::vector<EdgeUse> sorted_edge_uses(const SurfaceMesh& s);

// The projection onto the boundary of (band side united with the tubes of p.radius around the
// pinches): the closer to x of the closest surface point (when outside the tubes) and of the
// point at p.radius from the pinch point nearest x, in x's direction (when on the other side of
// the surface and outside the other tubes); the surface's closest point when neither applies.
// Side tests near a pinch use the winding number (its pseudo-normal means nothing).
// So a projected node is either on the surface or at exactly p.radius from a pinch (and then
// within p.radius of the surface). `bandSide(y)`: y lies on the band side of the surface. The
// normal at a tube point is the tube's, oriented as the surface's (`normalSign` * the
// direction away from the band side). Without pinches: the locator's closest point.
ProjectFn neck_projection(const TriangleLocator& loc, const Pinches& p,
  std::function<bool(const V3&)> bandSide, double normalSign);

// Face neighbours of hexes: nbr[6c+f] = the cell across face f, or -1. Found through the cells
// around each face's first node (`around`, node_cells(m)), in parallel.
// \throw InvalidInputError a face shared by more than two hexes (the smallest such cell named).
std::vector<int64_t> hex_face_neighbours(const VolumeMesh& m, const NodeCells& around);
std::vector<int64_t> hex_face_neighbours(const VolumeMesh& m);

// Worst-cell pass on hexes (the improvement minimises the summed inverse mean ratio, which
// leaves a few hexes with a poor scaled Jacobian where the surface turns sharply against the
// grid): the nodes of the covered cells whose scaled Jacobian is below `target` are moved by a
// compass search (steps from a fifth of their shortest edge down to 1/1000 of it,
// along the axes and their diagonals; surface nodes within the surface's tangent plane and
// projected back). A trial is compared with the current position by the scaled Jacobians of
// the node's hexes, each capped at `target`, sorted ascending and compared lexicographically
// (leximin): the smallest may not drop, and where several hexes tie as the worst (a node
// balanced between them) a move that raises the others counts, so their nodes can go on
// instead of stalling. Each surface node also searches with its layer column (the nodes across
// its layer hexes' edges off the surface: its side-1 copy and its side-2 node) translated with
// it, which keeps the thin layer hexes' shape where the node alone would shear them. Pinned
// nodes, nodes on the mesh's boundary and nodes of cells outside `cells` stay (a column moves
// without its pinned partners). The nodes of a round are coloured (in id order) so that no two
// of a colour share a hex, then the columns (no two of a colour reading a hex the other
// moves); a colour's nodes move in parallel, the colours in turn, so the result does not
// depend on the thread count. A node is tried again only after a node of its hexes (or
// column) moved. Rounds go on while the smallest scaled Jacobian still rises: they end when
// nothing moves, after 5 rounds in a row that together raised it by less than 1e-4, or after
// 100 (at most 200 trial positions per node or column and round). Returns the smallest scaled
// Jacobian of the covered cells.
double worst_cell_pass(VolumeMesh& m, const std::vector<int64_t>& cells,
  const std::vector<int64_t>& pinned, const std::vector<uint8_t>& onSurface,
  const ProjectFn& project, double target, int64_t& moves);
} // namespace hex_layers
} // namespace biomesh
