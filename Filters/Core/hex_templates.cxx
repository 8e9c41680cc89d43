#include "hex_templates.h"

#include <stdexcept>
#include <string>
#include <utility>

namespace biomesh
{
namespace
{
using P = HexTemplatePoint;
using Hex = std::array<P, 8>;

constexpr int D = kHexTemplateDen; // 1
constexpr int T1 = D / 3;          // 1/3
constexpr int T2 = 2 * D / 3;      // 2/3
// Free interior points, placed to maximise the minimum scaled Jacobian (tuned on the 1/36 grid).
// Edge template: the inner points (1/3 | 2/3, c, c) on its diagonal plane y = z, c = 3/4
// (c = 2/3 gives 0.408, 3/4 gives 0.429).
constexpr int EDGE_DIAG = 3 * D / 4;
// Face template: the four inner points of the surface S at (11/36 | 25/36, 11/36 | 25/36, 17/36)
// (at (1/3 | 2/3, 1/3 | 2/3, 1/2) the template's minimum is 0.316, here 0.433).
constexpr int FACE_IN = 11 * D / 36;
constexpr int FACE_H = 17 * D / 36;
static_assert(D % 36 == 0, "the templates' points lie on a 1/36 grid");

// Corner coordinates in VTK order (units of 1).
constexpr int kCorner[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
  { 1, 0, 1 }, { 1, 1, 1 }, { 0, 1, 1 } };
// The three neighbours of each corner, in right-handed order.
constexpr int kCornerNbr[8][3] = { { 1, 3, 4 }, { 2, 0, 5 }, { 3, 1, 6 }, { 0, 2, 7 }, { 7, 5, 0 },
  { 4, 6, 1 }, { 5, 7, 2 }, { 6, 4, 3 } };

long long corner_det(const Hex& h, int c)
{
  const P& o = h[c];
  const P& a = h[kCornerNbr[c][0]];
  const P& b = h[kCornerNbr[c][1]];
  const P& d = h[kCornerNbr[c][2]];
  const long long ax = a.u - o.u, ay = a.v - o.v, az = a.w - o.w;
  const long long bx = b.u - o.u, by = b.v - o.v, bz = b.w - o.w;
  const long long cx = d.u - o.u, cy = d.v - o.v, cz = d.w - o.w;
  return ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
}

Hex reversed(const Hex& h)
{
  return Hex{ h[0], h[3], h[2], h[1], h[4], h[7], h[6], h[5] };
}

/// A hex from its corners in tensor order (index r + 2 s + 4 t), oriented positively.
Hex make_hex(const std::array<P, 8>& t)
{
  Hex h{ t[0], t[1], t[3], t[2], t[4], t[5], t[7], t[6] };
  long long sum = 0;
  for (int c = 0; c < 8; ++c)
    sum += corner_det(h, c);
  if (sum == 0)
    throw std::logic_error("hex_templates: degenerate template hex");
  return sum > 0 ? h : reversed(h);
}

Hex box(int x0, int y0, int z0, int x1, int y1, int z1)
{
  std::array<P, 8> t;
  for (int i = 0; i < 8; ++i)
    t[i] = P{ (i & 1) ? x1 : x0, (i & 2) ? y1 : y0, (i & 4) ? z1 : z0 };
  return make_hex(t);
}

HexSubdivision grid_template(int n)
{
  HexSubdivision s;
  const int h = D / n;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        s.hexes.push_back(box(i * h, j * h, k * h, (i + 1) * h, (j + 1) * h, (k + 1) * h));
  return s;
}

P axis_point(int axis, int along, int a1, int a2)
{
  // coordinate `along` on `axis`, a1 / a2 on the next two axes (cyclically)
  int c[3];
  c[axis] = along;
  c[(axis + 1) % 3] = a1;
  c[(axis + 2) % 3] = a2;
  return P{ c[0], c[1], c[2] };
}

/// Corner 0 marked: the cube [0,1/3]^3 and, for each axis, the hex joining its face at 1/3
/// on that axis to the cube's far face on that axis.
HexSubdivision node_template()
{
  HexSubdivision s;
  s.hexes.push_back(box(0, 0, 0, T1, T1, T1));
  for (int axis = 0; axis < 3; ++axis)
  {
    std::array<P, 8> t;
    for (int i = 0; i < 8; ++i)
    {
      const int r = i & 1, a = (i >> 1) & 1, b = (i >> 2) & 1;
      const int e = r ? D : T1; // the far face spans the whole cube face
      t[i] = axis_point(axis, e, a * e, b * e);
    }
    s.hexes.push_back(make_hex(t));
  }
  return s;
}

/// The 2D 3-to-1 transition of the strip [0,1] x [0,1] (x, t): the bottom (t = 0) split in
/// thirds, the top (t = 1) unsplit, the sides unsplit; inner points at (1/3, 1/2), (2/3, 1/2).
/// Quads in tensor order (r + 2 t) of (x in units of 1/D, t in halves).
struct Quad2
{
  int x[4];
  int t[4];
};
constexpr Quad2 kThreeToOne[4] = {
  { { 0, T1, 0, T1 }, { 0, 0, 2, 1 } },   // left
  { { T1, T2, T1, T2 }, { 0, 0, 1, 1 } }, // middle
  { { T2, D, T2, D }, { 0, 0, 1, 2 } },   // right
  { { T1, T2, 0, D }, { 1, 1, 2, 2 } },   // top
};

/// Corners 0 and 1 marked (the edge along x at y = z = 0). The cross-section (y, z) is the 2D
/// node template: the corner square [0,1/3]^2 (split in three cubes along x) and two quads
/// meeting on the diagonal y = z from (1/3,1/3) to (1,1). Each quad, extruded along x, carries
/// the 3-to-1 transition from the three cubes to the unsplit far face (4 hexes each).
HexSubdivision edge_template()
{
  HexSubdivision s;
  for (int i = 0; i < 3; ++i)
    s.hexes.push_back(box(i * T1, 0, 0, (i + 1) * T1, T1, T1));
  // Quad "B": (y,z) = (0,1/3) (1/3,1/3) (1,1) (0,1), parameters s (y = 0 -> diagonal) and t
  // (z = 1/3 -> z = 1, in halves). At t = 1/2 the section passes through z = 2/3 on y = 0 (the
  // face split) and through y = z = EDGE_DIAG on the diagonal. Quad "A" is its mirror image
  // y <-> z, so the two agree on the diagonal.
  auto section = [](int sParam, int tHalves, bool mirror)
  {
    // z on y = 0 (1/3, 2/3, 1), or y = z on the diagonal (1/3, EDGE_DIAG, 1)
    const int lift = tHalves == 0 ? T1 : tHalves == 2 ? D : sParam ? EDGE_DIAG : T2;
    int y = sParam ? lift : 0;
    int z = lift;
    if (mirror)
      std::swap(y, z);
    return std::array<int, 2>{ y, z };
  };
  for (int m = 0; m < 2; ++m)
    for (const Quad2& q : kThreeToOne)
    {
      std::array<P, 8> t;
      for (int i = 0; i < 8; ++i)
      {
        const int r = i & 1, sp = (i >> 1) & 1, tp = (i >> 2) & 1;
        const int c = r + 2 * tp;
        const auto yz = section(sp, q.t[c], m == 1);
        t[i] = P{ q.x[c], yz[0], yz[1] };
      }
      s.hexes.push_back(make_hex(t));
    }
  return s;
}

/// Corners 0..3 marked (the face z = 0). Three layers:
///  - the 3x3 cubes of height 1/3 on the face;
///  - 3x3 hexes from z = 1/3 up to a surface S over the same grid whose points are at
///    height ~1/2 inside (FACE_H), 2/3 on the cube's side faces, 1 at the four vertical edges (so
///    the side faces see the 2D edge transition);
///  - above S, a 3-to-1 transition in y per column of S (the middle square of the column is the
///    bottom of the hex, its two end squares are two of its sides; 3 hexes) and then one in x
///    (one hex under the top face).
HexSubdivision face_template()
{
  HexSubdivision s;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      s.hexes.push_back(box(i * T1, j * T1, 0, (i + 1) * T1, (j + 1) * T1, T1));
  auto rim = [](int i) { return i == 0 || i == 3; };
  auto sPoint = [&](int i, int j)
  {
    if (rim(i) && rim(j))
      return P{ i * T1, j * T1, D };
    if (rim(i) || rim(j))
      return P{ i * T1, j * T1, T2 };
    return P{ i == 1 ? FACE_IN : D - FACE_IN, j == 1 ? FACE_IN : D - FACE_IN, FACE_H };
  };
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
    {
      std::array<P, 8> t;
      for (int c = 0; c < 8; ++c)
      {
        const int ii = i + (c & 1), jj = j + ((c >> 1) & 1);
        t[c] = (c & 4) ? sPoint(ii, jj) : P{ ii * T1, jj * T1, T1 };
      }
      s.hexes.push_back(make_hex(t));
    }
  // Column hexes: bottom = S square (i,1); the t = 1 side lies on the faces y = 0 and y = 1, at
  // the height S has there (so the S squares (i,0) and (i,2) are its s = 0 and s = 1 sides).
  for (int i = 0; i < 3; ++i)
  {
    std::array<P, 8> t;
    for (int c = 0; c < 8; ++c)
    {
      const int ii = i + (c & 1), sp = (c >> 1) & 1;
      t[c] = (c & 4) ? sPoint(ii, sp ? 3 : 0) : sPoint(ii, 1 + sp);
    }
    s.hexes.push_back(make_hex(t));
  }
  // Top hex: bottom = the middle column hex's top, top = the cube's face z = 1; its sides
  // x = 0 and x = 1 are the tops of the outer column hexes.
  {
    std::array<P, 8> t;
    for (int c = 0; c < 8; ++c)
    {
      const int r = c & 1, sp = (c >> 1) & 1;
      t[c] = (c & 4) ? P{ r * D, sp * D, D } : sPoint(1 + r, sp ? 3 : 0);
    }
    s.hexes.push_back(make_hex(t));
  }
  return s;
}

struct Symmetry
{
  int perm[3];
  bool flip[3];
  bool reverses;
};

std::vector<Symmetry> cube_symmetries()
{
  static const int perms[6][3] = { { 0, 1, 2 }, { 1, 2, 0 }, { 2, 0, 1 }, { 0, 2, 1 }, { 2, 1, 0 },
    { 1, 0, 2 } };
  std::vector<Symmetry> out;
  for (int p = 0; p < 6; ++p)
    for (int f = 0; f < 8; ++f)
    {
      Symmetry g;
      int parity = p < 3 ? 0 : 1;
      for (int i = 0; i < 3; ++i)
      {
        g.perm[i] = perms[p][i];
        g.flip[i] = (f >> i) & 1;
        parity += g.flip[i] ? 1 : 0;
      }
      g.reverses = parity % 2 == 1;
      out.push_back(g);
    }
  return out;
}

std::array<int, 3> apply(const Symmetry& g, const int c[3], int den)
{
  std::array<int, 3> q;
  for (int i = 0; i < 3; ++i)
    q[i] = g.flip[i] ? den - c[g.perm[i]] : c[g.perm[i]];
  return q;
}

int corner_index(const std::array<int, 3>& q)
{
  for (int c = 0; c < 8; ++c)
    if (kCorner[c][0] == q[0] && kCorner[c][1] == q[1] && kCorner[c][2] == q[2])
      return c;
  throw std::logic_error("hex_templates: not a corner");
}

unsigned apply_mask(const Symmetry& g, unsigned mask)
{
  unsigned out = 0;
  for (int c = 0; c < 8; ++c)
    if (mask & (1u << c))
      out |= 1u << corner_index(apply(g, kCorner[c], 1));
  return out;
}

HexSubdivision apply_template(const Symmetry& g, const HexSubdivision& s)
{
  HexSubdivision out;
  out.den = s.den;
  for (const Hex& h : s.hexes)
  {
    Hex m;
    for (int i = 0; i < 8; ++i)
    {
      const int c[3] = { h[i].u, h[i].v, h[i].w };
      const auto q = apply(g, c, s.den);
      m[i] = P{ q[0], q[1], q[2] };
    }
    out.hexes.push_back(g.reverses ? reversed(m) : m);
  }
  return out;
}

struct Tables
{
  HexTemplateKind kind[256];
  HexSubdivision sub[256];
  Tables()
  {
    for (auto& k : kind)
      k = HexTemplateKind::Unsupported;
    struct Canon
    {
      HexTemplateKind kind;
      unsigned mask;
      HexSubdivision sub;
    };
    const Canon canon[] = {
      { HexTemplateKind::None, 0x00u, grid_template(1) },
      { HexTemplateKind::Node, 0x01u, node_template() },
      { HexTemplateKind::Edge, 0x03u, edge_template() },
      { HexTemplateKind::Face, 0x0Fu, face_template() },
      { HexTemplateKind::Full, 0xFFu, grid_template(3) },
    };
    const std::vector<Symmetry> syms = cube_symmetries(); // identity first
    for (const Canon& c : canon)
      for (const Symmetry& g : syms)
      {
        const unsigned m = apply_mask(g, c.mask);
        if (kind[m] != HexTemplateKind::Unsupported)
          continue;
        kind[m] = c.kind;
        sub[m] = apply_template(g, c.sub);
      }
  }
};

const Tables& tables()
{
  static const Tables t;
  return t;
}
} // namespace

HexTemplateKind hex_template_kind(unsigned mask)
{
  if (mask > 0xFFu)
    return HexTemplateKind::Unsupported;
  return tables().kind[mask];
}

bool hex_template_supported(unsigned mask)
{
  return hex_template_kind(mask) != HexTemplateKind::Unsupported;
}

const HexSubdivision& hex_template(unsigned mask)
{
  if (!hex_template_supported(mask))
    throw std::invalid_argument(
      "hex_template: corner mask " + std::to_string(mask) + " is not a supported configuration");
  return tables().sub[mask];
}

std::array<double, 3> hex_template_map(
  const std::array<std::array<double, 3>, 8>& corners, const HexTemplatePoint& p, int den)
{
  const double r = double(p.u) / den, s = double(p.v) / den, t = double(p.w) / den;
  std::array<double, 3> out{ 0.0, 0.0, 0.0 };
  for (int c = 0; c < 8; ++c)
  {
    const double wr = kCorner[c][0] ? r : 1.0 - r;
    const double ws = kCorner[c][1] ? s : 1.0 - s;
    const double wt = kCorner[c][2] ? t : 1.0 - t;
    const double w = wr * ws * wt;
    for (int k = 0; k < 3; ++k)
      out[k] += w * corners[c][k];
  }
  return out;
}
} // namespace biomesh
