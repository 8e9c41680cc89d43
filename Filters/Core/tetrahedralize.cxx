#include "tetrahedralize.h"
#include "tet_refine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <map>
#include <queue>
#include <sstream>
#include <unordered_map>

#include "errors.h"
#include "memory_budget.h"
#include "surface_topology.h"
#include "tetgen_process.h"
#include "triangle_geometry.h"

namespace biomesh
{
namespace
{
std::string point_str(const double* p)
{
  std::ostringstream s;
  s.precision(6);
  s << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return s.str();
}

void face_centroid(const SurfaceMesh& s, int64_t f, double c[3])
{
  c[0] = c[1] = c[2] = 0;
  for (int i = 0; i < 3; ++i)
  {
    const double* p = s.points.data() + 3 * s.faces[size_t(3 * f + i)];
    for (int a = 0; a < 3; ++a)
      c[a] += p[a] / 3.0;
  }
}

std::string format_number(double v)
{
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// Checks what TetGen cannot be trusted to report well, naming the first offending place.
void validate_surface(const SurfaceMesh& s)
{
  if (s.face_count() == 0 || s.point_count() == 0)
  {
    throw InvalidInputError("the surface is empty: nothing to tetrahedralize");
  }
  if (s.materials.size() != size_t(2 * s.face_count()))
  {
    throw InvalidInputError("the surface needs two material labels per face (`Materials`)");
  }
  if (s.point_count() >= std::numeric_limits<int>::max() / 2 ||
      s.face_count() >= std::numeric_limits<int>::max() / 4)
  {
    throw InvalidInputError("the surface is too large for TetGen's 32-bit indices");
  }
  for (int64_t i = 0; i < s.point_count() * 3; ++i)
  {
    if (!std::isfinite(s.points[size_t(i)]))
    {
      throw InvalidInputError("surface point " + std::to_string(i / 3) + " is not finite");
    }
  }
  for (int64_t f = 0; f < s.face_count(); ++f)
  {
    for (int i = 0; i < 3; ++i)
    {
      const int64_t v = s.faces[size_t(3 * f + i)];
      if (v < 0 || v >= s.point_count())
      {
        throw InvalidInputError("surface face " + std::to_string(f) + " uses point id " +
                                std::to_string(v) + ", out of range");
      }
    }
    if (s.materials[size_t(2 * f)] == s.materials[size_t(2 * f + 1)])
    {
      double c[3];
      face_centroid(s, f, c);
      throw InvalidInputError("surface face " + std::to_string(f) + " near " + point_str(c) +
                              " has the same material (" +
                              std::to_string(s.materials[size_t(2 * f)]) + ") on both sides");
    }
  }
  const SurfaceTopology t = surface_topology(s);
  if (t.degenerate_faces)
  {
    throw InvalidInputError(std::to_string(t.degenerate_faces) +
                            " surface faces repeat a vertex (degenerate); remove them first");
  }
  if (t.duplicate_faces)
  {
    throw InvalidInputError(
      std::to_string(t.duplicate_faces) +
      " surface faces are duplicates of others (overlapping faces); remove them first");
  }
  if (t.open_material_edges || t.misoriented_material_edges)
  {
    const double* a = s.points.data() + 3 * t.first_bad_edge[0];
    const double* b = s.points.data() + 3 * t.first_bad_edge[1];
    const double mid[3] = { 0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2]) };
    if (t.open_material_edges)
    {
      throw TopologyError("the boundary of material " + std::to_string(t.first_bad_material) +
                          " is open (a hole or a missing face) at the edge between points " +
                          std::to_string(t.first_bad_edge[0]) + " and " +
                          std::to_string(t.first_bad_edge[1]) + " near " + point_str(mid) + "; " +
                          std::to_string(t.open_material_edges) +
                          " open (edge, material) pairs in all");
    }
    // Misorientation does not stop TetGen or the region labelling; it is not an error here.
  }
}

struct RegionLabelling
{
  std::vector<int32_t> label; // per region (attribute index), background for pockets
  std::vector<double> seed;   // 3 per region
  std::vector<double> volume; // per region
};

// Labels the regions of a -pAA tetrahedralization from the material pairs of their faces.
// Centroid of output triface i.
void triface_centroid(const TetGenOutput& o, int64_t i, double c[3])
{
  c[0] = c[1] = c[2] = 0;
  for (int k = 0; k < 3; ++k)
    for (int a = 0; a < 3; ++a)
      c[a] += o.points[size_t(3 * o.trifaces[size_t(3 * i + k)] + a)] / 3.0;
}

// Facet markers name material pairs, not faces: TetGen merges coplanar neighbouring triangles
// with equal markers into one facet, which makes far fewer constrained segments (stair-step
// surfaces: ~1.5x faster meshing, fewer Steiner points) than one marker per triangle.
using PairTable = std::vector<std::pair<int32_t, int32_t>>;

RegionLabelling label_regions(const TetGenOutput& o, const PairTable& pairs, int32_t background)
{
  const int64_t ntets = int64_t(o.tets.size() / 4);
  if (ntets == 0)
  {
    throw SolverError("TetGen produced no tetrahedra: the surface encloses no volume");
  }
  // Attributes are 1..R (TetGen numbers the regions it finds); map them to 0..R-1.
  std::vector<int> region(static_cast<size_t>(ntets));
  int nreg = 0;
  for (int64_t t = 0; t < ntets; ++t)
  {
    const int r = int(std::lround(o.tet_attributes[size_t(t)])) - 1;
    if (r < 0)
    {
      throw SolverError("TetGen returned an unlabelled region");
    }
    region[size_t(t)] = r;
    nreg = std::max(nreg, r + 1);
  }
  const int EXT = nreg; // the unbounded exterior
  RegionLabelling L;
  L.seed.assign(size_t(3 * nreg), 0.0);
  L.volume.assign(size_t(nreg), 0.0);
  std::vector<double> best(size_t(nreg), -1.0);
  for (int64_t t = 0; t < ntets; ++t)
  {
    const int* v = o.tets.data() + 4 * t;
    const double* p[4];
    for (int i = 0; i < 4; ++i)
      p[i] = o.points.data() + 3 * v[i];
    const double vol = std::abs(tet_signed_volume(p[0], p[1], p[2], p[3]));
    const int r = region[size_t(t)];
    L.volume[size_t(r)] += vol;
    if (vol > best[size_t(r)])
    {
      best[size_t(r)] = vol;
      for (int a = 0; a < 3; ++a)
        L.seed[size_t(3 * r + a)] = 0.25 * (p[0][a] + p[1][a] + p[2][a] + p[3][a]);
    }
  }

  // Sides of each constrained face; an adjacency that does not hold the face is the exterior.
  struct Side
  {
    int r0, r1;
    int32_t lo, hi;
    int64_t face; // output triface index, for messages
  };
  std::vector<Side> sides;
  const int64_t ntri = int64_t(o.trifaces.size() / 3);
  sides.reserve(size_t(ntri));
  auto tet_has_face = [&](int t, const int* f)
  {
    if (t < 0 || t >= ntets)
      return false;
    const int* v = o.tets.data() + 4 * int64_t(t);
    for (int i = 0; i < 3; ++i)
    {
      if (v[0] != f[i] && v[1] != f[i] && v[2] != f[i] && v[3] != f[i])
        return false;
    }
    return true;
  };
  for (int64_t i = 0; i < ntri; ++i)
  {
    const int marker = o.triface_markers[size_t(i)];
    if (marker <= 0 || marker > int(pairs.size()))
    {
      continue; // not from an input face
    }
    const int* f = o.trifaces.data() + 3 * i;
    const int a = o.adjacent_tets[size_t(2 * i)], b = o.adjacent_tets[size_t(2 * i + 1)];
    const int ra = tet_has_face(a, f) ? region[size_t(a)] : EXT;
    const int rb = tet_has_face(b, f) ? region[size_t(b)] : EXT;
    const auto& pr = pairs[size_t(marker - 1)];
    sides.push_back({ ra, rb, pr.first, pr.second, i });
  }

  // Candidates: a region's label is in the pair of every face around it.
  const int32_t UNSET = std::numeric_limits<int32_t>::min();
  std::vector<std::vector<int32_t>> cand(static_cast<size_t>(nreg + 1));
  std::vector<char> seen(size_t(nreg + 1), 0);
  std::vector<std::vector<int>> adj(static_cast<size_t>(nreg + 1));
  for (size_t k = 0; k < sides.size(); ++k)
  {
    const Side& sd = sides[k];
    if (sd.r0 == sd.r1)
    {
      double c[3];
      triface_centroid(o, sd.face, c);
      throw TopologyError(
        "the surface face near " + point_str(c) + " (materials " + std::to_string(sd.lo) + "|" +
        std::to_string(sd.hi) +
        ") has the same region on both sides: it does not separate two materials (a dangling "
        "or doubled face, or a hole elsewhere in that material's boundary)");
    }
    for (int r : { sd.r0, sd.r1 })
    {
      auto& c = cand[size_t(r)];
      if (!seen[size_t(r)])
      {
        c = { sd.lo, sd.hi };
        seen[size_t(r)] = 1;
      }
      else
      {
        c.erase(
          std::remove_if(c.begin(), c.end(), [&](int32_t l) { return l != sd.lo && l != sd.hi; }),
          c.end());
      }
      adj[size_t(r)].push_back(int(k));
    }
  }
  std::vector<int32_t> lab(size_t(nreg + 1), UNSET);
  std::deque<int> queue;
  auto conflict = [&](const Side& sd)
  {
    double c[3];
    triface_centroid(o, sd.face, c);
    return TopologyError(
      "the material labels do not fit together around the surface face near " + point_str(c) +
      " (materials " + std::to_string(sd.lo) + "|" + std::to_string(sd.hi) +
      "): a region would need two labels; check the `Materials` of the faces there");
  };
  auto assign = [&](int r, int32_t l)
  {
    lab[size_t(r)] = l;
    queue.push_back(r);
    while (!queue.empty())
    {
      const int q = queue.front();
      queue.pop_front();
      for (int k : adj[size_t(q)])
      {
        const Side& sd = sides[size_t(k)];
        const int other = sd.r0 == q ? sd.r1 : sd.r0;
        const int32_t mine = lab[size_t(q)];
        if (mine != sd.lo && mine != sd.hi)
          throw conflict(sd);
        const int32_t want = mine == sd.lo ? sd.hi : sd.lo;
        if (lab[size_t(other)] == UNSET)
        {
          lab[size_t(other)] = want;
          queue.push_back(other);
        }
        else if (lab[size_t(other)] != want)
        {
          throw conflict(sd);
        }
      }
    }
  };
  for (int r = 0; r <= nreg; ++r)
  {
    if (lab[size_t(r)] == UNSET && seen[size_t(r)] && cand[size_t(r)].empty())
    {
      for (int k : adj[size_t(r)])
        throw conflict(sides[size_t(k)]);
    }
    if (lab[size_t(r)] == UNSET && cand[size_t(r)].size() == 1)
      assign(r, cand[size_t(r)][0]);
  }
  // Ambiguous leftovers (e.g. one closed sheet only): the exterior is background if it can
  // be, then the smallest candidate label decides.
  if (lab[size_t(EXT)] == UNSET && seen[size_t(EXT)])
  {
    const auto& c = cand[size_t(EXT)];
    assign(EXT, std::find(c.begin(), c.end(), background) != c.end()
                  ? background
                  : *std::min_element(c.begin(), c.end()));
  }
  for (int r = 0; r < nreg; ++r)
  {
    if (lab[size_t(r)] == UNSET)
    {
      if (!seen[size_t(r)])
        throw SolverError("a TetGen region has no constrained face around it");
      assign(r, *std::min_element(cand[size_t(r)].begin(), cand[size_t(r)].end()));
    }
  }
  if (lab[size_t(EXT)] != UNSET && lab[size_t(EXT)] != background)
  {
    // Meshable space outside the surface cannot exist: TetGen always leaves it empty.
    const Side* any = nullptr;
    for (int k : adj[size_t(EXT)])
    {
      any = &sides[size_t(k)];
      break;
    }
    double c[3] = { 0, 0, 0 };
    if (any)
      triface_centroid(o, any->face, c);
    throw TopologyError(
      "the outside of the surface would carry material " + std::to_string(lab[size_t(EXT)]) +
      " rather than the background " + std::to_string(background) + " (e.g. at the face near " +
      point_str(c) +
      "); the outer boundary's `Materials` must pair each material with the background");
  }
  L.label.assign(lab.begin(), lab.begin() + nreg);
  return L;
}

TetGenInput make_input(const SurfaceMesh& s, PairTable& pairs)
{
  TetGenInput in;
  in.points = s.points;
  in.triangles.resize(s.faces.size());
  for (size_t i = 0; i < s.faces.size(); ++i)
    in.triangles[i] = int(s.faces[i]);
  std::map<std::pair<int32_t, int32_t>, int> ids;
  pairs.clear();
  in.facet_markers.resize(size_t(s.face_count()));
  for (int64_t f = 0; f < s.face_count(); ++f)
  {
    const std::pair<int32_t, int32_t> pr(
      s.materials[size_t(2 * f)], s.materials[size_t(2 * f + 1)]);
    auto it = ids.find(pr);
    if (it == ids.end())
    {
      it = ids.emplace(pr, int(pairs.size()) + 1).first;
      pairs.push_back(pr);
    }
    in.facet_markers[size_t(f)] = it->second;
  }
  return in;
}

// After a failed run: ask TetGen's -d check for the intersecting faces and describe them.
std::string diagnose(const SurfaceMesh& s, const TetGenInput& in, const TetGenLimits& limits)
{
  TetGenOutput o;
  const TetGenStatus st = run_tetgen("pdzQ", in, o, limits);
  if (!st.ok || o.trifaces.empty())
  {
    return "";
  }
  std::unordered_map<uint64_t, int64_t> byKey;
  auto key = [](int64_t a, int64_t b, int64_t c)
  {
    int64_t v[3] = { a, b, c };
    std::sort(v, v + 3);
    return uint64_t(v[0]) * 0x9E3779B97F4A7C15ull ^ uint64_t(v[1]) * 0xC2B2AE3D27D4EB4Full ^
           uint64_t(v[2]) * 0x165667B19E3779F9ull;
  };
  for (int64_t f = 0; f < s.face_count(); ++f)
  {
    byKey[key(s.faces[size_t(3 * f)], s.faces[size_t(3 * f + 1)], s.faces[size_t(3 * f + 2)])] = f;
  }
  std::vector<int64_t> found;
  double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
  for (size_t i = 0; i + 2 < o.trifaces.size(); i += 3)
  {
    auto it = byKey.find(key(o.trifaces[i], o.trifaces[i + 1], o.trifaces[i + 2]));
    if (it != byKey.end())
    {
      found.push_back(it->second);
      double c[3];
      face_centroid(s, it->second, c);
      for (int a = 0; a < 3; ++a)
      {
        lo[a] = std::min(lo[a], c[a]);
        hi[a] = std::max(hi[a], c[a]);
      }
    }
  }
  if (found.empty())
  {
    return "";
  }
  std::sort(found.begin(), found.end());
  std::ostringstream m;
  m << "; " << found.size() << " faces intersect other faces, e.g. face";
  for (size_t i = 0; i < std::min<size_t>(found.size(), 4); ++i)
  {
    const int64_t f = found[i];
    double c[3];
    face_centroid(s, f, c);
    m << (i ? ", " : " ") << f << " (materials " << s.materials[size_t(2 * f)] << "|"
      << s.materials[size_t(2 * f + 1)] << ") near " << point_str(c);
  }
  m << "; all within the box " << point_str(lo) << " - " << point_str(hi);
  return m.str();
}

std::string last_lines(const std::string& log, int n)
{
  std::vector<std::string> lines;
  std::istringstream in(log);
  std::string line;
  while (std::getline(in, line))
  {
    if (!line.empty())
      lines.push_back(line);
  }
  std::string out;
  for (size_t i = lines.size() > size_t(n) ? lines.size() - size_t(n) : 0; i < lines.size(); ++i)
  {
    out += (out.empty() ? "" : " / ") + lines[i];
  }
  return out;
}

[[noreturn]] void fail(const SurfaceMesh& s, const TetGenInput& in, const TetGenStatus& st,
  const TetGenLimits& limits, const char* pass)
{
  std::string msg = st.describe() + " in the " + pass + " pass";
  if (!st.timed_out)
  {
    msg += diagnose(s, in, limits);
  }
  const std::string tail = last_lines(st.log, 3);
  if (!tail.empty())
  {
    msg += "; TetGen said: " + tail;
  }
  throw SolverError(msg);
}
} // namespace

