// The decimation's tangential relaxation and its projections onto the input surface (see
// decimate_internal.h).
#include "decimate_internal.h"

namespace biomesh
{
namespace decimate_detail
{
int64_t Decimator::relax(int iterations)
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
        const V3 centroid = geom::mul(
          geom::add(geom::add(pos[size_t(t[0])], pos[size_t(t[1])]), pos[size_t(t[2])]), 1.0 / 3.0);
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

bool Decimator::project(const V3& p, const std::pair<int32_t, int32_t>& pr, V3& out, V3* normal,
  int64_t hint, int64_t* face) const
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
    const auto r = G.range_of({ refPos[size_t(t[0])], refPos[size_t(t[1])], refPos[size_t(t[2])] });
    int64_t q[3];
    for (int a = 0; a < 3; ++a)
      q[a] = std::max(r[size_t(2 * a)], lo[a]);
    const int64_t order =
      (q[0] - lo[0]) +
      (hi[0] - lo[0] + 1) * ((q[1] - lo[1]) + (hi[1] - lo[1] + 1) * (q[2] - lo[2]));
    const auto& list = refCells[G.cell(q[0], q[1], q[2])];
    const int64_t at =
      int64_t(std::find_if(list.begin(), list.end(), [f](const GridEntry& e) { return e.f == f; }) -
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
} // namespace decimate_detail
} // namespace biomesh
