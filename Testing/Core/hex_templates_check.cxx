// Exhaustive check of the hex 3-refinement templates (Filters/Core/hex_templates.{h,cxx}):
// every supported mask in every orientation, face and edge conformity against independently
// defined 2D patterns, positive Jacobians (also on perturbed hexes), exact tiling, and meshes of
// marked grids. A plain executable (ctest HexTemplates.Exhaustive): exit code 0 when all pass.
#include "hex_templates.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

using biomesh::HexSubdivision;
using biomesh::HexTemplateKind;
using biomesh::HexTemplatePoint;

static int g_fail = 0;
#define CHECK(cond, ...)                                                                           \
  do                                                                                               \
  {                                                                                                \
    if (!(cond))                                                                                   \
    {                                                                                              \
      if (g_fail < 40)                                                                             \
      {                                                                                            \
        std::printf("FAIL line %d: %s: ", __LINE__, #cond);                                        \
        std::printf(__VA_ARGS__);                                                                  \
        std::printf("\n");                                                                         \
      }                                                                                            \
      ++g_fail;                                                                                    \
    }                                                                                              \
  } while (0)

// ---------------------------------------------------------------------------------------------
// Independent restatement of the conventions (the spec the templates are tested against).
using I3 = std::array<long long, 3>;
using Vec = std::array<double, 3>;

const int kC[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 0, 1 },
  { 1, 1, 1 }, { 0, 1, 1 } };
const int kNbr[8][3] = { { 1, 3, 4 }, { 2, 0, 5 }, { 3, 1, 6 }, { 0, 2, 7 }, { 7, 5, 0 },
  { 4, 6, 1 }, { 5, 7, 2 }, { 6, 4, 3 } };
const int kFaces[6][4] = { { 0, 4, 7, 3 }, { 1, 2, 6, 5 }, { 0, 1, 5, 4 }, { 3, 7, 6, 2 },
  { 0, 3, 2, 1 }, { 4, 5, 6, 7 } };
const int kEdges[12][2] = { { 0, 1 }, { 1, 2 }, { 3, 2 }, { 0, 3 }, { 4, 5 }, { 5, 6 }, { 7, 6 },
  { 4, 7 }, { 0, 4 }, { 1, 5 }, { 2, 6 }, { 3, 7 } };

const char* kind_name(int k)
{
  switch (k)
  {
    case 0:
      return "none";
    case 1:
      return "node";
    case 2:
      return "edge";
    case 4:
      return "face";
    case 8:
      return "full";
    default:
      return "unsupported";
  }
}

/// Own classification: 0, 1, 2 adjacent (an edge), 4 coplanar (a face), 8; else -1.
int classify(unsigned mask)
{
  std::vector<int> c;
  for (int i = 0; i < 8; ++i)
    if (mask & (1u << i))
      c.push_back(i);
  const int n = int(c.size());
  if (n == 0 || n == 1 || n == 8)
    return n;
  if (n == 2)
  {
    int diff = 0;
    for (int k = 0; k < 3; ++k)
      diff += kC[c[0]][k] != kC[c[1]][k];
    return diff == 1 ? 2 : -1;
  }
  if (n == 4)
  {
    for (int k = 0; k < 3; ++k)
    {
      bool same = true;
      for (int i : c)
        same = same && kC[i][k] == kC[c[0]][k];
      if (same)
        return 4;
    }
  }
  return -1;
}

I3 ip(const HexTemplatePoint& p)
{
  return I3{ p.u, p.v, p.w };
}

