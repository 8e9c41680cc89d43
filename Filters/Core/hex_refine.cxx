#include "hex_refine.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include "errors.h"
#include "hex_templates.h"
#include "memory_budget.h"
#include "mesh_adjacency.h"

namespace biomesh
{
namespace
{
// VTK corner index <-> (x, y, z) bits (x = bit 0, y = bit 1, z = bit 2); the map is its own
// inverse.
constexpr int kBits[8] = { 0, 1, 3, 2, 4, 5, 7, 6 };
// The six faces of a VTK hex as corner masks.
constexpr unsigned kFaceMask[6] = { 0x0F, 0xF0, 0x33, 0xCC, 0x99, 0x66 };

unsigned hex_mask(const int64_t* q, const std::vector<uint8_t>& marks)
{
  unsigned m = 0;
  for (int i = 0; i < 8; ++i)
    if (marks[size_t(q[i])])
      m |= 1u << i;
  return m;
}

// The smallest supported configuration containing `m`: a face when every marked corner lies on
// one, else the whole hex.
unsigned grow_mask(unsigned m)
{
  if (hex_template_supported(m))
    return m;
  for (unsigned f : kFaceMask)
    if ((m & ~f) == 0)
      return f;
  return 0xFF;
}

// Keys of new nodes derived from existing ones (so both hexes sharing an edge or a face make
// the same node): node ids a..d (-1 when unused) and parametric s, t (negative: node scheme).
struct Key
{
  int64_t a, b, c, d;
  int32_t s, t;
  bool operator==(const Key& o) const
  {
    return a == o.a && b == o.b && c == o.c && d == o.d && s == o.s && t == o.t;
  }
};
struct KeyHash
{
  static uint64_t mix(uint64_t x)
  {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
  }
  size_t operator()(const Key& k) const
  {
    uint64_t h = mix(uint64_t(k.a));
    h = mix(h ^ uint64_t(k.b));
    h = mix(h ^ uint64_t(k.c));
    h = mix(h ^ uint64_t(k.d));
    h = mix(h ^ (uint64_t(uint32_t(k.s)) << 32 | uint32_t(k.t)));
    return size_t(h);
  }
};

struct Builder
{
  std::vector<double> P;
  std::vector<int64_t> cells;
  std::vector<int32_t> mat;
  std::vector<int64_t> parent;
  // Open addressing with linear probing (flat: one cache line per probe, unlike a node-based
  // map). Grows at 70 % load.
  struct Slot
  {
    Key k;
    int64_t id = -1;
  };
  std::vector<Slot> table;
  size_t used = 0;
  void reserve_keys(size_t n)
  {
    size_t cap = 64;
    while (cap * 7 < n * 10)
      cap *= 2;
    if (cap > table.size())
      rehash(cap);
  }
  void rehash(size_t cap)
  {
    std::vector<Slot> old(cap);
    old.swap(table);
    for (const Slot& sl : old)
      if (sl.id >= 0)
        *probe(sl.k) = sl;
  }
  Slot* probe(const Key& k)
  {
    const size_t mask = table.size() - 1;
    for (size_t i = KeyHash()(k) & mask;; i = (i + 1) & mask)
      if (table[i].id < 0 || table[i].k == k)
        return &table[i];
  }