// TetGen's volume bound for edge h: this many regular tets of edge h. A quality tet
// (radius-edge <= 1.414) of that volume mostly has edges near h; the longer ones are bisected
// afterwards. On the torso test 2 gives 68 k tets, 1 (the regular tet's volume) 80 k.
constexpr double kElectrodeVolumeFactor = 2.0;

namespace
{
// Volume of a regular tet of edge h.
double regular_tet_volume(double h)
{
  return h * h * h / (6.0 * std::sqrt(2.0));
}
} // namespace

double interior_max_volume(const SurfaceMesh& s, double edge_factor)
{
  double sum = 0;
  int64_t n = 0;
  for (int64_t f = 0; f < s.face_count(); ++f)
    for (int i = 0; i < 3; ++i)
    {
      const double* a = s.points.data() + 3 * s.faces[size_t(3 * f + i)];
      const double* b = s.points.data() + 3 * s.faces[size_t(3 * f + (i + 1) % 3)];
      sum += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                       (a[2] - b[2]) * (a[2] - b[2]));
      ++n;
    }
  return n && edge_factor > 0 ? regular_tet_volume(edge_factor * sum / double(n)) : 0.0;
}

double electrode_size_at(const TetrahedralizeParams& p, const double x[3])
{
  double h = HUGE_VAL;
  for (const auto& e : p.electrodes)
  {
    const double d = std::sqrt(
      (x[0] - e.x) * (x[0] - e.x) + (x[1] - e.y) * (x[1] - e.y) + (x[2] - e.z) * (x[2] - e.z));
    h = std::min(h, e.size + (p.gradation - 1.0) * std::max(0.0, d - e.radius));
  }
  return h;
}

