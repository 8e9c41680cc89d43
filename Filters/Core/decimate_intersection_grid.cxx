// The decimation's incremental grid of the current triangles and its intersection tests (see
// decimate_internal.h).
#include "decimate_internal.h"

namespace biomesh
{
namespace decimate_detail
{
Decimator::Frame Decimator::make_frame(double h) const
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

void Decimator::grid_update(int64_t f)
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

bool Decimator::pair_intersects(const std::array<V3, 3>& ta, const std::array<int64_t, 3>& ia,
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
} // namespace decimate_detail
} // namespace biomesh
