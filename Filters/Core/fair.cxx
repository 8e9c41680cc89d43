#include "fair.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include <Eigen/Dense>

#include "errors.h"
#include "memory_budget.h"
#include "parallel.h"
#include "surface_check.h"
#include "surface_features.h"
#include "surface_topology.h"
#include "triangle_geometry.h"
#include "union_find.h"

namespace biomesh
{
double taubin_mu(double lambda, double pass_band)
{
  return 1.0 / (pass_band - 1.0 / lambda);
}

namespace
{
double cot(const double* a, const double* b, const double* c)
{
  // Cotangent of the angle at a in triangle abc.
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double d = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  const double cx = u[1] * v[2] - u[2] * v[1], cy = u[2] * v[0] - u[0] * v[2],
               cz = u[0] * v[1] - u[1] * v[0];
  const double s = std::sqrt(cx * cx + cy * cy + cz * cz);
  return s > 0 ? d / s : 0.0;
}
// A triangle whose three vertices all lie on curves and that has two feature edges is an
// "ear" of the curve: smoothing the curve pulls its middle vertex onto the third edge (the
// chord) and folds the triangle over its neighbour. Flipping the chord into the neighbouring
// triangle of the same sheet removes the ear. Returns the number of flips.
int64_t flip_ears(SurfaceMesh& s)
{
  int64_t flips = 0;
  for (int round = 0; round < 3; ++round)
  {
    const SurfaceFeatures F = classify_surface(s);
    std::vector<char> used(size_t(s.face_count()), 0);
    int64_t done = 0;
    for (int64_t f = 0; f < s.face_count(); ++f)
    {
      if (used[size_t(f)])
        continue;
      int64_t* t = s.faces.data() + 3 * f;
      int features = 0, chordSlot = -1;
      bool allOnCurves = true;
      for (int i = 0; i < 3; ++i)
      {
        allOnCurves &= F.kind[size_t(t[i])] != VertexKind::Sheet;
        const int64_t e = F.find_edge(t[i], t[(i + 1) % 3]);
        if (F.edge_is_feature[size_t(e)])
          ++features;
        else
          chordSlot = i;
      }
      if (!allOnCurves || features != 2 || chordSlot < 0)
        continue;
      const int64_t a = t[chordSlot], b = t[(chordSlot + 1) % 3], apex = t[(chordSlot + 2) % 3];
      const int64_t e = F.find_edge(a, b);
      const int64_t o0 = F.edge_face_offsets[size_t(e)];
      const int64_t g =
        F.edge_faces[size_t(o0)] == f ? F.edge_faces[size_t(o0 + 1)] : F.edge_faces[size_t(o0)];
      if (used[size_t(g)])
        continue;
      int64_t* u = s.faces.data() + 3 * g;
      int64_t w = -1;
      for (int i = 0; i < 3; ++i)
        if (u[i] != a && u[i] != b)
          w = u[i];
      if (w < 0 || F.kind[size_t(w)] != VertexKind::Sheet || F.find_edge(apex, w) >= 0)
        continue;
      // The quad a-w-b-apex must be convex for the new diagonal apex-w to keep orientations.
      auto P = [&](int64_t id) { return s.points.data() + 3 * id; };
      auto normal = [&](int64_t p, int64_t q, int64_t r, double* n)
      {
        const double *x = P(p), *y = P(q), *z = P(r);
        const double d1[3] = { y[0] - x[0], y[1] - x[1], y[2] - x[2] };
        const double d2[3] = { z[0] - x[0], z[1] - x[1], z[2] - x[2] };
        n[0] = d1[1] * d2[2] - d1[2] * d2[1];
        n[1] = d1[2] * d2[0] - d1[0] * d2[2];
        n[2] = d1[0] * d2[1] - d1[1] * d2[0];
      };
      // f = (a, b, apex) in its orientation; new faces (apex, a, w) and (apex, w, b).
      double n0[3], n1[3], n2[3];
      normal(a, b, apex, n0);
      normal(apex, a, w, n1);
      normal(apex, w, b, n2);
      const double d1 = n0[0] * n1[0] + n0[1] * n1[1] + n0[2] * n1[2];
      const double d2 = n0[0] * n2[0] + n0[1] * n2[1] + n0[2] * n2[2];
      if (!(d1 > 0 && d2 > 0))
        continue;
      t[0] = apex;
      t[1] = a;
      t[2] = w;
      u[0] = apex;
      u[1] = w;
      u[2] = b;
      used[size_t(f)] = used[size_t(g)] = 1;
      ++done;
    }
    flips += done;
    if (!done)
      break;
  }
  return flips;
}
// Intersecting pairs among `query` (all faces if empty) that the input did not have already
// (both faces marked in `preexisting`).
std::vector<std::pair<int64_t, int64_t>> new_intersections(
  const SurfaceMesh& s, const std::vector<int64_t>& query, const std::vector<char>& preexisting)
{
  auto hits = find_intersections(s, query);
  hits.erase(std::remove_if(hits.begin(), hits.end(),
               [&](const std::pair<int64_t, int64_t>& h)
               { return preexisting[size_t(h.first)] && preexisting[size_t(h.second)]; }),
    hits.end());
  return hits;
}

// Vertices whose Taubin moves were undone are back on the stair steps: right-angled edges that
// decimation and TetGen keep (on the 128^3 torso, single-voxel notches of the outer surface,
// where the negative Taubin step overshoots into a fold; the worst tets of the decimated route
// stood on them). They are smoothed again with the plain umbrella operator, which only
// averages (no overshoot), the rest of the surface held: 10 Jacobi steps of 0.5, then the
// vertices of faces that intersect go back to the stair step for good, and the steps are
// redone, up to 4 rounds; if intersections remain, all of them go back. Returns how many
// vertices kept a smoothed place.
// Closed components of one material pair with no junction curve or corner ("bubbles", e.g. a
// stray voxel of one label inside another) that the fairing shrank to less than half their
// volume get their input positions back, and the number of them is returned. Taubin's filter
// removes shapes smaller than its pass band: an isolated voxel's cube ended as a flat speck
// (the liver phantom's seven stray voxels, 6.72 mm^3, kept 5e-7 mm^3 and became seven flat
// tets). The stair-step cube keeps the label's volume and meshes into proper tets.
//
// With `original` (labels that are copies of one material, FairParams::original_label) the
// faces between two copies of a material (seams) are left out, pairs are those of the
// materials copied, and a vertex counts as a sheet vertex when its other faces have one pair.
int64_t keep_small_bubbles(const SurfaceMesh& in, const SurfaceFeatures& F, SurfaceMesh& out,
  const std::function<int32_t(int32_t)>& original)
{
  const int64_t nv = in.point_count(), nf = in.face_count();
  auto pair_of = [&](int64_t f)
  {
    int32_t a = in.materials[size_t(2 * f)], b = in.materials[size_t(2 * f + 1)];
    if (original)
    {
      a = original(a);
      b = original(b);
    }
    return std::make_pair(std::min(a, b), std::max(a, b));
  };
  // The sign that orients a face from the smaller copied material to the larger.
  auto sign_of = [&](int64_t f)
  {
    if (!original)
      return 1.0;
    return original(in.materials[size_t(2 * f)]) < original(in.materials[size_t(2 * f + 1)]) ? 1.0
                                                                                             : -1.0;
  };
  auto seam = [&](int64_t f)
  {
    const auto pr = pair_of(f);
    return original && pr.first == pr.second;
  };
  // Sheet vertices: one pair around them (seams aside).
  std::vector<char> sheet(size_t(nv), 0);
  for (int64_t v = 0; v < nv; ++v)
  {
    if (F.kind[size_t(v)] == VertexKind::Sheet || !original)
    {
      sheet[size_t(v)] = F.kind[size_t(v)] == VertexKind::Sheet;
      continue;
    }
    bool one = true, any = false;
    std::pair<int32_t, int32_t> pr{ 0, 0 };
    for (int64_t k = F.vertex_face_offsets[size_t(v)]; k < F.vertex_face_offsets[size_t(v + 1)];
         ++k)
    {
      const int64_t f = F.vertex_faces[size_t(k)];
      if (seam(f))
        continue;
      if (!any)
        pr = pair_of(f);
      one &= pair_of(f) == pr;
      any = true;
    }
    sheet[size_t(v)] = one && any;
  }
  // Components by union-find over the faces' vertices (each set's root its smallest vertex).
  UnionFind components(nv);
  auto find = [&](int64_t x) { return components.find(x); };
  for (int64_t f = 0; f < nf; ++f)
  {
    if (seam(f))
      continue;
    const int64_t* t = in.faces.data() + 3 * f;
    for (int i = 1; i < 3; ++i)
      components.unite(t[0], t[i]);
  }
  struct Comp
  {
    bool bubble = true;
    int32_t m0 = 0, m1 = 0;
    bool seen = false;
    double before = 0, after = 0;
  };
  std::vector<Comp> comp(static_cast<size_t>(nv));
  auto vol6 = [](const double* a, const double* b, const double* c)
  {
    return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
           a[2] * (b[0] * c[1] - b[1] * c[0]);
  };
  for (int64_t f = 0; f < nf; ++f)
  {
    if (seam(f))
      continue;
    const int64_t* t = in.faces.data() + 3 * f;
    Comp& c = comp[size_t(find(t[0]))];
    const auto pr = pair_of(f);
    if (!c.seen)
    {
      c.seen = true;
      c.m0 = pr.first;
      c.m1 = pr.second;
    }
    if (pr.first != c.m0 || pr.second != c.m1)
      c.bubble = false;
    for (int i = 0; i < 3; ++i)
      if (!sheet[size_t(t[i])])
        c.bubble = false;
    const double s = sign_of(f);
    c.before += s * vol6(in.points.data() + 3 * t[0], in.points.data() + 3 * t[1],
                      in.points.data() + 3 * t[2]);
    c.after += s * vol6(out.points.data() + 3 * t[0], out.points.data() + 3 * t[1],
                     out.points.data() + 3 * t[2]);
  }
  std::vector<char> restore(static_cast<size_t>(nv), 0);
  int64_t kept = 0;
  for (int64_t v = 0; v < nv; ++v)
  {
    Comp& c = comp[size_t(v)];
    if (!c.seen || !c.bubble)
      continue;
    // Sheet edges are used in opposite directions by their two faces, so a bubble is closed and
    // its signed volume is the enclosed volume (up to the orientation's sign).
    if (std::abs(c.after) < 0.5 * std::abs(c.before))
    {
      restore[size_t(v)] = 1;
      ++kept;
    }
  }
  if (kept)
    for (int64_t v = 0; v < nv; ++v)
      if (restore[size_t(find(v))])
        std::copy(
          in.points.begin() + 3 * v, in.points.begin() + 3 * v + 3, out.points.begin() + 3 * v);
  return kept;
}

// The material wedges of `out` while its vertices are put back or smoothed again: every edge's
// ratio (fan_wedge_ratio) is computed once, then only at the edges of faces around the vertices
// that moved. An edge counts as thin when its ratio is below 1 and below the input's there
// (`inPoints`: what the input already had is not the fairing's doing).
class WedgeWatch
{
public:
  WedgeWatch(const SurfaceMesh& out, const double* inPoints, const SurfaceFeatures& F,
    const WedgeFloor& floor, double minChord, double minFeatureFaceDeg)
    : Fans(F.edges, F.edge_face_offsets, F.edge_faces)
    , Out(out)
    , In(inPoints)
    , F(F)
    , Floor(floor)
  {
    // Faces between feature vertices only, with the floor of their smallest angle (the input's
    // own smallest angle, where that is smaller, is not the fairing's doing).
    if (minFeatureFaceDeg > 0)
      for (int64_t f = 0; f < out.face_count(); ++f)
      {
        const int64_t* t = out.faces.data() + 3 * f;
        if (F.kind[size_t(t[0])] == VertexKind::Sheet ||
            F.kind[size_t(t[1])] == VertexKind::Sheet || F.kind[size_t(t[2])] == VertexKind::Sheet)
          continue;
        FeatureFaces.push_back(f);
        FeatureFaceDeg.push_back(std::min(minFeatureFaceDeg, min_angle_deg(inPoints, t)));
      }
    // Chords: sheet edges between two feature vertices (a narrow strip of sheet between two
    // junction curves, a curve's end at a corner). Decimation cannot remove them (they would
    // merge two curves), so fairing must not squeeze them: on the real liver two 0|127|255
    // curves along the vessel's exit came within 3e-4 voxel of each other, and the needles
    // between them were the mesh's worst tets (0.05 degrees).
    for (int64_t e = 0; e < int64_t(F.edges.size()); ++e)
    {
      const int64_t a = F.edges[size_t(e)][0], b = F.edges[size_t(e)][1];
      if (F.edge_is_feature[size_t(e)] || F.kind[size_t(a)] == VertexKind::Sheet ||
          F.kind[size_t(b)] == VertexKind::Sheet)
        continue;
      double l2 = 0;
      for (int k = 0; k < 3; ++k)
      {
        const double d = inPoints[3 * a + k] - inPoints[3 * b + k];
        l2 += d * d;
      }
      Chords.push_back({ a, b });
      ChordMin2.push_back(minChord * minChord * l2);
    }
    Ratio = Fans.ratios(out, out.points.data(), floor);
    InRatio.assign(Ratio.size(), std::numeric_limits<double>::quiet_NaN());
    FaceEdges.assign(size_t(3 * out.face_count()), -1);
    std::vector<int> used(size_t(out.face_count()), 0);
    for (int64_t e = 0; e < Fans.edge_count(); ++e)
      for (const int64_t* f = Fans.faces_begin(e); f != Fans.faces_end(e); ++f)
        FaceEdges[size_t(3 * *f + used[size_t(*f)]++)] = e;
  }

