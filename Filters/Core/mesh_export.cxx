#include "mesh_export.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include "errors.h"

namespace biomesh
{
namespace
{
// VTK face numbering, vertices ordered with outward normals for positive cells.
const int kTetFaces[4][3] = { { 0, 1, 3 }, { 1, 2, 3 }, { 2, 0, 3 }, { 0, 2, 1 } };
const int kHexFaces[6][4] = { { 0, 4, 7, 3 }, { 1, 2, 6, 5 }, { 0, 1, 5, 4 }, { 3, 7, 6, 2 },
  { 0, 3, 2, 1 }, { 4, 5, 6, 7 } };

void check_mesh(const VolumeMesh& m)
{
  if (m.cell_count() == 0)
    throw InvalidInputError("the mesh has no cells: nothing to write");
  if (m.verts_per_cell != 4 && m.verts_per_cell != 8)
    throw InvalidInputError("only tetrahedra and hexahedra can be written");
  if (m.material.size() != size_t(m.cell_count()))
    throw InvalidInputError("the mesh needs a `Material` label per cell");
  validate_cells(m, true); // node ids in range (found by fuzzing: the writers read past the points)
}

std::ofstream open_out(const std::string& path, bool binary = false)
{
  std::ofstream f(path, binary ? std::ios::binary : std::ios::out);
  if (!f)
    throw std::runtime_error("cannot open '" + path + "' for writing: " + std::strerror(errno));
  f.precision(17);
  return f;
}

void finish(std::ofstream& f, const std::string& path)
{
  f.flush();
  if (!f)
    throw std::runtime_error("failed writing '" + path + "' (disk full?)");
}

std::vector<int32_t> labels_of(const VolumeMesh& m)
{
  std::set<int32_t> s(m.material.begin(), m.material.end());
  return { s.begin(), s.end() };
}

std::string base_of(const std::string& path)
{
  for (const char* ext : { ".node", ".ele", ".face", ".poly" })
  {
    const size_t n = std::strlen(ext);
    if (path.size() > n && path.compare(path.size() - n, n, ext) == 0)
      return path.substr(0, path.size() - n);
  }
  return path;
}
} // namespace

std::string material_name(int32_t label, const ExportOptions& o)
{
  for (const auto& n : o.names)
    if (n.first == label)
      return n.second;
  return "material_" + std::to_string(label);
}

std::string pair_name(int32_t lo, int32_t hi, const ExportOptions& o)
{
  if (lo == kOutside)
    return "boundary_" + material_name(hi, o);
  return "interface_" + material_name(lo, o) + "_" + material_name(hi, o);
}

std::vector<MeshFace> mesh_faces(const VolumeMesh& m)
{
  check_mesh(m);
  const bool tets = m.verts_per_cell == 4;
  const int nf = tets ? 4 : 6, fs = tets ? 3 : 4;
  struct Rec
  {
    std::array<int64_t, 4> key;
    int64_t cell;
    int side;
  };
  std::vector<Rec> recs;
  recs.reserve(size_t(nf * m.cell_count()));
  for (int64_t c = 0; c < m.cell_count(); ++c)
    for (int f = 0; f < nf; ++f)
    {
      Rec r{ { -1, -1, -1, -1 }, c, f };
      for (int i = 0; i < fs; ++i)
        r.key[size_t(i)] =
          m.cells[size_t(m.verts_per_cell * c + (tets ? kTetFaces[f][i] : kHexFaces[f][i]))];
      std::sort(r.key.begin(), r.key.begin() + fs);
      recs.push_back(r);
    }
  std::sort(recs.begin(), recs.end(),
    [](const Rec& a, const Rec& b) { return a.key != b.key ? a.key < b.key : a.cell < b.cell; });
  std::vector<MeshFace> out;
  auto face_of = [&](const Rec& r, int32_t lo, int32_t hi)
  {
    MeshFace f;
    f.cell = r.cell;
    f.side = r.side;
    f.lo = lo;
    f.hi = hi;
    for (int i = 0; i < fs; ++i)
      f.verts.push_back(m.cells[size_t(
        m.verts_per_cell * r.cell + (tets ? kTetFaces[r.side][i] : kHexFaces[r.side][i]))]);
    return f;
  };
  for (size_t i = 0; i < recs.size();)
  {
    size_t j = i;
    while (j < recs.size() && recs[j].key == recs[i].key)
      ++j;
    const int32_t mi = m.material[size_t(recs[i].cell)];
    if (j - i == 1)
      out.push_back(face_of(recs[i], kOutside, mi));
    else
    {
      const int32_t mj = m.material[size_t(recs[i + 1].cell)];
      if (mi != mj)
      {
        // Written once, from the cell of the smaller label: the normal points from lo to hi.
        const Rec& r = mi < mj ? recs[i] : recs[i + 1];
        out.push_back(face_of(r, std::min(mi, mj), std::max(mi, mj)));
      }
    }
    i = j;
  }
  std::stable_sort(out.begin(), out.end(),
    [](const MeshFace& a, const MeshFace& b) {
      return a.lo != b.lo ? a.lo < b.lo : a.hi != b.hi ? a.hi < b.hi : a.cell < b.cell;
    });
  return out;
}

int64_t split_interface_nodes(VolumeMesh& m, const std::vector<std::pair<int32_t, int32_t>>& pairs)
{
  check_mesh(m);
  const std::vector<MeshFace> faces = mesh_faces(m);
  // For each selected pair, the larger label's cells get copies of the pair's nodes.
  std::map<std::pair<int64_t, int32_t>, int64_t> copy; // (node, material) -> new id
  int64_t added = 0;
  std::set<std::pair<int32_t, int32_t>> sel;
  for (auto pr : pairs)
    sel.insert({ std::min(pr.first, pr.second), std::max(pr.first, pr.second) });
  std::map<int64_t, std::set<int32_t>> needs; // node -> materials that get a copy
  for (const MeshFace& f : faces)
  {
    if (f.lo == kOutside || !sel.count({ f.lo, f.hi }))
      continue;
    for (int64_t v : f.verts)
      needs[v].insert(f.hi);
  }
  if (needs.empty())
    throw InvalidInputError("none of the interfaces to split exists in the mesh");
  for (const auto& kv : needs)
    for (int32_t mat : kv.second)
    {
      copy[{ kv.first, mat }] = m.point_count();
      m.points.insert(
        m.points.end(), m.points.begin() + 3 * kv.first, m.points.begin() + 3 * kv.first + 3);
      ++added;
    }
  for (int64_t c = 0; c < m.cell_count(); ++c)
    for (int i = 0; i < m.verts_per_cell; ++i)
    {
      int64_t& v = m.cells[size_t(m.verts_per_cell * c + i)];
      auto it = copy.find({ v, m.material[size_t(c)] });
      if (it != copy.end())
        v = it->second;
    }
  return added;
}

void write_gmsh(const VolumeMesh& m, const std::string& path, const ExportOptions& o)
{
  o.validate();
  check_mesh(m);
  const bool tets = m.verts_per_cell == 4;
  const std::vector<int32_t> labels = labels_of(m);
  const std::vector<MeshFace> faces = mesh_faces(m);
  // Physical groups: volumes 1..L, surfaces per (lo, hi) group after them.
  std::map<int32_t, int> volTag;
  for (size_t i = 0; i < labels.size(); ++i)
    volTag[labels[i]] = int(i + 1);
  std::map<std::pair<int32_t, int32_t>, int> surfTag;
  for (const MeshFace& f : faces)
    surfTag.emplace(std::make_pair(f.lo, f.hi), 0);
  int next = int(labels.size()) + 1;
  for (auto& kv : surfTag)
    kv.second = next++;
  std::ofstream f = open_out(path);
  const bool v4 = o.msh_version >= 4.0;
  f << "$MeshFormat\n" << (v4 ? "4.1" : "2.2") << " 0 8\n$EndMeshFormat\n";
  f << "$PhysicalNames\n" << labels.size() + surfTag.size() << "\n";
  for (auto& kv : surfTag)
    f << "2 " << kv.second << " \"" << pair_name(kv.first.first, kv.first.second, o) << "\"\n";
  for (int32_t l : labels)
    f << "3 " << volTag[l] << " \"" << material_name(l, o) << "\"\n";
  f << "$EndPhysicalNames\n";
  const int volType = tets ? 4 : 5, faceType = tets ? 2 : 3;
  const int64_t np = m.point_count();
  if (!v4)
  {
    f << "$Nodes\n" << np << "\n";
    for (int64_t i = 0; i < np; ++i)
      f << i + 1 << " " << m.points[size_t(3 * i)] << " " << m.points[size_t(3 * i + 1)] << " "
        << m.points[size_t(3 * i + 2)] << "\n";
    f << "$EndNodes\n$Elements\n" << faces.size() + size_t(m.cell_count()) << "\n";
    int64_t id = 1;
    for (const MeshFace& fc : faces)
    {
      const int tag = surfTag[{ fc.lo, fc.hi }];
      f << id++ << " " << faceType << " 2 " << tag << " " << tag;
      for (int64_t v : fc.verts)
        f << " " << v + 1;
      f << "\n";
    }
    for (int64_t c = 0; c < m.cell_count(); ++c)
    {
      const int tag = volTag[m.material[size_t(c)]];
      f << id++ << " " << volType << " 2 " << tag << " " << tag;
      for (int i = 0; i < m.verts_per_cell; ++i)
        f << " " << m.cells[size_t(m.verts_per_cell * c + i)] + 1;
      f << "\n";
    }
    f << "$EndElements\n";
    finish(f, path);
    return;
  }
  // MSH 4.1: one entity per physical group, each with its physical tag.
  double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
  for (int64_t i = 0; i < np; ++i)
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = std::min(lo[a], m.points[size_t(3 * i + a)]);
      hi[a] = std::max(hi[a], m.points[size_t(3 * i + a)]);
    }
  f << "$Entities\n0 0 " << surfTag.size() << " " << labels.size() << "\n";
  for (auto& kv : surfTag)
    f << kv.second << " " << lo[0] << " " << lo[1] << " " << lo[2] << " " << hi[0] << " " << hi[1]
      << " " << hi[2] << " 1 " << kv.second << " 0\n";
  for (int32_t l : labels)
    f << volTag[l] << " " << lo[0] << " " << lo[1] << " " << lo[2] << " " << hi[0] << " " << hi[1]
      << " " << hi[2] << " 1 " << volTag[l] << " 0\n";
  f << "$EndEntities\n";
  // Nodes: in the volume entity of the first cell using them.
  std::vector<int> nodeEntity(size_t(np), 0);
  for (int64_t c = 0; c < m.cell_count(); ++c)
    for (int i = 0; i < m.verts_per_cell; ++i)
    {
      int& e = nodeEntity[size_t(m.cells[size_t(m.verts_per_cell * c + i)])];
      if (!e)
        e = volTag[m.material[size_t(c)]];
    }
  std::map<int, std::vector<int64_t>> byEntity;
  for (int64_t i = 0; i < np; ++i)
    byEntity[nodeEntity[size_t(i)] ? nodeEntity[size_t(i)] : 1].push_back(i);
  f << "$Nodes\n" << byEntity.size() << " " << np << " 1 " << np << "\n";
  for (const auto& kv : byEntity)
  {
    f << "3 " << kv.first << " 0 " << kv.second.size() << "\n";
    for (int64_t i : kv.second)
      f << i + 1 << "\n";
    for (int64_t i : kv.second)
      f << m.points[size_t(3 * i)] << " " << m.points[size_t(3 * i + 1)] << " "
        << m.points[size_t(3 * i + 2)] << "\n";
  }
  f << "$EndNodes\n";
  std::map<int, std::vector<int64_t>> cellsByVol;
  for (int64_t c = 0; c < m.cell_count(); ++c)
    cellsByVol[volTag[m.material[size_t(c)]]].push_back(c);
  std::map<int, std::vector<const MeshFace*>> facesBySurf;
  for (const MeshFace& fc : faces)
    facesBySurf[surfTag[{ fc.lo, fc.hi }]].push_back(&fc);
  f << "$Elements\n"
    << cellsByVol.size() + facesBySurf.size() << " " << faces.size() + size_t(m.cell_count())
    << " 1 " << faces.size() + size_t(m.cell_count()) << "\n";
  int64_t id = 1;
  for (const auto& kv : facesBySurf)
  {
    f << "2 " << kv.first << " " << faceType << " " << kv.second.size() << "\n";
    for (const MeshFace* fc : kv.second)
    {
      f << id++;
      for (int64_t v : fc->verts)
        f << " " << v + 1;
      f << "\n";
    }
  }
  for (const auto& kv : cellsByVol)
  {
    f << "3 " << kv.first << " " << volType << " " << kv.second.size() << "\n";
    for (int64_t c : kv.second)
    {
      f << id++;
      for (int i = 0; i < m.verts_per_cell; ++i)
        f << " " << m.cells[size_t(m.verts_per_cell * c + i)] + 1;
      f << "\n";
    }
  }
  f << "$EndElements\n";
  finish(f, path);
}

