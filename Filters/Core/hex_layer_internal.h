// Hex layer insertion's private header: shared by hex_layer_insertion.cxx and
// hex_worst_cell.cxx (the worst-cell pass after the improvement). Not installed.
#pragma once

#include <array>
#include <cstdint>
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
// projected back) to where the smallest scaled Jacobian of their hexes is largest; a move is
// taken only when that smallest value rises, so no hex gets worse than the worst around the
// node was. Pinned nodes, nodes on the mesh's boundary and nodes of cells outside `cells` stay.
// The nodes of a round are coloured (in id order) so that no two of a colour share a hex; a
// colour's nodes move in parallel, the colours in turn, so the result does not depend on the
// thread count. Rounds until nothing moves
// (at most 5; at most 200 trial positions per node and round). Returns the smallest scaled Jacobian
// of the covered cells.
double worst_cell_pass(VolumeMesh& m, const std::vector<int64_t>& cells,
  const std::vector<int64_t>& pinned, const std::vector<uint8_t>& onSurface,
  const TriangleLocator& loc, double target, int64_t& moves);
} // namespace hex_layers
} // namespace biomesh
