#include "decimate_internal.h"
#include "fair.h"
#include "surface_check.h"

#include <chrono>

namespace biomesh
{
namespace decimate_detail
{
// Plane quadrics of the faces (unweighted: the cost is a sum of squared distances), plus
// line quadrics along feature edges so that curves keep their course (into *Q unless null);
// the lengths of F's edges.
void initial_quadrics(const SurfaceMesh& s, const SurfaceFeatures& F, std::vector<Quadric>* Qp,
  std::vector<double>& edgeLengths)
{
  auto at = [&](int64_t v) {
    return V3{ s.points[size_t(3 * v)], s.points[size_t(3 * v + 1)], s.points[size_t(3 * v + 2)] };
  };
  edgeLengths.clear();
  edgeLengths.reserve(F.edges.size());
  for (size_t e = 0; e < F.edges.size(); ++e)
    edgeLengths.push_back(geom::norm(geom::sub(at(F.edges[e][1]), at(F.edges[e][0]))));
  if (!Qp)
    return;
  std::vector<Quadric>& Q = *Qp;
  Q.assign(size_t(s.point_count()), Quadric());
  for (int64_t f = 0; f < s.face_count(); ++f)
  {
    const std::array<int64_t, 3> t{ s.faces[size_t(3 * f)], s.faces[size_t(3 * f + 1)],
      s.faces[size_t(3 * f + 2)] };
    const V3 p0 = at(t[0]);
    V3 n = geom::cross(geom::sub(at(t[1]), p0), geom::sub(at(t[2]), p0));
    const double len = geom::norm(n);
    if (!(len > 0))
      continue;
    n = geom::mul(n, 1.0 / len);
    const double d = -geom::dot(n, p0);
    for (int64_t v : t)
      Q[size_t(v)].add_plane(n, d);
  }
  for (size_t e = 0; e < F.edges.size(); ++e)
  {
    const int64_t a = F.edges[e][0], b = F.edges[e][1];
    const V3 pa = at(a);
    const V3 dir0 = geom::sub(at(b), pa);
    const double len = edgeLengths[e];
    if (!F.edge_is_feature[e] || !(len > 0))
      continue;
    // Two planes through the edge, perpendicular to each other and to the edge.
    const V3 dir = geom::mul(dir0, 1.0 / len);
    V3 any = std::abs(dir[0]) < 0.9 ? V3{ 1, 0, 0 } : V3{ 0, 1, 0 };
    V3 n1 = geom::cross(dir, any);
    n1 = geom::mul(n1, 1.0 / geom::norm(n1));
    const V3 n2 = geom::cross(dir, n1);
    for (int64_t v : { a, b })
    {
      Q[size_t(v)].add_plane(n1, -geom::dot(n1, pa));
      Q[size_t(v)].add_plane(n2, -geom::dot(n2, pa));
    }
  }
}

double median_length(std::vector<double>& edgeLengths)
{
  if (edgeLengths.empty())
    return 1.0;
  const auto mid = edgeLengths.begin() + std::ptrdiff_t(edgeLengths.size() / 2);
  std::nth_element(edgeLengths.begin(), mid, edgeLengths.end());
  return *mid;
}

WholeInput measure_whole_input(const SurfaceMesh& s, const DecimateParams& p)
{
  WholeInput w;
  std::vector<double> lengths;
  initial_quadrics(s, classify_surface(s), &w.quadrics, lengths);
  // The blocks' median edge is taken over the faces' edge uses (an edge counts once per face),
  // not over the distinct edges as the serial decimator takes it. Switching the blocks to the
  // serial definition was tried: torso 96-192 and the synthetic inputs at 96 gave the same
  // meshes, but the real liver's thin label 84 (1-2 voxels) came out +5.4 % in volume instead
  // of +0.27 %, over the corpus' 3 % floor. So the blocks keep the definition the corpus
  // validated; the sensitivity itself is noted in issue 25.
  lengths.clear();
  lengths.reserve(size_t(3 * s.face_count()));
  for (int64_t f = 0; f < s.face_count(); ++f)
    for (int i = 0; i < 3; ++i)
      lengths.push_back(geom::norm(geom::sub(
        point(s, s.faces[size_t(3 * f + i)]), point(s, s.faces[size_t(3 * f + (i + 1) % 3)]))));
  w.median_edge = median_length(lengths);
  if (p.thickness_factor > 0)
  {
    ThicknessParams tp;
    tp.max_distance = 32.0 * w.median_edge;
    w.thickness = point_thickness(s, face_thickness(s, tp));
  }
  return w;
}

Decimator::Decimator(
  const SurfaceMesh& s, const DecimateParams& p, DecimateReport& r, const DecimatorSetup& setup)
  : P(p)
  , R(r)
{
  const int64_t nv = s.point_count(), nf = s.face_count();
  pos.resize(size_t(nv));
  for (int64_t i = 0; i < nv; ++i)
    pos[size_t(i)] = { s.points[size_t(3 * i)], s.points[size_t(3 * i + 1)],
      s.points[size_t(3 * i + 2)] };
  faces.resize(size_t(nf));
  pairs.resize(size_t(nf));
  for (int64_t f = 0; f < nf; ++f)
  {
    faces[size_t(f)] = { s.faces[size_t(3 * f)], s.faces[size_t(3 * f + 1)],
      s.faces[size_t(3 * f + 2)] };
    pairs[size_t(f)] = { s.materials[size_t(2 * f)], s.materials[size_t(2 * f + 1)] };
  }
  faceAlive.assign(size_t(nf), 1);
  vertAlive.assign(size_t(nv), 1);
  refPos = pos;
  refFaces = faces;
  vf.resize(size_t(nv));
  for (int64_t f = 0; f < nf; ++f)
    for (int64_t v : faces[size_t(f)])
      vf[size_t(v)].push_back(f);
  const SurfaceFeatures F = classify_surface(s);
  kind = F.kind;
  locked.assign(size_t(nv), 0);
  for (int64_t id : p.pinned)
    locked[size_t(id)] = 1;
  // Edges with a single face: the boundary of an open surface.
  for (size_t e = 0; e < F.edges.size(); ++e)
  {
    if (F.edge_face_offsets[e + 1] - F.edge_face_offsets[e] == 1 && p.preserve_boundary)
    {
      locked[size_t(F.edges[e][0])] = 1;
      locked[size_t(F.edges[e][1])] = 1;
    }
  }
  version.assign(size_t(nv), 0);
  refused.resize(size_t(nv));
  stamp.assign(size_t(nf), 0);
  aliveFaces = nf;

  std::vector<double> edgeLengths;
  initial_quadrics(s, F, setup.quadrics ? nullptr : &Q, edgeLengths);
  if (setup.quadrics)
    Q = *setup.quadrics;
  medianEdge = setup.median_edge > 0 ? setup.median_edge : median_length(edgeLengths);
  maxError = p.max_error > 0 ? p.max_error : (p.max_error == 0 ? 2.0 * medianEdge : -1.0);
  R.max_error_used = maxError;
  cosNormal = std::cos(p.max_normal_change * kPi / 180.0);
  sinMinAngle = std::sin(p.min_angle * kPi / 180.0);
  maxEdge2 = p.max_edge > 0 ? (p.max_edge * medianEdge) * (p.max_edge * medianEdge) : 0.0;
  if (p.thickness_factor > 0)
  {
    // Per vertex, the squared longest edge the thickness sizing allows (rays reach 32
    // median edges: thicker layers bound nothing the error bound does not).
    std::vector<double> own;
    if (!setup.thickness)
    {
      ThicknessParams tp;
      tp.max_distance = 32.0 * medianEdge;
      own = point_thickness(s, face_thickness(s, tp));
    }
    const std::vector<double>& t = setup.thickness ? *setup.thickness : own;
    limit2.resize(t.size());
    for (size_t i = 0; i < t.size(); ++i)
    {
      const double l = p.thickness_factor * t[i];
      limit2[i] = std::isfinite(l) ? l * l : std::numeric_limits<double>::infinity();
    }
  }
  if (p.prevent_intersections)
    build_grid();
  for (size_t e = 0; e < F.edges.size(); ++e)
    push(F.edges[e][0], F.edges[e][1]);
}

void Decimator::run(int64_t targetFaces, const ProgressRange& prog)
{
  const int64_t start = aliveFaces;
  int64_t steps = 0;
  while (aliveFaces > targetFaces && !heap.empty())
  {
    const Candidate c = pop();
    if (!vertAlive[size_t(c.u)] || !vertAlive[size_t(c.v)] || version[size_t(c.u)] != c.vu ||
        version[size_t(c.v)] != c.vv)
      continue;
    if (maxError > 0 && c.cost > maxError * maxError)
    {
      ++R.rejected_error;
      break; // every remaining candidate costs more
    }
    if (!try_collapse(c))
    {
      // Remember the refusal once on each side.
      for (int side = 0; side < 2; ++side)
      {
        auto& l = refused[size_t(side ? c.v : c.u)];
        const int64_t other = side ? c.u : c.v;
        if (std::find(l.begin(), l.end(), other) == l.end())
          l.push_back(other);
      }
      continue;
    }
    ++R.collapses;
    maybe_regrid();
    if ((++steps & 4095) == 0 && start > targetFaces)
      prog(double(start - aliveFaces) / double(start - targetFaces));
  }
}

int64_t Decimator::improve_by_flips(int rounds)
{
  int64_t flips = 0;
  for (int round = 0; round < rounds; ++round)
  {
    int64_t done = 0;
    for (size_t f = 0; f < faces.size(); ++f)
    {
      if (!faceAlive[f])
        continue;
      for (int i = 0; i < 3; ++i)
      {
        const auto& t = faces[f];
        if (try_flip(int64_t(f), t[size_t(i)], t[size_t((i + 1) % 3)]))
        {
          ++done;
          break;
        }
      }
    }
    flips += done;
    if (!done)
      break;
  }
  return flips;
}

bool Decimator::try_flip(int64_t f, int64_t a, int64_t b)
{
  if (locked[size_t(a)] && locked[size_t(b)])
    return false;
  if (is_feature(a, b))
    return false;
  std::vector<int64_t> fab;
  edge_faces(a, b, fab);
  if (fab.size() != 2)
    return false;
  const int64_t g = fab[0] == f ? fab[1] : fab[0];
  // f = (a, b, c) with a -> b; g = (b, a, d).
  int64_t c = -1, d = -1;
  for (int64_t w : faces[size_t(f)])
    if (w != a && w != b)
      c = w;
  for (int64_t w : faces[size_t(g)])
    if (w != a && w != b)
      d = w;
  if (c < 0 || d < 0 || c == d)
    return false;
  // Valence above 3 at a and b, and no existing edge c-d.
  if (vf[size_t(a)].size() <= 3 || vf[size_t(b)].size() <= 3)
    return false;
  for (int64_t h : vf[size_t(c)])
  {
    const auto& t = faces[size_t(h)];
    if (t[0] == d || t[1] == d || t[2] == d)
      return false;
  }
  const V3 &pa = pos[size_t(a)], &pb = pos[size_t(b)], &pc = pos[size_t(c)], &pd = pos[size_t(d)];
  const double before = std::min(face_min_angle(pa, pb, pc), face_min_angle(pb, pa, pd));
  const double after = std::min(face_min_angle(pa, pd, pc), face_min_angle(pd, pb, pc));
  if (!(after > before + 1e-6))
    return false;
  // Keep the surface: the old pair nearly flat and the new faces close to it. Each old
  // face's normal counts by its area, so that a degenerate face (a cap between three
  // nearly collinear vertices, whose normal says nothing about the surface) neither blocks
  // nor allows the flip; for two faces of equal area this is the plain test (the pair
  // within maxFlipAngle, each new face within it of both).
  const V3 n0 = geom::cross(geom::sub(pb, pa), geom::sub(pc, pa));
  const V3 n1 = geom::cross(geom::sub(pa, pb), geom::sub(pd, pb));
  const V3 m0 = geom::cross(geom::sub(pd, pa), geom::sub(pc, pa));
  const V3 m1 = geom::cross(geom::sub(pb, pd), geom::sub(pc, pd));
  const double w0 = geom::norm(n0), w1 = geom::norm(n1);
  if (!(w0 + w1 > 0) || !(geom::norm(m0) > 0) || !(geom::norm(m1) > 0))
    return false;
  auto cosang = [](const V3& x, const V3& y)
  {
    const double l = geom::norm(x) * geom::norm(y);
    return l > 0 ? geom::dot(x, y) / l : -1.0;
  };
  auto weighted = [&](const V3& x)
  { return (w0 * cosang(x, n0) + w1 * cosang(x, n1)) / (w0 + w1); };
  const double flat = std::cos(maxFlipAngle * kPi / 180.0);
  const double halfFlat = std::cos(0.5 * maxFlipAngle * kPi / 180.0);
  if (weighted(geom::add(n0, n1)) < halfFlat || weighted(m0) < flat || weighted(m1) < flat)
    return false;
  // A flip moves the volume of the tetrahedron abcd from one side of the sheet to the
  // other; keep that tiny next to the edge's own scale.
  const double lab = geom::norm(geom::sub(pb, pa));
  const double tetVolume =
    std::abs(geom::dot(geom::sub(pb, pa), geom::cross(geom::sub(pc, pa), geom::sub(pd, pa)))) / 6.0;
  if (tetVolume > maxFlipVolume * lab * lab * lab)
    return false;
  // The orientation of f is a -> b -> c, so the new faces are (a, d, c) and (d, b, c).
  const std::array<int64_t, 3> nf0{ a, d, c }, nf1{ d, b, c };
  if (!wedges_allow({ f, g }, { nf0, nf1 }, { pairs[size_t(f)], pairs[size_t(g)] },
        [&](int64_t w) { return pos[size_t(w)]; }))
    return false;
  if (P.prevent_intersections)
  {
    const std::vector<std::array<V3, 3>> tris = { { pa, pd, pc }, { pd, pb, pc } };
    const std::vector<std::array<int64_t, 3>> ids = { nf0, nf1 };
    // Exclude f and g themselves: test against faces near, skipping those two.
    if (flip_intersects(tris, ids, f, g))
      return false;
  }
  for (int64_t w : faces[size_t(f)])
  {
    auto& l = vf[size_t(w)];
    l.erase(std::remove(l.begin(), l.end(), f), l.end());
  }
  for (int64_t w : faces[size_t(g)])
  {
    auto& l = vf[size_t(w)];
    l.erase(std::remove(l.begin(), l.end(), g), l.end());
  }
  faces[size_t(f)] = nf0;
  faces[size_t(g)] = nf1;
  for (int64_t w : nf0)
    vf[size_t(w)].push_back(f);
  for (int64_t w : nf1)
    vf[size_t(w)].push_back(g);
  grid_update(f);
  grid_update(g);
  return true;
}

int64_t Decimator::remove_small_angles(int rounds, double angle, bool gentle)
{
  if (angle <= 0)
    return 0;
  const double savedAngle = maxFlipAngle, savedVolume = maxFlipVolume;
  if (!gentle)
  {
    maxFlipAngle = 25.0;
    maxFlipVolume = 2e-2;
  }
  int64_t remaining = 0;
  for (int round = 0; round < rounds; ++round)
  {
    remaining = 0;
    int64_t fixed = 0;
    for (size_t f = 0; f < faces.size(); ++f)
    {
      if (!faceAlive[f])
        continue;
      const auto t = faces[f];
      const double ang = face_min_angle(pos[size_t(t[0])], pos[size_t(t[1])], pos[size_t(t[2])]);
      if (ang >= angle)
        continue;
      bool done = false;
      // Flip the edge opposite the largest angle first (a sliver's long edge).
      int order[3] = { 0, 1, 2 };
      auto edgeLen = [&](int i) {
        return geom::norm(
          geom::sub(pos[size_t(t[size_t(i)])], pos[size_t(t[size_t((i + 1) % 3)])]));
      };
      std::sort(order, order + 3, [&](int a, int b) { return edgeLen(a) > edgeLen(b); });
      for (int i : order)
        if (!done && try_flip(int64_t(f), t[size_t(i)], t[size_t((i + 1) % 3)]))
          done = true;
      if (!done)
      {
        // Collapse the shortest edge.
        for (int k = 2; k >= 0 && !done; --k)
        {
          const int i = order[k];
          Candidate c;
          if (plan(t[size_t(i)], t[size_t((i + 1) % 3)], c) &&
              !(gentle && maxError > 0 && c.cost > maxError * maxError) && try_collapse(c))
          {
            ++R.collapses;
            done = true;
          }
        }
      }
      fixed += done;
      remaining += !done;
    }
    if (!fixed)
      break;
  }
  maxFlipAngle = savedAngle;
  maxFlipVolume = savedVolume;
  return remaining;
}

int64_t Decimator::remove_valence3()
{
  int64_t removed = 0;
  for (size_t vi = 0; vi < pos.size(); ++vi)
  {
    const int64_t v = int64_t(vi);
    if (!vertAlive[vi] || vf[vi].size() != 3 || eff_kind(v) != VertexKind::Sheet)
      continue;
    std::vector<int64_t> nbrs;
    for (int64_t f : vf[vi])
      for (int64_t w : faces[size_t(f)])
        if (w != v)
          nbrs.push_back(w);
    std::sort(nbrs.begin(), nbrs.end());
    nbrs.erase(std::unique(nbrs.begin(), nbrs.end()), nbrs.end());
    Quadric q = Q[vi];
    for (int64_t n : nbrs)
    {
      Quadric qn = q;
      qn += Q[size_t(n)];
      Candidate c;
      c.u = v;
      c.v = n;
      c.target = pos[size_t(n)];
      c.cost = std::max(0.0, qn.eval(c.target));
      c.vu = version[vi];
      c.vv = version[size_t(n)];
      if (!(maxError > 0 && c.cost > maxError * maxError) && try_collapse(c))
      {
        ++R.collapses;
        ++removed;
        break;
      }
    }
  }
  return removed;
}

SurfaceMesh Decimator::result() const
{
  SurfaceMesh out;
  std::vector<int64_t> remap(pos.size(), -1);
  int64_t n = 0;
  for (size_t v = 0; v < pos.size(); ++v)
  {
    if (vertAlive[v] && !vf[v].empty())
    {
      remap[v] = n++;
      out.points.insert(out.points.end(), pos[v].begin(), pos[v].end());
    }
  }
  for (size_t f = 0; f < faces.size(); ++f)
  {
    if (!faceAlive[f])
      continue;
    for (int64_t v : faces[f])
      out.faces.push_back(remap[size_t(v)]);
    out.materials.push_back(pairs[f].first);
    out.materials.push_back(pairs[f].second);
  }
  return out;
}

bool Decimator::is_feature(int64_t a, int64_t b) const
{
  int n = 0;
  int64_t fs[2] = { -1, -1 };
  for (int64_t f : vf[size_t(a)])
  {
    const auto& t = faces[size_t(f)];
    if (t[0] == b || t[1] == b || t[2] == b)
    {
      if (n < 2)
        fs[n] = f;
      ++n;
    }
  }
  if (n != 2 || pairs[size_t(fs[0])] != pairs[size_t(fs[1])])
    return true;
  auto dir = [&](int64_t f)
  {
    const auto& t = faces[size_t(f)];
    for (int i = 0; i < 3; ++i)
      if (t[i] == a)
        return t[(i + 1) % 3] == b;
    return false;
  };
  return dir(fs[0]) == dir(fs[1]);
}

bool Decimator::plan(int64_t a, int64_t b, Candidate& c) const
{
  const VertexKind ka = eff_kind(a), kb = eff_kind(b);
  const bool feature = is_feature(a, b);
  const Quadric q = [&]
  {
    Quadric s = Q[size_t(a)];
    s += Q[size_t(b)];
    return s;
  }();
  auto finish = [&](int64_t u, int64_t v, const V3& x)
  {
    c.u = u;
    c.v = v;
    c.target = x;
    c.cost = std::max(0.0, q.eval(x));
    c.vu = version[size_t(u)];
    c.vv = version[size_t(v)];
    return true;
  };
  if (!feature)
  {
    if (ka == VertexKind::Sheet && kb == VertexKind::Sheet)
    {
      const int64_t v = std::min(a, b), u = std::max(a, b);
      return finish(u, v, optimum(q, u, v));
    }
    if (ka == VertexKind::Sheet)
      return finish(a, b, pos[size_t(b)]);
    if (kb == VertexKind::Sheet)
      return finish(b, a, pos[size_t(a)]);
    return false; // a chord between two curves or corners
  }
  if (ka == VertexKind::Curve && kb == VertexKind::Curve)
  {
    const int64_t v = std::min(a, b), u = std::max(a, b);
    const V3 mid = geom::mul(geom::add(pos[size_t(a)], pos[size_t(b)]), 0.5);
    V3 best = pos[size_t(a)];
    double bc = q.eval(best);
    for (const V3& x : { pos[size_t(b)], mid })
    {
      const double cx = q.eval(x);
      if (cx < bc)
      {
        bc = cx;
        best = x;
      }
    }
    return finish(u, v, best);
  }
  if (ka == VertexKind::Curve && kb == VertexKind::Corner)
    return finish(a, b, pos[size_t(b)]);
  if (kb == VertexKind::Curve && ka == VertexKind::Corner)
    return finish(b, a, pos[size_t(a)]);
  return false;
}

V3 Decimator::optimum(const Quadric& q, int64_t u, int64_t v) const
{
  const V3 mid = geom::mul(geom::add(pos[size_t(u)], pos[size_t(v)]), 0.5);
  const Eigen::Matrix3d A = q.A();
  const Eigen::Vector3d b = q.b();
  if (P.preserve_volume)
  {
    // Volume of the faces around u and v now, and its gradient after the collapse.
    double V0 = 0;
    Eigen::Vector3d g(0, 0, 0);
    std::vector<int64_t>& around = scratchAround;
    around.assign(vf[size_t(u)].begin(), vf[size_t(u)].end());
    around.insert(around.end(), vf[size_t(v)].begin(), vf[size_t(v)].end());
    std::sort(around.begin(), around.end());
    around.erase(std::unique(around.begin(), around.end()), around.end());
    for (int64_t f : around)
    {
      const auto& t = faces[size_t(f)];
      const V3 &p0 = pos[size_t(t[0])], &p1 = pos[size_t(t[1])], &p2 = pos[size_t(t[2])];
      V0 += geom::dot(p0, geom::cross(p1, p2)) / 6.0;
      int hasU = -1, hasV = -1;
      for (int i = 0; i < 3; ++i)
      {
        if (t[i] == u)
          hasU = i;
        if (t[i] == v)
          hasV = i;
      }
      if (hasU >= 0 && hasV >= 0)
        continue; // removed by the collapse
      const int i = hasU >= 0 ? hasU : hasV;
      const V3 cr = geom::cross(pos[size_t(t[(i + 1) % 3])], pos[size_t(t[(i + 2) % 3])]);
      g += Eigen::Vector3d(cr[0], cr[1], cr[2]) / 6.0;
    }
    if (g.norm() > 0)
    {
      Eigen::Matrix4d K;
      K.topLeftCorner<3, 3>() = 2 * A;
      K.block<3, 1>(0, 3) = g;
      K.block<1, 3>(3, 0) = g.transpose();
      K(3, 3) = 0;
      Eigen::Vector4d rhs;
      rhs.head<3>() = -2 * b;
      rhs(3) = V0;
      Eigen::FullPivLU<Eigen::Matrix4d> lu(K);
      lu.setThreshold(1e-10);
      if (lu.rank() == 4)
      {
        const Eigen::Vector4d x = lu.solve(rhs);
        const V3 r{ x(0), x(1), x(2) };
        if (geom::norm(geom::sub(r, mid)) <
            4 * medianEdge + geom::norm(geom::sub(pos[size_t(u)], pos[size_t(v)])))
          return r;
      }
      // Flat neighbourhood: keep the midpoint's volume by moving it along g.
      const Eigen::Vector3d m(mid[0], mid[1], mid[2]);
      const Eigen::Vector3d x = m + g * ((V0 - g.dot(m)) / g.squaredNorm());
      return { x(0), x(1), x(2) };
    }
  }
  Eigen::FullPivLU<Eigen::Matrix3d> lu(A);
  lu.setThreshold(1e-10);
  if (lu.rank() == 3)
  {
    const Eigen::Vector3d x = lu.solve(-b);
    const V3 r{ x(0), x(1), x(2) };
    if (geom::norm(geom::sub(r, mid)) < 4 * medianEdge)
      return r;
  }
  V3 best = mid;
  double bc = q.eval(mid);
  for (const V3& x : { pos[size_t(u)], pos[size_t(v)] })
    if (q.eval(x) < bc)
    {
      bc = q.eval(x);
      best = x;
    }
  return best;
}

bool Decimator::try_collapse(const Candidate& c)
{
  const int64_t u = c.u, v = c.v;
  std::vector<int64_t>& fuv = scratchFuv;
  edge_faces(u, v, fuv);
  if (fuv.empty())
    return false;
  auto inFuv = [&](int64_t f) { return std::find(fuv.begin(), fuv.end(), f) != fuv.end(); };

  // Geometry of the changed faces first: it refuses most candidates, and cheaply.
  std::vector<int64_t>& changed = scratchChanged;
  changed.clear();
  for (int64_t f : vf[size_t(u)])
    if (!inFuv(f))
      changed.push_back(f);
  // v's faces even when v stays: they are not changed, but the faces u hands over must be
  // checked against them (the grid check below skips every face at v).
  for (int64_t f : vf[size_t(v)])
    if (!inFuv(f))
      changed.push_back(f);
  auto newpos = [&](int64_t w) -> V3 { return (w == u || w == v) ? c.target : pos[size_t(w)]; };
  double oldMin = 1;
  for (int64_t w : { u, v })
    for (int64_t f : vf[size_t(w)])
    {
      const auto& t = faces[size_t(f)];
      oldMin =
        std::min(oldMin, min_angle_sin(pos[size_t(t[0])], pos[size_t(t[1])], pos[size_t(t[2])]));
    }
  std::vector<std::array<V3, 3>>& newTri = scratchTri;
  std::vector<std::array<int64_t, 3>>& newIds = scratchIds;
  newTri.clear();
  newIds.clear();
  for (int64_t f : changed)
  {
    const auto& t = faces[size_t(f)];
    const V3 o0 = pos[size_t(t[0])], o1 = pos[size_t(t[1])], o2 = pos[size_t(t[2])];
    const V3 n0 = newpos(t[0]), n1 = newpos(t[1]), n2 = newpos(t[2]);
    const V3 nOld = geom::cross(geom::sub(o1, o0), geom::sub(o2, o0));
    const V3 nNew = geom::cross(geom::sub(n1, n0), geom::sub(n2, n0));
    const double lo = geom::norm(nOld), ln = geom::norm(nNew);
    if (!(ln > 0) || !(lo > 0) || geom::dot(nOld, nNew) < cosNormal * lo * ln)
    {
      ++R.rejected_normal;
      return false;
    }
    const double ang = min_angle_sin(n0, n1, n2);
    if (ang < sinMinAngle && ang < oldMin)
    {
      ++R.rejected_angle;
      return false;
    }
    if (!limit2.empty())
    {
      // The thickness sizing: no edge at the merged vertex may grow beyond the smaller
      // limit of its two ends.
      const double lm = std::min(limit2[size_t(u)], limit2[size_t(v)]);
      const V3 on[3] = { n0, n1, n2 }, oo[3] = { o0, o1, o2 };
      for (int i = 0; i < 3; ++i)
      {
        const int64_t a = t[size_t(i)], b = t[size_t((i + 1) % 3)];
        const bool ma = a == u || a == v, mb = b == u || b == v;
        if (!ma && !mb)
          continue;
        const double l = std::min(ma ? lm : limit2[size_t(a)], mb ? lm : limit2[size_t(b)]);
        const V3 dn = geom::sub(on[(i + 1) % 3], on[i]), dold = geom::sub(oo[(i + 1) % 3], oo[i]);
        const double e2 = geom::dot(dn, dn);
        if (e2 > l && e2 > geom::dot(dold, dold))
        {
          ++R.rejected_thickness;
          return false;
        }
      }
    }
    if (maxEdge2 > 0)
    {
      const double e2 = std::max({ geom::dot(geom::sub(n1, n0), geom::sub(n1, n0)),
        geom::dot(geom::sub(n2, n1), geom::sub(n2, n1)),
        geom::dot(geom::sub(n0, n2), geom::sub(n0, n2)) });
      if (e2 > maxEdge2)
      {
        ++R.rejected_length;
        return false;
      }
    }
    newTri.push_back({ n0, n1, n2 });
    std::array<int64_t, 3> ids = t;
    for (auto& w : ids)
      if (w == u)
        w = v;
    newIds.push_back(ids);
  }

  // Link condition: common neighbours are exactly the apexes of the faces on the edge.
  std::vector<int64_t>& opp = scratchOpp;
  opp.clear();
  for (int64_t f : fuv)
    for (int64_t w : faces[size_t(f)])
      if (w != u && w != v)
        opp.push_back(w);
  std::sort(opp.begin(), opp.end());
  if (std::adjacent_find(opp.begin(), opp.end()) != opp.end())
  {
    ++R.rejected_topology;
    return false;
  }
  std::vector<int64_t>&nu = scratchNu, &nv = scratchNv, &common = scratchCommon;
  neighbours_into(u, nu);
  neighbours_into(v, nv);
  common.clear();
  std::set_intersection(nu.begin(), nu.end(), nv.begin(), nv.end(), std::back_inserter(common));
  if (common != opp)
  {
    ++R.rejected_topology;
    return false;
  }
  const bool featureEdge = is_feature(u, v);
  for (int64_t w : opp)
  {
    // No two curves or a curve and a sheet edge may merge.
    if (is_feature(u, w) || (featureEdge && is_feature(v, w)))
    {
      ++R.rejected_topology;
      return false;
    }
  }
  // No duplicate faces: (u, a, b) and (v, a, b) must not both exist.
  for (int64_t f : vf[size_t(u)])
  {
    if (inFuv(f))
      continue;
    int64_t a = -1, b = -1;
    for (int64_t w : faces[size_t(f)])
      if (w != u)
        (a < 0 ? a : b) = w;
    for (int64_t g : vf[size_t(v)])
    {
      const auto& t = faces[size_t(g)];
      const bool ha = t[0] == a || t[1] == a || t[2] == a;
      const bool hb = t[0] == b || t[1] == b || t[2] == b;
      if (ha && hb)
      {
        ++R.rejected_topology;
        return false;
      }
    }
  }
  {
    // Wedges: the changed faces (u renamed v) and the faces on the edge replace the old ones.
    std::vector<int64_t>& gone = scratchGone;
    gone.assign(changed.begin(), changed.end());
    gone.insert(gone.end(), fuv.begin(), fuv.end());
    std::vector<std::pair<int32_t, int32_t>>& newPairs = scratchPairs;
    newPairs.clear();
    for (int64_t f : changed)
      newPairs.push_back(pairs[size_t(f)]);
    if (!wedges_allow(gone, newIds, newPairs, newpos))
    {
      ++R.rejected_wedge;
      return false;
    }
  }
  if (P.prevent_intersections && intersects(newTri, newIds, u, v))
  {
    ++R.rejected_intersection;
    return false;
  }

  // Apply.
  for (int64_t f : fuv)
  {
    faceAlive[size_t(f)] = 0;
    --aliveFaces;
    grid_remove(f);
    for (int64_t w : faces[size_t(f)])
    {
      auto& l = vf[size_t(w)];
      l.erase(std::remove(l.begin(), l.end(), f), l.end());
    }
  }
  for (int64_t f : vf[size_t(u)])
  {
    for (auto& w : faces[size_t(f)])
      if (w == u)
        w = v;
    vf[size_t(v)].push_back(f);
  }
  vf[size_t(u)].clear();
  vertAlive[size_t(u)] = 0;
  pos[size_t(v)] = c.target;
  Q[size_t(v)] += Q[size_t(u)];
  if (!limit2.empty())
    limit2[size_t(v)] = std::min(limit2[size_t(v)], limit2[size_t(u)]);
  version[size_t(u)]++;
  version[size_t(v)]++;
  for (int64_t f : changed)
    grid_update(f);
  // Costs changed only on the edges at v; refused collapses around v get another chance
  // since their neighbourhood changed.
  std::vector<int64_t>& ring = scratchRing;
  neighbours_into(v, ring);
  refused[size_t(u)].clear();
  refused[size_t(v)].clear();
  for (int64_t w : ring)
  {
    push(v, w);
    std::vector<int64_t>& again = scratchAgain;
    again.assign(refused[size_t(w)].begin(), refused[size_t(w)].end());
    refused[size_t(w)].clear();
    for (int64_t x : again)
    {
      auto& back = refused[size_t(x)];
      back.erase(std::remove(back.begin(), back.end(), w), back.end());
      if (x != v && vertAlive[size_t(x)])
        push(w, x);
    }
  }
  return true;
}

// Per vertex the vertices of its faces (itself included, with repeats): the neighbourhood held
// where a result must be undone locally.
std::vector<std::vector<int64_t>> vertex_rings(const SurfaceMesh& m)
{
  std::vector<std::vector<int64_t>> r(size_t(m.point_count()));
  for (int64_t f = 0; f < m.face_count(); ++f)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        r[size_t(m.faces[size_t(3 * f + i)])].push_back(m.faces[size_t(3 * f + j)]);
  return r;
}

// The clean-up after the collapses: flips, small angles, relaxation.
void clean_up(Decimator& d, const DecimateParams& p, DecimateReport& r)
{
  if (p.flip_edges)
    r.flips = d.improve_by_flips(8);
  d.remove_small_angles(6, p.min_angle);
  if (p.relax_iterations > 0)
  {
    r.relaxed_moves = d.relax(p.relax_iterations);
    d.remove_small_angles(3, p.min_angle);
  }
}

// The finishing clean-up (finish_angle).
void finish(Decimator& d, const DecimateParams& p, DecimateReport& r)
{
  d.remove_small_angles(3, p.finish_angle, true);
  if (p.relax_iterations > 0)
    r.relaxed_moves += d.relax(1);
  r.valence3_removed = d.remove_valence3();
}
} // namespace decimate_detail

using decimate_detail::block_count;
using decimate_detail::clean_up;
using decimate_detail::decimate_in_blocks;
using decimate_detail::Decimator;
using decimate_detail::finish;
using decimate_detail::measure_whole_input;
using decimate_detail::PassTimes;
using decimate_detail::vertex_rings;
using decimate_detail::WholeInput;

SurfaceMesh decimate(
  const SurfaceMesh& s, const DecimateParams& p, DecimateReport* report, const ProgressFn& progress)
{
  p.validate();
  ProgressRange prog(progress);
  if (s.verts_per_face != 3)
    throw InvalidInputError("decimation needs a triangle surface");
  if (s.materials.size() != size_t(2 * s.face_count()))
    throw InvalidInputError("the surface needs two material labels per face (`Materials`)");
  // Faces, vertex-face lists, quadrics, heap, reference copy and grids: ~400 bytes per face.
  check_memory("decimating " + std::to_string(s.face_count()) + " triangles",
    400.0 * double(s.face_count()) + 200.0 * double(s.point_count()));
  for (int64_t id : s.faces)
    if (id < 0 || id >= s.point_count())
      throw InvalidInputError("a face uses point id " + std::to_string(id) + ", out of range");
  // The candidate heap stores point ids in 32 bits (such a surface needs > 800 GB here anyway).
  if (s.point_count() >= int64_t(std::numeric_limits<uint32_t>::max()))
    throw InvalidInputError("decimation takes at most 4294967294 points");
  for (int64_t id : p.pinned)
    if (id < 0 || id >= s.point_count())
      throw InvalidInputError("pinned point id " + std::to_string(id) + " is out of range");
  for (double h : p.voxel_spacing)
    if (!(h >= 0) || !std::isfinite(h))
      throw InvalidInputError("the voxel spacing must be finite and >= 0 (0: unknown)");
  DecimateReport local;
  DecimateReport& r = report ? *report : local;
  r = DecimateReport();
  r.input_faces = s.face_count();
  if (s.face_count() == 0)
    return s;
  // Each step checks its own faces for intersections, but where the input has distinct vertices
  // at (nearly) one position (pinches of diagonal voxel contacts) a touch can slip through
  // (found by the random-volume tests: two coplanar faces of a border sheet, 6e-4 voxel apart).
  // The result is checked as a whole; where it touches itself, the decimation is redone from
  // the input with the vertices there and their input neighbours pinned (undone locally), up to
  // three times.
  using Clock = std::chrono::steady_clock;
  PassTimes times;
  std::vector<std::vector<int64_t>> inputRing;
  DecimateParams q = p;
  const int64_t target = int64_t(std::ceil(double(s.face_count()) * (1.0 - p.target_reduction)));
  const int blocks = block_count(s, p);
  // Blocks: the starting quadrics, median edge and thickness of the whole input (as the serial
  // decimator measures them), shared by every block, the seam pass and every redo.
  WholeInput whole;
  if (blocks > 1)
  {
    const auto t0 = Clock::now();
    whole = measure_whole_input(s, p);
    times.setup += seconds_since(t0);
  }
  std::unique_ptr<Decimator> dp;
  SurfaceMesh out;
  std::vector<int64_t> src; // out's points' input ids
  bool outClean = !p.prevent_intersections;
  int64_t redone = 0;
  for (int attempt = 0;; ++attempt)
  {
    r = DecimateReport();
    r.input_faces = s.face_count();
    prog(0.1);
    if (blocks > 1)
      out = decimate_in_blocks(
        s, q, blocks, target, whole, r, src, times, ProgressRange(prog.sub(0.1, 0.9)));
    else
    {
      auto t0 = Clock::now();
      dp = std::make_unique<Decimator>(s, q, r);
      Decimator& d = *dp;
      times.setup += seconds_since(t0);
      t0 = Clock::now();
      d.run(target, ProgressRange(prog.sub(0.1, 0.9)));
      times.collapse += seconds_since(t0);
      t0 = Clock::now();
      clean_up(d, p, r);
      out = d.result();
      src = d.result_sources();
      times.cleanup += seconds_since(t0);
    }
    if (!p.prevent_intersections)
      break;
    const auto t0 = Clock::now();
    const auto hits = find_intersections(out);
    times.check += seconds_since(t0);
    outClean = hits.empty();
    if (outClean || attempt == 3)
      break;
    if (inputRing.empty())
      inputRing = vertex_rings(s);
    for (const auto& h : hits)
      for (int64_t f : { h.first, h.second })
        for (int i = 0; i < 3; ++i)
        {
          const int64_t v = src[size_t(out.faces[size_t(3 * f + i)])];
          q.pinned.insert(q.pinned.end(), inputRing[size_t(v)].begin(), inputRing[size_t(v)].end());
        }
    std::sort(q.pinned.begin(), q.pinned.end());
    q.pinned.erase(std::unique(q.pinned.begin(), q.pinned.end()), q.pinned.end());
    redone += int64_t(hits.size());
  }
  r.redone_intersections = redone;
  auto t0 = Clock::now();
  if (blocks == 1 && p.finish_angle > p.min_angle)
  {
    Decimator& d = *dp;
    finish(d, p, r);
    SurfaceMesh finished = d.result();
    // The finish is optional, so it too is checked as a whole and dropped when it made the
    // surface touch itself. (The blocks finish within their passes, checked with the rest.)
    const bool keep = !p.prevent_intersections || find_intersections(finished).empty() || !outClean;
    if (keep)
    {
      out = std::move(finished);
      src = d.result_sources();
    }
    else
      r.finish_dropped = true;
  }
  times.cleanup += seconds_since(t0);
  t0 = Clock::now();
  if (p.preserve_volume && out.face_count() > 0)
  {
    // The collapses keep each sheet's volume locally, yet small materials still drift by
    // 0.5-5 % (the 40^3 torso's 556-voxel heart 5.4 %, a 2x2-voxel tube -25 %): the whole
    // surface gets its materials' input volumes back by per-sheet normal offsets
    // (restore_material_volumes, fair.h). Where the offsets fold an edge, make a face
    // degenerate or make the surface touch itself, the vertices there and their neighbours are
    // held and the offsets solved again without them (undone locally), up to four times; then
    // the restoration is dropped.
    std::vector<int64_t> held;
    if (!p.pinned.empty())
    {
      std::vector<int64_t> pins = p.pinned;
      std::sort(pins.begin(), pins.end());
      for (int64_t v = 0; v < out.point_count(); ++v)
        if (std::binary_search(pins.begin(), pins.end(), src[size_t(v)]))
          held.push_back(v);
    }
    SurfaceCheckParams cp;
    cp.intersections = false;
    const SurfaceCheckReport before = check_surface(out, cp);
    cp.intersections = p.prevent_intersections && outClean;
    const std::map<int32_t, double> target = surface_material_volumes(s);
    std::vector<std::vector<int64_t>> ring;
    for (int attempt = 0; attempt < 5; ++attempt)
    {
      SurfaceMesh restored = out;
      const double moved = restore_material_volumes(restored, target, held);
      if (!(moved > 0))
        break;
      const SurfaceCheckReport after = check_surface(restored, cp);
      std::vector<int64_t> bad;
      if (after.folded_edges.size() > before.folded_edges.size())
        for (const auto& e : after.folded_edges)
          bad.insert(bad.end(), { e.first, e.second });
      if (after.degenerate_faces.size() > before.degenerate_faces.size())
        for (int64_t f : after.degenerate_faces)
          bad.insert(bad.end(), out.faces.begin() + 3 * f, out.faces.begin() + 3 * f + 3);
      for (const auto& h : after.intersecting_pairs)
        for (int64_t f : { h.first, h.second })
          bad.insert(bad.end(), out.faces.begin() + 3 * f, out.faces.begin() + 3 * f + 3);
      if (bad.empty())
      {
        out = std::move(restored);
        r.volume_offset = moved;
        r.volume_held_vertices = int64_t(held.size());
        break;
      }
      if (ring.empty())
        ring = vertex_rings(out);
      for (int64_t v : bad)
        held.insert(held.end(), ring[size_t(v)].begin(), ring[size_t(v)].end());
      std::sort(held.begin(), held.end());
      held.erase(std::unique(held.begin(), held.end()), held.end());
    }
  }
  r.blocks = blocks;
  // Counted on the result as returned: the volume restoration moves vertices after the passes
  // counted theirs (a 20 x 20 x 40 torso in two blocks: 2 such triangles where 1 was reported).
  r.small_angle_faces = 0;
  for (int64_t f = 0; f < out.face_count(); ++f)
    r.small_angle_faces += geom::min_angle_deg(point(out, out.faces[size_t(3 * f)]),
                             point(out, out.faces[size_t(3 * f + 1)]),
                             point(out, out.faces[size_t(3 * f + 2)])) < p.min_angle;
  r.seconds_setup = times.setup;
  r.seconds_collapse = times.collapse;
  r.seconds_cleanup = times.cleanup;
  r.seconds_check = times.check;
  r.seconds_volume = seconds_since(t0);
  r.output_faces = out.face_count();
  prog(1.0);
  return out;
}
} // namespace biomesh
