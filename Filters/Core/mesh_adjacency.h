#pragma once
// Adjacency tables of volume meshes shared by the hex filters.
#include <cstdint>
#include <vector>

#include "volume_mesh.h"

namespace biomesh
{
/// Node -> cells in CSR form: the cells using node v are ids[off[v]] .. ids[off[v + 1] - 1], in
/// increasing order (a cell using a node twice is listed twice).
struct NodeCells
{
  std::vector<int64_t> off, ids;
};

/// The cells around every node of `m` (any verts_per_cell; node ids must be in range).
NodeCells node_cells(const VolumeMesh& m);
} // namespace biomesh
