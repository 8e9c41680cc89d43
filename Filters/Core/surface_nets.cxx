#include "surface_nets.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <string>

#include "errors.h"
#include "fair.h"
#include "memory_budget.h"
#include "parallel.h"
#include "stair_step_surface.h"
#include "surface_check.h"
#include "surface_features.h"

namespace biomesh
{
namespace
{
// Smallest angle (radians) of triangle abc, and its unnormalised normal.
double min_angle(const double* a, const double* b, const double* c, double n[3])
{
  const double* p[3] = { a, b, c };
  double best = M_PI;
  for (int i = 0; i < 3; ++i)
  {
    const double* o = p[i];
    const double* u = p[(i + 1) % 3];
    const double* v = p[(i + 2) % 3];
    const double e1[3] = { u[0] - o[0], u[1] - o[1], u[2] - o[2] };
    const double e2[3] = { v[0] - o[0], v[1] - o[1], v[2] - o[2] };
    const double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2],
                 cz = e1[0] * e2[1] - e1[1] * e2[0];
    const double s = std::sqrt(cx * cx + cy * cy + cz * cz);
    const double d = e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2];
    best = std::min(best, std::atan2(s, d));
    if (i == 0)
    {
      n[0] = cx;
      n[1] = cy;
      n[2] = cz;
    }
  }
  return best;
}

// Score of splitting quad (a,b,c,d) into (a,b,c)+(a,c,d): the smaller minimum angle, with a
// fold (normals more than 90 degrees apart) counting as worst.
double split_score(const double* a, const double* b, const double* c, const double* d)
{
  double n1[3], n2[3];
  const double m = std::min(min_angle(a, b, c, n1), min_angle(a, c, d, n2));
  const double dot = n1[0] * n2[0] + n1[1] * n2[1] + n1[2] * n2[2];
  return dot > 0 ? m : m - M_PI;
}
} // namespace

SurfaceMesh triangulate_quads(const SurfaceMesh& q)
{
  if (q.verts_per_face != 4)
    throw InvalidInputError("triangulate_quads needs a quad surface");
  const int64_t nq = q.face_count();
  SurfaceMesh t;
  t.points = q.points;
  t.verts_per_face = 3;
  t.faces.resize(size_t(6 * nq));
  t.materials.resize(size_t(4 * nq));
  const bool hasMaterials = q.materials.size() == size_t(2 * nq);
  parallel_for(nq, 16384,
    [&](int64_t b, int64_t e)
    {
      for (int64_t f = b; f < e; ++f)
      {
        const int64_t* v = q.faces.data() + 4 * f;
        const double* P[4];
        for (int i = 0; i < 4; ++i)
          P[i] = q.points.data() + 3 * v[i];
        const double s02 = split_score(P[0], P[1], P[2], P[3]);
        const double s13 = split_score(P[1], P[2], P[3], P[0]);
        const int r = s13 > s02 + 1e-12 ? 1 : 0; // rotate the quad by r before splitting 0-2
        int64_t* o = t.faces.data() + 6 * f;
        o[0] = v[r];
        o[1] = v[(r + 1) % 4];
        o[2] = v[(r + 2) % 4];
        o[3] = v[r];
        o[4] = v[(r + 2) % 4];
        o[5] = v[(r + 3) % 4];
        for (int k = 0; k < 2; ++k)
        {
          t.materials[size_t(4 * f + 2 * k)] = hasMaterials ? q.materials[size_t(2 * f)] : 0;
          t.materials[size_t(4 * f + 2 * k + 1)] =
            hasMaterials ? q.materials[size_t(2 * f + 1)] : 0;
        }
      }
    });
  return t;
}