  int64_t add_point(const double x[3])
  {
    P.insert(P.end(), x, x + 3);
    return int64_t(P.size() / 3) - 1;
  }
  template <class F>
  int64_t keyed_point(const Key& k, F&& position)
  {
    if (10 * (used + 1) > 7 * table.size())
      rehash(std::max<size_t>(64, 2 * table.size()));
    Slot* sl = probe(k);
    if (sl->id >= 0)
      return sl->id;
    double x[3];
    position(x);
    const int64_t id = add_point(x);
    sl->k = k;
    sl->id = id;
    ++used;
    return id;
  }
  void emit(const int64_t* h, int32_t m, int64_t par)
  {
    cells.insert(cells.end(), h, h + 8);
    mat.push_back(m);
    parent.push_back(par);
  }
};

// ---- convex scheme: one template per hex --------------------------------------------------
// A template's distinct points and, per sub-hex corner, the index of its point: each point of
// a hex is then resolved (hashed) once, not once per sub-hex using it.
struct IndexedTemplate
{
  std::vector<HexTemplatePoint> points;
  std::vector<int> corners; // 8 per sub-hex
};
const IndexedTemplate& indexed_template(unsigned mask)
{
  static const std::vector<IndexedTemplate> all = []
  {
    std::vector<IndexedTemplate> t(256);
    for (unsigned m = 1; m < 256; ++m)
    {
      if (!hex_template_supported(m))
        continue;
      for (const auto& h : hex_template(m).hexes)
        for (const HexTemplatePoint& q : h)
        {
          auto it = std::find(t[m].points.begin(), t[m].points.end(), q);
          t[m].corners.push_back(int(it - t[m].points.begin()));
          if (it == t[m].points.end())
            t[m].points.push_back(q);
        }
    }
    return t;
  }();
  return all[mask];
}

void refine_convex(const VolumeMesh& in, const std::vector<uint8_t>& marks,
  const std::vector<int64_t>& parentIn, Builder& B, const ProgressRange& prog)
{
  B.P.insert(B.P.end(), in.points.begin(), in.points.end());
  const int64_t nc = in.cell_count();
  for (int64_t c = 0; c < nc; ++c)
  {
    const int64_t* q = in.cells.data() + 8 * c;
    const unsigned mask = hex_mask(q, marks);
    if (mask == 0)
    {
      B.emit(q, in.material[size_t(c)], parentIn[size_t(c)]);
      continue;
    }
    const HexSubdivision& T = hex_template(mask);
    const int den = T.den;
    std::array<std::array<double, 3>, 8> X;
    for (int i = 0; i < 8; ++i)
      for (int k = 0; k < 3; ++k)
        X[size_t(i)][size_t(k)] = in.points[size_t(3 * q[i] + k)];
    // Corner of the unit cube at parametric (x, y, z) bits -> VTK index.
    auto corner = [&](int bx, int by, int bz) { return q[kBits[bx | (by << 1) | (bz << 2)]]; };
    auto node = [&](const HexTemplatePoint& p) -> int64_t
    {
      const int c3[3] = { p.u, p.v, p.w };
      int onB = 0;
      for (int a = 0; a < 3; ++a)
        onB += (c3[a] == 0 || c3[a] == den);
      auto position = [&](double* x)
      {
        const std::array<double, 3> y = hex_template_map(X, p, den);
        std::copy(y.begin(), y.end(), x);
      };
      if (onB == 3)
        return corner(p.u / den, p.v / den, p.w / den);
      if (onB == 0) // inside the hex (each distinct point is resolved once per hex)
      {
        double x[3];
        position(x);
        return B.add_point(x);
      }
      if (onB == 2)
      {
        int free = 0;
        for (int a = 0; a < 3; ++a)
          if (c3[a] != 0 && c3[a] != den)
            free = a;
        int b0[3], b1[3];
        for (int a = 0; a < 3; ++a)
          b0[a] = b1[a] = c3[a] / den;
        b0[free] = 0;
        b1[free] = 1;
        const int64_t n0 = corner(b0[0], b0[1], b0[2]), n1 = corner(b1[0], b1[1], b1[2]);
        const int t = c3[free];
        const Key k = n0 < n1 ? Key{ n0, n1, -1, -1, t, den } : Key{ n1, n0, -1, -1, den - t, den };
        return B.keyed_point(k, position);
      }
      // On a face: canonical frame from the face's smallest node id.
      int fixed = 0;
      for (int a = 0; a < 3; ++a)
        if (c3[a] == 0 || c3[a] == den)
          fixed = a;
      const int a1 = (fixed + 1) % 3, a2 = (fixed + 2) % 3;
      int best[3] = { 0, 0, 0 };
      int64_t bestId = -1;
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j)
        {
          int b[3];
          b[fixed] = c3[fixed] / den;
          b[a1] = i;
          b[a2] = j;
          const int64_t id = corner(b[0], b[1], b[2]);
          if (bestId < 0 || id < bestId)
          {
            bestId = id;
            std::copy(b, b + 3, best);
          }
        }
      int n1b[3], n2b[3];
      std::copy(best, best + 3, n1b);
      std::copy(best, best + 3, n2b);
      n1b[a1] ^= 1;
      n2b[a2] ^= 1;
      int64_t n1 = corner(n1b[0], n1b[1], n1b[2]), n2 = corner(n2b[0], n2b[1], n2b[2]);
      int s = best[a1] ? den - c3[a1] : c3[a1];
      int t = best[a2] ? den - c3[a2] : c3[a2];
      if (n2 < n1)
      {
        std::swap(n1, n2);
        std::swap(s, t);
      }
      return B.keyed_point(Key{ bestId, n1, n2, -1, s, t }, position);
    };
    const IndexedTemplate& IT = indexed_template(mask);
    int64_t pid[128];
    for (size_t i = 0; i < IT.points.size(); ++i)
      pid[i] = node(IT.points[i]);
    for (size_t h = 0; h < T.hexes.size(); ++h)
    {
      int64_t ids[8];
      for (int i = 0; i < 8; ++i)
        ids[i] = pid[IT.corners[8 * h + size_t(i)]];
      B.emit(ids, in.material[size_t(c)], parentIn[size_t(c)]);
    }
    if ((c & 4095) == 0)
      prog(double(c) / double(nc));
  }
}

// ---- node scheme: recursive one-node template ------------------------------------------------
struct NodeDicer
{
  const std::vector<uint8_t>& marks; // on the input nodes
  int64_t nInput;
  Builder* B; // null: count only
  int64_t counted = 0;
  int32_t material = 0;
  int64_t par = 0;