Vec sub(const Vec& a, const Vec& b)
{
  return Vec{ a[0] - b[0], a[1] - b[1], a[2] - b[2] };
}
Vec cross(const Vec& a, const Vec& b)
{
  return Vec{ a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}
double dot(const Vec& a, const Vec& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
double norm(const Vec& a)
{
  return std::sqrt(dot(a, a));
}

long long idet(const I3& a, const I3& b, const I3& c)
{
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
}
I3 isub(const I3& a, const I3& b)
{
  return I3{ a[0] - b[0], a[1] - b[1], a[2] - b[2] };
}

/// Exact integer corner Jacobian determinants.
std::array<long long, 8> corner_dets(const std::array<I3, 8>& h)
{
  std::array<long long, 8> d;
  for (int c = 0; c < 8; ++c)
    d[c] = idet(isub(h[kNbr[c][0]], h[c]), isub(h[kNbr[c][1]], h[c]), isub(h[kNbr[c][2]], h[c]));
  return d;
}

/// min over corners of det(J) / (|e1||e2||e3|)
double min_scaled_jacobian(const std::array<Vec, 8>& x)
{
  double m = 1e300;
  for (int c = 0; c < 8; ++c)
  {
    const Vec a = sub(x[kNbr[c][0]], x[c]), b = sub(x[kNbr[c][1]], x[c]),
              e = sub(x[kNbr[c][2]], x[c]);
    const double l = norm(a) * norm(b) * norm(e);
    m = std::min(m, l > 0 ? dot(a, cross(b, e)) / l : -1.0);
  }
  return m;
}

/// Volume of the trilinear hex by 2x2x2 Gauss quadrature (exact: det J has degree <= 2 per
/// parameter).
double hex_volume(const std::array<Vec, 8>& x)
{
  const double g[2] = { 0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0) };
  double vol = 0;
  for (double r : g)
    for (double s : g)
      for (double t : g)
      {
        Vec dr{ 0, 0, 0 }, ds{ 0, 0, 0 }, dt{ 0, 0, 0 };
        for (int c = 0; c < 8; ++c)
        {
          const double wr = kC[c][0] ? r : 1 - r, ws = kC[c][1] ? s : 1 - s,
                       wt = kC[c][2] ? t : 1 - t;
          const double sr = kC[c][0] ? 1 : -1, ss = kC[c][1] ? 1 : -1, st = kC[c][2] ? 1 : -1;
          for (int k = 0; k < 3; ++k)
          {
            dr[k] += sr * ws * wt * x[c][k];
            ds[k] += wr * ss * wt * x[c][k];
            dt[k] += wr * ws * st * x[c][k];
          }
        }
        vol += 0.125 * dot(dr, cross(ds, dt));
      }
  return vol;
}

std::array<Vec, 8> to_vec(const std::array<I3, 8>& h, double scale)
{
  std::array<Vec, 8> x;
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 3; ++k)
      x[i][k] = double(h[i][k]) * scale;
  return x;
}

/// A quad as a cycle, canonical up to rotation (oriented) or up to rotation and reversal.
template <class T>
std::vector<T> canon_cycle(std::vector<T> q, bool oriented)
{
  std::vector<T> best;
  for (int dir = 0; dir < (oriented ? 1 : 2); ++dir)
  {
    for (size_t r = 0; r < q.size(); ++r)
    {
      std::vector<T> c(q.size());
      for (size_t i = 0; i < q.size(); ++i)
        c[i] = q[(r + i) % q.size()];
      if (best.empty() || c < best)
        best = c;
    }
    std::reverse(q.begin(), q.end());
  }
  return best;
}

// ---------------------------------------------------------------------------------------------
// The face and edge splits a template must induce (requirement 1), stated independently.
using Q2 = std::array<std::array<int, 2>, 4>; // 2D quad, (u, v) in units of 1/3
std::vector<Q2> canonical_face_pattern(int n)
{
  std::vector<Q2> q;
  if (n == 0)
    q.push_back(Q2{ { { 0, 0 }, { 3, 0 }, { 3, 3 }, { 0, 3 } } });
  else if (n == 1) // corner (0,0)
  {
    q.push_back(Q2{ { { 0, 0 }, { 1, 0 }, { 1, 1 }, { 0, 1 } } });
    q.push_back(Q2{ { { 1, 0 }, { 3, 0 }, { 3, 3 }, { 1, 1 } } });
    q.push_back(Q2{ { { 0, 1 }, { 1, 1 }, { 3, 3 }, { 0, 3 } } });
  }
  else if (n == 2) // edge (0,0)-(1,0)
  {
    for (int i = 0; i < 3; ++i)
      q.push_back(Q2{ { { i, 0 }, { i + 1, 0 }, { i + 1, 1 }, { i, 1 } } });
    q.push_back(Q2{ { { 0, 1 }, { 1, 1 }, { 1, 2 }, { 0, 3 } } });
    q.push_back(Q2{ { { 1, 1 }, { 2, 1 }, { 2, 2 }, { 1, 2 } } });
    q.push_back(Q2{ { { 2, 1 }, { 3, 1 }, { 3, 3 }, { 2, 2 } } });
    q.push_back(Q2{ { { 1, 2 }, { 2, 2 }, { 3, 3 }, { 0, 3 } } });
  }
  else // 4
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
        q.push_back(Q2{ { { i, j }, { i + 1, j }, { i + 1, j + 1 }, { i, j + 1 } } });
  return q;
}