namespace
{
double longest_edge2(const VolumeMesh& m, int64_t t)
{
  const int64_t* q = m.cells.data() + 4 * t;
  double best = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
    {
      double d = 0;
      for (int k = 0; k < 3; ++k)
      {
        const double u = m.points[size_t(3 * q[i] + k)] - m.points[size_t(3 * q[j] + k)];
        d += u * u;
      }
      best = std::max(best, d);
    }
  return best;
}

// Per-node sizes from the per-material sizes, graded outward over the mesh edges (Dijkstra:
// h(i) <= h(j) + (gradation - 1) |x_i - x_j|); +inf where no material size reaches.
std::vector<double> graded_material_sizes(const TetGenOutput& o, const TetrahedralizeParams& p)
{
  const size_t np = o.points.size() / 3, nt = o.tets.size() / 4;
  std::vector<double> h(np, HUGE_VAL);
  for (size_t t = 0; t < nt; ++t)
  {
    auto it = p.size_per_material.find(int32_t(std::lround(o.tet_attributes[t])));
    if (it != p.size_per_material.end())
      for (int i = 0; i < 4; ++i)
        h[size_t(o.tets[4 * t + size_t(i)])] =
          std::min(h[size_t(o.tets[4 * t + size_t(i)])], it->second);
  }
  std::vector<int64_t> off(np + 1, 0);
  for (size_t t = 0; t < nt; ++t)
    for (int i = 0; i < 4; ++i)
      off[size_t(o.tets[4 * t + size_t(i)]) + 1] += 3;
  for (size_t i = 1; i <= np; ++i)
    off[i] += off[i - 1];
  std::vector<int> nb(static_cast<size_t>(off[np]));
  std::vector<int64_t> pos(off.begin(), off.end() - 1);
  for (size_t t = 0; t < nt; ++t)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        if (i != j)
          nb[size_t(pos[size_t(o.tets[4 * t + size_t(i)])]++)] = o.tets[4 * t + size_t(j)];
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  for (size_t i = 0; i < np; ++i)
    if (std::isfinite(h[i]))
      q.push({ h[i], int(i) });
  const double slope = p.gradation - 1.0;
  while (!q.empty())
  {
    const auto [hi, i] = q.top();
    q.pop();
    if (hi > h[size_t(i)])
      continue;
    for (int64_t k = off[size_t(i)]; k < off[size_t(i) + 1]; ++k)
    {
      const int j = nb[size_t(k)];
      double d2 = 0;
      for (int a = 0; a < 3; ++a)
        d2 +=
          std::pow(o.points[3 * size_t(i) + size_t(a)] - o.points[3 * size_t(j) + size_t(a)], 2);
      const double hj = hi + slope * std::sqrt(d2);
      if (hj < h[size_t(j)])
      {
        h[size_t(j)] = hj;
        q.push({ hj, j });
      }
    }
  }
  return h;
}

} // namespace