  bool marked(int64_t id) const { return id >= 0 && id < nInput && marks[size_t(id)]; }
  const double* pt(int64_t id) const { return B->P.data() + 3 * id; }

  int64_t edge_point(int64_t x, int64_t y)
  {
    return B->keyed_point(Key{ x, y, -1, -1, -2, 0 },
      [&](double* o)
      {
        for (int k = 0; k < 3; ++k)
          o[k] = (2.0 * pt(x)[k] + pt(y)[k]) / 3.0;
      });
  }
  // The point at (1/3, 1/3) from corner x of face (x, a, z, b) (a and b x's face neighbours).
  int64_t face_point(int64_t x, int64_t a, int64_t b, int64_t z)
  {
    int64_t s[3] = { a, b, z };
    std::sort(s, s + 3);
    return B->keyed_point(Key{ x, s[0], s[1], s[2], -3, 0 },
      [&](double* o)
      {
        for (int k = 0; k < 3; ++k)
          o[k] = (4.0 * pt(x)[k] + 2.0 * pt(a)[k] + 2.0 * pt(b)[k] + pt(z)[k]) / 9.0;
      });
  }

  void dice(const std::array<int64_t, 8>& h)
  {
    int best = -1;
    for (int i = 0; i < 8; ++i)
      if (marked(h[size_t(i)]) && (best < 0 || h[size_t(i)] < h[size_t(best)]))
        best = i;
    if (best < 0)
    {
      if (B)
        B->emit(h.data(), material, par);
      else
        ++counted;
      return;
    }
    if (!B)
    {
      ++counted; // the corner cube
      // The three other children carry the other marks; their new nodes are never marked.
      const int cb = kBits[best];
      int64_t p[8];
      for (int b = 0; b < 8; ++b)
        p[b] = h[size_t(kBits[b ^ cb])];
      const int64_t nn = -1; // a placeholder id that is never marked
      dice({ nn, p[1], p[3], nn, nn, p[5], p[7], nn });
      dice({ nn, nn, p[3], p[2], nn, nn, p[7], p[6] });
      dice({ nn, nn, nn, nn, p[4], p[5], p[7], p[6] });
      return;
    }
    const int cb = kBits[best];
    int64_t p[8]; // by local bits, the marked corner at local (0, 0, 0)
    for (int b = 0; b < 8; ++b)
      p[b] = h[size_t(kBits[b ^ cb])];
    const int64_t ex = edge_point(p[0], p[1]), ey = edge_point(p[0], p[2]),
                  ez = edge_point(p[0], p[4]);
    const int64_t fxy = face_point(p[0], p[1], p[2], p[3]),
                  fxz = face_point(p[0], p[1], p[4], p[5]),
                  fyz = face_point(p[0], p[2], p[4], p[6]);
    // The interior point at (1/3, 1/3, 1/3) from the marked corner: the local frame's corners in
    // VTK order (kBits maps both ways).
    std::array<std::array<double, 3>, 8> local;
    for (int i = 0; i < 8; ++i)
      std::copy(pt(p[kBits[i]]), pt(p[kBits[i]]) + 3, local[size_t(i)].begin());
    const std::array<double, 3> xi = hex_template_map(local, HexTemplatePoint{ 1, 1, 1 }, 3);
    const int64_t ii = B->add_point(xi.data());
    const bool flip = __builtin_popcount(unsigned(cb)) % 2 == 1;
    auto child = [&](std::array<int64_t, 8> c)
    {
      if (flip)
        c = { c[0], c[3], c[2], c[1], c[4], c[7], c[6], c[5] };
      return c;
    };
    B->emit(child({ p[0], ex, fxy, ey, ez, fxz, ii, fyz }).data(), material, par);
    dice(child({ ex, p[1], p[3], fxy, fxz, p[5], p[7], ii }));
    dice(child({ ey, fxy, p[3], p[2], fyz, ii, p[7], p[6] }));
    dice(child({ ez, fxz, ii, fyz, p[4], p[5], p[7], p[6] }));
  }
};

int64_t count_node_scheme(const VolumeMesh& in, const std::vector<uint8_t>& marks)
{
  NodeDicer D{ marks, in.point_count(), nullptr };
  for (int64_t c = 0; c < in.cell_count(); ++c)
  {
    std::array<int64_t, 8> h;
    std::copy(in.cells.begin() + 8 * c, in.cells.begin() + 8 * c + 8, h.begin());
    D.dice(h);
  }
  return D.counted;
}

int64_t count_convex_scheme(const VolumeMesh& in, const std::vector<uint8_t>& marks)
{
  int64_t n = 0;
  for (int64_t c = 0; c < in.cell_count(); ++c)
  {
    const unsigned m = hex_mask(in.cells.data() + 8 * c, marks);
    n += m ? int64_t(hex_template(m).hexes.size()) : 1;
  }
  return n;
}

void refine_node(const VolumeMesh& in, const std::vector<uint8_t>& marks,
  const std::vector<int64_t>& parentIn, Builder& B, const ProgressRange& prog)
{
  B.P.insert(B.P.end(), in.points.begin(), in.points.end());
  NodeDicer D{ marks, in.point_count(), &B };
  const int64_t nc = in.cell_count();
  for (int64_t c = 0; c < nc; ++c)
  {
    std::array<int64_t, 8> h;
    std::copy(in.cells.begin() + 8 * c, in.cells.begin() + 8 * c + 8, h.begin());
    D.material = in.material[size_t(c)];
    D.par = parentIn[size_t(c)];
    D.dice(h);
    if ((c & 4095) == 0)
      prog(double(c) / double(nc));
  }
}
} // namespace

