// Exodus II output through the exodusII library that VTK bundles (VTK::exodusII).
//
// vtkExodusIIWriter writes element blocks from a plain vtkUnstructuredGrid but only writes side
// sets that come from a vtkModelMetadata read from another Exodus file, so boundary and
// interface side sets could not be carried through it; this writer calls the same library
// directly: one element block per material (named after it), one side set and one node set per
// boundary / interface group (named like the Gmsh physical groups).
#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <vtk_exodusII.h>

#include "errors.h"
#include "mesh_export.h"

namespace biomesh
{
namespace
{
struct ExodusFile
{
  int id = -1;
  std::string path;
  ~ExodusFile()
  {
    if (id >= 0)
      ex_close(id);
  }
  void check(int rc, const char* what) const
  {
    if (rc < 0)
    {
      const char *msg = nullptr, *func = nullptr;
      int err = 0;
      ex_get_err(&msg, &func, &err);
      throw std::runtime_error("writing the Exodus file '" + path + "' failed at " + what + ": " +
                               (msg && *msg ? msg : "unknown error"));
    }
  }
};
} // namespace

void write_exodus(const VolumeMesh& m, const std::string& path, const ExportOptions& o)
{
  o.validate();
  if (m.cell_count() == 0)
    throw InvalidInputError("the mesh has no cells: nothing to write");
  validate_cells(m, true);
  if (m.verts_per_cell != 4 && m.verts_per_cell != 8)
    throw InvalidInputError("only tetrahedra and hexahedra can be written");
  if (m.material.size() != size_t(m.cell_count()))
    throw InvalidInputError("the mesh needs a `Material` label per cell");
  const bool tets = m.verts_per_cell == 4;
  const int nv = m.verts_per_cell;

  // Cells grouped by material; Exodus numbers elements block after block, from 1.
  std::map<int32_t, std::vector<int64_t>> blocks;
  for (int64_t c = 0; c < m.cell_count(); ++c)
    blocks[m.material[size_t(c)]].push_back(c);
  std::vector<int64_t> exoElement(static_cast<size_t>(m.cell_count()));
  {
    int64_t next = 1;
    for (const auto& b : blocks)
      for (int64_t c : b.second)
        exoElement[size_t(c)] = next++;
  }
  // Block ids must be positive: labels > 0 keep their value, others get ids above the largest.
  std::map<int32_t, int64_t> blockId;
  int64_t spare = std::max<int64_t>(0, blocks.rbegin()->first);
  for (const auto& b : blocks)
    blockId[b.first] = b.first > 0 ? b.first : ++spare;

  const std::vector<MeshFace> faces = mesh_faces(m);
  std::map<std::pair<int32_t, int32_t>, std::vector<const MeshFace*>> groups;
  for (const MeshFace& f : faces)
    groups[{ f.lo, f.hi }].push_back(&f);

  ExodusFile f;
  f.path = path;
  ex_opts(EX_DEFAULT); // report errors through return codes, never abort or print
  int cpu = 8, io = 8;
  f.id = ex_create(path.c_str(), EX_CLOBBER | EX_64BIT_OFFSET | EX_ALL_INT64_API, &cpu, &io);
  if (f.id < 0)
    throw std::runtime_error("cannot create the Exodus file '" + path + "'");
  f.check(ex_set_max_name_length(f.id, 80), "ex_set_max_name_length");
  f.check(ex_put_init(f.id, "BioMesh3D mesh", 3, m.point_count(), m.cell_count(),
            int64_t(blocks.size()), int64_t(groups.size()), int64_t(groups.size())),
    "ex_put_init");

  {
    std::vector<double> x(size_t(m.point_count())), y(x.size()), z(x.size());
    for (size_t i = 0; i < x.size(); ++i)
    {
      x[i] = m.points[3 * i];
      y[i] = m.points[3 * i + 1];
      z[i] = m.points[3 * i + 2];
    }
    f.check(ex_put_coord(f.id, x.data(), y.data(), z.data()), "ex_put_coord");
    const char* cn[3] = { "x", "y", "z" };
    f.check(ex_put_coord_names(f.id, const_cast<char**>(cn)), "ex_put_coord_names");
  }

  std::vector<std::string> names;
  for (const auto& b : blocks)
  {
    const int64_t id = blockId[b.first];
    f.check(ex_put_block(f.id, EX_ELEM_BLOCK, id, tets ? "TETRA4" : "HEX8",
              int64_t(b.second.size()), nv, 0, 0, 0),
      "ex_put_block");
    // Exodus TETRA4 and HEX8 use VTK's node order.
    std::vector<int64_t> conn;
    conn.reserve(b.second.size() * size_t(nv));
    for (int64_t c : b.second)
      for (int i = 0; i < nv; ++i)
        conn.push_back(m.cells[size_t(nv * c + i)] + 1);
    f.check(ex_put_conn(f.id, EX_ELEM_BLOCK, id, conn.data(), nullptr, nullptr), "ex_put_conn");
    names.push_back(material_name(b.first, o));
  }
  auto put_names = [&](ex_entity_type type, const char* what)
  {
    std::vector<char*> p;
    for (std::string& n : names)
      p.push_back(&n[0]);
    f.check(ex_put_names(f.id, type, p.data()), what);
  };
  put_names(EX_ELEM_BLOCK, "ex_put_names (blocks)");

  // Side numbers: Exodus TETRA side s+1 is VTK face s; HEX sides in VTK face order are 4 2 1 3 5 6.
  const int hexSide[6] = { 4, 2, 1, 3, 5, 6 };
  names.clear();
  int64_t setId = 1;
  std::vector<std::vector<int64_t>> nodeSets;
  for (const auto& g : groups)
  {
    std::vector<int64_t> elems, sides, nodes;
    for (const MeshFace* fc : g.second)
    {
      elems.push_back(exoElement[size_t(fc->cell)]);
      sides.push_back(tets ? fc->side + 1 : hexSide[fc->side]);
      for (int64_t v : fc->verts)
        nodes.push_back(v + 1);
    }
    f.check(ex_put_set_param(f.id, EX_SIDE_SET, setId, int64_t(elems.size()), 0),
      "ex_put_set_param (side set)");
    f.check(
      ex_put_set(f.id, EX_SIDE_SET, setId, elems.data(), sides.data()), "ex_put_set (side set)");
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    nodeSets.push_back(std::move(nodes));
    names.push_back(pair_name(g.first.first, g.first.second, o));
    ++setId;
  }
  if (!groups.empty())
    put_names(EX_SIDE_SET, "ex_put_names (side sets)");
  setId = 1;
  for (const auto& nodes : nodeSets)
  {
    f.check(ex_put_set_param(f.id, EX_NODE_SET, setId, int64_t(nodes.size()), 0),
      "ex_put_set_param (node set)");
    f.check(ex_put_set(f.id, EX_NODE_SET, setId, nodes.data(), nullptr), "ex_put_set (node set)");
    ++setId;
  }
  if (!groups.empty())
    put_names(EX_NODE_SET, "ex_put_names (node sets)");
  const int rc = ex_close(f.id);
  f.id = -1;
  if (rc < 0)
    throw std::runtime_error("failed closing the Exodus file '" + path + "' (disk full?)");
}
} // namespace biomesh