// TetGen's volume bounds leave some tets in the spheres with edges above the size:
// longest-edge bisection (conforming, interfaces kept) until none is left.
void enforce_electrode_sizes(
  VolumeMesh& m, const TetrahedralizeParams& p, TetrahedralizeReport* report)
{
  // The smallest size of the electrodes whose sphere holds a node of the tet, 0 if none.
  auto target = [&](int64_t t)
  {
    double s = 0;
    for (int i = 0; i < 4; ++i)
    {
      const double* x = m.points.data() + 3 * m.cells[size_t(4 * t + i)];
      for (const auto& e : p.electrodes)
      {
        const double d2 =
          (x[0] - e.x) * (x[0] - e.x) + (x[1] - e.y) * (x[1] - e.y) + (x[2] - e.z) * (x[2] - e.z);
        if (d2 <= e.radius * e.radius && (s == 0 || e.size < s))
          s = e.size;
      }
    }
    return s;
  };
  int rounds = 0;
  for (; rounds < 60; ++rounds)
  {
    TetRefineParams rp;
    rp.marked.assign(size_t(m.cell_count()), 0);
    int64_t n = 0;
    for (int64_t t = 0; t < m.cell_count(); ++t)
    {
      const double s = target(t);
      if (s > 0 && longest_edge2(m, t) > s * s * (1 + 1e-12))
      {
        rp.marked[size_t(t)] = 1;
        ++n;
      }
    }
    if (n == 0)
      break;
    rp.levels = 1;
    rp.bisections_per_level = 1; // only the longest edge of each tet still too long
    m = refine_tets(m, rp);
  }
  if (!report)
    return;
  report->electrode_bisection_rounds = rounds;
  report->electrode_tets = 0;
  report->electrode_max_edge_ratio = 0;
  double smallest = HUGE_VAL;
  for (const auto& e : p.electrodes)
    smallest = std::min(smallest, e.size);
  double total = 0, zoneVol = 0;
  int64_t zoneTets = 0;
  for (int64_t t = 0; t < m.cell_count(); ++t)
  {
    const int64_t* q = m.cells.data() + 4 * t;
    const double vol = tet_signed_volume(m.points.data() + 3 * q[0], m.points.data() + 3 * q[1],
      m.points.data() + 3 * q[2], m.points.data() + 3 * q[3]);
    total += vol;
    const double s = target(t);
    if (s > 0)
    {
      ++report->electrode_tets;
      report->electrode_max_edge_ratio =
        std::max(report->electrode_max_edge_ratio, std::sqrt(longest_edge2(m, t)) / s);
      if (s == smallest)
      {
        zoneVol += vol;
        ++zoneTets;
      }
    }
  }
  report->uniform_equivalent_tets = zoneTets > 0 ? total / (zoneVol / double(zoneTets)) : 0;
}