const int kC2[4][2] = { { 0, 0 }, { 1, 0 }, { 1, 1 }, { 0, 1 } };

/// Expected quads on cube face (axis a, side) for the face's marks; each quad as an unoriented
/// canonical cycle of 3D integer points (units 1/den). Returns false for an unsupported face
/// mark set.
bool expected_face_quads(
  int a, int side, const bool marked2[4], int den, std::set<std::vector<I3>>& out)
{
  const int b = a == 0 ? 1 : 0, c = a == 2 ? 1 : 2;
  unsigned m = 0;
  for (int k = 0; k < 4; ++k)
    m |= marked2[k] ? 1u << k : 0u;
  const unsigned canonMask[5] = { 0x0u, 0x1u, 0x3u, 0, 0xFu };
  const int n = __builtin_popcount(m);
  if (n == 3 || (n == 2 && m != 0x3 && m != 0x6 && m != 0xC && m != 0x9))
    return false;
  std::set<std::set<std::vector<I3>>> variants;
  for (int sym = 0; sym < 8; ++sym)
  {
    const bool swap = sym & 4, fu = sym & 1, fv = sym & 2;
    auto map2 = [&](int u, int v, int scale)
    {
      if (swap)
        std::swap(u, v);
      if (fu)
        u = scale - u;
      if (fv)
        v = scale - v;
      return std::array<int, 2>{ u, v };
    };
    unsigned mm = 0;
    for (int k = 0; k < 4; ++k)
      if (canonMask[n] & (1u << k))
      {
        const auto q = map2(kC2[k][0], kC2[k][1], 1);
        for (int j = 0; j < 4; ++j)
          if (kC2[j][0] == q[0] && kC2[j][1] == q[1])
            mm |= 1u << j;
      }
    if (mm != m)
      continue;
    std::set<std::vector<I3>> quads;
    for (const Q2& q : canonical_face_pattern(n))
    {
      std::vector<I3> cyc;
      for (const auto& uv : q)
      {
        const auto w = map2(uv[0], uv[1], 3);
        I3 p;
        p[a] = side * den;
        p[b] = (long long)w[0] * den / 3;
        p[c] = (long long)w[1] * den / 3;
        cyc.push_back(p);
      }
      quads.insert(canon_cycle(cyc, false));
    }
    variants.insert(quads);
  }
  CHECK(variants.size() == 1, "spec face pattern not symmetric (n=%d)", n);
  if (variants.empty())
    return false;
  out = *variants.begin();
  return true;
}

// ---------------------------------------------------------------------------------------------
struct TemplateStats
{
  int hexes = -1;
  double minSJ = 1e300;
  double minSJDistorted = 1e300;
  int masks = 0;
};