std::vector<uint8_t> grow_hex_marks_convex(const VolumeMesh& mesh, std::vector<uint8_t> marks)
{
  if (marks.size() != size_t(mesh.point_count()))
    throw InvalidInputError("the node marks need one value per node");
  const NodeCells nc = node_cells(mesh);
  std::vector<int64_t> work;
  std::vector<uint8_t> queued(size_t(mesh.cell_count()), 1);
  for (int64_t c = mesh.cell_count() - 1; c >= 0; --c)
    work.push_back(c);
  while (!work.empty())
  {
    const int64_t c = work.back();
    work.pop_back();
    queued[size_t(c)] = 0;
    const int64_t* q = mesh.cells.data() + 8 * c;
    const unsigned m = hex_mask(q, marks);
    const unsigned g = grow_mask(m);
    if (g == m)
      continue;
    for (int i = 0; i < 8; ++i)
      if ((g >> i & 1) && !marks[size_t(q[i])])
      {
        marks[size_t(q[i])] = 1;
        for (int64_t k = nc.off[size_t(q[i])]; k < nc.off[size_t(q[i] + 1)]; ++k)
        {
          const int64_t d = nc.ids[size_t(k)];
          if (!queued[size_t(d)])
          {
            queued[size_t(d)] = 1;
            work.push_back(d);
          }
        }
      }
  }
  return marks;
}

