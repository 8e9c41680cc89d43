#include "quadric_decimation.h"
#include "surface_check.h"
#include "surface_thickness.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <queue>

#include "errors.h"
#include "memory_budget.h"
#include "parallel.h"
#include "surface_features.h"
#include "triangle_geometry.h"

namespace biomesh
{
namespace
{
using geom::V3;
constexpr double kPi = 3.14159265358979323846;

// Symmetric 4x4 quadric: cost(x) = x^T A x + 2 b^T x + c, stored as the upper triangle.
struct Quadric
{
  double q[10] = { 0, 0, 0, 0, 0, 0, 0, 0, 0, 0 }; // xx xy xz xw yy yz yw zz zw ww

  void add_plane(const V3& n, double d, double w = 1.0)
  {
    const double p[4] = { n[0], n[1], n[2], d };
    int k = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i; j < 4; ++j)
        q[k++] += w * p[i] * p[j];
  }
  Quadric& operator+=(const Quadric& o)
  {
    for (int i = 0; i < 10; ++i)
      q[i] += o.q[i];
    return *this;
  }
  double eval(const V3& x) const
  {
    const double X = x[0], Y = x[1], Z = x[2];
    return q[0] * X * X + 2 * q[1] * X * Y + 2 * q[2] * X * Z + 2 * q[3] * X + q[4] * Y * Y +
           2 * q[5] * Y * Z + 2 * q[6] * Y + q[7] * Z * Z + 2 * q[8] * Z + q[9];
  }
  Eigen::Matrix3d A() const
  {
    Eigen::Matrix3d m;
    m << q[0], q[1], q[2], q[1], q[4], q[5], q[2], q[5], q[7];
    return m;
  }
  Eigen::Vector3d b() const { return Eigen::Vector3d(q[3], q[6], q[8]); }
};

struct Candidate
{
  double cost;
  int64_t u, v; // u is removed, v kept (moved to target)
  uint32_t vu, vv;
  V3 target;
};

class Decimator
{
public:
  Decimator(const SurfaceMesh& s, const DecimateParams& p, DecimateReport& r)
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