void write_abaqus(const VolumeMesh& m, const std::string& path, const ExportOptions& o)
{
  o.validate();
  check_mesh(m);
  const bool tets = m.verts_per_cell == 4;
  const std::vector<MeshFace> faces = mesh_faces(m);
  std::ofstream f = open_out(path);
  f << "*HEADING\nBioMesh3D mesh: " << m.cell_count() << (tets ? " tetrahedra" : " hexahedra")
    << "\n";
  f << "*NODE\n";
  for (int64_t i = 0; i < m.point_count(); ++i)
    f << i + 1 << ", " << m.points[size_t(3 * i)] << ", " << m.points[size_t(3 * i + 1)] << ", "
      << m.points[size_t(3 * i + 2)] << "\n";
  f << "*ELEMENT, TYPE=" << (tets ? "C3D4" : "C3D8") << "\n";
  for (int64_t c = 0; c < m.cell_count(); ++c)
  {
    f << c + 1;
    for (int i = 0; i < m.verts_per_cell; ++i)
      f << ", " << m.cells[size_t(m.verts_per_cell * c + i)] + 1;
    f << "\n";
  }
  auto write_ids = [&](const std::vector<int64_t>& ids)
  {
    for (size_t i = 0; i < ids.size(); ++i)
      f << ids[i] + 1 << ((i + 1) % 16 == 0 || i + 1 == ids.size() ? "\n" : ", ");
  };
  std::map<int32_t, std::vector<int64_t>> elsets;
  for (int64_t c = 0; c < m.cell_count(); ++c)
    elsets[m.material[size_t(c)]].push_back(c);
  for (const auto& kv : elsets)
  {
    f << "*ELSET, ELSET=" << material_name(kv.first, o) << "\n";
    write_ids(kv.second);
  }
  // Node sets and element-based surfaces per boundary/interface group. Abaqus face numbers:
  // C3D4 S1 (1,2,3) S2 (1,4,2) S3 (2,4,3) S4 (3,4,1); C3D8 S1 bottom, S2 top, S3 y-, S4 x+,
  // S5 y+, S6 x-. VTK's face index maps onto them as below.
  const int tetSide[4] = { 2, 3, 4, 1 };
  const int hexSide[6] = { 6, 4, 3, 5, 1, 2 };
  std::map<std::pair<int32_t, int32_t>, std::vector<const MeshFace*>> groups;
  for (const MeshFace& fc : faces)
    groups[{ fc.lo, fc.hi }].push_back(&fc);
  for (const auto& g : groups)
  {
    const std::string name = pair_name(g.first.first, g.first.second, o);
    std::set<int64_t> nodes;
    for (const MeshFace* fc : g.second)
      nodes.insert(fc->verts.begin(), fc->verts.end());
    f << "*NSET, NSET=" << name << "\n";
    write_ids(std::vector<int64_t>(nodes.begin(), nodes.end()));
    std::map<int, std::vector<int64_t>> bySide;
    for (const MeshFace* fc : g.second)
      bySide[tets ? tetSide[fc->side] : hexSide[fc->side]].push_back(fc->cell);
    for (const auto& s : bySide)
    {
      f << "*ELSET, ELSET=" << name << "_S" << s.first << "\n";
      write_ids(s.second);
    }
    f << "*SURFACE, NAME=" << name << ", TYPE=ELEMENT\n";
    for (const auto& s : bySide)
      f << name << "_S" << s.first << ", S" << s.first << "\n";
  }
  finish(f, path);
}

