#include "mesh_adjacency.h"

#include <numeric>

namespace biomesh
{
NodeCells node_cells(const VolumeMesh& m)
{
  NodeCells r;
  const int nv = m.verts_per_cell;
  r.off.assign(size_t(m.point_count() + 1), 0);
  for (int64_t v : m.cells)
    ++r.off[size_t(v + 1)];
  std::partial_sum(r.off.begin(), r.off.end(), r.off.begin());
  r.ids.resize(m.cells.size());
  std::vector<int64_t> fill(r.off.begin(), r.off.end() - 1);
  for (int64_t c = 0; c < m.cell_count(); ++c)
    for (int i = 0; i < nv; ++i)
    {
      const int64_t v = m.cells[size_t(nv * c + i)];
      r.ids[size_t(fill[size_t(v)]++)] = c;
    }
  return r;
}
} // namespace biomesh
