// Node classification: free, sliding on one sheet of the boundary or an interface, on a
// junction curve, projected onto the caller's surface, or fixed.
#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>
#include <vector>

#include "improver.h"
#include "radix_sort.h"

namespace biomesh
{
namespace improve
{
// A node slides along its junction curve when it has exactly two curve neighbours, the
// curve bends there by less than the crease angle, every material pair around the node is
// one of its curve edges' (no sheet touches the curve at just this node), and each sheet
// is flat there within the crease angle. Fills the
// umbrella's curve (neighbour, node, neighbour) and the unit tangent t.
bool Improver::curve_node(int64_t v, const std::vector<int64_t>& nbr,
  std::vector<std::pair<int32_t, int32_t>> pairs, Umbrella& u, double cosCrease, V3& t) const
{
  if (nbr.size() != 2 || P.surface_nodes == SurfaceNodes::Fixed)
    return false;
  std::sort(pairs.begin(), pairs.end());
  for (const auto& pr : u.pairs)
    if (!std::binary_search(pairs.begin(), pairs.end(), pr))
      return false;
  // Each sheet around the node flat (no crease of a sheet runs through the node): moving
  // along the curve then keeps every face in its plane.
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  for (const auto& pr : pairs)
  {
    Umbrella sheet;
    for (size_t k = 0; k < u.tris.size(); ++k)
      if (u.pairs[k] == pr)
        sheet.tris.push_back(u.tris[k]);
    V3 n;
    if (!flat_umbrella(sheet, cosCrease, n))
      return false;
  }
  const V3 a = pos(nbr[0]), x = pos(v), b = pos(nbr[1]);
  const V3 d0 = geom::sub(x, a), d1 = geom::sub(b, x);
  const double l0 = geom::norm(d0), l1 = geom::norm(d1);
  if (!(l0 > 0 && l1 > 0) || geom::dot(d0, d1) < cosCrease * l0 * l1)
    return false;
  u.curve = { a, x, b };
  t = geom::sub(b, a);
  t = geom::mul(t, 1.0 / geom::norm(t));
  return true;
}

// Whether the triangles around a node lie within the crease angle of their mean normal n.
bool Improver::flat_umbrella(const Umbrella& u, double cosCrease, V3& n)
{
  n = { 0, 0, 0 };
  for (const auto& t : u.tris)
    n = geom::add(n, geom::cross(geom::sub(t[1], t[0]), geom::sub(t[2], t[0])));
  const double nl = geom::norm(n);
  if (!(nl > 0))
    return false;
  n = geom::mul(n, 1.0 / nl);
  for (const auto& t : u.tris)
  {
    const V3 fn = geom::cross(geom::sub(t[1], t[0]), geom::sub(t[2], t[0]));
    const double fl = geom::norm(fn);
    if (!(fl > 0) || std::abs(geom::dot(fn, n)) < cosCrease * fl)
      return false;
  }
  return true;
}

void Improver::classify_nodes(int64_t np)
{
  state.assign(size_t(np), NodeState::Free);
  slot.assign(size_t(np), -1);
  // Faces (sorted vertex ids) -> cells, to find boundary and interface faces.
  const int nf = tets ? 4 : 6;
  const int fs = tets ? 3 : 4;
  static const int tf[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
  static const int hf[6][4] = { { 0, 3, 2, 1 }, { 4, 5, 6, 7 }, { 0, 1, 5, 4 }, { 1, 2, 6, 5 },
    { 2, 3, 7, 6 }, { 3, 0, 4, 7 } };
  // A face: its sorted node ids and (cell, face in the cell) as 8 cell + face, which sorts as
  // the cell (a valid cell has no two faces with the same nodes). The face's nodes in their
  // cell's order are looked up again where needed: carrying them through the sort made the
  // records 72 bytes instead of 40 (the sort of 1.6 M faces was 4 % of the liver's improvement).
  struct F
  {
    std::array<int64_t, 4> k;
    int64_t cellFace;
  };
  auto ordered_of = [&](int64_t cellFace)
  {
    std::array<int64_t, 4> o{ -1, -1, -1, -1 };
    const int64_t c = cellFace >> 3;
    const int f = int(cellFace & 7);
    for (int i = 0; i < fs; ++i)
      o[size_t(i)] = m.cells[size_t(nvc * c + (tets ? tf[f][i] : hf[f][i]))];
    return o;
  };
  std::vector<F> faces;
  // Up to 2^21 nodes a tet face's sorted nodes pack into one key that sorts as they do; the
  // faces are pushed in the order of cellFace, so a stable sort of (key, cellFace) is the
  // sort by (k, cellFace) below, in 16 bytes a face instead of 40.
  const bool packed = tets && np <= (int64_t(1) << 21);
  std::vector<std::pair<uint64_t, int64_t>> keys;
  if (packed)
  {
    keys.reserve(size_t(4 * m.cell_count()));
    for (int64_t c = 0; c < m.cell_count(); ++c)
      for (int f = 0; f < 4; ++f)
      {
        std::array<int64_t, 3> k{ m.cells[size_t(4 * c + tf[f][0])],
          m.cells[size_t(4 * c + tf[f][1])], m.cells[size_t(4 * c + tf[f][2])] };
        std::sort(k.begin(), k.end());
        keys.emplace_back(uint64_t(k[0]) << 42 | uint64_t(k[1]) << 21 | uint64_t(k[2]), 8 * c + f);
      }
    radix_sort_by_first(keys);
  }
  else
  {
    faces.reserve(size_t(nf * m.cell_count()));
    for (int64_t c = 0; c < m.cell_count(); ++c)
      for (int f = 0; f < nf; ++f)
      {
        F rec;
        rec.k = { -1, -1, -1, -1 };
        for (int i = 0; i < fs; ++i)
          rec.k[size_t(i)] = m.cells[size_t(nvc * c + (tets ? tf[f][i] : hf[f][i]))];
        std::sort(rec.k.begin(), rec.k.begin() + fs);
        rec.cellFace = 8 * c + f;
        faces.push_back(rec);
      }
    std::sort(faces.begin(), faces.end(),
      [](const F& a, const F& b) { return a.k != b.k ? a.k < b.k : a.cellFace < b.cellFace; });
  }
  // Surface faces per node: (pair key, triangles).
  std::vector<std::vector<std::pair<std::pair<int32_t, int32_t>, std::array<V3, 3>>>> surf(
    static_cast<size_t>(np));
  // Surface edges (smaller id, larger id, pair of a face on them), for junction curves.
  std::vector<std::tuple<int64_t, int64_t, std::pair<int32_t, int32_t>>> sedges;
  auto add_face = [&](int64_t cellFace, std::pair<int32_t, int32_t> pr)
  {
    struct
    {
      std::array<int64_t, 4> ordered;
    } f{ ordered_of(cellFace) };
    for (int i = 0; i < fs; ++i)
    {
      const int64_t a = f.ordered[size_t(i)], b = f.ordered[size_t((i + 1) % fs)];
      sedges.emplace_back(std::min(a, b), std::max(a, b), pr);
    }
    std::vector<std::array<int64_t, 3>> tris;
    if (fs == 3)
      tris.push_back({ f.ordered[0], f.ordered[1], f.ordered[2] });
    else
    {
      tris.push_back({ f.ordered[0], f.ordered[1], f.ordered[2] });
      tris.push_back({ f.ordered[0], f.ordered[2], f.ordered[3] });
    }
    for (int i = 0; i < fs; ++i)
    {
      const int64_t v = f.ordered[size_t(i)];
      for (const auto& t : tris)
        surf[size_t(v)].push_back({ pr, { pos(t[0]), pos(t[1]), pos(t[2]) } });
    }
  };
  // Runs of equal faces in the sorted list: boundary faces (one cell) and faces between
  // materials or between active and inactive cells.
  auto scan = [&](size_t n, const auto& same, const auto& cellFaceAt)
  {
    for (size_t i = 0; i < n;)
    {
      size_t j = i;
      while (j < n && same(j, i))
        ++j;
      const int64_t cf0 = cellFaceAt(i), c0 = cf0 >> 3;
      if (j - i == 1)
        add_face(cf0, { m.material[size_t(c0)], std::numeric_limits<int32_t>::min() });
      else
      {
        const int64_t c1 = cellFaceAt(i + 1) >> 3;
        const int32_t m0 = m.material[size_t(c0)], m1 = m.material[size_t(c1)];
        if (m0 != m1 || active[size_t(c0)] != active[size_t(c1)])
          add_face(cf0, { std::min(m0, m1), std::max(m0, m1) });
      }
      i = j;
    }
  };
  if (packed)
    scan(
      keys.size(), [&](size_t a, size_t b) { return keys[a].first == keys[b].first; },
      [&](size_t a) { return keys[a].second; });
  else
    scan(
      faces.size(), [&](size_t a, size_t b) { return faces[a].k == faces[b].k; },
      [&](size_t a) { return faces[a].cellFace; });
  // Junction-curve edges: surface edges whose faces have more than one material pair.
  // Each node gets its curve neighbours and the pairs of its curve edges' faces.
  std::sort(sedges.begin(), sedges.end());
  std::vector<std::vector<int64_t>> curveNbr(static_cast<size_t>(np));
  std::vector<std::vector<std::pair<int32_t, int32_t>>> curvePairs(static_cast<size_t>(np));
  for (size_t i = 0; i < sedges.size();)
  {
    size_t j = i;
    bool several = false;
    while (j < sedges.size() && std::get<0>(sedges[j]) == std::get<0>(sedges[i]) &&
           std::get<1>(sedges[j]) == std::get<1>(sedges[i]))
    {
      several |= std::get<2>(sedges[j]) != std::get<2>(sedges[i]);
      ++j;
    }
    if (several)
    {
      const int64_t a = std::get<0>(sedges[i]), b = std::get<1>(sedges[i]);
      curveNbr[size_t(a)].push_back(b);
      curveNbr[size_t(b)].push_back(a);
      for (size_t k = i; k < j; ++k)
      {
        curvePairs[size_t(a)].push_back(std::get<2>(sedges[k]));
        curvePairs[size_t(b)].push_back(std::get<2>(sedges[k]));
      }
    }
    i = j;
  }
  // Nodes of inactive cells are fixed.
  for (int64_t c = 0; c < m.cell_count(); ++c)
    if (!active[size_t(c)])
      for (int i = 0; i < nvc; ++i)
        state[size_t(m.cells[size_t(nvc * c + i)])] = NodeState::Fixed;
  for (int64_t id : P.pinned)
    state[size_t(id)] = NodeState::Fixed;
  std::vector<char> isProjected(static_cast<size_t>(np), 0);
  for (int64_t id : P.projected)
    isProjected[size_t(id)] = 1;
  const double cosCrease = std::cos(P.crease_angle * 3.14159265358979323846 / 180.0);
  for (int64_t v = 0; v < np; ++v)
  {
    if (state[size_t(v)] == NodeState::Fixed)
      continue;
    if (isProjected[size_t(v)])
    {
      state[size_t(v)] = NodeState::Project;
      continue;
    }
    if (surf[size_t(v)].empty())
      continue;
    if (P.surface_nodes == SurfaceNodes::Fixed)
    {
      state[size_t(v)] = NodeState::Fixed;
      continue;
    }
    const auto& l = surf[size_t(v)];
    bool onePair = true;
    Umbrella u;
    for (const auto& e : l)
    {
      onePair &= e.first == l[0].first;
      u.tris.push_back(e.second);
      u.pairs.push_back(e.first);
    }
    // Nodes on junction curves and creases are fixed but keep their surface triangles: an
    // edge split next to them projects its new node onto those of the edge's sheet.
    V3 n{ 0, 0, 0 };
    u.anchor = pos(v);
    // Boundary faces are stored as their cell sees them (outward, tf above).
    for (size_t k = 0; k < u.tris.size(); ++k)
      if (u.pairs[k].second == std::numeric_limits<int32_t>::min())
      {
        const auto& t = u.tris[k];
        const V3 fn = geom::cross(geom::sub(t[1], t[0]), geom::sub(t[2], t[0]));
        const double fl = geom::norm(fn);
        if (fl > 0)
          u.outward = geom::add(u.outward, geom::mul(fn, 1.0 / fl));
      }
    if (geom::norm(u.outward) > 0)
      u.outward = geom::mul(u.outward, 1.0 / geom::norm(u.outward));
    state[size_t(v)] =
      onePair && flat_umbrella(u, cosCrease, n) ? NodeState::Slide : NodeState::Fixed;
    if (!onePair && curve_node(v, curveNbr[size_t(v)], curvePairs[size_t(v)], u, cosCrease, n))
      state[size_t(v)] = NodeState::Curve;
    slot[size_t(v)] = int64_t(umbrella.size());
    umbrella.push_back(std::move(u));
    slideNormal.push_back(n);
  }
  for (int64_t v = 0; v < np; ++v)
  {
    R.free_nodes += state[size_t(v)] == NodeState::Free;
    R.sliding_nodes += state[size_t(v)] == NodeState::Slide ||
                       state[size_t(v)] == NodeState::Project ||
                       state[size_t(v)] == NodeState::Curve;
    R.fixed_nodes += state[size_t(v)] == NodeState::Fixed;
  }
}

} // namespace improve
} // namespace biomesh
