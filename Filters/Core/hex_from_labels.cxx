#include "hex_from_labels.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>

#include "errors.h"
#include "memory_budget.h"
#include "parallel.h"

namespace biomesh
{
namespace
{
// One hex per kept voxel of L, grid corner (i, j, k) at low + (i, j, k) * L.spacing.
VolumeMesh hexes_on_grid(const LabelVolume& grid, const std::array<double, 3>& low,
  const HexFromLabelsParams& p, HexFromLabelsReport* report, const ProgressRange& prog)
{
  const LabelVolume* L = &grid;
  const auto& d = L->dims;
  auto kept = [&](int32_t l)
  {
    if (!p.keep.empty())
      return std::find(p.keep.begin(), p.keep.end(), l) != p.keep.end();
    return p.include_background || l != p.background;
  };
  std::vector<char> keepVoxel(L->labels.size());
  // The kept labels, decided once per distinct label.
  {
    std::map<int32_t, char> dec;
    for (size_t i = 0; i < L->labels.size(); ++i)
    {
      const int32_t l = L->labels[i];
      auto it = dec.find(l);
      if (it == dec.end())
        it = dec.emplace(l, kept(l) ? 1 : 0).first;
      keepVoxel[i] = it->second;
    }
  }
  // Corners used by kept voxels: one bit each, ranked per 64-bit word.
  const int64_t cx = d[0] + 1, cy = d[1] + 1, cz = d[2] + 1;
  const int64_t ncorner = cx * cy * cz;
  std::vector<uint64_t> bits(size_t((ncorner + 63) / 64), 0);
  auto cidx = [&](int64_t i, int64_t j, int64_t k) { return i + cx * (j + cy * k); };
  int64_t nhex = 0;
  for (int64_t k = 0; k < d[2]; ++k)
    for (int64_t j = 0; j < d[1]; ++j)
      for (int64_t i = 0; i < d[0]; ++i)
      {
        if (!keepVoxel[size_t(L->index(i, j, k))])
          continue;
        ++nhex;
        for (int c = 0; c < 8; ++c)
        {
          const int64_t q = cidx(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
          bits[size_t(q >> 6)] |= uint64_t(1) << (q & 63);
        }
      }
  if (nhex == 0)
    throw InvalidInputError("no voxel carries a kept label: nothing to mesh");
  // 64 bytes of node ids, 4 of material, ~24 per node (about one node per hex).
  check_memory("hexes from " + std::to_string(nhex) + " voxels", 92.0 * double(nhex));
  prog(0.5);
  std::vector<int64_t> rank(bits.size() + 1, 0);
  for (size_t w = 0; w < bits.size(); ++w)
    rank[w + 1] = rank[w] + __builtin_popcountll(bits[w]);
  auto node = [&](int64_t q)
  {
    const uint64_t w = bits[size_t(q >> 6)];
    const uint64_t below = (q & 63) ? (w & ((uint64_t(1) << (q & 63)) - 1)) : 0;
    return rank[size_t(q >> 6)] + __builtin_popcountll(below);
  };
  VolumeMesh m;
  m.verts_per_cell = 8;
  const int64_t nnode = rank.back();
  m.points.resize(size_t(3 * nnode));
  const std::array<double, 3> h = L->spacing;
  parallel_for(cz, 8,
    [&](int64_t b, int64_t e)
    {
      for (int64_t k = b; k < e; ++k)
        for (int64_t j = 0; j < cy; ++j)
          for (int64_t i = 0; i < cx; ++i)
          {
            const int64_t q = cidx(i, j, k);
            if (!(bits[size_t(q >> 6)] >> (q & 63) & 1))
              continue;
            const int64_t n = node(q);
            m.points[size_t(3 * n)] = low[0] + h[0] * double(i);
            m.points[size_t(3 * n + 1)] = low[1] + h[1] * double(j);
            m.points[size_t(3 * n + 2)] = low[2] + h[2] * double(k);
          }
    });
  prog(0.7);
  // Hexes per slab, then each slab fills its own range.
  std::vector<int64_t> slab(size_t(d[2] + 1), 0);
  parallel_for(d[2], 4,
    [&](int64_t b, int64_t e)
    {
      for (int64_t k = b; k < e; ++k)
      {
        int64_t n = 0;
        for (int64_t j = 0; j < d[1]; ++j)
          for (int64_t i = 0; i < d[0]; ++i)
            n += keepVoxel[size_t(L->index(i, j, k))];
        slab[size_t(k + 1)] = n;
      }
    });
  std::partial_sum(slab.begin(), slab.end(), slab.begin());
  m.cells.resize(size_t(8 * nhex));
  m.material.resize(size_t(nhex));
  // VTK order: (0,0,0) (1,0,0) (1,1,0) (0,1,0), then the same at k+1.
  const int corner[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
    { 1, 0, 1 }, { 1, 1, 1 }, { 0, 1, 1 } };
  parallel_for(d[2], 4,
    [&](int64_t b, int64_t e)
    {
      for (int64_t k = b; k < e; ++k)
      {
        int64_t c = slab[size_t(k)];
        for (int64_t j = 0; j < d[1]; ++j)
          for (int64_t i = 0; i < d[0]; ++i)
          {
            const int64_t vox = L->index(i, j, k);
            if (!keepVoxel[size_t(vox)])
              continue;
            for (int v = 0; v < 8; ++v)
              m.cells[size_t(8 * c + v)] =
                node(cidx(i + corner[v][0], j + corner[v][1], k + corner[v][2]));
            m.material[size_t(c)] = L->labels[size_t(vox)];
            ++c;
          }
      }
    });
  prog(1.0);
  if (report)
  {
    report->hexes = nhex;
    report->nodes = nnode;
    report->dims = d;
    report->spacing = h;
  }
  return m;
}
} // namespace

VolumeMesh hex_from_labels(const LabelVolume& input, const HexFromLabelsParams& p,
  HexFromLabelsReport* report, const ProgressFn& progress)
{
  p.validate();
  ProgressRange prog(progress);
  validate(input);
  if (input.voxel_count() == 0)
    throw InvalidInputError("the label volume is empty");
  if (p.resample < 1 || p.resample > 64)
    throw InvalidInputError("the resample factor must be between 1 and 64");
  LabelVolume resampled;
  const LabelVolume* L = &input;
  if (p.resample > 1)
  {
    ResampleParams rp;
    rp.factor = p.resample;
    rp.background = p.background;
    resampled = resample_majority(input, rp);
    L = &resampled;
  }
  prog(0.2);
  // A voxel is the box of its spacing around its centre origin + index * spacing (LabelVolume),
  // so the grid's corner 0 lies half a voxel below the centre of voxel 0. For a resampled grid
  // (centre of block I at input origin + (F*I + (F-1)/2) * spacing, spacing F * spacing) that
  // puts block I on input origin + (F*I - 1/2) * spacing to + (F*I + F - 1/2) * spacing: exactly
  // the input voxels [F*I, F*I + F) it was voted from; the last, partial block is a full block
  // like resample_majority's voxel there (and the stair-step surface of the tet route).
  std::array<double, 3> low;
  for (size_t a = 0; a < 3; ++a)
    low[a] = L->origin[a] - 0.5 * L->spacing[a];
  return hexes_on_grid(*L, low, p, report, prog);
}

VolumeMesh regular_hex_grid(
  const std::array<double, 3>& lo, const std::array<double, 3>& hi, double h, int32_t label)
{
  check_range("Hex grid", kHexCellSize, h);
  if (!(h > 0) || !std::isfinite(h))
    throw InvalidInputError("the cell size must be positive");
  std::array<int64_t, 3> n{};
  std::array<double, 3> s{};
  int64_t total = 1;
  for (int a = 0; a < 3; ++a)
  {
    const double len = hi[size_t(a)] - lo[size_t(a)];
    if (!(len > 0) || !std::isfinite(len))
      throw InvalidInputError("the grid box is empty or not finite");
    n[size_t(a)] = std::max<int64_t>(1, int64_t(std::ceil(len / h - 1e-9)));
    s[size_t(a)] = len / double(n[size_t(a)]);
    total *= n[size_t(a)];
  }
  if (total > 200000000)
    throw InvalidInputError(
      "the grid would have " + std::to_string(total) + " hexes (cell size too small for the box)");
  LabelVolume v;
  v.dims = n;
  v.spacing = s;
  for (size_t a = 0; a < 3; ++a)
    v.origin[a] = lo[a] + 0.5 * s[a]; // voxel centres; the corners start exactly at lo
  v.labels.assign(size_t(total), label);
  HexFromLabelsParams p;
  p.include_background = true;
  p.background = label;
  return hexes_on_grid(v, lo, p, nullptr, ProgressRange(ProgressFn()));
}
} // namespace biomesh