SurfaceMesh surface_nets(const LabelVolume& volume, const SurfaceNetsParams& p,
  SurfaceNetsReport* report, const ProgressFn& progress)
{
  p.validate();
  if (p.iterations < 0 || p.iterations > 100000)
    throw InvalidInputError(
      "surface nets: iterations must be in [0, 100000], not " + std::to_string(p.iterations));
  if (!(p.relaxation > 0 && p.relaxation <= 1))
    throw InvalidInputError("surface nets: the relaxation factor must be in (0, 1]");
  if (!(p.constraint >= 0 && p.constraint <= 0.5))
    throw InvalidInputError(
      "surface nets: the constraint must be in [0, 0.5] voxels (a vertex stays in its cell)");
  if (p.resample < 1)
    throw InvalidInputError("surface nets: the resample factor must be at least 1");
  const ProgressRange prog(progress);
  SurfaceNetsReport R;
  auto t0 = std::chrono::steady_clock::now();

  StairStepParams sp;
  sp.background = p.background;
  sp.keep = p.keep;
  sp.resample = p.resample;
  sp.triangles = false;
  sp.square_faces = SquareFaces::Off; // the nets' cells are the voxels
  SurfaceMesh q = stair_step_surface(volume, sp, prog.sub(0.0, 0.25));
  R.seconds_extract = seconds_since(t0);
  const int64_t nv = q.point_count();
  const int64_t nq = q.face_count();
  if (nq == 0)
  {
    SurfaceMesh empty;
    empty.verts_per_face = p.triangles ? 3 : 4;
    if (report)
      *report = R;
    return empty;
  }
  t0 = std::chrono::steady_clock::now();
  // Classification (a triangulated copy), neighbour lists, three position buffers, the
  // triangulated output and the intersection guard: ~450 bytes per quad.
  check_memory("surface nets on " + std::to_string(nq) + " voxel faces", 450.0 * double(nq));

  // Vertex classes from a fixed triangulation (its diagonals are never feature edges).
  SurfaceFeatures F;
  {
    SurfaceMesh t;
    t.points = q.points;
    t.verts_per_face = 3;
    t.faces.resize(size_t(6 * nq));
    t.materials.resize(size_t(4 * nq));
    for (int64_t f = 0; f < nq; ++f)
    {
      const int64_t* v = q.faces.data() + 4 * f;
      const int64_t tri[6] = { v[0], v[1], v[2], v[0], v[2], v[3] };
      std::copy(tri, tri + 6, t.faces.begin() + 6 * f);
      for (int k = 0; k < 4; ++k)
        t.materials[size_t(4 * f + k)] = q.materials[size_t(2 * f + k % 2)];
    }
    F = classify_surface(t);
  }
  prog(0.35);
  // Neighbours along quad edges (the links of the net; diagonals excluded).
  std::vector<int64_t> off(size_t(nv) + 1, 0), nbr;
  {
    std::vector<std::array<int64_t, 2>> e;
    e.reserve(size_t(4 * nq));
    for (int64_t f = 0; f < nq; ++f)
      for (int i = 0; i < 4; ++i)
      {
        const int64_t a = q.faces[size_t(4 * f + i)], b = q.faces[size_t(4 * f + (i + 1) % 4)];
        e.push_back({ std::min(a, b), std::max(a, b) });
      }
    std::sort(e.begin(), e.end());
    e.erase(std::unique(e.begin(), e.end()), e.end());
    for (const auto& x : e)
    {
      ++off[size_t(x[0] + 1)];
      ++off[size_t(x[1] + 1)];
    }
    for (int64_t v = 0; v < nv; ++v)
      off[size_t(v + 1)] += off[size_t(v)];
    nbr.resize(size_t(off.back()));
    std::vector<int64_t> fill(off.begin(), off.end() - 1);
    for (const auto& x : e)
    {
      nbr[size_t(fill[size_t(x[0])]++)] = x[1];
      nbr[size_t(fill[size_t(x[1])]++)] = x[0];
    }
  }
  for (int64_t v = 0; v < nv; ++v)
  {
    switch (F.kind[size_t(v)])
    {
      case VertexKind::Sheet:
        ++R.sheet_vertices;
        break;
      case VertexKind::Curve:
        ++R.curve_vertices;
        break;
      default:
        ++R.corners;
    }
  }

  // Relaxation: Jacobi sweeps, each vertex clamped to its box around its voxel corner.
  const std::vector<double> origin = q.points;
  std::array<double, 3> half{};
  for (int a = 0; a < 3; ++a)
    half[size_t(a)] = p.constraint * volume.spacing[size_t(a)] * double(p.resample);
  std::vector<double> cur = q.points, next(cur.size());
  const double mu = taubin_mu(p.relaxation, 0.1);
  auto step = [&](double factor)
  {
    parallel_for(nv, 8192,
      [&](int64_t b, int64_t e)
      {
        for (int64_t v = b; v < e; ++v)
        {
          const double* x = cur.data() + 3 * v;
          double* y = next.data() + 3 * v;
          double avg[3] = { 0, 0, 0 };
          int n = 0;
          const VertexKind k = F.kind[size_t(v)];
          if (k == VertexKind::Sheet)
          {
            for (int64_t j = off[size_t(v)]; j < off[size_t(v + 1)]; ++j)
            {
              const double* o = cur.data() + 3 * nbr[size_t(j)];
              avg[0] += o[0];
              avg[1] += o[1];
              avg[2] += o[2];
              ++n;
            }
          }
          else if (k == VertexKind::Curve && p.smooth_curves)
          {
            for (int64_t c : F.curve_neighbours[size_t(v)])
            {
              const double* o = cur.data() + 3 * c;
              avg[0] += o[0];
              avg[1] += o[1];
              avg[2] += o[2];
              ++n;
            }
          }
          for (int a = 0; a < 3; ++a)
          {
            double t = x[a];
            if (n > 0)
              t += factor * (avg[a] / n - x[a]);
            const double c = origin[size_t(3 * v + a)];
            y[a] = std::clamp(t, c - half[size_t(a)], c + half[size_t(a)]);
          }
        }
      });
    cur.swap(next);
  };
  for (int it = 0; it < p.iterations; ++it)
  {
    step(p.relaxation);
    if (p.taubin)
      step(mu);
    prog(0.35 + 0.4 * double(it + 1) / double(p.iterations));
  }
  q.points = cur;
  R.seconds_relax = seconds_since(t0);
  if (!p.triangles)
  {
    R.vertices = nv;
    R.faces = nq;
    if (report)
      *report = R;
    prog(1.0);
    return q;
  }

  t0 = std::chrono::steady_clock::now();
  SurfaceMesh out = triangulate_quads(q);
  R.seconds_triangulate = seconds_since(t0);
  prog(0.8);

  t0 = std::chrono::steady_clock::now();
  if (p.prevent_intersections && p.iterations > 0)
  {
    // The stair-step positions (any diagonals) are intersection free; undo the relaxation of
    // the vertices of intersecting triangles, one ring wider each round, until none are left.
    SurfaceMesh stairs = out;
    stairs.points = origin;
    // Triangles of the quads around a vertex (both triangles of each quad, whatever diagonal).
    auto faces_around = [&](const std::vector<int64_t>& verts)
    {
      std::vector<int64_t> q;
      for (int64_t v : verts)
        for (int64_t k = F.vertex_face_offsets[size_t(v)]; k < F.vertex_face_offsets[size_t(v + 1)];
             ++k)
        {
          const int64_t quad = F.vertex_faces[size_t(k)] / 2;
          q.push_back(2 * quad);
          q.push_back(2 * quad + 1);
        }
      std::sort(q.begin(), q.end());
      q.erase(std::unique(q.begin(), q.end()), q.end());
      return q;
    };
    std::vector<uint8_t> reverted(size_t(nv), 0);
    std::vector<int64_t> query; // empty: every face (first round)
    for (int round = 0;; ++round)
    {
      auto hits = find_intersections(out, query);
      if (!hits.empty())
      {
        // Pairs that touch already at the stair-step positions (non-manifold contacts the
        // predicates count) are not made by the relaxation: leave them.
        std::vector<int64_t> hq;
        for (const auto& h : hits)
        {
          hq.push_back(h.first);
          hq.push_back(h.second);
        }
        std::sort(hq.begin(), hq.end());
        hq.erase(std::unique(hq.begin(), hq.end()), hq.end());
        auto before = find_intersections(stairs, hq);
        for (auto& pr : before)
          if (pr.first > pr.second)
            std::swap(pr.first, pr.second);
        std::sort(before.begin(), before.end());
        hits.erase(std::remove_if(hits.begin(), hits.end(),
                     [&](std::pair<int64_t, int64_t> h)
                     {
                       if (h.first > h.second)
                         std::swap(h.first, h.second);
                       return std::binary_search(before.begin(), before.end(), h);
                     }),
          hits.end());
      }
      if (hits.empty())
        break;
      R.reverted_rounds = round + 1;
      if (round >= 32)
      {
        out.points = origin; // cannot happen unless the predicates disagree; be safe
        std::fill(reverted.begin(), reverted.end(), uint8_t(1));
        break;
      }
      std::vector<int64_t> verts;
      for (const auto& h : hits)
        for (int64_t f : { h.first, h.second })
          for (int i = 0; i < 3; ++i)
            verts.push_back(out.faces[size_t(3 * f + i)]);
      std::sort(verts.begin(), verts.end());
      verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
      for (int ring = 0; ring < round; ++ring)
      {
        const size_t n0 = verts.size();
        for (size_t i = 0; i < n0; ++i)
          for (int64_t j = off[size_t(verts[i])]; j < off[size_t(verts[i] + 1)]; ++j)
            verts.push_back(nbr[size_t(j)]);
        std::sort(verts.begin(), verts.end());
        verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
      }
      for (int64_t v : verts)
      {
        std::copy(origin.begin() + 3 * v, origin.begin() + 3 * v + 3, out.points.begin() + 3 * v);
        reverted[size_t(v)] = 1;
      }
      // Only faces that moved can make new intersections.
      query = faces_around(verts);
    }
    R.reverted_vertices = int64_t(std::count(reverted.begin(), reverted.end(), uint8_t(1)));
  }
  R.seconds_check = seconds_since(t0);
  R.vertices = nv;
  R.faces = out.face_count();
  if (report)
    *report = R;
  prog(1.0);
  return out;
}
} // namespace biomesh