  // The vertices in `moved` changed place: their faces' edges are measured again.
  void moved(const std::vector<int64_t>& verts)
  {
    std::vector<int64_t> edges;
    for (int64_t v : verts)
      for (int64_t k = F.vertex_face_offsets[size_t(v)]; k < F.vertex_face_offsets[size_t(v + 1)];
           ++k)
        for (int i = 0; i < 3; ++i)
          edges.push_back(FaceEdges[size_t(3 * F.vertex_faces[size_t(k)] + i)]);
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    for (int64_t e : edges)
      if (e >= 0)
        Ratio[size_t(e)] = Fans.ratio(e, Out, Out.points.data(), Floor);
  }

  // Faces at thin edges (sorted, unique); `edges` gets how many edges are thin.
  std::vector<int64_t> thin_faces(int64_t* edges = nullptr)
  {
    std::vector<int64_t> faces;
    int64_t n = 0;
    for (int64_t e = 0; e < Fans.edge_count(); ++e)
    {
      if (!(Ratio[size_t(e)] < 1.0))
        continue;
      double& in = InRatio[size_t(e)];
      if (std::isnan(in))
        in = Fans.ratio(e, Out, In, Floor);
      if (Ratio[size_t(e)] < in)
      {
        ++n;
        faces.insert(faces.end(), Fans.faces_begin(e), Fans.faces_end(e));
      }
    }
    if (edges)
      *edges = n;
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    return faces;
  }