std::vector<double> interior_lattice_points(
  const SurfaceMesh& s, int32_t background, double a, double clearance)
{
  std::vector<double> out;
  const int64_t nf = s.face_count();
  if (nf == 0 || !(a > 0))
    return out;
  double lo[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, hi[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
  for (int64_t i = 0; i < s.point_count(); ++i)
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], s.points[size_t(3 * i + k)]);
      hi[k] = std::max(hi[k], s.points[size_t(3 * i + k)]);
    }
  int64_t n[3];
  for (int k = 0; k < 3; ++k)
    n[k] = int64_t(std::floor((hi[k] - lo[k]) / a)) + 1;
  // One byte per lattice point of the bounding box, the crossings of its rows and the output
  // (counted in doubles: a tiny spacing must be refused, not overflow).
  const double boxPoints = 2.0 * double(n[0]) * double(n[1]) * double(n[2]);
  check_memory("an interior lattice of " + format_number(boxPoints) + " points",
    1.2 * boxPoints + 24.0 * double(s.face_count()));
  // The two cubic sublattices (corners and centres), offset from the box by (1/pi, 1/e,
  // (sqrt 2 - 1) / 2) of a cell: no lattice plane lies on a voxel plane of a stair-step
  // surface, and no row on the diagonal of its square faces (equal offsets put the rows with
  // y = z there, where the inside test cannot decide).
  const double off[2][3] = { { 0.3183098861837907, 0.3678794411714423, 0.2071067811865476 },
    { 0.8183098861837907, 0.8678794411714423, 0.7071067811865476 } };
  auto coord = [&](int sub, int k, int64_t i) { return lo[k] + (double(i) + off[sub][k]) * a; };
  const int64_t rowsPerSub = n[1] * n[2];
  const int64_t perSub = n[0] * rowsPerSub;
  // Inside test by parity: the crossings of each lattice row (a line along x) with the faces
  // between a material and the background, sorted along the row; points between the 1st and
  // 2nd, 3rd and 4th, ... crossing are inside some material (interfaces between two materials
  // do not count). A row that meets an edge or a vertex of such a face within rounding is
  // left empty rather than decided by a tie rule.
  std::vector<std::pair<int64_t, double>> hits; // (row id, x)
  std::vector<char> badRow(size_t(2 * rowsPerSub), 0);
  auto P = [&](int64_t v, int k) { return s.points[size_t(3 * v + k)]; };
  for (int64_t f = 0; f < nf; ++f)
  {
    const int32_t m0 = s.materials[size_t(2 * f)], m1 = s.materials[size_t(2 * f + 1)];
    if ((m0 == background) == (m1 == background))
      continue;
    const int64_t A = s.faces[size_t(3 * f)], B = s.faces[size_t(3 * f + 1)],
                  C = s.faces[size_t(3 * f + 2)];
    const double ylo = std::min({ P(A, 1), P(B, 1), P(C, 1) }),
                 yhi = std::max({ P(A, 1), P(B, 1), P(C, 1) });
    const double zlo = std::min({ P(A, 2), P(B, 2), P(C, 2) }),
                 zhi = std::max({ P(A, 2), P(B, 2), P(C, 2) });
    // The face's normal; its projection onto the rows' (y, z) plane has (twice) the area nx.
    const double ux = P(B, 0) - P(A, 0), uy = P(B, 1) - P(A, 1), uz = P(B, 2) - P(A, 2);
    const double vx = P(C, 0) - P(A, 0), vy = P(C, 1) - P(A, 1), vz = P(C, 2) - P(A, 2);
    const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    const double nn = std::sqrt(nx * nx + ny * ny + nz * nz);
    const double extent = std::max(
      { std::abs(ux), std::abs(uy), std::abs(uz), std::abs(vx), std::abs(vy), std::abs(vz) });
    const bool parallel = std::abs(nx) <= 1e-12 * nn;
    for (int sub = 0; sub < 2; ++sub)
    {
      // The rows under the face's box, one more on each side (the test below decides).
      const int64_t j0 =
        std::max<int64_t>(0, int64_t(std::ceil((ylo - lo[1]) / a - off[sub][1])) - 1);
      const int64_t j1 =
        std::min<int64_t>(n[1] - 1, int64_t(std::floor((yhi - lo[1]) / a - off[sub][1])) + 1);
      const int64_t k0 =
        std::max<int64_t>(0, int64_t(std::ceil((zlo - lo[2]) / a - off[sub][2])) - 1);
      const int64_t k1 =
        std::min<int64_t>(n[2] - 1, int64_t(std::floor((zhi - lo[2]) / a - off[sub][2])) + 1);
      for (int64_t k = k0; k <= k1; ++k)
        for (int64_t j = j0; j <= j1; ++j)
        {
          const double y = coord(sub, 1, j), z = coord(sub, 2, k);
          auto cr = [&](int64_t u, int64_t v)
          { return (P(u, 1) - y) * (P(v, 2) - z) - (P(u, 2) - z) * (P(v, 1) - y); };
          const double w0 = cr(B, C), w1 = cr(C, A), w2 = cr(A, B);
          const double sum = w0 + w1 + w2;
          if (parallel)
          {
            // A face along the rows (a voxel face of a stair-step surface normal to y or z):
            // rows off its plane do not meet it; a row in its plane is undecided.
            if (std::abs(ny * (y - P(A, 1)) + nz * (z - P(A, 2))) <= 1e-12 * nn * extent)
              badRow[size_t(sub * rowsPerSub + k * n[1] + j)] = 1;
            continue;
          }
          const double tol = 1e-12 * (std::abs(w0) + std::abs(w1) + std::abs(w2));
          const int64_t row = sub * rowsPerSub + k * n[1] + j;
          const bool pos = w0 > tol && w1 > tol && w2 > tol,
                     neg = w0 < -tol && w1 < -tol && w2 < -tol;
          if (pos || neg)
            hits.push_back({ row, (w0 * P(A, 0) + w1 * P(B, 0) + w2 * P(C, 0)) / sum });
          else if (!(w0 < -tol || w1 < -tol || w2 < -tol) || !(w0 > tol || w1 > tol || w2 > tol))
            badRow[size_t(row)] = 1; // on an edge or vertex of the face: undecided
        }
    }
  }
  std::sort(hits.begin(), hits.end());
  std::vector<char> keep(size_t(2 * perSub), 0);
  for (size_t h = 0; h < hits.size();)
  {
    size_t e = h;
    while (e < hits.size() && hits[e].first == hits[h].first)
      ++e;
    const int64_t row = hits[h].first;
    if ((e - h) % 2 == 0 && !badRow[size_t(row)])
    {
      const int sub = int(row / rowsPerSub);
      for (size_t q = h; q + 1 < e; q += 2)
      {
        const int64_t i0 =
          std::max<int64_t>(0, int64_t(std::ceil((hits[q].second - lo[0]) / a - off[sub][0])));
        const int64_t i1 = std::min<int64_t>(
          n[0] - 1, int64_t(std::floor((hits[q + 1].second - lo[0]) / a - off[sub][0])));
        for (int64_t i = i0; i <= i1; ++i)
          keep[size_t(row * n[0] + i)] = 1;
      }
    }
    h = e;
  }
  // Clearance: points closer than `clearance` to any face (interfaces included) are dropped,
  // testing each face against the lattice points in its bounding box grown by the clearance.
  for (int64_t f = 0; f < nf; ++f)
  {
    geom::V3 t[3];
    for (int c = 0; c < 3; ++c)
      t[c] = { P(s.faces[size_t(3 * f + c)], 0), P(s.faces[size_t(3 * f + c)], 1),
        P(s.faces[size_t(3 * f + c)], 2) };
    for (int sub = 0; sub < 2; ++sub)
    {
      int64_t r0[3], r1[3];
      for (int k = 0; k < 3; ++k)
      {
        const double l =
          std::min({ t[0][size_t(k)], t[1][size_t(k)], t[2][size_t(k)] }) - clearance;
        const double u =
          std::max({ t[0][size_t(k)], t[1][size_t(k)], t[2][size_t(k)] }) + clearance;
        r0[k] = std::max<int64_t>(0, int64_t(std::ceil((l - lo[k]) / a - off[sub][k])) - 1);
        r1[k] = std::min<int64_t>(n[k] - 1, int64_t(std::floor((u - lo[k]) / a - off[sub][k])) + 1);
      }
      for (int64_t k = r0[2]; k <= r1[2]; ++k)
        for (int64_t j = r0[1]; j <= r1[1]; ++j)
          for (int64_t i = r0[0]; i <= r1[0]; ++i)
          {
            const size_t id = size_t(sub * perSub + (k * n[1] + j) * n[0] + i);
            if (!keep[id])
              continue;
            const geom::V3 x{ coord(sub, 0, i), coord(sub, 1, j), coord(sub, 2, k) };
            if (geom::point_triangle_distance(x, t[0], t[1], t[2]) < clearance)
              keep[id] = 0;
          }
    }
  }
  for (int sub = 0; sub < 2; ++sub)
    for (int64_t k = 0; k < n[2]; ++k)
      for (int64_t j = 0; j < n[1]; ++j)
        for (int64_t i = 0; i < n[0]; ++i)
          if (keep[size_t(sub * perSub + (k * n[1] + j) * n[0] + i)])
            out.insert(out.end(), { coord(sub, 0, i), coord(sub, 1, j), coord(sub, 2, k) });
  return out;
}