void write_medit(const VolumeMesh& m, const std::string& path, const ExportOptions& o)
{
  o.validate();
  check_mesh(m);
  (void)o;
  const bool tets = m.verts_per_cell == 4;
  const std::vector<MeshFace> faces = mesh_faces(m);
  std::ofstream f = open_out(path);
  f << "MeshVersionFormatted 2\nDimension 3\nVertices\n" << m.point_count() << "\n";
  for (int64_t i = 0; i < m.point_count(); ++i)
    f << m.points[size_t(3 * i)] << " " << m.points[size_t(3 * i + 1)] << " "
      << m.points[size_t(3 * i + 2)] << " 0\n";
  // Face references: 1 + index of the (lo, hi) group.
  std::map<std::pair<int32_t, int32_t>, int> ref;
  for (const MeshFace& fc : faces)
    ref.emplace(std::make_pair(fc.lo, fc.hi), int(ref.size()) + 1);
  f << (tets ? "Triangles\n" : "Quadrilaterals\n") << faces.size() << "\n";
  for (const MeshFace& fc : faces)
  {
    for (int64_t v : fc.verts)
      f << v + 1 << " ";
    f << ref[{ fc.lo, fc.hi }] << "\n";
  }
  f << (tets ? "Tetrahedra\n" : "Hexahedra\n") << m.cell_count() << "\n";
  for (int64_t c = 0; c < m.cell_count(); ++c)
  {
    for (int i = 0; i < m.verts_per_cell; ++i)
      f << m.cells[size_t(m.verts_per_cell * c + i)] + 1 << " ";
    f << m.material[size_t(c)] << "\n";
  }
  f << "End\n";
  finish(f, path);
}