/// Requirements 1 and 2 for one mask. Returns the minimum scaled Jacobian in the unit cube.
void check_template(unsigned mask, std::map<int, TemplateStats>& stats, std::mt19937& rng)
{
  const int kind = classify(mask);
  const HexSubdivision& s = biomesh::hex_template(mask);
  const int den = s.den;
  CHECK(den > 0 && den % 3 == 0, "mask %u: den %d", mask, den);
  TemplateStats& st = stats[kind];
  if (st.hexes < 0)
    st.hexes = int(s.hexes.size());
  CHECK(st.hexes == int(s.hexes.size()), "mask %u: %zu sub-hexes, other %s masks have %d", mask,
    s.hexes.size(), kind_name(kind), st.hexes);
  ++st.masks;
  const int expectCount[9] = { 1, 4, 11, 0, 22, 0, 0, 0, 27 };
  CHECK(int(s.hexes.size()) == expectCount[kind], "mask %u: %zu sub-hexes", mask, s.hexes.size());

  // Per hex: range, distinct corners, positive corner Jacobians, volume.
  std::vector<std::array<I3, 8>> H;
  double volume = 0;
  std::set<std::vector<I3>> hexSet;
  for (const auto& h : s.hexes)
  {
    std::array<I3, 8> q;
    for (int i = 0; i < 8; ++i)
    {
      q[i] = ip(h[i]);
      for (int k = 0; k < 3; ++k)
        CHECK(q[i][k] >= 0 && q[i][k] <= den, "mask %u: point outside the cube", mask);
    }
    std::set<I3> distinct(q.begin(), q.end());
    CHECK(distinct.size() == 8, "mask %u: sub-hex with repeated corners", mask);
    std::vector<I3> sorted(q.begin(), q.end());
    std::sort(sorted.begin(), sorted.end());
    CHECK(hexSet.insert(sorted).second, "mask %u: duplicate sub-hex", mask);
    for (long long d : corner_dets(q))
      CHECK(d > 0, "mask %u: corner Jacobian %lld <= 0", mask, d);
    const auto x = to_vec(q, 1.0 / den);
    st.minSJ = std::min(st.minSJ, min_scaled_jacobian(x));
    const double v = hex_volume(x);
    CHECK(v > 0, "mask %u: sub-hex volume %g", mask, v);
    volume += v;
    H.push_back(q);
  }
  CHECK(std::fabs(volume - 1.0) < 1e-12, "mask %u: volumes sum to %.15g", mask, volume);

  // Faces: interior faces shared by exactly two sub-hexes with opposite orientation; boundary
  // faces on a cube face, pointing out, forming the face split of requirement 1.
  std::map<std::vector<I3>, std::vector<std::vector<I3>>> faces; // sorted corners -> cycles
  for (const auto& q : H)
    for (const auto& f : kFaces)
    {
      std::vector<I3> cyc{ q[f[0]], q[f[1]], q[f[2]], q[f[3]] };
      std::vector<I3> key = cyc;
      std::sort(key.begin(), key.end());
      faces[key].push_back(cyc);
    }
  std::map<std::pair<int, int>, std::set<std::vector<I3>>> boundary; // (axis, side) -> quads
  for (const auto& kv : faces)
  {
    const auto& cycles = kv.second;
    CHECK(
      cycles.size() <= 2, "mask %u: a sub-face is shared by %zu sub-hexes", mask, cycles.size());
    if (cycles.size() == 2)
    {
      std::vector<I3> rev(cycles[1].rbegin(), cycles[1].rend());
      CHECK(canon_cycle(cycles[0], true) == canon_cycle(rev, true),
        "mask %u: shared sub-face not oppositely oriented (overlap)", mask);
      continue;
    }
    if (cycles.size() != 1)
      continue;
    const auto& cyc = cycles[0];
    int axis = -1, side = -1;
    for (int k = 0; k < 3; ++k)
      for (int sd = 0; sd < 2; ++sd)
      {
        bool on = true;
        for (const I3& p : cyc)
          on = on && p[k] == sd * den;
        if (on)
          axis = k, side = sd;
      }
    CHECK(axis >= 0, "mask %u: an unshared sub-face inside the cube", mask);
    if (axis < 0)
      continue;
    // outward: Newell normal along +axis on side 1, -axis on side 0
    Vec nrm{ 0, 0, 0 };
    for (int i = 0; i < 4; ++i)
    {
      const I3& p = cyc[i];
      const I3& q = cyc[(i + 1) % 4];
      nrm[0] += double(p[1] - q[1]) * double(p[2] + q[2]);
      nrm[1] += double(p[2] - q[2]) * double(p[0] + q[0]);
      nrm[2] += double(p[0] - q[0]) * double(p[1] + q[1]);
    }
    CHECK((side ? 1 : -1) * nrm[axis] > 0, "mask %u: boundary sub-face points inwards", mask);
    boundary[std::make_pair(axis, side)].insert(canon_cycle(cyc, false));
  }
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side)
    {
      const int b = axis == 0 ? 1 : 0, c = axis == 2 ? 1 : 2;
      bool marked2[4];
      for (int k = 0; k < 4; ++k)
      {
        int cc[3];
        cc[axis] = side;
        cc[b] = kC2[k][0];
        cc[c] = kC2[k][1];
        int corner = -1;
        for (int i = 0; i < 8; ++i)
          if (kC[i][0] == cc[0] && kC[i][1] == cc[1] && kC[i][2] == cc[2])
            corner = i;
        marked2[k] = mask & (1u << corner);
      }
      std::set<std::vector<I3>> expect;
      const bool ok = expected_face_quads(axis, side, marked2, den, expect);
      CHECK(ok, "mask %u: face with an unsupported mark set", mask);
      const auto& got = boundary[std::make_pair(axis, side)];
      CHECK(got == expect,
        "mask %u: face (axis %d, side %d) split differs from the face pattern (%zu vs %zu quads)",
        mask, axis, side, got.size(), expect.size());
    }

  // Edges: the template points on each cube edge.
  std::set<I3> pts;
  for (const auto& q : H)
    pts.insert(q.begin(), q.end());
  for (const auto& e : kEdges)
  {
    I3 p0, p1;
    for (int k = 0; k < 3; ++k)
      p0[k] = kC[e[0]][k] * den, p1[k] = kC[e[1]][k] * den;
    int axis = 0;
    while (p0[axis] == p1[axis])
      ++axis;
    std::set<long long> on;
    for (const I3& p : pts)
    {
      bool ok = true;
      for (int k = 0; k < 3; ++k)
        if (k != axis)
          ok = ok && p[k] == p0[k];
      if (ok)
        on.insert(p[axis]);
    }
    const bool m0 = mask & (1u << e[0]), m1 = mask & (1u << e[1]); // e[0] is the low end
    std::set<long long> expect{ 0, den };
    if (m0)
      expect.insert(den / 3);
    if (m1)
      expect.insert(2 * den / 3);
    CHECK(
      on == expect, "mask %u: edge %d-%d split wrong (%zu points)", mask, e[0], e[1], on.size());
  }

  // Distorted cube: corners perturbed by up to 0.15.
  std::uniform_real_distribution<double> U(-0.15, 0.15);
  for (int trial = 0; trial < 2000; ++trial)
  {
    std::array<std::array<double, 3>, 8> corners;
    for (int c = 0; c < 8; ++c)
      for (int k = 0; k < 3; ++k)
        corners[c][k] = kC[c][k] + U(rng);
    for (const auto& h : s.hexes)
    {
      std::array<Vec, 8> x;
      for (int i = 0; i < 8; ++i)
        x[i] = biomesh::hex_template_map(corners, h[i], den);
      const double sj = min_scaled_jacobian(x);
      st.minSJDistorted = std::min(st.minSJDistorted, sj);
      CHECK(sj > 0, "mask %u: distorted sub-hex with scaled Jacobian %g", mask, sj);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Requirement 3: a grid of n^3 unit cubes with marked nodes.
struct MeshResult
{
  bool allSupported = true;
  size_t hexes = 0, points = 0;
  double minSJ = 1e300, minSJDistorted = 1e300;
};

MeshResult run_mesh(const char* name, int n, const std::vector<char>& marks, std::mt19937& rng,
  bool expectSupported = true)
{
  MeshResult R;
  auto node = [&](int i, int j, int k) { return (size_t(k) * (n + 1) + j) * (n + 1) + i; };
  const int den = biomesh::kHexTemplateDen;
  std::map<I3, int> pid;
  std::vector<I3> P;
  std::vector<std::array<int, 8>> hexes;
  std::vector<std::array<int, 3>> cubeOf;
  // deformed grid nodes
  std::uniform_real_distribution<double> U(-0.15, 0.15);
  std::vector<Vec> gridPos((n + 1) * (n + 1) * (n + 1));
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        gridPos[node(i, j, k)] = Vec{ i + U(rng), j + U(rng), k + U(rng) };
  std::vector<Vec> X; // deformed positions of the mesh points
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        unsigned mask = 0;
        std::array<std::array<double, 3>, 8> corners;
        for (int c = 0; c < 8; ++c)
        {
          const size_t id = node(i + kC[c][0], j + kC[c][1], k + kC[c][2]);
          if (marks[id])
            mask |= 1u << c;
          corners[c] = gridPos[id];
        }
        if (!biomesh::hex_template_supported(mask))
        {
          R.allSupported = false;
          bool threw = false;
          try
          {
            biomesh::hex_template(mask);
          }
          catch (const std::invalid_argument&)
          {
            threw = true;
          }
          CHECK(threw, "%s: hex_template(%u) did not throw", name, mask);
          continue;
        }
        const HexSubdivision& s = biomesh::hex_template(mask);
        CHECK(s.den == den, "%s: den", name);
        const int kind = classify(mask);
        const int expectCount[9] = { 1, 4, 11, 0, 22, 0, 0, 0, 27 };
        CHECK(int(s.hexes.size()) == expectCount[kind], "%s: cube with mask %u split into %zu",
          name, mask, s.hexes.size());
        if (mask == 0xFFu)
          CHECK(s.hexes.size() == 27, "%s: fully marked cube split into %zu", name, s.hexes.size());
        for (const auto& h : s.hexes)
        {
          std::array<int, 8> ids;
          for (int v = 0; v < 8; ++v)
          {
            const I3 g{ (long long)i * den + h[v].u, (long long)j * den + h[v].v,
              (long long)k * den + h[v].w };
            auto it = pid.find(g);
            if (it == pid.end())
            {
              it = pid.emplace(g, int(P.size())).first;
              P.push_back(g);
              X.push_back(biomesh::hex_template_map(corners, h[v], den));
            }
            else
            {
              // the same point computed from this cube's map must agree (shared faces)
              const Vec y = biomesh::hex_template_map(corners, h[v], den);
              CHECK(norm(sub(y, X[it->second])) < 1e-12, "%s: shared point maps differently", name);
            }
            ids[v] = it->second;
          }
          hexes.push_back(ids);
        }
      }
  if (expectSupported)
    CHECK(R.allSupported, "%s: a cube has an unsupported mark set", name);
  if (!R.allSupported)
    return R;
  R.hexes = hexes.size();
  R.points = P.size();

  double vol = 0;
  std::map<std::array<int, 4>, std::vector<std::array<int, 4>>> faces;
  for (const auto& h : hexes)
  {
    std::array<I3, 8> q;
    std::array<Vec, 8> y;
    for (int v = 0; v < 8; ++v)
      q[v] = P[h[v]], y[v] = X[h[v]];
    for (long long d : corner_dets(q))
      CHECK(d > 0, "%s: corner Jacobian %lld", name, d);
    const auto x = to_vec(q, 1.0 / den);
    vol += hex_volume(x);
    R.minSJ = std::min(R.minSJ, min_scaled_jacobian(x));
    const double sjd = min_scaled_jacobian(y);
    R.minSJDistorted = std::min(R.minSJDistorted, sjd);
    CHECK(sjd > 0, "%s: distorted-grid sub-hex scaled Jacobian %g", name, sjd);
    for (const auto& f : kFaces)
    {
      std::array<int, 4> cyc{ h[f[0]], h[f[1]], h[f[2]], h[f[3]] };
      std::array<int, 4> key = cyc;
      std::sort(key.begin(), key.end());
      faces[key].push_back(cyc);
    }
  }
  CHECK(std::fabs(vol - double(n) * n * n) < 1e-9 * n * n * n, "%s: volume %.12g, grid %d", name,
    vol, n * n * n);
  for (const auto& kv : faces)
  {
    const auto& cycles = kv.second;
    CHECK(cycles.size() <= 2, "%s: a face shared by %zu hexes", name, cycles.size());
    if (cycles.size() == 2)
    {
      std::vector<int> a(cycles[0].begin(), cycles[0].end());
      std::vector<int> b(cycles[1].rbegin(), cycles[1].rend());
      CHECK(canon_cycle(a, true) == canon_cycle(b, true), "%s: shared face not opposite", name);
    }
    else if (cycles.size() == 1)
    {
      bool onBoundary = false;
      for (int k = 0; k < 3; ++k)
        for (long long side : { 0LL, (long long)n * den })
        {
          bool on = true;
          for (int id : cycles[0])
            on = on && P[id][k] == side;
          onBoundary = onBoundary || on;
        }
      CHECK(onBoundary, "%s: unshared face inside the grid (hanging nodes)", name);
    }
  }
  return R;
}

std::vector<char> box_marks(int n, const std::vector<std::array<int, 6>>& boxes)
{
  std::vector<char> m((n + 1) * (n + 1) * (n + 1), 0);
  for (const auto& b : boxes)
    for (int k = b[4]; k <= b[5]; ++k)
      for (int j = b[2]; j <= b[3]; ++j)
        for (int i = b[0]; i <= b[1]; ++i)
          m[(size_t(k) * (n + 1) + j) * (n + 1) + i] = 1;
  return m;
}

int main()
{
  std::mt19937 rng(12345);

  // Conventions of the test itself: corner neighbour order and face orientation on the unit cube.
  {
    std::array<I3, 8> cube;
    for (int c = 0; c < 8; ++c)
      cube[c] = I3{ kC[c][0], kC[c][1], kC[c][2] };
    for (long long d : corner_dets(cube))
      CHECK(d == 1, "unit cube corner det %lld", d);
    CHECK(std::fabs(hex_volume(to_vec(cube, 1.0)) - 1.0) < 1e-14, "unit cube volume");
  }

  // Supported masks: exactly the 28 configurations, classified as an independent rule says.
  std::map<int, int> kindCount;
  for (unsigned mask = 0; mask < 256; ++mask)
  {
    const int kind = classify(mask);
    const HexTemplateKind k = biomesh::hex_template_kind(mask);
    CHECK(int(k) == kind, "mask %u: kind %d, expected %d", mask, int(k), kind);
    CHECK(biomesh::hex_template_supported(mask) == (kind >= 0), "mask %u supported?", mask);
    ++kindCount[kind];
    if (kind < 0)
    {
      bool threw = false;
      try
      {
        biomesh::hex_template(mask);
      }
      catch (const std::invalid_argument&)
      {
        threw = true;
      }
      CHECK(threw, "mask %u: unsupported but no std::invalid_argument", mask);
    }
  }
  CHECK(kindCount[0] == 1 && kindCount[1] == 8 && kindCount[2] == 12 && kindCount[4] == 6 &&
          kindCount[8] == 1 && kindCount[-1] == 228,
    "configuration counts");
  CHECK(!biomesh::hex_template_supported(256u) && !biomesh::hex_template_supported(0x1FFu),
    "mask > 255");

  // Requirements 1, 2 and 4 on every supported mask.
  std::map<int, TemplateStats> stats;
  for (unsigned mask = 0; mask < 256; ++mask)
    if (classify(mask) >= 0)
      check_template(mask, stats, rng);

  // Requirement 3: meshes.
  struct Case
  {
    const char* name;
    int n;
    std::vector<std::array<int, 6>> boxes; // i0 i1 j0 j1 k0 k1 (node ranges)
  };
  const std::vector<Case> cases = {
    { "no marks 4^3", 4, {} },
    { "one node", 4, { { 2, 2, 2, 2, 2, 2 } } },
    { "one edge", 4, { { 1, 2, 2, 2, 2, 2 } } },
    { "one face 2x2 nodes", 4, { { 1, 2, 1, 2, 2, 2 } } },
    { "box 3^3 nodes inside 4^3", 4, { { 1, 3, 1, 3, 1, 3 } } },
    { "box 2^3 nodes at a grid corner", 4, { { 0, 1, 0, 1, 0, 1 } } },
    { "flat box touching the boundary", 4, { { 0, 2, 1, 4, 2, 2 } } },
    { "line of nodes", 4, { { 0, 4, 2, 2, 2, 2 } } },
    { "all marked", 4, { { 0, 4, 0, 4, 0, 4 } } },
    { "three separated boxes", 4,
      { { 0, 1, 0, 1, 0, 1 }, { 3, 4, 3, 4, 2, 4 }, { 3, 4, 0, 0, 0, 1 } } },
    { "two boxes joined into a longer box", 4, { { 1, 2, 1, 3, 1, 2 }, { 3, 3, 1, 3, 1, 2 } } },
  };
  std::printf(
    "mesh cases (n^3 unit cubes, grid nodes perturbed by <= 0.15 for the distorted check):\n");
  for (const Case& c : cases)
  {
    const MeshResult r = run_mesh(c.name, c.n, box_marks(c.n, c.boxes), rng);
    std::printf("  %-36s hexes %6zu points %6zu  min scaled J %.4f (distorted grid %.4f)\n", c.name,
      r.hexes, r.points, r.minSJ, r.minSJDistorted);
  }
  // An L-shaped node set has a cube with three marked corners of a face at its inner corner: not
  // a template configuration (needs the convex growth); the mesh driver must see it as such.
  {
    const auto m = box_marks(4, { { 1, 3, 1, 1, 1, 3 }, { 1, 1, 1, 3, 1, 3 } });
    const MeshResult r = run_mesh("L-shape", 4, m, rng, false);
    CHECK(!r.allSupported, "L-shaped node set reported as supported");
    std::printf("  %-36s has unsupported cubes, as expected\n", "L-shape (3 corners of a face)");
  }
  // Random unions of boxes on 6^3, kept when every cube's mark set is supported.
  {
    int accepted = 0, attempts = 0;
    size_t hexTotal = 0;
    double minSJ = 1e300, minSJD = 1e300;
    const int n = 6;
    std::uniform_int_distribution<int> nb(1, 4), co(0, n);
    while (accepted < 60 && attempts < 20000)
    {
      ++attempts;
      std::vector<std::array<int, 6>> boxes;
      const int k = nb(rng);
      for (int b = 0; b < k; ++b)
      {
        std::array<int, 6> bx;
        for (int a = 0; a < 3; ++a)
        {
          int lo = co(rng), hi = co(rng);
          if (lo > hi)
            std::swap(lo, hi);
          if (hi - lo > 2)
            hi = std::min(n, lo + (co(rng) % 3));
          bx[2 * a] = lo, bx[2 * a + 1] = hi;
        }
        boxes.push_back(bx);
      }
      const auto m = box_marks(n, boxes);
      bool ok = true;
      for (int z = 0; z < n && ok; ++z)
        for (int y = 0; y < n && ok; ++y)
          for (int x = 0; x < n && ok; ++x)
          {
            unsigned mask = 0;
            for (int c = 0; c < 8; ++c)
              if (m[(size_t(z + kC[c][2]) * (n + 1) + y + kC[c][1]) * (n + 1) + x + kC[c][0]])
                mask |= 1u << c;
            ok = biomesh::hex_template_supported(mask);
          }
      if (!ok)
        continue;
      ++accepted;
      const MeshResult r = run_mesh("random boxes", n, m, rng);
      hexTotal += r.hexes;
      minSJ = std::min(minSJ, r.minSJ);
      minSJD = std::min(minSJD, r.minSJDistorted);
    }
    CHECK(accepted >= 30, "random cases: only %d accepted", accepted);
    std::printf(
      "  random unions of boxes on 6^3: %d meshes, %zu hexes, min scaled J %.4f (distorted %.4f)\n",
      accepted, hexTotal, minSJ, minSJD);
  }

  std::printf("\ntemplates (all orientations checked; scaled J = min over corners of det J / "
              "(|e1||e2||e3|)):\n");
  std::printf(
    "  %-5s masks sub-hexes  min scaled J (unit cube)  min scaled J (corners perturbed <= 0.15)\n",
    "kind");
  for (const auto& kv : stats)
    std::printf("  %-5s %5d %9d  %24.4f  %.4f\n", kind_name(kv.first), kv.second.masks,
      kv.second.hexes, kv.second.minSJ, kv.second.minSJDistorted);

  if (g_fail)
  {
    std::printf("\n%d check(s) FAILED\n", g_fail);
    return 1;
  }
  std::printf("\nall checks passed\n");
  return 0;
}