    // Plane quadrics of the faces (unweighted: the cost is a sum of squared distances), plus
    // line quadrics along feature edges so that curves keep their course.
    Q.resize(size_t(nv));
    std::vector<double> edgeLengths;
    for (int64_t f = 0; f < nf; ++f)
    {
      const auto& t = faces[size_t(f)];
      V3 n = geom::cross(geom::sub(pos[size_t(t[1])], pos[size_t(t[0])]),
        geom::sub(pos[size_t(t[2])], pos[size_t(t[0])]));
      const double len = geom::norm(n);
      if (!(len > 0))
        continue;
      n = geom::mul(n, 1.0 / len);
      const double d = -geom::dot(n, pos[size_t(t[0])]);
      for (int64_t v : t)
        Q[size_t(v)].add_plane(n, d);
    }
    for (size_t e = 0; e < F.edges.size(); ++e)
    {
      const int64_t a = F.edges[e][0], b = F.edges[e][1];
      const V3 dir0 = geom::sub(pos[size_t(b)], pos[size_t(a)]);
      const double len = geom::norm(dir0);
      edgeLengths.push_back(len);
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
        Q[size_t(v)].add_plane(n1, -geom::dot(n1, pos[size_t(a)]));
        Q[size_t(v)].add_plane(n2, -geom::dot(n2, pos[size_t(a)]));
      }
    }
    std::sort(edgeLengths.begin(), edgeLengths.end());
    medianEdge = edgeLengths.empty() ? 1.0 : edgeLengths[edgeLengths.size() / 2];
    maxError = p.max_error > 0 ? p.max_error : (p.max_error == 0 ? 2.0 * medianEdge : -1.0);
    R.max_error_used = maxError;
    cosNormal = std::cos(p.max_normal_change * kPi / 180.0);
    sinMinAngle = std::sin(p.min_angle * kPi / 180.0);
    maxEdge2 = p.max_edge > 0 ? (p.max_edge * medianEdge) * (p.max_edge * medianEdge) : 0.0;
    if (p.thickness_factor > 0)
    {
      // Per vertex, the squared longest edge the thickness sizing allows (rays reach 32
      // median edges: thicker layers bound nothing the error bound does not).
      ThicknessParams tp;
      tp.max_distance = 32.0 * medianEdge;
      const std::vector<double> t = point_thickness(s, face_thickness(s, tp));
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

  void run(int64_t targetFaces, const ProgressRange& prog)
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

  // Edge flips within sheets that raise the smaller angle of the two triangles, keep the
  // normals close and create no intersection: cleans up the slivers the collapses leave.
  int64_t improve_by_flips(int rounds)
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

  bool try_flip(int64_t f, int64_t a, int64_t b)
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
      std::abs(geom::dot(geom::sub(pb, pa), geom::cross(geom::sub(pc, pa), geom::sub(pd, pa)))) /
      6.0;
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

  bool flip_intersects(const std::vector<std::array<V3, 3>>& tris,
    const std::vector<std::array<int64_t, 3>>& ids, int64_t f, int64_t g)
  {
    // (Dead faces are never in the grid: the collapse that kills a face removes it.)
    if (grid_hits(tris, ids, std::array<int64_t, 2>{ f, g }))
      return true;
    return pair_intersects(tris[0], ids[0], tris[1], ids[1]);
  }

  // Triangles below the angle bound (left by the input, e.g. a faired stair-step surface):
  // flip one of their edges if that helps, else collapse their shortest edge (all topology,
  // normal and intersection checks apply; the error bound does not). Returns how many remain.
  // `gentle` (the finishing pass, for triangles that are within the bound but thin): flips
  // only between nearly flat pairs and collapses only within the error bound, so that thin
  // structures keep their volume.
  int64_t remove_small_angles(int rounds, double angle, bool gentle = false)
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

  // Sheet vertices with three faces: the tet under such a vertex has three faces on the
  // surface, and neither TetGen nor the improvement can mend it (the worst tet of the 128^3
  // torso after improvement). Each is removed by a half-edge collapse into one of its
  // neighbours, which stays where it is (the other vertices do not move), within the error
  // bound and with every check of a collapse. Returns how many were removed.
  int64_t remove_valence3()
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

  int64_t count_small_angles(double angle) const
  {
    int64_t n = 0;
    for (size_t f = 0; f < faces.size(); ++f)
      if (faceAlive[f])
      {
        const auto& t = faces[f];
        n += face_min_angle(pos[size_t(t[0])], pos[size_t(t[1])], pos[size_t(t[2])]) < angle;
      }
    return n;
  }

  // Tangential relaxation (after Botsch and Kobbelt's remeshing): each sheet vertex moves
  // halfway towards the centroid of its neighbours within its tangent plane, and is projected
  // back onto the input surface of its own sheet; moves that would turn a normal by more than
  // 30 degrees, create a triangle worse than the bound (or worse than before), or an
  // intersection are skipped. Interleaved with edge flips. Makes the triangles rounder, which
  // is what TetGen's quality refinement needs (long thin boundary triangles make it split the
  // boundary over and over).
  int64_t relax(int iterations)
  {
    if (refCells.empty())
      build_reference_grid();
    int64_t moves = 0;
    const double cos30 = std::cos(30.0 * kPi / 180.0);
    // Flips inside the relaxation must be nearly flat: on a convex sheet every flip cuts a
    // corner off, and thousands of them shrink thin structures.
    const double savedAngle = maxFlipAngle, savedVolume = maxFlipVolume;
    maxFlipAngle = 5.0;
    maxFlipVolume = 1e-4;
    // Per face, the distance of its centroid from the input sheet (NaN: not known, -1: the
    // projection failed), kept while none of its vertices moves: each face was projected again
    // for each of its three vertices.
    std::vector<double> sag;
    // Per vertex, its projection onto its sheet's input faces, kept while it does not move
    // (flips between the iterations do not move vertices, and a sheet vertex's faces all
    // carry one material pair).
    struct Foot
    {
      char state = 0; // 0 unknown, 1 found, 2 none within reach
      V3 at, normal;
      int64_t face = -1; // the nearest input face (a hint for the next projection)
    };
    std::vector<Foot> foot(pos.size());
    // Per face, the input face its centroid was last projected onto (a hint only).
    std::vector<int64_t> sagFace(faces.size(), -1);
    for (int it = 0; it < iterations; ++it)
    {
      if (P.flip_edges)
        improve_by_flips(2);
      sag.assign(faces.size(), std::numeric_limits<double>::quiet_NaN());
      for (size_t vi = 0; vi < pos.size(); ++vi)
      {
        const int64_t v = int64_t(vi);
        if (!vertAlive[vi] || vf[vi].empty() || eff_kind(v) != VertexKind::Sheet)
          continue;
        // Area-weighted vertex normal and centroid of the one-ring.
        V3 n{ 0, 0, 0 }, c{ 0, 0, 0 };
        double wsum = 0;
        for (int64_t f : vf[vi])
        {
          const auto& t = faces[size_t(f)];
          const V3 fn = geom::cross(geom::sub(pos[size_t(t[1])], pos[size_t(t[0])]),
            geom::sub(pos[size_t(t[2])], pos[size_t(t[0])]));
          const double area = 0.5 * geom::norm(fn);
          n = geom::add(n, fn);
          const V3 centroid =
            geom::mul(geom::add(geom::add(pos[size_t(t[0])], pos[size_t(t[1])]), pos[size_t(t[2])]),
              1.0 / 3.0);
          c = geom::add(c, geom::mul(centroid, area));
          wsum += area;
        }
        const double nl = geom::norm(n);
        if (!(nl > 0) || !(wsum > 0))
          continue;
        // Vertices on creases (faces around them more than 30 degrees apart) stay: sliding
        // them would round the crease off.
        {
          bool crease = false;
          for (int64_t f : vf[vi])
          {
            const auto& t = faces[size_t(f)];
            const V3 fn = geom::cross(geom::sub(pos[size_t(t[1])], pos[size_t(t[0])]),
              geom::sub(pos[size_t(t[2])], pos[size_t(t[0])]));
            const double fl = geom::norm(fn);
            if (fl > 0 && geom::dot(fn, n) < cos30 * fl * nl)
              crease = true;
          }
          if (crease)
            continue;
        }
        n = geom::mul(n, 1.0 / nl);
        c = geom::mul(c, 1.0 / wsum);
        V3 d = geom::sub(c, pos[vi]);
        d = geom::sub(d, geom::mul(n, geom::dot(d, n)));
        const V3 moved = geom::add(pos[vi], geom::mul(d, 0.5));
        // Project the tangentially moved vertex back onto the input sheet, keeping its signed
        // offset along the input's normal: decimated vertices sit slightly off the smooth
        // input (volume-preserving placement puts them outside on convex parts); projecting
        // them onto it would inscribe the polyhedron and shrink small structures, while a
        // plain offset vector would drift sideways from one pass to the next.
        const auto pr = pairs[size_t(vf[vi][0])];
        Foot& ft = foot[vi];
        if (ft.state == 0)
          ft.state = project(pos[vi], pr, ft.at, &ft.normal, ft.face, &ft.face) ? 1 : 2;
        V3 there, nThere;
        int64_t thereFace = -1;
        if (ft.state != 1 || !project(moved, pr, there, &nThere, ft.face, &thereFace))
          continue;
        const V3 here = ft.at, nHere = ft.normal;
        const double offset = geom::dot(geom::sub(pos[vi], here), nHere);
        const V3 x = geom::add(there, geom::mul(nThere, offset));
        if (!(geom::norm(geom::sub(x, pos[vi])) > 1e-12 * medianEdge))
          continue;
        // Validate.
        bool ok = true;
        double oldMin = 1, newMin = 1;
        std::vector<std::array<V3, 3>> tris;
        std::vector<std::array<int64_t, 3>> ids;
        for (int64_t f : vf[vi])
        {
          const auto& t = faces[size_t(f)];
          V3 o[3], q[3];
          for (int i = 0; i < 3; ++i)
          {
            o[i] = pos[size_t(t[size_t(i)])];
            q[i] = t[size_t(i)] == v ? x : o[i];
          }
          const V3 no = geom::cross(geom::sub(o[1], o[0]), geom::sub(o[2], o[0]));
          const V3 nn = geom::cross(geom::sub(q[1], q[0]), geom::sub(q[2], q[0]));
          const double lo = geom::norm(no), ln = geom::norm(nn);
          if (!(lo > 0 && ln > 0) || geom::dot(no, nn) < cos30 * lo * ln)
          {
            ok = false;
            break;
          }
          oldMin = std::min(oldMin, min_angle_sin(o[0], o[1], o[2]));
          newMin = std::min(newMin, min_angle_sin(q[0], q[1], q[2]));
          // The face must not sag away from the input: its centroid may not get further from
          // the input sheet than it was (or than a quarter edge).
          {
            const auto fp = pairs[size_t(f)];
            double& so = sag[size_t(f)];
            if (std::isnan(so))
            {
              const V3 co = geom::mul(geom::add(geom::add(o[0], o[1]), o[2]), 1.0 / 3.0);
              V3 po;
              so = project(co, fp, po, nullptr, sagFace[size_t(f)], &sagFace[size_t(f)])
                     ? geom::norm(geom::sub(co, po))
                     : -1.0;
            }
            const V3 cn = geom::mul(geom::add(geom::add(q[0], q[1]), q[2]), 1.0 / 3.0);
            const double bound = std::max(so, 0.25 * medianEdge);
            V3 pn;
            if (so < 0 || (!hint_within(cn, fp, sagFace[size_t(f)], bound) &&
                            (!project(cn, fp, pn, nullptr, sagFace[size_t(f)]) ||
                              geom::norm(geom::sub(cn, pn)) > bound)))
            {
              ok = false;
              break;
            }
          }
          tris.push_back({ q[0], q[1], q[2] });
          ids.push_back(t);
        }
        if (!ok || (newMin < oldMin && newMin < sinMinAngle))
          continue;
        {
          std::vector<std::pair<int32_t, int32_t>>& movedPairs = scratchPairs;
          movedPairs.clear();
          for (int64_t f : vf[vi])
            movedPairs.push_back(pairs[size_t(f)]);
          if (!wedges_allow(
                vf[vi], ids, movedPairs, [&](int64_t w) { return w == v ? x : pos[size_t(w)]; }))
            continue;
        }
        if (P.prevent_intersections && !cells.empty() && moved_intersects(tris, ids, v))
          continue;
        pos[vi] = x;
        ft.state = 0;
        ft.face = thereFace;
        for (int64_t f : vf[vi])
        {
          grid_update(f);
          sag[size_t(f)] = std::numeric_limits<double>::quiet_NaN();
        }
        ++moves;
      }
    }
    if (P.flip_edges)
      improve_by_flips(2);
    maxFlipAngle = savedAngle;
    maxFlipVolume = savedVolume;
    return moves;
  }

  void build_reference_grid()
  {
    // The frame of the first intersection grid, or (without one) of the surface as it is now.
    refFrame = P.prevent_intersections ? frame0 : make_frame(2.0 * medianEdge);
    refCells.assign(refFrame.count(), {});
    for (size_t f = 0; f < refFaces.size(); ++f)
    {
      const auto& t = refFaces[f];
      const std::array<V3, 3> tr{ refPos[size_t(t[0])], refPos[size_t(t[1])],
        refPos[size_t(t[2])] };
      const auto r = refFrame.range_of(tr);
      const GridEntry e = entry_of(int64_t(f), tr);
      for (int64_t z = r[4]; z <= r[5]; ++z)
        for (int64_t y = r[2]; y <= r[3]; ++y)
          for (int64_t x = r[0]; x <= r[1]; ++x)
            refCells[refFrame.cell(x, y, z)].push_back(e);
    }
  }

  // Squared distance from p to the box [lo, hi] (0 inside).
  static double box_distance2(const V3& p, const double lo[3], const double hi[3])
  {
    double d2 = 0;
    for (int a = 0; a < 3; ++a)
    {
      const double t = p[size_t(a)] < lo[a] ? lo[a] - p[size_t(a)]
                                            : (p[size_t(a)] > hi[a] ? p[size_t(a)] - hi[a] : 0.0);
      d2 += t * t;
    }
    return d2;
  }

  // Closest point to p on the input faces of material pair pr, within two grid cells. The 27
  // cells around p are visited nearest first and those farther from p than the best face so
  // far are skipped (the relaxation's projections were 9 % of the liver pipeline's CPU time,
  // testing ~300 faces each); ties go to the face the plain z-y-x scan meets first, so the
  // result is the scan's.
  //
  // `hint` (optional): a face likely to be the nearest (where the point was projected before):
  // when the scan would meet it, it is the first best, so that the cells and faces beyond it
  // are pruned at once; the tie rule makes the result the scan's all the same. `face` gets the
  // nearest face's id.
  // Whether `hint` is a face project(p, pr, ..., hint) takes as its first best and lies within
  // `bound` of p: then the projection would succeed and be no farther than bound (the sag test
  // of the relaxation asks only that, and its hint usually answers it without the search).
  bool hint_within(
    const V3& p, const std::pair<int32_t, int32_t>& pr, int64_t hint, double bound) const
  {
    int64_t lo[3], hi[3];
    block_around(p, lo, hi);
    if (!hint_in_block(hint, pr, lo, hi))
      return false;
    const auto& t = refFaces[size_t(hint)];
    return geom::point_triangle_distance(
             p, refPos[size_t(t[0])], refPos[size_t(t[1])], refPos[size_t(t[2])]) <= bound;
  }

  // The reference grid's block of up to 3x3x3 cells around p's cell (clamped to the grid).
  void block_around(const V3& p, int64_t lo[3], int64_t hi[3]) const
  {
    const Frame& G = refFrame;
    for (int a = 0; a < 3; ++a)
    {
      const int64_t c =
        std::clamp(int64_t(std::floor((p[size_t(a)] - G.lo[a]) / G.h)), int64_t(0), G.n[a] - 1);
      lo[a] = std::max<int64_t>(0, c - 1);
      hi[a] = std::min(G.n[a] - 1, c + 1);
    }
  }

  // Whether input face `hint` is one project() takes as its first best for a point with block
  // [lo, hi]: a face of pair pr whose cell range meets the block.
  bool hint_in_block(int64_t hint, const std::pair<int32_t, int32_t>& pr, const int64_t lo[3],
    const int64_t hi[3]) const
  {
    if (hint < 0 || !(pairs[size_t(hint)] == pr))
      return false;
    const auto& t = refFaces[size_t(hint)];
    const auto r =
      refFrame.range_of({ refPos[size_t(t[0])], refPos[size_t(t[1])], refPos[size_t(t[2])] });
    return r[0] <= hi[0] && r[1] >= lo[0] && r[2] <= hi[1] && r[3] >= lo[1] && r[4] <= hi[2] &&
           r[5] >= lo[2];
  }

  bool project(const V3& p, const std::pair<int32_t, int32_t>& pr, V3& out, V3* normal = nullptr,
    int64_t hint = -1, int64_t* face = nullptr) const
  {
    const Frame& G = refFrame;
    const double gh = G.h;
    int64_t lo[3], hi[3];
    block_around(p, lo, hi);
    struct Near
    {
      double d2;
      int64_t order, cell;
    };
    Near near[27];
    int count = 0;
    for (int64_t z = lo[2]; z <= hi[2]; ++z)
      for (int64_t y = lo[1]; y <= hi[1]; ++y)
        for (int64_t x = lo[0]; x <= hi[0]; ++x)
        {
          const double cl[3] = { G.lo[0] + double(x) * gh, G.lo[1] + double(y) * gh,
            G.lo[2] + double(z) * gh };
          const double ch[3] = { cl[0] + gh, cl[1] + gh, cl[2] + gh };
          near[count] = { box_distance2(p, cl, ch), count, int64_t(G.cell(x, y, z)) };
          ++count;
        }
    double best = 1e300;
    int64_t bestFace = -1;
    if (hint_in_block(hint, pr, lo, hi))
    {
      const auto& t = refFaces[size_t(hint)];
      V3 q;
      best = geom::point_triangle_distance(
        p, refPos[size_t(t[0])], refPos[size_t(t[1])], refPos[size_t(t[2])], &q);
      bestFace = hint;
      out = q;
    }
    // With a first best, cells farther than it cannot hold a nearer (or tying) face: drop
    // them before the sort (usually all but a few of the 27).
    if (bestFace >= 0)
    {
      int kept = 0;
      for (int k = 0; k < count; ++k)
        if (!(near[k].d2 > best * best * (1 + 1e-9)))
          near[kept++] = near[k];
      count = kept;
    }
    std::sort(near, near + count,
      [](const Near& a, const Near& b)
      { return a.d2 < b.d2 || (a.d2 == b.d2 && a.order < b.order); });
    // Where the z-y-x scan of the block meets face f first: its first cell (the low corner of
    // the face's cell range within the block) and its place in that cell's list.
    auto scan_key = [&](int64_t f)
    {
      const auto& t = refFaces[size_t(f)];
      const auto r =
        G.range_of({ refPos[size_t(t[0])], refPos[size_t(t[1])], refPos[size_t(t[2])] });
      int64_t q[3];
      for (int a = 0; a < 3; ++a)
        q[a] = std::max(r[size_t(2 * a)], lo[a]);
      const int64_t order =
        (q[0] - lo[0]) +
        (hi[0] - lo[0] + 1) * ((q[1] - lo[1]) + (hi[1] - lo[1] + 1) * (q[2] - lo[2]));
      const auto& list = refCells[G.cell(q[0], q[1], q[2])];
      const int64_t at = int64_t(
        std::find_if(list.begin(), list.end(), [f](const GridEntry& e) { return e.f == f; }) -
        list.begin());
      return order * (int64_t(1) << 40) + at;
    };
    for (int k = 0; k < count; ++k)
    {
      // A face in a cell no nearer than the best distance cannot be nearer (the margin covers
      // rounding; equal distances are visited for the tie rule).
      if (bestFace >= 0 && near[k].d2 > best * best * (1 + 1e-9))
        break;
      for (const GridEntry& en : refCells[size_t(near[k].cell)])
      {
        // Faces whose box is farther than the best face cannot be nearer (or tie).
        if (bestFace >= 0)
        {
          const double lo[3] = { en.lo[0], en.lo[1], en.lo[2] },
                       hi[3] = { en.hi[0], en.hi[1], en.hi[2] };
          if (box_distance2(p, lo, hi) > best * best * (1 + 1e-9))
            continue;
        }
        const int64_t f = en.f;
        if (pairs[size_t(f)] != pr || f == bestFace)
          continue;
        const auto& t = refFaces[size_t(f)];
        V3 q;
        const double d = geom::point_triangle_distance(
          p, refPos[size_t(t[0])], refPos[size_t(t[1])], refPos[size_t(t[2])], &q);
        if (d < best || (d == best && scan_key(f) < scan_key(bestFace)))
        {
          best = d;
          bestFace = f;
          out = q;
        }
      }
    }
    if (normal && bestFace >= 0)
    {
      const auto& t = refFaces[size_t(bestFace)];
      const V3 n = geom::cross(geom::sub(refPos[size_t(t[1])], refPos[size_t(t[0])]),
        geom::sub(refPos[size_t(t[2])], refPos[size_t(t[0])]));
      const double l = geom::norm(n);
      *normal = l > 0 ? geom::mul(n, 1.0 / l) : V3{ 0, 0, 0 };
    }
    if (face)
      *face = bestFace;
    return best < gh;
  }

  bool moved_intersects(const std::vector<std::array<V3, 3>>& tris,
    const std::vector<std::array<int64_t, 3>>& ids, int64_t v)
  {
    for (size_t i = 0; i < tris.size(); ++i)
      for (size_t j = i + 1; j < tris.size(); ++j)
        if (pair_intersects(tris[i], ids[i], tris[j], ids[j]))
          return true;
    return grid_hits(tris, ids, vf[size_t(v)]);
  }

  SurfaceMesh result() const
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

  // The input ids of result()'s points, in its order.
  std::vector<int64_t> result_sources() const
  {
    std::vector<int64_t> src;
    for (size_t v = 0; v < pos.size(); ++v)
      if (vertAlive[v] && !vf[v].empty())
        src.push_back(int64_t(v));
    return src;
  }

  int64_t alive_faces() const { return aliveFaces; }

private:
  const DecimateParams& P;
  DecimateReport& R;
  std::vector<V3> pos;
  std::vector<std::array<int64_t, 3>> faces;
  std::vector<std::pair<int32_t, int32_t>> pairs;
  std::vector<char> faceAlive, vertAlive, locked;
  std::vector<std::vector<int64_t>> vf;
  std::vector<VertexKind> kind;
  std::vector<Quadric> Q;
  std::vector<uint32_t> version;
  // Partners of refused collapses, reconsidered when the vertex's neighbourhood changes.
  std::vector<std::vector<int64_t>> refused;
  // The candidates: a binary heap of small entries (cost and edge, 24 bytes; cheapest first,
  // ties by edge), their targets and versions in a pool of slots.
  // The heap holds many stale entries (1.5 M pushes for 137 k collapses on the liver) and
  // its pops were ~20 % of the decimation with 56-byte candidates in it; the heap's moves
  // depend only on the comparisons, so the order of the pops is the same.
  struct HeapEntry
  {
    double cost;
    uint32_t u, v, slot;
    bool operator>(const HeapEntry& o) const
    {
      if (cost != o.cost)
        return cost > o.cost;
      if (u != o.u)
        return u > o.u;
      return v > o.v;
    }
  };
  struct Slot
  {
    V3 target;
    uint32_t vu, vv;
  };
  std::priority_queue<HeapEntry, std::vector<HeapEntry>, std::greater<HeapEntry>> heap;
  std::vector<Slot> slots;
  std::vector<uint32_t> freeSlots;

  void push_candidate(const Candidate& c)
  {
    uint32_t k;
    if (!freeSlots.empty())
    {
      k = freeSlots.back();
      freeSlots.pop_back();
    }
    else
    {
      k = uint32_t(slots.size());
      slots.emplace_back();
    }
    slots[k] = { c.target, c.vu, c.vv };
    heap.push({ c.cost, uint32_t(c.u), uint32_t(c.v), k });
  }

  Candidate pop()
  {
    const HeapEntry e = heap.top();
    heap.pop();
    const Slot& sl = slots[e.slot];
    Candidate c;
    c.cost = e.cost;
    c.u = e.u;
    c.v = e.v;
    c.vu = sl.vu;
    c.vv = sl.vv;
    c.target = sl.target;
    freeSlots.push_back(e.slot);
    return c;
  }
  int64_t aliveFaces = 0;
  double medianEdge = 1, maxError = -1, cosNormal = 0.5;
  double maxFlipAngle = 10.0, maxFlipVolume = 2e-3, sinMinAngle = 0;
  double maxEdge2 = 0;        // squared longest edge a collapse may create (0: none)
  std::vector<double> limit2; // per vertex: squared longest edge of the thickness sizing
  std::vector<int64_t> scratchFuv, scratchChanged, scratchOpp, scratchNu, scratchNv, scratchCommon,
    scratchRing, scratchAgain;
  mutable std::vector<int64_t> scratchAround; // optimum() (const)
  std::vector<int64_t> scratchGone;
  std::vector<FanFace> scratchFan;
  std::vector<std::array<int64_t, 2>> scratchEdges;
  std::vector<std::array<int64_t, 3>> scratchOld;
  std::vector<std::pair<int32_t, int32_t>> scratchPairs;
  std::vector<std::array<V3, 3>> scratchTri;
  std::vector<std::array<int64_t, 3>> scratchIds;
  // The input surface, for projecting relaxed vertices back onto it.
  std::vector<V3> refPos;
  std::vector<std::array<int64_t, 3>> refFaces;
  // Grid cells (of the input surface and of the current one) list the faces whose bounding box
  // meets them, with that box (in floats rounded outwards): the intersection tests and the
  // projections reject most faces from the list alone, without loading the face and its
  // points (those loads were the decimation's largest cost).
  struct GridEntry
  {
    int64_t f;
    float lo[3], hi[3];
  };
  // A uniform grid's placement: low corner, cell size, cells per axis.
  struct Frame
  {
    double lo[3] = { 0, 0, 0 }, h = 1;
    int64_t n[3] = { 1, 1, 1 };
    size_t cell(int64_t x, int64_t y, int64_t z) const { return size_t(x + n[0] * (y + n[1] * z)); }
    size_t count() const { return size_t(n[0] * n[1] * n[2]); }
    // The cells (clamped to the grid) under triangle t's bounding box: x0 x1 y0 y1 z0 z1.
    std::array<int64_t, 6> range_of(const std::array<V3, 3>& t) const
    {
      std::array<int64_t, 6> r;
      for (int a = 0; a < 3; ++a)
      {
        const double l = std::min({ t[0][size_t(a)], t[1][size_t(a)], t[2][size_t(a)] });
        const double u = std::max({ t[0][size_t(a)], t[1][size_t(a)], t[2][size_t(a)] });
        r[size_t(2 * a)] = std::clamp(int64_t(std::floor((l - lo[a]) / h)), int64_t(0), n[a] - 1);
        r[size_t(2 * a + 1)] =
          std::clamp(int64_t(std::floor((u - lo[a]) / h)), int64_t(0), n[a] - 1);
      }
      return r;
    }
  };
  // Reference grid (the input surface, for projections) and its frame.
  Frame refFrame;
  std::vector<std::vector<GridEntry>> refCells;
  // Intersection grid (the current surface). Its cells start at twice the median input edge
  // and grow with the faces: whenever the faces have halved since the grid was built it is
  // built again with cells sqrt(2) as large (with the input's cells a collapse late in the
  // liver's decimation scanned ~50 cells of thin faces; the tests' answers do not depend on
  // the cell size, only the time does).
  Frame frame0, grid;
  int64_t gridFaces = 0; // alive faces when the intersection grid was last built
  std::vector<std::vector<GridEntry>> cells;
  std::vector<std::array<int64_t, 6>> faceRange;
  std::vector<std::array<double, 6>> boxScratch;
  std::vector<uint32_t> stamp;
  uint32_t curStamp = 0;

  VertexKind eff_kind(int64_t v) const
  {
    return locked[size_t(v)] ? VertexKind::Corner : kind[size_t(v)];
  }

  // Faces around edge (a, b).
  void edge_faces(int64_t a, int64_t b, std::vector<int64_t>& out) const
  {
    out.clear();
    for (int64_t f : vf[size_t(a)])
    {
      const auto& t = faces[size_t(f)];
      if (t[0] == b || t[1] == b || t[2] == b)
        out.push_back(f);
    }
  }

  bool is_feature(int64_t a, int64_t b) const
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

  static double face_min_angle(const V3& a, const V3& b, const V3& c)
  {
    return geom::min_angle_deg(a, b, c);
  }
  // Sine of the smallest angle: monotonic in the angle (which is at most 60 degrees), and
  // much cheaper than the angle itself.
  static double min_angle_sin(const V3& a, const V3& b, const V3& c)
  {
    const V3 ab = geom::sub(b, a), ac = geom::sub(c, a), bc = geom::sub(c, b);
    const double la = geom::dot(bc, bc), lb = geom::dot(ac, ac), lc = geom::dot(ab, ab);
    if (!(la > 0 && lb > 0 && lc > 0))
      return 0;
    const double area2 = geom::norm(geom::cross(ab, ac));
    const double big = la <= lb && la <= lc ? lb * lc : (lb <= la && lb <= lc ? la * lc : la * lb);
    return area2 / std::sqrt(big);
  }

  // Chooses direction and target of the collapse of edge (a, b); false if not allowed.
  bool plan(int64_t a, int64_t b, Candidate& c) const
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

  // Quadric optimum of a sheet collapse, volume-preserving if asked; falls back to the best
  // of the endpoints and the midpoint when the system is singular.
  V3 optimum(const Quadric& q, int64_t u, int64_t v) const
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

  void push(int64_t a, int64_t b)
  {
    Candidate c;
    if (plan(a, b, c))
      push_candidate(c);
  }

  // The distinct neighbours of v, sorted, in n (cleared first).
  void neighbours_into(int64_t v, std::vector<int64_t>& n) const
  {
    n.clear();
    for (int64_t f : vf[size_t(v)])
      for (int64_t w : faces[size_t(f)])
        if (w != v)
          n.push_back(w);
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }

  // ---- material wedges (surface_wedges.h) ------------------------------------------------
  // The edges of `tris` (vertex ids), each once.
  static void edges_of(
    const std::vector<std::array<int64_t, 3>>& tris, std::vector<std::array<int64_t, 2>>& edges)
  {
    edges.clear();
    for (const auto& t : tris)
      for (int i = 0; i < 3; ++i)
        edges.push_back({ std::min(t[size_t(i)], t[size_t((i + 1) % 3)]),
          std::max(t[size_t(i)], t[size_t((i + 1) % 3)]) });
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  }

  // The smallest wedge ratio (fan_wedge_ratio) over `edges` in the mesh after a tentative
  // change: the live faces holding each edge, less `gone` (faces removed or replaced), plus
  // those of `added` (vertex ids, labels `addedPairs`) holding it; points at at(id).
  template <class At>
  double wedge_ratio(const std::vector<std::array<int64_t, 2>>& edges,
    const std::vector<int64_t>& gone, const std::vector<std::array<int64_t, 3>>& added,
    const std::vector<std::pair<int32_t, int32_t>>& addedPairs, const At& at)
  {
    double r = std::numeric_limits<double>::infinity();
    std::vector<FanFace>& fan = scratchFan;
    auto push = [&](const std::array<int64_t, 3>& t, const std::pair<int32_t, int32_t>& pr,
                  int64_t x, int64_t y)
    {
      const V3 p0 = at(t[0]), p1 = at(t[1]), p2 = at(t[2]);
      const V3 n = geom::cross(geom::sub(p1, p0), geom::sub(p2, p0));
      const int64_t apex = t[0] != x && t[0] != y ? t[0] : t[1] != x && t[1] != y ? t[1] : t[2];
      const V3 q = at(apex);
      fan.push_back({ { q[0], q[1], q[2] }, { n[0], n[1], n[2] }, pr.first, pr.second });
    };
    for (const auto& e : edges)
    {
      const int64_t x = e[0], y = e[1];
      fan.clear();
      for (int64_t f : vf[size_t(x)])
      {
        if (!faceAlive[size_t(f)] || std::find(gone.begin(), gone.end(), f) != gone.end())
          continue;
        const auto& t = faces[size_t(f)];
        if (t[0] == y || t[1] == y || t[2] == y)
          push(t, pairs[size_t(f)], x, y);
      }
      for (size_t k = 0; k < added.size(); ++k)
      {
        const auto& t = added[k];
        const bool hx = t[0] == x || t[1] == x || t[2] == x;
        const bool hy = t[0] == y || t[1] == y || t[2] == y;
        if (hx && hy)
          push(t, addedPairs[k], x, y);
      }
      const V3 a = at(x), b = at(y);
      r = std::min(r, fan_wedge_ratio(a.data(), b.data(), fan.data(), int(fan.size()), P.wedge));
      if (r == 0)
        break;
    }
    return r;
  }

  // Whether a change may be made as far as wedges go: the new smallest ratio over the edges of
  // the `added` faces is at least 1 or no worse than the old one over the edges of the faces
  // it replaces (`gone`).
  template <class At>
  bool wedges_allow(const std::vector<int64_t>& gone,
    const std::vector<std::array<int64_t, 3>>& added,
    const std::vector<std::pair<int32_t, int32_t>>& addedPairs, const At& at)
  {
    std::vector<std::array<int64_t, 2>>& edges = scratchEdges;
    edges_of(added, edges);
    const double after = wedge_ratio(edges, gone, added, addedPairs, at);
    if (after >= 1.0)
      return true;
    std::vector<std::array<int64_t, 3>>& old = scratchOld;
    old.clear();
    for (int64_t f : gone)
      old.push_back(faces[size_t(f)]);
    edges_of(old, edges);
    static const std::vector<int64_t> none;
    static const std::vector<std::array<int64_t, 3>> noFaces;
    static const std::vector<std::pair<int32_t, int32_t>> noPairs;
    const double before =
      wedge_ratio(edges, none, noFaces, noPairs, [&](int64_t w) { return pos[size_t(w)]; });
    return after >= before;
  }

  bool try_collapse(const Candidate& c)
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

  // ---- intersection grid ----------------------------------------------------------------
  void build_grid()
  {
    frame0 = grid = make_frame(2.0 * medianEdge);
    fill_grid();
  }

  // (Re)fills the intersection grid with the alive faces.
  void fill_grid()
  {
    cells.assign(grid.count(), {});
    faceRange.resize(faces.size());
    for (size_t f = 0; f < faces.size(); ++f)
      if (faceAlive[f])
        grid_insert(int64_t(f));
    gridFaces = aliveFaces;
  }

  // After collapses: a coarser intersection grid once the faces have halved.
  void maybe_regrid()
  {
    if (!P.prevent_intersections || 2 * aliveFaces >= gridFaces)
      return;
    grid = make_frame(
      frame0.h * std::sqrt(double(faces.size()) / double(std::max<int64_t>(aliveFaces, 1))));
    fill_grid();
  }

  // A frame around the current points with cells of size h (or larger: at most 8 M cells and
  // a few per face).
  Frame make_frame(double h) const
  {
    Frame G;
    double hi[3] = { -1e300, -1e300, -1e300 };
    G.lo[0] = G.lo[1] = G.lo[2] = 1e300;
    // Over every point, removed ones included (they lie within the input's box).
    for (const V3& p : pos)
      for (int a = 0; a < 3; ++a)
      {
        G.lo[a] = std::min(G.lo[a], p[size_t(a)]);
        hi[a] = std::max(hi[a], p[size_t(a)]);
      }
    double extent = 0;
    for (int a = 0; a < 3; ++a)
      extent = std::max(extent, hi[a] - G.lo[a]);
    G.h = h;
    // Coincident points (found by fuzzing: a zero median edge made the cell size 0).
    if (!(G.h > 0) || !std::isfinite(G.h))
      G.h = extent > 0 ? extent / 16.0 : 1.0;
    for (;;)
    {
      double totalD = 1;
      for (int a = 0; a < 3; ++a)
        totalD *= std::floor((hi[a] - G.lo[a]) / G.h) + 1;
      const int64_t total = totalD < 9e18 ? int64_t(totalD) : std::numeric_limits<int64_t>::max();
      // Sparse surfaces (tiny components far apart) would otherwise allocate millions of
      // empty buckets.
      const int64_t cap =
        std::min<int64_t>(int64_t(1) << 23, std::max<int64_t>(4096, 4 * int64_t(faces.size())));
      if (total <= cap)
        break;
      G.h *= 1.5;
    }
    for (int a = 0; a < 3; ++a)
      G.n[a] = int64_t((hi[a] - G.lo[a]) / G.h) + 1;
    return G;
  }

  std::array<V3, 3> tri(int64_t f) const
  {
    const auto& t = faces[size_t(f)];
    return { pos[size_t(t[0])], pos[size_t(t[1])], pos[size_t(t[2])] };
  }

  // Face f with triangle t's bounding box, rounded outwards to floats.
  static GridEntry entry_of(int64_t f, const std::array<V3, 3>& t)
  {
    GridEntry e;
    e.f = f;
    for (int a = 0; a < 3; ++a)
    {
      const double lo = std::min({ t[0][size_t(a)], t[1][size_t(a)], t[2][size_t(a)] });
      const double hi = std::max({ t[0][size_t(a)], t[1][size_t(a)], t[2][size_t(a)] });
      e.lo[a] = float(lo);
      if (double(e.lo[a]) > lo)
        e.lo[a] = std::nextafter(e.lo[a], -std::numeric_limits<float>::infinity());
      e.hi[a] = float(hi);
      if (double(e.hi[a]) < hi)
        e.hi[a] = std::nextafter(e.hi[a], std::numeric_limits<float>::infinity());
    }
    return e;
  }

  void grid_insert(int64_t f)
  {
    const auto t = tri(f);
    const auto r = grid.range_of(t);
    faceRange[size_t(f)] = r;
    const GridEntry e = entry_of(f, t);
    for (int64_t z = r[4]; z <= r[5]; ++z)
      for (int64_t y = r[2]; y <= r[3]; ++y)
        for (int64_t x = r[0]; x <= r[1]; ++x)
          cells[grid.cell(x, y, z)].push_back(e);
  }

  // Whether one of the triangles `tris` (node ids `ids`) intersects a face of the grid other
  // than those in the `skipped` ranges of face ids (the faces the change replaces or that
  // share its nodes; marked as seen before the scan, so that it never loads their records).
  // The cells under the triangles' common bounding box are scanned once (the triangles of one
  // collapse, flip or move share a node and mostly the same cells), and each face met is
  // tested once against the triangles whose box it meets.
  template <class... Skipped>
  bool grid_hits(const std::vector<std::array<V3, 3>>& tris,
    const std::vector<std::array<int64_t, 3>>& ids, const Skipped&... skipped)
  {
    if (tris.empty())
      return false;
    if (++curStamp == 0)
    {
      std::fill(stamp.begin(), stamp.end(), 0);
      curStamp = 1;
    }
    auto mark = [&](const auto& faceIds)
    {
      for (int64_t f : faceIds)
        stamp[size_t(f)] = curStamp;
    };
    (mark(skipped), ...);
    const size_t n = tris.size();
    boxScratch.resize(n);
    double all[6] = { 1e300, -1e300, 1e300, -1e300, 1e300, -1e300 };
    for (size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a)
      {
        const auto& t = tris[i];
        boxScratch[i][size_t(2 * a)] =
          std::min({ t[0][size_t(a)], t[1][size_t(a)], t[2][size_t(a)] });
        boxScratch[i][size_t(2 * a + 1)] =
          std::max({ t[0][size_t(a)], t[1][size_t(a)], t[2][size_t(a)] });
        all[2 * a] = std::min(all[2 * a], boxScratch[i][size_t(2 * a)]);
        all[2 * a + 1] = std::max(all[2 * a + 1], boxScratch[i][size_t(2 * a + 1)]);
      }
    auto apart = [](const GridEntry& e, const double* b)
    {
      // Boxes apart: pair_intersects would say no.
      return double(e.hi[0]) < b[0] || double(e.lo[0]) > b[1] || double(e.hi[1]) < b[2] ||
             double(e.lo[1]) > b[3] || double(e.hi[2]) < b[4] || double(e.lo[2]) > b[5];
    };
    const auto r = grid.range_of(
      { V3{ all[0], all[2], all[4] }, V3{ all[1], all[3], all[5] }, V3{ all[0], all[2], all[4] } });
    for (int64_t z = r[4]; z <= r[5]; ++z)
      for (int64_t y = r[2]; y <= r[3]; ++y)
        for (int64_t x = r[0]; x <= r[1]; ++x)
          for (const GridEntry& e : cells[grid.cell(x, y, z)])
          {
            if (apart(e, all))
              continue;
            // An entry whose box meets the union of the new faces' boxes but none of them
            // cannot intersect: decided from the entry alone, before loading the face.
            bool near = false;
            for (size_t i = 0; i < n && !near; ++i)
              near = !apart(e, boxScratch[i].data());
            if (!near)
              continue;
            const int64_t g = e.f;
            if (stamp[size_t(g)] == curStamp)
              continue;
            stamp[size_t(g)] = curStamp;
            const auto tg = tri(g);
            for (size_t i = 0; i < n; ++i)
              if (!apart(e, boxScratch[i].data()) &&
                  pair_intersects(tris[i], ids[i], tg, faces[size_t(g)]))
                return true;
          }
    return false;
  }

  void grid_remove(int64_t f)
  {
    if (!P.prevent_intersections)
      return;
    const auto r = faceRange[size_t(f)];
    for (int64_t z = r[4]; z <= r[5]; ++z)
      for (int64_t y = r[2]; y <= r[3]; ++y)
        for (int64_t x = r[0]; x <= r[1]; ++x)
        {
          auto& c = cells[grid.cell(x, y, z)];
          c.erase(std::remove_if(c.begin(), c.end(), [f](const GridEntry& e) { return e.f == f; }),
            c.end());
        }
  }

  // Face f moved: its entry is rewritten in the cells of both its old and its new range,
  // dropped from the cells it left and added to those it reached (the order of a cell's
  // entries does not matter: grid_hits answers whether any face intersects).
  void grid_update(int64_t f)
  {
    if (!P.prevent_intersections)
      return;
    const auto t = tri(f);
    const auto rn = grid.range_of(t);
    const auto ro = faceRange[size_t(f)];
    const GridEntry e = entry_of(f, t);
    auto inside = [](const std::array<int64_t, 6>& r, int64_t x, int64_t y, int64_t z)
    { return x >= r[0] && x <= r[1] && y >= r[2] && y <= r[3] && z >= r[4] && z <= r[5]; };
    for (int64_t z = ro[4]; z <= ro[5]; ++z)
      for (int64_t y = ro[2]; y <= ro[3]; ++y)
        for (int64_t x = ro[0]; x <= ro[1]; ++x)
        {
          auto& c = cells[grid.cell(x, y, z)];
          auto it = std::find_if(c.begin(), c.end(), [f](const GridEntry& g) { return g.f == f; });
          if (it == c.end())
            continue;
          if (inside(rn, x, y, z))
            *it = e;
          else
          {
            *it = c.back();
            c.pop_back();
          }
        }
    for (int64_t z = rn[4]; z <= rn[5]; ++z)
      for (int64_t y = rn[2]; y <= rn[3]; ++y)
        for (int64_t x = rn[0]; x <= rn[1]; ++x)
          if (!inside(ro, x, y, z))
            cells[grid.cell(x, y, z)].push_back(e);
    faceRange[size_t(f)] = rn;
  }

  bool intersects(const std::vector<std::array<V3, 3>>& tris,
    const std::vector<std::array<int64_t, 3>>& ids, int64_t u, int64_t v)
  {
    // New faces against each other (they all share v).
    for (size_t i = 0; i < tris.size(); ++i)
      for (size_t j = i + 1; j < tris.size(); ++j)
        if (pair_intersects(tris[i], ids[i], tris[j], ids[j]))
          return true;
    // Against every other face near them, except those replaced or removed by this collapse
    // or among the new faces.
    return grid_hits(tris, ids, vf[size_t(u)], vf[size_t(v)]);
  }

  static bool pair_intersects(const std::array<V3, 3>& ta, const std::array<int64_t, 3>& ia,
    const std::array<V3, 3>& tb, const std::array<int64_t, 3>& ib)
  {
    for (int a = 0; a < 3; ++a)
    {
      const double a0 = std::min({ ta[0][size_t(a)], ta[1][size_t(a)], ta[2][size_t(a)] });
      const double a1 = std::max({ ta[0][size_t(a)], ta[1][size_t(a)], ta[2][size_t(a)] });
      const double b0 = std::min({ tb[0][size_t(a)], tb[1][size_t(a)], tb[2][size_t(a)] });
      const double b1 = std::max({ tb[0][size_t(a)], tb[1][size_t(a)], tb[2][size_t(a)] });
      if (a1 < b0 || b1 < a0)
        return false;
    }
    int sa[3], sb[3], ns = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (ia[size_t(i)] == ib[size_t(j)])
        {
          sa[ns] = i;
          sb[ns] = j;
          ++ns;
        }
    V3 A[3], B[3];
    int k = 0;
    for (int i = 0; i < ns; ++i)
      A[k++] = ta[size_t(sa[i])];
    for (int i = 0; i < 3; ++i)
      if (std::find(sa, sa + ns, i) == sa + ns)
        A[k++] = ta[size_t(i)];
    k = 0;
    for (int i = 0; i < ns; ++i)
      B[k++] = tb[size_t(sb[i])];
    for (int i = 0; i < 3; ++i)
      if (std::find(sb, sb + ns, i) == sb + ns)
        B[k++] = tb[size_t(i)];
    return geom::triangles_intersect(A, B, ns);
  }
};
} // namespace