std::string tetgen_switches(const TetrahedralizeParams& p)
{
  std::string sw = "pzQAAnn";
  if (p.radius_edge_ratio > 0)
  {
    sw += "q" + format_number(p.radius_edge_ratio);
    if (p.min_dihedral > 0)
      sw += "/" + format_number(p.min_dihedral);
  }
  else if (p.min_dihedral > 0)
  {
    sw += "q2/" + format_number(p.min_dihedral);
  }
  if (p.max_volume > 0)
    sw += "a" + format_number(p.max_volume); // global bound
  if (!p.max_volume_per_material.empty())
    sw += "a"; // per-region bounds from the region list
  if (p.keep_boundary)
    sw += "Y";
  return sw;
}

VolumeMesh tetrahedralize(const SurfaceMesh& input, const TetrahedralizeParams& params,
  TetrahedralizeReport* report, const ProgressFn& progress)
{
  params.validate();
  TetrahedralizeParams p = params; // the interior size below may set max_volume
  ProgressRange prog(progress);
  if (input.verts_per_face != 3 && input.verts_per_face != 4)
  {
    throw InvalidInputError("surface faces must be triangles or quads");
  }
  const SurfaceMesh s = input.verts_per_face == 3 ? input : triangulate(input);
  validate_surface(s);
  if (p.radius_edge_ratio < 0 || p.min_dihedral < 0 || p.min_dihedral >= 70 || p.max_volume < 0)
  {
    throw InvalidInputError("TetGen bounds must be non-negative (minimum dihedral below 70)");
  }
  if (p.extra_points.size() % 3)
  {
    throw InvalidInputError("extra points must be given as x,y,z triples");
  }
  for (const auto& e : p.electrodes)
    if (!std::isfinite(e.x + e.y + e.z + e.radius + e.size) || !(e.radius > 0) || !(e.size > 0))
      throw InvalidInputError(
        "an electrode needs a finite position, a positive radius and a positive size (got " +
        format_number(e.x) + ", " + format_number(e.y) + ", " + format_number(e.z) + ", r " +
        format_number(e.radius) + ", size " + format_number(e.size) + ")");
  if ((!p.electrodes.empty() || !p.size_per_material.empty()) &&
      !(p.gradation > 1.0 && p.gradation <= 10.0))
    throw InvalidInputError("the size gradation must be above 1 and at most 10");
  for (const auto& kv : p.size_per_material)
    if (!(kv.second > 0) || !std::isfinite(kv.second))
      throw InvalidInputError(
        "the size of material " + std::to_string(kv.first) + " must be positive");
  prog(0.02);

  TetGenLimits limits;
  limits.isolate = p.isolate;
  limits.seconds = p.time_limit;
  // TetGen's child gets the process-wide budget unless a tighter limit is given (not under
  // AddressSanitizer, whose shadow memory alone exceeds any address-space limit).
#if defined(__SANITIZE_ADDRESS__)
  limits.memory_bytes = p.memory_limit;
#else
  limits.memory_bytes =
    p.memory_limit > 0 ? std::min(p.memory_limit, memory_limit_bytes()) : memory_limit_bytes();
#endif

  // One TetGen run: the quality mesh, with every region the surface bounds numbered (-AA)
  // and the tets next to each constrained face listed (-nn) for the labelling below.
  PairTable pairs;
  TetGenInput in = make_input(s, pairs);
  // Extra points become isolated vertices of the PLC: TetGen keeps every input point as a
  // mesh node. (Its -i insertion crashed on several phantoms with Debian's TetGen 1.5.)
  in.points.insert(in.points.end(), p.extra_points.begin(), p.extra_points.end());
  for (const auto& e : p.electrodes)
    in.points.insert(in.points.end(), { e.x, e.y, e.z });
  // Interior sized from the surface: without a bound TetGen's Delaunay refinement leaves the
  // inside of a decimated surface with tets that grade up to the size of the organs, of poorer
  // shape (torso 128^3: average scaled Jacobian 0.49 before, 0.57 after improvement; with the
  // bound from 1.6 x the mean surface edge 0.55 / 0.65, for 2x the tets).
  if (p.interior_edge_factor < 0 || !std::isfinite(p.interior_edge_factor))
    throw InvalidInputError("the interior edge factor must be 0 (off) or positive");
  if (p.interior_edge_factor > 0 && p.max_volume == 0)
    p.max_volume = interior_max_volume(s, p.interior_edge_factor);
  // The interior lattice: where one global bound sets the size, points of a body-centred cubic
  // lattice seed the inside, so that TetGen's refinement works only in the layer along the
  // surface (liver, 608 k tets: TetGen and the improvement then take 3.7-4.6 and 3.0-5.0 s
  // CPU instead of 3.6-5.0 and 6.8-7.4 s, and the average scaled Jacobian after improvement is
  // 0.878 instead of 0.718). Not with per-material sizes or bounds (the lattice would be too
  // coarse for the finer materials); where the electrode sizing field asks for less than the
  // spacing, and near extra points, the lattice leaves the room to TetGen.
  if (!(p.lattice_spacing > 0 && p.lattice_spacing <= 10) ||
      !(p.lattice_clearance >= 0.25 && p.lattice_clearance <= 10))
    throw InvalidInputError(
      "the lattice spacing must be in (0, 10] and its clearance in [0.25, 10] (got " +
      format_number(p.lattice_spacing) + ", " + format_number(p.lattice_clearance) + ")");
  int64_t latticePoints = 0;
  double latticeSpacing = 0;
  if (p.interior_lattice && p.max_volume > 0 && p.max_volume_per_material.empty() &&
      p.size_per_material.empty())
  {
    // Cube edge: lattice_spacing x the edge of the regular tet of the volume bound (its BCC
    // tets then have 0.6 of the bound's volume at the default 0.95: TetGen leaves them whole).
    latticeSpacing = p.lattice_spacing * std::cbrt(p.max_volume * 6.0 * std::sqrt(2.0));
    const double clearance = p.lattice_clearance * latticeSpacing;
    std::vector<double> lattice =
      interior_lattice_points(s, p.background, latticeSpacing, clearance);
    const size_t fixedEnd = in.points.size();
    size_t kept = fixedEnd;
    in.points.resize(fixedEnd + lattice.size());
    for (size_t i = 0; i + 2 < lattice.size(); i += 3)
    {
      const double* x = lattice.data() + i;
      bool ok = p.electrodes.empty() || electrode_size_at(p, x) >= latticeSpacing;
      for (size_t e = size_t(s.point_count()) * 3; ok && e < fixedEnd; e += 3)
      {
        const double d2 = (x[0] - in.points[e]) * (x[0] - in.points[e]) +
                          (x[1] - in.points[e + 1]) * (x[1] - in.points[e + 1]) +
                          (x[2] - in.points[e + 2]) * (x[2] - in.points[e + 2]);
        ok = d2 >= clearance * clearance;
      }
      if (ok)
      {
        std::copy(x, x + 3, in.points.begin() + std::ptrdiff_t(kept));
        kept += 3;
      }
    }
    in.points.resize(kept);
    latticePoints = int64_t((kept - fixedEnd) / 3);
  }
  if (report)
  {
    report->lattice_points = latticePoints;
    report->lattice_spacing = latticeSpacing;
  }
  const std::string sw = tetgen_switches(p);
  TetGenOutput o;
  TetGenStatus st = run_tetgen(sw, in, o, limits, prog.sub(0.02, 0.85));
  if (!st.ok)
  {
    in.points.resize(s.points.size());
    fail(s, in, st, limits, "meshing");
  }
  if (report)
  {
    report->switches = sw;
    report->seconds_mesh = st.seconds;
  }

  // Each region's label from the material pairs of its faces; background regions (enclosed
  // pockets) are dropped.
  const RegionLabelling L = label_regions(o, pairs, p.background);
  if (report)
  {
    report->regions.clear();
    report->holes = 0;
    for (size_t r = 0; r < L.label.size(); ++r)
    {
      const double* c = L.seed.data() + 3 * r;
      if (L.label[r] == p.background)
        ++report->holes;
      else
        report->regions.push_back({ L.label[r], { c[0], c[1], c[2] }, L.volume[r] });
    }
  }
  {
    const size_t nt0 = o.tets.size() / 4;
    size_t kept = 0;
    for (size_t t = 0; t < nt0; ++t)
    {
      const int32_t label = L.label[size_t(std::lround(o.tet_attributes[t]) - 1)];
      if (label == p.background)
        continue;
      std::copy(o.tets.begin() + long(4 * t), o.tets.begin() + long(4 * t + 4),
        o.tets.begin() + long(4 * kept));
      o.tet_attributes[kept++] = double(label);
    }
    if (kept == 0)
    {
      throw InvalidInputError("the surface encloses only background (label " +
                              std::to_string(p.background) + "): no material to mesh");
    }
    o.tets.resize(4 * kept);
    o.tet_attributes.resize(kept);
    o.adjacent_tets.clear();
  }
  // Electrodes must be nodes of the kept tets.
  if (!p.electrodes.empty())
  {
    std::vector<uint8_t> used(o.points.size() / 3, 0);
    for (int id : o.tets)
      used[size_t(id)] = 1;
    for (size_t e = 0; e < p.electrodes.size(); ++e)
    {
      // By position: TetGen drops points outside the surface and renumbers the rest.
      const auto& E0 = p.electrodes[e];
      bool found = false;
      for (size_t i = s.points.size() / 3; i < used.size() && !found; ++i)
        found = used[i] && o.points[3 * i] == E0.x && o.points[3 * i + 1] == E0.y &&
                o.points[3 * i + 2] == E0.z;
      if (!found)
      {
        const auto& E = p.electrodes[e];
        throw InvalidInputError("electrode " + std::to_string(e + 1) + " at (" +
                                format_number(E.x) + ", " + format_number(E.y) + ", " +
                                format_number(E.z) +
                                ") lies outside every material: it cannot become a mesh node");
      }
    }
  }
  prog(0.88);

  // TetGen 1.5's per-region volume bounds (-A with -a) are not always met; refine the tets
  // that exceed their material's bound with a per-tet volume list (-ra), which is.
  // Electrode sizing is met the same way: each tet's bound is the volume of a regular tet
  // whose edge is the sizing field's smallest value at its nodes and centroid.
  if (!p.max_volume_per_material.empty() || !p.electrodes.empty() || !p.size_per_material.empty())
  {
    auto bound_of = [&](int32_t label)
    {
      auto it = p.max_volume_per_material.find(label);
      if (it != p.max_volume_per_material.end() && it->second > 0)
        return it->second;
      return p.max_volume > 0 ? p.max_volume : -1.0;
    };
    // The electrode field's smallest value at a tet's nodes and centroid.
    auto electrode_size = [&](const double* pts, const int* v)
    {
      double h = HUGE_VAL;
      double c[3] = { 0, 0, 0 };
      for (int i = 0; i < 5; ++i)
      {
        double x[3];
        for (int k = 0; k < 3; ++k)
        {
          x[k] = i < 4 ? pts[3 * v[i] + k] : c[k];
          if (i < 4)
            c[k] += 0.25 * x[k];
        }
        h = std::min(h, electrode_size_at(p, x));
      }
      return h;
    };
    const int rounds = p.electrodes.empty() && p.size_per_material.empty() ? 4 : 10;
    for (int round = 0; round < rounds; ++round)
    {
      const int64_t nt2 = int64_t(o.tets.size() / 4);
      std::vector<double> bounds(static_cast<size_t>(nt2));
      const std::vector<double> nodeSize =
        p.size_per_material.empty() ? std::vector<double>() : graded_material_sizes(o, p);
      int64_t violations = 0;
      for (int64_t t = 0; t < nt2; ++t)
      {
        const int* v = o.tets.data() + 4 * t;
        const double vol = std::abs(tet_signed_volume(o.points.data() + 3 * v[0],
          o.points.data() + 3 * v[1], o.points.data() + 3 * v[2], o.points.data() + 3 * v[3]));
        bounds[size_t(t)] = bound_of(int32_t(std::lround(o.tet_attributes[size_t(t)])));
        // The sizing field at the tet (electrodes, graded material sizes) tightens the bound.
        double h = p.electrodes.empty() ? HUGE_VAL : electrode_size(o.points.data(), v);
        for (int i = 0; i < 4 && !nodeSize.empty(); ++i)
          h = std::min(h, nodeSize[size_t(v[i])]);
        if (std::isfinite(h))
        {
          const double sb = kElectrodeVolumeFactor * regular_tet_volume(h);
          if (bounds[size_t(t)] <= 0 || sb < bounds[size_t(t)])
            bounds[size_t(t)] = sb;
        }
        violations += bounds[size_t(t)] > 0 && vol > bounds[size_t(t)];
      }
      if (violations == 0)
        break;
      TetGenInput rin;
      rin.points = std::move(o.points);
      rin.tets = std::move(o.tets);
      rin.tet_attributes = std::move(o.tet_attributes);
      rin.tet_volumes = std::move(bounds);
      rin.trifaces = std::move(o.trifaces);
      rin.triface_markers = std::move(o.triface_markers);
      std::string swr = "rzQa";
      if (p.radius_edge_ratio > 0)
        swr += "q" + format_number(p.radius_edge_ratio) +
               (p.min_dihedral > 0 ? "/" + format_number(p.min_dihedral) : std::string());
      if (p.keep_boundary)
        swr += "Y";
      // Debian's TetGen 1.5 sometimes crashes (segmentation fault, failed assertion) refining
      // with -r -q when it may split boundary faces (seen on torso meshes with electrodes);
      // then the round is redone keeping the surface as it is (-Y): the tets inside still get
      // their sizes, and the electrode spheres their edge bound from the bisection afterwards.
      o = TetGenOutput();
      TetGenStatus str = run_tetgen(swr, rin, o, limits);
      if ((!str.ok || o.tet_attributes.size() * 4 != o.tets.size()) && !p.keep_boundary &&
          !str.cancelled)
      {
        swr += "Y";
        o = TetGenOutput();
        str = run_tetgen(swr, rin, o, limits);
      }
      if (!str.ok || o.tet_attributes.size() * 4 != o.tets.size())
        throw SolverError(
          str.describe() + (p.electrodes.empty() && p.size_per_material.empty()
                               ? " while refining to the per-material volume bounds"
                               : " while refining to the electrode and material sizes"));
      if (report)
      {
        report->switches += " + " + swr;
        report->seconds_mesh += str.seconds;
      }
    }
  }
  prog(0.95);

  // Drop the points only dropped tets used (inside pockets), keeping the order of the rest:
  // the input points all stay first and unchanged.
  std::vector<int64_t> remap(o.points.size() / 3, -1);
  for (int id : o.tets)
    remap[size_t(id)] = 0;
  int64_t used = 0;
  for (auto& r : remap)
    if (r == 0)
      r = used++;
  if (used != int64_t(remap.size()))
  {
    std::vector<double> pts(static_cast<size_t>(3 * used));
    for (size_t i = 0; i < remap.size(); ++i)
      if (remap[i] >= 0)
        std::copy(o.points.begin() + long(3 * i), o.points.begin() + long(3 * i + 3),
          pts.begin() + 3 * remap[i]);
    o.points.swap(pts);
    for (int& id : o.tets)
      id = int(remap[size_t(id)]);
  }

  VolumeMesh m;
  m.verts_per_cell = 4;
  m.points = std::move(o.points);
  const int64_t nt = int64_t(o.tets.size() / 4);
  m.cells.resize(size_t(nt * 4));
  m.material.resize(size_t(nt));
  for (int64_t t = 0; t < nt; ++t)
  {
    int64_t v[4];
    for (int i = 0; i < 4; ++i)
      v[i] = o.tets[size_t(4 * t + i)];
    const double vol = tet_signed_volume(m.points.data() + 3 * v[0], m.points.data() + 3 * v[1],
      m.points.data() + 3 * v[2], m.points.data() + 3 * v[3]);
    if (vol < 0)
      std::swap(v[0], v[1]); // VTK ordering: positive volume
    std::copy(v, v + 4, m.cells.begin() + 4 * t);
    m.material[size_t(t)] = int32_t(std::lround(o.tet_attributes[size_t(t)]));
  }
  if (!p.electrodes.empty())
    enforce_electrode_sizes(m, p, report);
  prog(1.0);
  return m;
}
} // namespace biomesh