void write_tetgen(const VolumeMesh& m, const std::string& path, const ExportOptions& o)
{
  o.validate();
  check_mesh(m);
  (void)o;
  if (m.verts_per_cell != 4)
    throw InvalidInputError("the TetGen format holds tetrahedra only");
  const std::string base = base_of(path);
  const std::vector<MeshFace> faces = mesh_faces(m);
  std::vector<int> marker(size_t(m.point_count()), 0);
  for (const MeshFace& fc : faces)
    for (int64_t v : fc.verts)
      marker[size_t(v)] = 1;
  {
    std::ofstream f = open_out(base + ".node");
    f << m.point_count() << " 3 0 1\n";
    for (int64_t i = 0; i < m.point_count(); ++i)
      f << i << " " << m.points[size_t(3 * i)] << " " << m.points[size_t(3 * i + 1)] << " "
        << m.points[size_t(3 * i + 2)] << " " << marker[size_t(i)] << "\n";
    finish(f, base + ".node");
  }
  {
    std::ofstream f = open_out(base + ".ele");
    f << m.cell_count() << " 4 1\n";
    for (int64_t c = 0; c < m.cell_count(); ++c)
    {
      f << c;
      for (int i = 0; i < 4; ++i)
        f << " " << m.cells[size_t(4 * c + i)];
      f << " " << m.material[size_t(c)] << "\n";
    }
    finish(f, base + ".ele");
  }
  {
    // Boundary markers: 1 + index of the (lo, hi) group.
    std::map<std::pair<int32_t, int32_t>, int> ref;
    for (const MeshFace& fc : faces)
      ref.emplace(std::make_pair(fc.lo, fc.hi), int(ref.size()) + 1);
    std::ofstream f = open_out(base + ".face");
    f << faces.size() << " 1\n";
    for (size_t i = 0; i < faces.size(); ++i)
      f << i << " " << faces[i].verts[0] << " " << faces[i].verts[1] << " " << faces[i].verts[2]
        << " " << ref[{ faces[i].lo, faces[i].hi }] << "\n";
    finish(f, base + ".face");
  }
}

