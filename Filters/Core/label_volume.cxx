#include "label_volume.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <unordered_set>

#include "errors.h"
#include "memory_budget.h"
#include "parallel.h"

namespace biomesh
{
void validate_geometry(const std::array<int64_t, 3>& dims, const std::array<double, 3>& spacing,
  const std::array<double, 3>& origin)
{
  for (int a = 0; a < 3; ++a)
  {
    if (dims[size_t(a)] <= 0)
    {
      std::ostringstream s;
      s << "label volume is empty (dimensions " << dims[0] << " x " << dims[1] << " x " << dims[2]
        << ")";
      throw InvalidInputError(s.str());
    }
    if (!(spacing[size_t(a)] > 0) || !std::isfinite(spacing[size_t(a)]))
    {
      std::ostringstream s;
      s << "label volume spacing must be positive and finite, axis " << a << " has "
        << spacing[size_t(a)];
      throw InvalidInputError(s.str());
    }
    if (!std::isfinite(origin[size_t(a)]))
    {
      throw InvalidInputError("label volume origin is not finite");
    }
  }
}

void validate(const LabelVolume& v)
{
  validate_geometry(v.dims, v.spacing, v.origin);
  if (int64_t(v.labels.size()) != v.voxel_count())
  {
    std::ostringstream s;
    s << "label volume has " << v.labels.size() << " labels for " << v.voxel_count() << " voxels";
    throw InvalidInputError(s.str());
  }
}

template <typename T>
LabelVolume to_volume(const LabelView<T>& v)
{
  LabelVolume out;
  out.dims = v.dims;
  out.spacing = v.spacing;
  out.origin = v.origin;
  out.labels.resize(size_t(v.voxel_count()));
  parallel_for(v.voxel_count(), 1 << 20,
    [&](int64_t b, int64_t e)
    {
      for (int64_t i = b; i < e; ++i)
        out.labels[size_t(i)] = int32_t(v.labels[i]);
    });
  return out;
}

template <typename T>
std::vector<LabelCount> label_histogram(const LabelView<T>& v)
{
  const int64_t n = v.voxel_count();
  const int64_t grain = 1 << 20;
  const int64_t chunks = (n + grain - 1) / grain;
  std::vector<std::map<int32_t, int64_t>> partial(size_t(std::max<int64_t>(chunks, 1)));
  parallel_for(n, grain,
    [&](int64_t b, int64_t e)
    {
      auto& m = partial[size_t(b / grain)];
      int32_t last = int32_t(v.labels[size_t(b)]);
      int64_t run = 0;
      for (int64_t i = b; i < e; ++i)
      {
        const int32_t l = int32_t(v.labels[size_t(i)]);
        if (l == last)
        {
          ++run;
        }
        else
        {
          m[last] += run;
          last = l;
          run = 1;
        }
      }
      m[last] += run;
    });
  std::map<int32_t, int64_t> all;
  for (const auto& m : partial)
  {
    for (const auto& kv : m)
    {
      all[kv.first] += kv.second;
    }
  }
  std::vector<LabelCount> out;
  for (const auto& kv : all)
  {
    out.push_back({ kv.first, kv.second });
  }
  return out;
}

std::vector<LabelCount> label_histogram(const LabelVolume& v)
{
  return label_histogram(view_of(v));
}

void keep_labels(LabelVolume& v, const std::vector<int32_t>& keep, int32_t background)
{
  if (keep.empty())
  {
    return;
  }
  std::vector<int32_t> sorted(keep);
  std::sort(sorted.begin(), sorted.end());
  parallel_for(v.voxel_count(), 1 << 20,
    [&](int64_t b, int64_t e)
    {
      for (int64_t i = b; i < e; ++i)
      {
        int32_t& l = v.labels[size_t(i)];
        if (!std::binary_search(sorted.begin(), sorted.end(), l))
        {
          l = background;
        }
      }
    });
}

template <typename T>
LabelVolume resample_majority(
  const LabelView<T>& in, const ResampleParams& params, const ProgressFn& progress)
{
  params.validate();
  validate_geometry(in.dims, in.spacing, in.origin);
  const int f = params.factor;
  if (f < 1)
  {
    throw InvalidInputError("resample factor must be at least 1, got " + std::to_string(f));
  }
  check_memory("resampling by " + std::to_string(f), 4.0 * double((in.dims[0] + f - 1) / f) *
                                                       double((in.dims[1] + f - 1) / f) *
                                                       double((in.dims[2] + f - 1) / f));
  if (f == 1)
  {
    return to_volume(in);
  }
  if (f > 64)
  {
    throw InvalidInputError("resample factor must be at most 64, got " + std::to_string(f));
  }
  ProgressRange report(progress);
  LabelVolume out;
  for (int a = 0; a < 3; ++a)
  {
    out.dims[a] = (in.dims[a] + f - 1) / f;
    out.spacing[a] = in.spacing[a] * f;
    out.origin[a] = in.origin[a] + 0.5 * (f - 1) * in.spacing[a];
  }
  out.labels.resize(size_t(out.voxel_count()));
  const int64_t onx = out.dims[0], ony = out.dims[1], onz = out.dims[2];
  const int32_t bg = params.background;
  parallel_for(onz, 1,
    [&](int64_t k0, int64_t k1)
    {
      std::vector<std::pair<int32_t, int>> counts;
      counts.reserve(size_t(f) * f * f);
      for (int64_t K = k0; K < k1; ++K)
      {
        for (int64_t J = 0; J < ony; ++J)
        {
          for (int64_t I = 0; I < onx; ++I)
          {
            counts.clear();
            const int64_t kmax = std::min<int64_t>(in.dims[2], (K + 1) * f);
            const int64_t jmax = std::min<int64_t>(in.dims[1], (J + 1) * f);
            const int64_t imax = std::min<int64_t>(in.dims[0], (I + 1) * f);
            for (int64_t k = K * f; k < kmax; ++k)
            {
              for (int64_t j = J * f; j < jmax; ++j)
              {
                const T* row = in.labels + in.dims[0] * (j + in.dims[1] * k);
                for (int64_t i = I * f; i < imax; ++i)
                {
                  const int32_t l = int32_t(row[i]);
                  bool found = false;
                  for (auto& c : counts)
                  {
                    if (c.first == l)
                    {
                      ++c.second;
                      found = true;
                      break;
                    }
                  }
                  if (!found)
                  {
                    counts.emplace_back(l, 1);
                  }
                }
              }
            }
            // Most votes wins; ties go to a non-background label, then to the smallest label.
            int32_t best = counts[0].first;
            int bestCount = counts[0].second;
            for (size_t c = 1; c < counts.size(); ++c)
            {
              const int32_t l = counts[c].first;
              const int n = counts[c].second;
              bool better = n > bestCount;
              if (n == bestCount)
              {
                if (best == bg && l != bg)
                {
                  better = true;
                }
                else if ((best == bg) == (l == bg) && l < best)
                {
                  better = true;
                }
              }
              if (better)
              {
                best = l;
                bestCount = n;
              }
            }
            out.labels[size_t(out.index(I, J, K))] = best;
          }
        }
      }
    });
  report(1.0);
  return out;
}

LabelVolume resample_majority(
  const LabelVolume& in, const ResampleParams& params, const ProgressFn& progress)
{
  params.validate();
  validate(in);
  if (params.factor == 1)
  {
    check_memory("copying the label volume", 4.0 * double(in.voxel_count()));
    return in;
  }
  return resample_majority(view_of(in), params, progress);
}

#define BIOMESH_INSTANTIATE(T)                                                                     \
  template LabelVolume to_volume<T>(const LabelView<T>&);                                          \
  template std::vector<LabelCount> label_histogram<T>(const LabelView<T>&);                        \
  template LabelVolume resample_majority<T>(                                                       \
    const LabelView<T>&, const ResampleParams&, const ProgressFn&);
BIOMESH_INSTANTIATE(int8_t)
BIOMESH_INSTANTIATE(uint8_t)
BIOMESH_INSTANTIATE(int16_t)
BIOMESH_INSTANTIATE(uint16_t)
BIOMESH_INSTANTIATE(int32_t)
#undef BIOMESH_INSTANTIATE
} // namespace biomesh