  // The smallest angle of triangle t of the points pts, degrees (0 when degenerate).
  static double min_angle_deg(const double* pts, const int64_t* t)
  {
    auto at = [&](int i) {
      return geom::V3{ pts[3 * t[i]], pts[3 * t[i] + 1], pts[3 * t[i] + 2] };
    };
    return geom::min_angle_deg(at(0), at(1), at(2));
  }

  // Vertices of the feature faces that the smoothing made flatter than their floor.
  std::vector<int64_t> flat_feature_face_vertices() const
  {
    std::vector<int64_t> v;
    for (size_t i = 0; i < FeatureFaces.size(); ++i)
    {
      const int64_t* t = Out.faces.data() + 3 * FeatureFaces[i];
      if (min_angle_deg(Out.points.data(), t) < FeatureFaceDeg[i])
        v.insert(v.end(), { t[0], t[1], t[2] });
    }
    return v;
  }

  // Endpoints of chords shorter than the minimum fraction of their input length.
  std::vector<int64_t> short_chord_vertices() const
  {
    std::vector<int64_t> v;
    for (size_t c = 0; c < Chords.size(); ++c)
    {
      const int64_t a = Chords[c][0], b = Chords[c][1];
      double l2 = 0;
      for (int k = 0; k < 3; ++k)
      {
        const double d = Out.points[size_t(3 * a + k)] - Out.points[size_t(3 * b + k)];
        l2 += d * d;
      }
      if (l2 < ChordMin2[c])
        v.insert(v.end(), { a, b });
    }
    return v;
  }

private:
  EdgeFans Fans;
  std::vector<int64_t> FeatureFaces;
  std::vector<double> FeatureFaceDeg;
  std::vector<std::array<int64_t, 2>> Chords;
  std::vector<double> ChordMin2;
  const SurfaceMesh& Out;
  const double* In;
  const SurfaceFeatures& F;
  WedgeFloor Floor;
  std::vector<double> Ratio, InRatio;
  std::vector<int64_t> FaceEdges;
};

int64_t resmooth_reverted(const SurfaceMesh& in, const SurfaceFeatures& F,
  const std::vector<uint8_t>& movable, const std::vector<uint8_t>& reverted,
  const std::vector<char>& preexisting, WedgeWatch& wedges, SurfaceMesh& out)
{
  std::vector<int64_t> rv;
  for (int64_t v = 0; v < in.point_count(); ++v)
    if (reverted[size_t(v)] && movable[size_t(v)])
      rv.push_back(v);
  if (rv.empty())
    return 0;
  const std::vector<double> start = out.points; // intersection free
  std::vector<uint8_t> held(size_t(in.point_count()), 0);
  std::vector<int64_t> query;
  for (int64_t v : rv)
    for (int64_t k = F.vertex_face_offsets[size_t(v)]; k < F.vertex_face_offsets[size_t(v + 1)];
         ++k)
      query.push_back(F.vertex_faces[size_t(k)]);
  std::sort(query.begin(), query.end());
  query.erase(std::unique(query.begin(), query.end()), query.end());
  std::vector<double> next;
  for (int round = 0; round < 4; ++round)
  {
    out.points = start;
    for (int it = 0; it < 10; ++it)
    {
      next = out.points;
      for (int64_t v : rv)
      {
        if (held[size_t(v)])
          continue;
        double c[3] = { 0, 0, 0 };
        if (F.kind[size_t(v)] == VertexKind::Curve)
        {
          const auto& cn = F.curve_neighbours[size_t(v)];
          for (int a = 0; a < 3; ++a)
            c[a] = 0.5 * (out.points[size_t(3 * cn[0] + a)] + out.points[size_t(3 * cn[1] + a)]);
        }
        else
        {
          const int64_t b = F.neighbour_offsets[size_t(v)], e = F.neighbour_offsets[size_t(v + 1)];
          for (int64_t k = b; k < e; ++k)
            for (int a = 0; a < 3; ++a)
              c[a] += out.points[size_t(3 * F.neighbours[size_t(k)] + a)];
          for (int a = 0; a < 3; ++a)
            c[a] /= double(std::max<int64_t>(e - b, 1));
        }
        for (int a = 0; a < 3; ++a)
          next[size_t(3 * v + a)] =
            out.points[size_t(3 * v + a)] + 0.5 * (c[a] - out.points[size_t(3 * v + a)]);
      }
      out.points.swap(next);
    }
    const auto hits = new_intersections(out, query, preexisting);
    wedges.moved(rv);
    const auto thin = wedges.thin_faces();
    const auto chords = wedges.short_chord_vertices();
    const auto flat = wedges.flat_feature_face_vertices();
    for (int64_t v : chords)
      held[size_t(v)] = 1;
    for (int64_t v : flat)
      held[size_t(v)] = 1;
    if (hits.empty() && thin.empty() && chords.empty() && flat.empty())
    {
      int64_t kept = 0;
      for (int64_t v : rv)
        kept += !held[size_t(v)];
      return kept;
    }
    for (const auto& h : hits)
      for (int64_t f : { h.first, h.second })
        for (int i = 0; i < 3; ++i)
          held[size_t(out.faces[size_t(3 * f + i)])] = 1;
    for (int64_t f : thin)
      for (int i = 0; i < 3; ++i)
        held[size_t(out.faces[size_t(3 * f + i)])] = 1;
  }
  out.points = start;
  return 0;
}
} // namespace

namespace
{
// Gives every material back the volume it had before smoothing: each sheet (material pair)
// moves its movable sheet vertices by one common offset along their normals, the offsets the
// minimum-norm solution of the linear volume balance (a sheet between a and b moving by d
// along its normal adds d x its area to a and takes it from b), two Newton rounds. Taubin's
// filter inflates small closed structures (a 1080-voxel spine grew 3.5 % on the 64^3 torso)
// and shrinks thin ones. Returns the largest offset applied.
double restore_volumes(const SurfaceMesh& s, const SurfaceFeatures& F,
  const std::vector<uint8_t>& movable, const std::map<int32_t, double>& target, const double ref[3],
  std::vector<double>& x)
{
  const int64_t nv = s.point_count();
  // Sheets: one per material pair; per vertex the pair of its faces (sheet vertices have one).
  std::map<std::pair<int32_t, int32_t>, int> sheetOf;
  std::vector<int> vertexSheet(size_t(nv), -1);
  for (int64_t v = 0; v < nv; ++v)
  {
    if (!movable[size_t(v)] || F.kind[size_t(v)] != VertexKind::Sheet ||
        F.vertex_face_offsets[size_t(v)] == F.vertex_face_offsets[size_t(v + 1)])
      continue;
    const int64_t f = F.vertex_faces[size_t(F.vertex_face_offsets[size_t(v)])];
    const auto key = std::make_pair(s.materials[size_t(2 * f)], s.materials[size_t(2 * f + 1)]);
    const auto it = sheetOf.emplace(key, int(sheetOf.size())).first;
    vertexSheet[size_t(v)] = it->second;
  }
  if (sheetOf.empty())
    return 0;
  std::map<int32_t, int> row;
  for (int32_t m : s.materials)
    row.emplace(m, 0);
  {
    int i = 0;
    for (auto& kv : row)
      kv.second = i++;
  }
  double largest = 0;
  for (int round = 0; round < 2; ++round)
  {
    // Unit normals (area-weighted, oriented from materials[0] to materials[1]) and the area
    // each sheet vertex stands for (a third of its faces').
    std::vector<double> normal(size_t(3 * nv), 0.0), area(size_t(nv), 0.0);
    for (int64_t f = 0; f < s.face_count(); ++f)
    {
      const int64_t* t = s.faces.data() + 3 * f;
      const double* a = x.data() + 3 * t[0];
      const double* b = x.data() + 3 * t[1];
      const double* c = x.data() + 3 * t[2];
      const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
      const double w[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
      const double n[3] = { u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
        u[0] * w[1] - u[1] * w[0] };
      const double A = 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (int i = 0; i < 3; ++i)
      {
        area[size_t(t[i])] += A / 3.0;
        for (int k = 0; k < 3; ++k)
          normal[size_t(3 * t[i] + k)] += n[k];
      }
    }
    std::vector<double> sheetArea(sheetOf.size(), 0.0);
    for (int64_t v = 0; v < nv; ++v)
    {
      const int sh = vertexSheet[size_t(v)];
      double* n = normal.data() + 3 * v;
      const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      if (sh < 0 || !(l > 0))
        continue;
      for (int k = 0; k < 3; ++k)
        n[k] /= l;
      sheetArea[size_t(sh)] += area[size_t(v)];
    }
    const std::map<int32_t, double> now = material_volumes(s, x, ref);
    Eigen::MatrixXd K =
      Eigen::MatrixXd::Zero(Eigen::Index(row.size()), Eigen::Index(sheetOf.size()));
    Eigen::VectorXd r(Eigen::Index(row.size()));
    for (const auto& kv : row)
    {
      const auto t = target.find(kv.first);
      r(kv.second) = (t == target.end() ? 0.0 : t->second) - now.at(kv.first);
    }
    for (const auto& kv : sheetOf)
    {
      K(row.at(kv.first.first), kv.second) += sheetArea[size_t(kv.second)];
      K(row.at(kv.first.second), kv.second) -= sheetArea[size_t(kv.second)];
    }
    const Eigen::VectorXd d = K.completeOrthogonalDecomposition().solve(r);
    if (!d.allFinite())
      return largest;
    for (int64_t v = 0; v < nv; ++v)
    {
      const int sh = vertexSheet[size_t(v)];
      if (sh < 0)
        continue;
      for (int k = 0; k < 3; ++k)
        x[size_t(3 * v + k)] += d(sh) * normal[size_t(3 * v + k)];
    }
    largest = std::max(largest, d.cwiseAbs().maxCoeff());
  }
  return largest;
}
} // namespace

std::map<int32_t, double> surface_material_volumes(const SurfaceMesh& s)
{
  const double ref[3] = { 0, 0, 0 };
  return material_volumes(s, s.points, ref);
}

double restore_material_volumes(
  SurfaceMesh& s, const std::map<int32_t, double>& target, const std::vector<int64_t>& pinned)
{
  if (s.verts_per_face != 3 || s.materials.size() != size_t(2 * s.face_count()))
    throw InvalidInputError(
      "restoring volumes needs a triangle surface with two materials per face");
  const SurfaceFeatures F = classify_surface(s);
  std::vector<uint8_t> movable(size_t(s.point_count()), 1);
  for (int64_t id : pinned)
    if (id >= 0 && id < s.point_count())
      movable[size_t(id)] = 0;
  const double ref[3] = { 0, 0, 0 };
  return restore_volumes(s, F, movable, target, ref, s.points);
}

SurfaceMesh fair(
  const SurfaceMesh& input, const FairParams& p, FairReport* report, const ProgressFn& progress)
{
  p.validate();
  ProgressRange prog(progress);
  if (input.verts_per_face != 3)
    throw InvalidInputError("fairing needs a triangle surface");
  if (input.materials.size() != size_t(2 * input.face_count()))
    throw InvalidInputError("the surface needs two material labels per face (`Materials`)");
  // Positions (x3), classification and adjacency (~200 bytes per face), the output copy.
  check_memory("fairing " + std::to_string(input.face_count()) + " triangles",
    300.0 * double(input.face_count()) + 120.0 * double(input.point_count()));
  // Below -lambda (FairParams::validate()).
  const double mu = p.mu != 0 ? p.mu : taubin_mu(p.lambda, p.pass_band);
  const int64_t nv = input.point_count();
  for (int64_t id : input.faces)
    if (id < 0 || id >= nv)
      throw InvalidInputError("a face uses point id " + std::to_string(id) + ", out of range");
  for (int64_t id : p.pinned)
    if (id < 0 || id >= nv)
      throw InvalidInputError("pinned point id " + std::to_string(id) + " is out of range");
  // A face with a repeated point has an edge from a point to itself (found by fuzzing: the
  // ear flips looked that edge up and read before the edge table).
  for (int64_t f = 0; f < input.face_count(); ++f)
  {
    const int64_t* t = input.faces.data() + 3 * f;
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw InvalidInputError(
        "face " + std::to_string(f) +
        " repeats a point (degenerate); remove it with BioMesh Edit Surface first");
  }

  // Ear flips first (connectivity only; materials and orientation kept).
  SurfaceMesh work = input;
  const int64_t flips = p.smooth_curves ? flip_ears(work) : 0;
  const SurfaceMesh& in = work;
  const SurfaceFeatures F = classify_surface(in);
  std::vector<uint8_t> movable(size_t(nv), 0);
  for (int64_t v = 0; v < nv; ++v)
    movable[size_t(v)] = F.kind[size_t(v)] == VertexKind::Sheet ||
                         (p.smooth_curves && F.kind[size_t(v)] == VertexKind::Curve);
  for (int64_t id : p.pinned)
    movable[size_t(id)] = 0;
  int64_t pinchHeld = 0;
  if (p.hold_pinches)
  {
    std::vector<uint8_t> end(size_t(nv), 0); // the ends of pinch edges
    for (size_t e = 0; e < F.edges.size(); ++e)
    {
      const int64_t b = F.edge_face_offsets[e];
      if (F.edge_face_offsets[e + 1] - b != 4)
        continue;
      bool onePair = true;
      std::pair<int32_t, int32_t> first{ 0, 0 };
      for (int64_t k = 0; k < 4; ++k)
      {
        const int64_t f = F.edge_faces[size_t(b + k)];
        const int32_t m0 = in.materials[size_t(2 * f)], m1 = in.materials[size_t(2 * f + 1)];
        const std::pair<int32_t, int32_t> pr{ std::min(m0, m1), std::max(m0, m1) };
        if (k == 0)
          first = pr;
        onePair = onePair && pr == first;
      }
      if (onePair)
        end[size_t(F.edges[e][0])] = end[size_t(F.edges[e][1])] = 1;
    }
    for (int64_t v = 0; v < nv; ++v)
      if (end[size_t(v)])
        for (int64_t k = F.vertex_face_offsets[size_t(v)]; k < F.vertex_face_offsets[size_t(v + 1)];
             ++k)
          for (int i = 0; i < 3; ++i)
          {
            const int64_t w = in.faces[size_t(3 * F.vertex_faces[size_t(k)] + i)];
            pinchHeld += movable[size_t(w)];
            movable[size_t(w)] = 0;
          }
  }
  if (report)
  {
    report->pinch_held = pinchHeld;
    report->sheet_vertices = F.count(VertexKind::Sheet);
    report->curve_vertices = F.count(VertexKind::Curve);
    report->corners = F.count(VertexKind::Corner);
    report->pinned = int64_t(p.pinned.size());
    report->mu = mu;
    report->ear_flips = flips;
  }

  SurfaceMesh out = in;
  std::vector<double> cur = in.points, next = in.points;
  // Cotangent weights per (vertex, neighbour slot) of the CSR neighbour lists.
  std::vector<double> weight;
  const bool cotangent = p.weighting == FairWeighting::Cotangent;
  if (cotangent)
    weight.assign(F.neighbours.size(), 0.0);
  auto slot = [&](int64_t v, int64_t w)
  {
    const auto b = F.neighbours.begin() + F.neighbour_offsets[size_t(v)];
    const auto e = F.neighbours.begin() + F.neighbour_offsets[size_t(v + 1)];
    return int64_t(std::lower_bound(b, e, w) - F.neighbours.begin());
  };
  // Slots of each face's three edges, both directions, precomputed once.
  std::vector<std::array<int64_t, 6>> faceSlots;
  if (cotangent)
  {
    faceSlots.resize(size_t(in.face_count()));
    for (int64_t f = 0; f < in.face_count(); ++f)
    {
      const int64_t* t = in.faces.data() + 3 * f;
      for (int i = 0; i < 3; ++i)
      {
        const int64_t b = t[(i + 1) % 3], c = t[(i + 2) % 3];
        faceSlots[size_t(f)][size_t(2 * i)] = slot(b, c);
        faceSlots[size_t(f)][size_t(2 * i + 1)] = slot(c, b);
      }
    }
  }

  auto step = [&](double factor)
  {
    if (cotangent)
    {
      std::fill(weight.begin(), weight.end(), 0.0);
      for (int64_t f = 0; f < in.face_count(); ++f)
      {
        const int64_t* t = in.faces.data() + 3 * f;
        for (int i = 0; i < 3; ++i)
        {
          const double w = 0.5 * cot(cur.data() + 3 * t[i], cur.data() + 3 * t[(i + 1) % 3],
                                   cur.data() + 3 * t[(i + 2) % 3]);
          weight[size_t(faceSlots[size_t(f)][size_t(2 * i)])] += w;
          weight[size_t(faceSlots[size_t(f)][size_t(2 * i + 1)])] += w;
        }
      }
    }
    parallel_for(nv, 4096,
      [&](int64_t b, int64_t e)
      {
        for (int64_t v = b; v < e; ++v)
        {
          double* x = next.data() + 3 * v;
          const double* c = cur.data() + 3 * v;
          x[0] = c[0];
          x[1] = c[1];
          x[2] = c[2];
          if (!movable[size_t(v)])
            continue;
          double d[3] = { 0, 0, 0 };
          if (F.kind[size_t(v)] == VertexKind::Curve)
          {
            const auto& cn = F.curve_neighbours[size_t(v)];
            for (int a = 0; a < 3; ++a)
              d[a] = 0.5 * (cur[size_t(3 * cn[0] + a)] + cur[size_t(3 * cn[1] + a)]) - c[a];
          }
          else
          {
            double wsum = 0;
            for (int64_t k = F.neighbour_offsets[size_t(v)]; k < F.neighbour_offsets[size_t(v + 1)];
                 ++k)
            {
              const int64_t w = F.neighbours[size_t(k)];
              // Clamped at zero: negative cotangent weights (obtuse angles) destabilise Taubin.
              const double wt = cotangent ? std::max(weight[size_t(k)], 0.0) : 1.0;
              wsum += wt;
              for (int a = 0; a < 3; ++a)
                d[a] += wt * (cur[size_t(3 * w + a)] - c[a]);
            }
            if (!(wsum > 0))
            {
              // Degenerate weights: fall back to the umbrella operator.
              wsum = 0;
              d[0] = d[1] = d[2] = 0;
              for (int64_t k = F.neighbour_offsets[size_t(v)];
                   k < F.neighbour_offsets[size_t(v + 1)]; ++k)
              {
                const int64_t w = F.neighbours[size_t(k)];
                wsum += 1;
                for (int a = 0; a < 3; ++a)
                  d[a] += cur[size_t(3 * w + a)] - c[a];
              }
            }
            for (int a = 0; a < 3; ++a)
              d[a] /= wsum;
          }
          for (int a = 0; a < 3; ++a)
            x[a] = c[a] + factor * d[a];
        }
      });
    cur.swap(next);
  };

  for (int it = 0; it < p.iterations; ++it)
  {
    step(p.lambda);
    step(mu);
    prog(0.8 * double(it + 1) / double(std::max(p.iterations, 1)));
  }
  out.points = cur;
  const int64_t kept = keep_small_bubbles(in, F, out, p.original_label);
  if (p.preserve_volumes && p.iterations > 0)
  {
    // The bubbles kept as they were stay (their volume is the input's already).
    std::vector<uint8_t> free = movable;
    for (int64_t v = 0; v < nv; ++v)
      if (free[size_t(v)] && std::equal(out.points.begin() + 3 * v, out.points.begin() + 3 * v + 3,
                               in.points.begin() + 3 * v))
        free[size_t(v)] = 0;
    // Volumes are measured from the input's centroid, to keep the terms small.
    double ref[3] = { 0, 0, 0 };
    for (int64_t v = 0; v < in.point_count(); ++v)
      for (int k = 0; k < 3; ++k)
        ref[k] += in.points[size_t(3 * v + k)] / double(in.point_count());
    const double d =
      restore_volumes(in, F, free, material_volumes(in, in.points, ref), ref, out.points);
    if (report)
      report->volume_offset = d;
  }
  if (report)
    report->kept_bubbles = kept;

  if (p.prevent_intersections && p.iterations > 0)
  {
    // The input has no intersections (if it has, the caller's check reports them); undo the
    // moves around intersecting faces, widening the undone ring each round.
    // The input's own intersections are needed only to discount them, so they are looked for
    // only when the faired surface has some (a stair-step surface has none to discount, and
    // checking it, with its many coplanar neighbours, took 0.3 s of the liver's fairing).
    std::vector<uint8_t> reverted(size_t(nv), 0);
    std::vector<char> preexisting(size_t(in.face_count()), 0);
    auto firstHits = find_intersections(out);
    if (!firstHits.empty())
    {
      for (const auto& pr : find_intersections(in))
        preexisting[size_t(pr.first)] = preexisting[size_t(pr.second)] = 1;
      firstHits.erase(std::remove_if(firstHits.begin(), firstHits.end(),
                        [&](const std::pair<int64_t, int64_t>& h)
                        { return preexisting[size_t(h.first)] && preexisting[size_t(h.second)]; }),
        firstHits.end());
    }
    // Material wedges: the input's own ratios discount what it already had (a stair-step
    // surface has 90 degrees or more everywhere).
    WedgeWatch wedges(out, in.points.data(), F, p.wedge, p.min_chord, p.min_feature_face_angle);
    for (int round = 0; round < 12; ++round)
    {
      const auto hits = round == 0 ? firstHits : new_intersections(out, {}, preexisting);
      int64_t thinEdges = 0;
      const auto thin = wedges.thin_faces(&thinEdges);
      std::vector<int64_t> verts = wedges.short_chord_vertices();
      const std::vector<int64_t> flat = wedges.flat_feature_face_vertices();
      if (round == 0 && report)
      {
        report->thin_wedge_edges = thinEdges;
        report->short_chords = int64_t(verts.size() / 2);
        report->flat_feature_faces = int64_t(flat.size() / 3);
      }
      verts.insert(verts.end(), flat.begin(), flat.end());
      if (hits.empty() && thin.empty() && verts.empty())
        break;
      for (const auto& h : hits)
        for (int64_t f : { h.first, h.second })
          for (int i = 0; i < 3; ++i)
            verts.push_back(out.faces[size_t(3 * f + i)]);
      for (int64_t f : thin)
        for (int i = 0; i < 3; ++i)
          verts.push_back(out.faces[size_t(3 * f + i)]);
      std::sort(verts.begin(), verts.end());
      verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
      if (round > 0)
      {
        // Widen by one ring.
        std::vector<int64_t> ring = verts;
        for (int64_t v : verts)
          for (int64_t k = F.neighbour_offsets[size_t(v)]; k < F.neighbour_offsets[size_t(v + 1)];
               ++k)
            ring.push_back(F.neighbours[size_t(k)]);
        std::sort(ring.begin(), ring.end());
        ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
        verts.swap(ring);
      }
      for (int64_t v : verts)
      {
        std::copy(
          in.points.begin() + 3 * v, in.points.begin() + 3 * v + 3, out.points.begin() + 3 * v);
        reverted[size_t(v)] = 1;
      }
      wedges.moved(verts);
      if (report)
        report->reverted_rounds = round + 1;
    }
    const int64_t resmoothed =
      resmooth_reverted(in, F, movable, reverted, preexisting, wedges, out);
    if (report)
    {
      report->reverted_vertices = int64_t(std::count(reverted.begin(), reverted.end(), uint8_t(1)));
      report->resmoothed_vertices = resmoothed;
    }
  }
  prog(1.0);
  return out;
}
} // namespace biomesh