SurfaceMesh material_surface(const VolumeMesh& m, int32_t label)
{
  const std::vector<MeshFace> faces = mesh_faces(m);
  SurfaceMesh s;
  s.verts_per_face = 3;
  std::map<int64_t, int64_t> remap;
  auto id = [&](int64_t v)
  {
    auto it = remap.find(v);
    if (it != remap.end())
      return it->second;
    const int64_t n = int64_t(remap.size());
    remap[v] = n;
    s.points.insert(s.points.end(), m.points.begin() + 3 * v, m.points.begin() + 3 * v + 3);
    return n;
  };
  for (const MeshFace& fc : faces)
  {
    if (fc.hi != label && fc.lo != label)
      continue;
    // The stored orientation points out of fc.cell; for the other side, reverse.
    const bool ownCell = m.material[size_t(fc.cell)] == label;
    std::vector<int64_t> v = fc.verts;
    if (!ownCell)
      std::reverse(v.begin(), v.end());
    const int32_t other = fc.lo == label ? fc.hi : fc.lo;
    for (size_t k = 1; k + 1 < v.size(); ++k)
    {
      s.faces.insert(s.faces.end(), { id(v[0]), id(v[k]), id(v[k + 1]) });
      s.materials.insert(s.materials.end(), { label, other });
    }
  }
  if (s.faces.empty())
    throw InvalidInputError("material " + std::to_string(label) + " is not in the mesh");
  return s;
}

