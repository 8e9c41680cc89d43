#include "mesh_agreement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "errors.h"

namespace biomesh
{
namespace
{
template <class Rank, class T>
LabelAgreement agreement(
  const VolumeMesh& m, const LabelView<T>& v, int32_t background, const std::vector<int32_t>& mats)
{
  const Rank none = std::numeric_limits<Rank>::max();
  const size_t nvox = size_t(v.voxel_count());
  std::vector<Rank> found(nvox, none);
  const int64_t nt = m.cell_count();
  for (int64_t t = 0; t < nt; ++t)
  {
    const int64_t* c = m.cells.data() + 4 * t;
    const double* p[4];
    double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
    for (int i = 0; i < 4; ++i)
    {
      p[i] = m.points.data() + 3 * c[i];
      for (int a = 0; a < 3; ++a)
      {
        lo[a] = std::min(lo[a], p[i][a]);
        hi[a] = std::max(hi[a], p[i][a]);
      }
    }
    int64_t i0[3], i1[3];
    for (int a = 0; a < 3; ++a)
    {
      i0[a] = std::max<int64_t>(
        0, int64_t(std::ceil((lo[a] - v.origin[size_t(a)]) / v.spacing[size_t(a)])));
      i1[a] = std::min<int64_t>(v.dims[size_t(a)] - 1,
        int64_t(std::floor((hi[a] - v.origin[size_t(a)]) / v.spacing[size_t(a)])));
    }
    const double vol = tet_signed_volume(p[0], p[1], p[2], p[3]);
    if (!(std::abs(vol) > 0))
      continue;
    const double tol = -1e-12 * std::abs(vol);
    const double s = vol > 0 ? 1.0 : -1.0;
    const Rank label =
      Rank(std::lower_bound(mats.begin(), mats.end(), m.material[size_t(t)]) - mats.begin());
    // The exact test of a voxel centre x: the four tets with x in place of one corner are not
    // inverted (within tol). Each of those volumes is an affine function of x, so the test
    // first evaluates the four planes (a dot product each, against the ~25 operations of a
    // determinant: this loop was 1.6 % of the liver pipeline) and uses the determinants only
    // where a plane's value lies within a rounding margin of tol, so that the decision is the
    // determinants' own.
    double pn[4][3], pc[4], scale = 0;
    for (int m = 0; m < 4; ++m)
    {
      // Volume with corner m replaced by x: s * (x - a) . n / 6 for the face opposite m.
      const double* a = p[(m + 1) % 4];
      const double* b = p[(m + 2) % 4];
      const double* c = p[(m + 3) % 4];
      const double e1[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
      const double e2[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
      double n[3] = { e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
        e1[0] * e2[1] - e1[1] * e2[0] };
      // s times that volume is |vol| lambda_m(x) (lambda_m the barycentric coordinate), and
      // (x - a) . n is 6 |vol| lambda_m(x) up to the sign of its value at corner m.
      const double at =
        ((p[m][0] - a[0]) * n[0] + (p[m][1] - a[1]) * n[1] + (p[m][2] - a[2]) * n[2]);
      const double sg = at >= 0 ? 1.0 : -1.0;
      for (int k = 0; k < 3; ++k)
        pn[m][k] = sg * n[k] / 6.0;
      pc[m] = -(pn[m][0] * a[0] + pn[m][1] * a[1] + pn[m][2] * a[2]);
      scale = std::max(scale, (std::abs(n[0]) + std::abs(n[1]) + std::abs(n[2])) *
                                (hi[0] - lo[0] + hi[1] - lo[1] + hi[2] - lo[2] + std::abs(a[0]) +
                                  std::abs(a[1]) + std::abs(a[2])));
    }
    const double margin = 1e-9 * scale;
    auto exact = [&](const double x[3])
    {
      return s * tet_signed_volume(x, p[1], p[2], p[3]) >= tol &&
             s * tet_signed_volume(p[0], x, p[2], p[3]) >= tol &&
             s * tet_signed_volume(p[0], p[1], x, p[3]) >= tol &&
             s * tet_signed_volume(p[0], p[1], p[2], x) >= tol;
    };
    for (int64_t k = i0[2]; k <= i1[2]; ++k)
      for (int64_t j = i0[1]; j <= i1[1]; ++j)
        for (int64_t i = i0[0]; i <= i1[0]; ++i)
        {
          const double x[3] = { v.origin[0] + i * v.spacing[0], v.origin[1] + j * v.spacing[1],
            v.origin[2] + k * v.spacing[2] };
          int verdict = 1; // 1 inside, 0 outside, -1 undecided
          for (int m = 0; m < 4 && verdict != 0; ++m)
          {
            const double g = pn[m][0] * x[0] + pn[m][1] * x[1] + pn[m][2] * x[2] + pc[m] - tol;
            if (g < -margin)
              verdict = 0;
            else if (g <= margin)
              verdict = -1;
          }
          if (verdict == 0 || (verdict < 0 && !exact(x)))
            continue;
          Rank& f = found[size_t(i + v.dims[0] * (j + v.dims[1] * k))];
          f = std::min(f, label);
        }
  }
  LabelAgreement r;
  r.voxels = int64_t(nvox);
  // Counts per label in a dense table over the labels' range (a map lookup per voxel was half
  // of this function's time on 25 M voxels), a map when the range is wide.
  const auto [lo, hi] = std::minmax_element(v.labels, v.labels + nvox);
  const int64_t range = nvox == 0 ? 0 : int64_t(*hi) - int64_t(*lo) + 1;
  auto count = [&](auto&& slot)
  {
    for (size_t i = 0; i < nvox; ++i)
    {
      const int32_t want = int32_t(v.labels[i]);
      const int32_t got = found[i] == none ? background : mats[size_t(found[i])];
      auto& pl = slot(want);
      pl.first++;
      if (got == want)
      {
        r.agree++;
        pl.second++;
      }
    }
  };
  if (range > 0 && range <= (int64_t(1) << 20))
  {
    std::vector<std::pair<int64_t, int64_t>> table(size_t(range), { 0, 0 });
    const int32_t base = int32_t(*lo);
    count([&](int32_t l) -> std::pair<int64_t, int64_t>& { return table[size_t(l - base)]; });
    for (int64_t k = 0; k < range; ++k)
      if (table[size_t(k)].first > 0)
        r.per_label[int32_t(base + k)] = table[size_t(k)];
  }
  else
    count([&](int32_t l) -> std::pair<int64_t, int64_t>& { return r.per_label[l]; });
  for (const auto& kv : r.per_label)
    r.voxel_volume[kv.first] = double(kv.second.first) * v.spacing[0] * v.spacing[1] * v.spacing[2];
  return r;
}
} // namespace

template <typename T>
LabelAgreement label_agreement(const VolumeMesh& m, const LabelView<T>& v, int32_t background)
{
  validate_geometry(v.dims, v.spacing, v.origin);
  if (!v.labels)
    throw InvalidInputError("label agreement needs the volume's labels");
  if (m.verts_per_cell != 4)
    throw InvalidInputError("label agreement needs a tetrahedral mesh");
  // The tets' materials, in increasing order, and per voxel the rank of the smallest one found
  // there (1 byte a voxel while there are fewer than 255 materials: 25 M voxels take 25 MB,
  // not 100).
  std::vector<int32_t> mats(m.material.begin(), m.material.end());
  std::sort(mats.begin(), mats.end());
  mats.erase(std::unique(mats.begin(), mats.end()), mats.end());
  if (mats.size() < 255)
    return agreement<uint8_t>(m, v, background, mats);
  return agreement<int32_t>(m, v, background, mats);
}

LabelAgreement label_agreement(const VolumeMesh& m, const LabelVolume& v, int32_t background)
{
  validate(v);
  return label_agreement(m, view_of(v), background);
}

template LabelAgreement label_agreement<int8_t>(
  const VolumeMesh&, const LabelView<int8_t>&, int32_t);
template LabelAgreement label_agreement<uint8_t>(
  const VolumeMesh&, const LabelView<uint8_t>&, int32_t);
template LabelAgreement label_agreement<int16_t>(
  const VolumeMesh&, const LabelView<int16_t>&, int32_t);
template LabelAgreement label_agreement<uint16_t>(
  const VolumeMesh&, const LabelView<uint16_t>&, int32_t);
template LabelAgreement label_agreement<int32_t>(
  const VolumeMesh&, const LabelView<int32_t>&, int32_t);
} // namespace biomesh