SurfaceMesh decimate(
  const SurfaceMesh& s, const DecimateParams& p, DecimateReport* report, const ProgressFn& progress)
{
  ProgressRange prog(progress);
  if (s.verts_per_face != 3)
    throw InvalidInputError("decimation needs a triangle surface");
  if (s.materials.size() != size_t(2 * s.face_count()))
    throw InvalidInputError("the surface needs two material labels per face (`Materials`)");
  // Faces, vertex-face lists, quadrics, heap, reference copy and grids: ~400 bytes per face.
  check_memory("decimating " + std::to_string(s.face_count()) + " triangles",
    400.0 * double(s.face_count()) + 200.0 * double(s.point_count()));
  if (!(p.target_reduction >= 0 && p.target_reduction < 1))
    throw InvalidInputError("target reduction must be in [0, 1)");
  if (p.min_angle < 0 || p.min_angle >= 60)
    throw InvalidInputError("minimum angle must be in [0, 60) degrees");
  if (!(p.finish_angle >= 0 && p.finish_angle < 60))
    throw InvalidInputError("finish angle must be in [0, 60) degrees");
  if (!(p.max_edge >= 0) || (p.max_edge > 0 && p.max_edge < 1))
    throw InvalidInputError(
      "maximum edge must be 0 (no bound) or at least 1 (x the median input edge)");
  if (!(p.thickness_factor == 0 || (p.thickness_factor >= 0.5 && p.thickness_factor <= 1e6)))
    throw InvalidInputError("the thickness factor must be 0 (off) or in [0.5, 1e6]");
  if (!(p.max_normal_change > 0 && p.max_normal_change <= 180))
    throw InvalidInputError("maximum normal change must be in (0, 180] degrees");
  for (int64_t id : s.faces)
    if (id < 0 || id >= s.point_count())
      throw InvalidInputError("a face uses point id " + std::to_string(id) + ", out of range");
  // The candidate heap stores point ids in 32 bits (such a surface needs > 800 GB here anyway).
  if (s.point_count() >= int64_t(std::numeric_limits<uint32_t>::max()))
    throw InvalidInputError("decimation takes at most 4294967294 points");
  for (int64_t id : p.pinned)
    if (id < 0 || id >= s.point_count())
      throw InvalidInputError("pinned point id " + std::to_string(id) + " is out of range");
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
  std::vector<std::vector<int64_t>> inputRing;
  DecimateParams q = p;
  const int64_t target = int64_t(std::ceil(double(s.face_count()) * (1.0 - p.target_reduction)));
  std::unique_ptr<Decimator> dp;
  SurfaceMesh out;
  bool outClean = !p.prevent_intersections;
  int64_t redone = 0;
  for (int attempt = 0;; ++attempt)
  {
    r = DecimateReport();
    r.input_faces = s.face_count();
    dp = std::make_unique<Decimator>(s, q, r);
    Decimator& d = *dp;
    prog(0.1);
    d.run(target, ProgressRange(prog.sub(0.1, 0.9)));
    if (p.flip_edges)
      r.flips = d.improve_by_flips(8);
    r.small_angle_faces = d.remove_small_angles(6, p.min_angle);
    if (p.relax_iterations > 0)
    {
      r.relaxed_moves = d.relax(p.relax_iterations);
      r.small_angle_faces = d.remove_small_angles(3, p.min_angle);
    }
    out = d.result();
    if (!p.prevent_intersections)
      break;
    const auto hits = find_intersections(out);
    outClean = hits.empty();
    if (outClean || attempt == 3)
      break;
    if (inputRing.empty())
    {
      inputRing.resize(size_t(s.point_count()));
      for (int64_t f = 0; f < s.face_count(); ++f)
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            inputRing[size_t(s.faces[size_t(3 * f + i)])].push_back(s.faces[size_t(3 * f + j)]);
    }
    const std::vector<int64_t> src = d.result_sources();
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
  Decimator& d = *dp;
  if (p.finish_angle > p.min_angle)
  {
    d.remove_small_angles(3, p.finish_angle, true);
    if (p.relax_iterations > 0)
      r.relaxed_moves += d.relax(1);
    r.valence3_removed = d.remove_valence3();
    SurfaceMesh finished = d.result();
    // The finish is optional, so it too is checked as a whole and dropped when it made the
    // surface touch itself.
    const bool keep = !p.prevent_intersections || find_intersections(finished).empty() || !outClean;
    if (keep)
    {
      out = std::move(finished);
      r.small_angle_faces = d.count_small_angles(p.min_angle);
    }
    else
      r.finish_dropped = true;
  }
  r.output_faces = out.face_count();
  prog(1.0);
  return out;
}
} // namespace biomesh