SurfaceMesh interface_surface(const VolumeMesh& m, int32_t lo, int32_t hi)
{
  const std::vector<MeshFace> faces = mesh_faces(m);
  SurfaceMesh s;
  s.verts_per_face = 3;
  std::map<int64_t, int64_t> remap;
  auto id = [&](int64_t v)
  {
    auto it = remap.find(v);
    if (it != remap.end())
      return it->second;
    const int64_t n = int64_t(remap.size());
    remap[v] = n;
    s.points.insert(s.points.end(), m.points.begin() + 3 * v, m.points.begin() + 3 * v + 3);
    return n;
  };
  for (const MeshFace& fc : faces)
  {
    if (fc.lo != lo || fc.hi != hi)
      continue;
    // Stored orientation: out of fc.cell. Interfaces point out of lo; boundaries out of hi.
    const int32_t from = lo == kOutside ? hi : lo;
    std::vector<int64_t> v = fc.verts;
    if (m.material[size_t(fc.cell)] != from)
      std::reverse(v.begin(), v.end());
    for (size_t k = 1; k + 1 < v.size(); ++k)
    {
      s.faces.insert(s.faces.end(), { id(v[0]), id(v[k]), id(v[k + 1]) });
      s.materials.insert(s.materials.end(), { lo, hi });
    }
  }
  if (s.faces.empty())
    throw InvalidInputError("the mesh has no faces between materials " +
                            (lo == kOutside ? std::string("outside") : std::to_string(lo)) +
                            " and " + std::to_string(hi));
  return s;
}

void write_surface(const SurfaceMesh& s, const std::string& path)
{
  if (s.verts_per_face != 3)
    throw InvalidInputError("surface export needs triangles");
  std::string ext = path.size() > 4 ? path.substr(path.size() - 4) : "";
  std::transform(
    ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".stl")
  {
    std::ofstream f = open_out(path, true);
    char header[80] = "binary STL written by BioMesh3D";
    f.write(header, 80);
    const uint32_t n = uint32_t(s.face_count());
    f.write(reinterpret_cast<const char*>(&n), 4);
    for (int64_t t = 0; t < s.face_count(); ++t)
    {
      float rec[12];
      const double* p[3];
      for (int i = 0; i < 3; ++i)
        p[i] = s.points.data() + 3 * s.faces[size_t(3 * t + i)];
      const double u[3] = { p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2] };
      const double v[3] = { p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2] };
      double nrm[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0] };
      const double l = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
      for (int a = 0; a < 3; ++a)
        rec[a] = float(l > 0 ? nrm[a] / l : 0);
      for (int i = 0; i < 3; ++i)
        for (int a = 0; a < 3; ++a)
          rec[3 + 3 * i + a] = float(p[i][a]);
      f.write(reinterpret_cast<const char*>(rec), sizeof rec);
      const uint16_t attr = 0;
      f.write(reinterpret_cast<const char*>(&attr), 2);
    }
    finish(f, path);
  }
  else if (ext == ".off")
  {
    std::ofstream f = open_out(path);
    f << "OFF\n" << s.point_count() << " " << s.face_count() << " 0\n";
    for (int64_t i = 0; i < s.point_count(); ++i)
      f << s.points[size_t(3 * i)] << " " << s.points[size_t(3 * i + 1)] << " "
        << s.points[size_t(3 * i + 2)] << "\n";
    for (int64_t t = 0; t < s.face_count(); ++t)
      f << "3 " << s.faces[size_t(3 * t)] << " " << s.faces[size_t(3 * t + 1)] << " "
        << s.faces[size_t(3 * t + 2)] << "\n";
    finish(f, path);
  }
  else
  {
    throw InvalidInputError("surface export writes .stl or .off, not '" + path + "'");
  }
}
} // namespace biomesh