HexRefineResult refine_hexes(const VolumeMesh& mesh, const HexRefineParams& p,
  HexRefineReport* report, const ProgressFn& progress)
{
  p.validate();
  validate_refine_input(mesh, 8,
    "hex refinement needs hexahedra (use BioMesh Refine Tet for tetrahedra)", p.levels, 4,
    p.marked.size(), p.near);
  const ProgressRange prog(progress);

  HexRefineResult cur; // the mesh of the last level (the input is not copied for the first)
  const VolumeMesh* curMesh = &mesh;
  cur.parent.resize(size_t(mesh.cell_count()));
  for (int64_t c = 0; c < mesh.cell_count(); ++c)
    cur.parent[size_t(c)] = c;
  std::vector<uint8_t> cellMark = p.marked;
  if (report)
  {
    *report = HexRefineReport{};
    report->cells_in = mesh.cell_count();
  }
  for (int level = 0; level < p.levels; ++level)
  {
    const VolumeMesh& m = *curMesh;
    const int64_t np = m.point_count(), nc = m.cell_count();
    std::vector<uint8_t> marks(size_t(np), 0);
    for (int64_t c = 0; c < nc; ++c)
    {
      const int64_t* q = m.cells.data() + 8 * c;
      bool mark = !cellMark.empty() && cellMark[size_t(cur.parent[size_t(c)])];
      mark |= std::find(p.materials.begin(), p.materials.end(), m.material[size_t(c)]) !=
              p.materials.end();
      if (!mark && !p.near.empty())
      {
        double cen[3] = { 0, 0, 0 };
        for (int i = 0; i < 8; ++i)
          for (int k = 0; k < 3; ++k)
            cen[k] += 0.125 * m.points[size_t(3 * q[i] + k)];
        for (const auto& s : p.near)
        {
          const double d2 = (cen[0] - s[0]) * (cen[0] - s[0]) + (cen[1] - s[1]) * (cen[1] - s[1]) +
                            (cen[2] - s[2]) * (cen[2] - s[2]);
          mark |= d2 <= s[3] * s[3];
        }
      }
      if (mark)
        for (int i = 0; i < 8; ++i)
          marks[size_t(q[i])] = 1;
    }
    for (int64_t i = 0; i < np && !p.near.empty(); ++i)
      for (const auto& s : p.near)
      {
        const double* x = m.points.data() + 3 * i;
        const double d2 = (x[0] - s[0]) * (x[0] - s[0]) + (x[1] - s[1]) * (x[1] - s[1]) +
                          (x[2] - s[2]) * (x[2] - s[2]);
        if (d2 <= s[3] * s[3])
          marks[size_t(i)] = 1;
      }
    const int64_t marked = std::count(marks.begin(), marks.end(), uint8_t(1));
    if (level == 0 && marked == 0)
    {
      if (p.near.empty() && p.materials.empty() && p.marked.empty())
      {
        cur.mesh = mesh; // nothing asked for: unchanged
        return cur;
      }
      throw InvalidInputError(
        "no hex is marked for refinement: " + describe_empty_marks(mesh, p.near, p.materials));
    }
    // The grown marks: for the convex scheme, the automatic rule and the first level's report.
    std::vector<uint8_t> grown;
    int64_t grownCount = 0;
    if (p.scheme != HexRefineScheme::Node || (report && level == 0))
    {
      grown = grow_hex_marks_convex(m, marks);
      grownCount = std::count(grown.begin(), grown.end(), uint8_t(1));
    }
    HexRefineScheme s = p.scheme;
    if (s == HexRefineScheme::Automatic)
      s = grownCount < 2 * marked ? HexRefineScheme::Convex : HexRefineScheme::Node;
    if (report && level == 0)
    {
      report->marked_nodes = marked;
      report->grown_nodes = grownCount;
      report->used = s;
    }
    const int64_t outCells =
      s == HexRefineScheme::Convex ? count_convex_scheme(m, grown) : count_node_scheme(m, marks);
    // 64 bytes of connectivity, 4 of label, 8 of parent per hex; about one new node (24 bytes +
    // ~48 of key map) per new hex.
    check_memory("hex refinement to " + std::to_string(outCells) + " hexes",
      double(outCells) * 76.0 + double(outCells - nc) * 72.0 + double(np) * 24.0);
    Builder B;
    // About one keyed (edge or face) node per two new hexes.
    B.reserve_keys(size_t(std::max<int64_t>((outCells - nc) / 2, 16)));
    B.P.reserve(size_t(3 * (np + 2 * std::max<int64_t>(outCells - nc, 0))));
    B.cells.reserve(size_t(8 * outCells));
    B.mat.reserve(size_t(outCells));
    B.parent.reserve(size_t(outCells));
    const ProgressRange sub(prog.sub(double(level) / p.levels, double(level + 1) / p.levels));
    if (s == HexRefineScheme::Convex)
      refine_convex(m, grown, cur.parent, B, sub);
    else
      refine_node(m, marks, cur.parent, B, sub);
    HexRefineResult next;
    next.mesh.verts_per_cell = 8;
    next.mesh.points = std::move(B.P);
    next.mesh.cells = std::move(B.cells);
    next.mesh.material = std::move(B.mat);
    next.parent = std::move(B.parent);
    cur = std::move(next);
    curMesh = &cur.mesh;
  }
  if (report)
  {
    report->cells_out = curMesh->cell_count();
    report->points_out = curMesh->point_count();
  }
  if (curMesh == &mesh)
    cur.mesh = mesh; // zero levels
  return cur;
}
} // namespace biomesh
