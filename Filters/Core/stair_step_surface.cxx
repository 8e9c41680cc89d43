#include "stair_step_surface.h"

#include <algorithm>

#include "errors.h"
#include "parallel.h"

namespace biomesh
{
namespace
{
// Labels with the outside of the volume reading as background.
struct PaddedLabels
{
  const int32_t* L;
  int64_t nx, ny, nz;
  int32_t bg;
  int32_t operator()(int64_t i, int64_t j, int64_t k) const
  {
    if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz)
    {
      return bg;
    }
    return L[i + nx * (j + ny * k)];
  }
};

// Compact ids of the used voxel corners: a bit per corner plus per-word ranks, so that
// id = rowStart + wordRank + popcount(bits below) in O(1) with ~1.6 bits per corner.
struct CornerIndex
{
  int64_t cx = 0, cy = 0, cz = 0, wpr = 0;
  std::vector<uint64_t> bits;
  std::vector<uint32_t> wordRank;
  std::vector<int64_t> rowStart;

  int64_t id(int64_t i, int64_t j, int64_t k) const
  {
    const int64_t row = j + cy * k;
    const int64_t w = row * wpr + (i >> 6);
    const uint64_t below = (uint64_t(1) << (i & 63)) - 1;
    return rowStart[size_t(row)] + wordRank[size_t(w)] +
           int64_t(__builtin_popcountll(bits[size_t(w)] & below));
  }
};

// Calls emit(a, b, c, d, lo, hi) for each boundary face of slab k in a fixed order; corners a..d
// are given so that the quad's normal points from label lo to label hi.
template <typename Emit>
void slab_faces(const PaddedLabels& L, const CornerIndex& C, int64_t k, Emit&& emit)
{
  const int64_t nx = L.nx, ny = L.ny, nz = L.nz;
  // z-faces on plane k: between voxel (i,j,k-1) below and (i,j,k) above; +z normal order.
  for (int64_t j = 0; j < ny; ++j)
  {
    for (int64_t i = 0; i < nx; ++i)
    {
      const int32_t below = L(i, j, k - 1), above = L(i, j, k);
      if (below != above)
      {
        const int64_t a = C.id(i, j, k), b = C.id(i + 1, j, k), c = C.id(i + 1, j + 1, k),
                      d = C.id(i, j + 1, k);
        if (below < above)
        {
          emit(a, b, c, d, below, above);
        }
        else
        {
          emit(a, d, c, b, above, below);
        }
      }
    }
  }
  if (k >= nz)
  {
    return;
  }
  // x-faces of voxel layer k: between (i-1,j,k) and (i,j,k); +x normal order.
  for (int64_t j = 0; j < ny; ++j)
  {
    for (int64_t i = 0; i <= nx; ++i)
    {
      const int32_t left = L(i - 1, j, k), right = L(i, j, k);
      if (left != right)
      {
        const int64_t a = C.id(i, j, k), b = C.id(i, j + 1, k), c = C.id(i, j + 1, k + 1),
                      d = C.id(i, j, k + 1);
        if (left < right)
        {
          emit(a, b, c, d, left, right);
        }
        else
        {
          emit(a, d, c, b, right, left);
        }
      }
    }
  }
  // y-faces of voxel layer k: between (i,j-1,k) and (i,j,k); +y normal order.
  for (int64_t j = 0; j <= ny; ++j)
  {
    for (int64_t i = 0; i < nx; ++i)
    {
      const int32_t front = L(i, j - 1, k), back = L(i, j, k);
      if (front != back)
      {
        const int64_t a = C.id(i, j, k), b = C.id(i, j, k + 1), c = C.id(i + 1, j, k + 1),
                      d = C.id(i + 1, j, k);
        if (front < back)
        {
          emit(a, b, c, d, front, back);
        }
        else
        {
          emit(a, d, c, b, back, front);
        }
      }
    }
  }
}
} // namespace

SurfaceMesh stair_step_surface(
  const LabelVolume& input, const StairStepParams& params, const ProgressFn& progress)
{
  validate(input);
  ProgressRange report(progress);
  if (params.resample < 1)
  {
    throw InvalidInputError("resample factor must be at least 1");
  }

  // Resampling and label filtering make a working copy only when they change something.
  LabelVolume work;
  const LabelVolume* vol = &input;
  if (params.resample > 1 || !params.keep.empty())
  {
    ResampleParams rp;
    rp.factor = params.resample;
    rp.background = params.background;
    if (!params.keep.empty())
    {
      work = input;
      keep_labels(work, params.keep, params.background);
      if (params.resample > 1)
      {
        work = resample_majority(work, rp);
      }
    }
    else
    {
      work = resample_majority(input, rp);
    }
    vol = &work;
  }
  report(0.1);

  const int64_t nx = vol->dims[0], ny = vol->dims[1], nz = vol->dims[2];
  const PaddedLabels L{ vol->labels.data(), nx, ny, nz, params.background };

  CornerIndex C;
  C.cx = nx + 1;
  C.cy = ny + 1;
  C.cz = nz + 1;
  C.wpr = (C.cx + 63) / 64;
  const int64_t rows = C.cy * C.cz;
  C.bits.assign(size_t(rows * C.wpr), 0);
  C.wordRank.assign(size_t(rows * C.wpr), 0);
  C.rowStart.assign(size_t(rows + 1), 0);

  // Pass 1: a corner is used when the 2x2x2 voxels around it do not all carry one label.
  parallel_for(C.cz, 1,
    [&](int64_t k0, int64_t k1)
    {
      for (int64_t k = k0; k < k1; ++k)
      {
        for (int64_t j = 0; j < C.cy; ++j)
        {
          const int64_t row = j + C.cy * k;
          uint64_t* w = C.bits.data() + row * C.wpr;
          int64_t count = 0;
          for (int64_t i = 0; i < C.cx; ++i)
          {
            const int32_t l0 = L(i - 1, j - 1, k - 1);
            const bool used = L(i, j - 1, k - 1) != l0 || L(i - 1, j, k - 1) != l0 ||
                              L(i, j, k - 1) != l0 || L(i - 1, j - 1, k) != l0 ||
                              L(i, j - 1, k) != l0 || L(i - 1, j, k) != l0 || L(i, j, k) != l0;
            if (used)
            {
              w[i >> 6] |= uint64_t(1) << (i & 63);
            }
          }
          uint32_t* r = C.wordRank.data() + row * C.wpr;
          for (int64_t q = 0; q < C.wpr; ++q)
          {
            r[q] = uint32_t(count);
            count += __builtin_popcountll(w[q]);
          }
          C.rowStart[size_t(row + 1)] = count;
        }
      }
    });
  for (int64_t row = 0; row < rows; ++row)
  {
    C.rowStart[size_t(row + 1)] += C.rowStart[size_t(row)];
  }
  const int64_t npoints = C.rowStart[size_t(rows)];
  report(0.3);

  SurfaceMesh out;
  out.verts_per_face = params.triangles ? 3 : 4;
  out.points.resize(size_t(npoints * 3));
  const auto& sp = vol->spacing;
  const auto& org = vol->origin;
  parallel_for(C.cz, 1,
    [&](int64_t k0, int64_t k1)
    {
      for (int64_t k = k0; k < k1; ++k)
      {
        for (int64_t j = 0; j < C.cy; ++j)
        {
          const int64_t row = j + C.cy * k;
          int64_t id = C.rowStart[size_t(row)];
          for (int64_t q = 0; q < C.wpr; ++q)
          {
            uint64_t w = C.bits[size_t(row * C.wpr + q)];
            while (w)
            {
              const int64_t i = q * 64 + __builtin_ctzll(w);
              w &= w - 1;
              double* p = out.points.data() + 3 * id++;
              p[0] = org[0] + (double(i) - 0.5) * sp[0];
              p[1] = org[1] + (double(j) - 0.5) * sp[1];
              p[2] = org[2] + (double(k) - 0.5) * sp[2];
            }
          }
        }
      }
    });
  report(0.45);

  // Pass 2: count faces per slab; pass 3: write them at their slab's offset.
  const int64_t slabs = nz + 1;
  std::vector<int64_t> offset(size_t(slabs + 1), 0);
  parallel_for(slabs, 1,
    [&](int64_t k0, int64_t k1)
    {
      for (int64_t k = k0; k < k1; ++k)
      {
        int64_t n = 0;
        slab_faces(L, C, k, [&](int64_t, int64_t, int64_t, int64_t, int32_t, int32_t) { ++n; });
        offset[size_t(k + 1)] = n;
      }
    });
  for (int64_t k = 0; k < slabs; ++k)
  {
    offset[size_t(k + 1)] += offset[size_t(k)];
  }
  const int64_t nquads = offset[size_t(slabs)];
  report(0.6);

  // A quad is written as two triangles (a,b,c), (a,c,d) with the quad's orientation.
  const int per = params.triangles ? 2 : 1;
  const int idsPerQuad = params.triangles ? 6 : 4;
  out.faces.resize(size_t(nquads * idsPerQuad));
  out.materials.resize(size_t(nquads * per * 2));
  parallel_for(slabs, 1,
    [&](int64_t k0, int64_t k1)
    {
      for (int64_t k = k0; k < k1; ++k)
      {
        int64_t q = offset[size_t(k)];
        slab_faces(L, C, k,
          [&](int64_t a, int64_t b, int64_t c, int64_t d, int32_t lo, int32_t hi)
          {
            int64_t* f = out.faces.data() + idsPerQuad * q;
            int32_t* m = out.materials.data() + 2 * per * q;
            if (per == 2)
            {
              const int64_t ids[6] = { a, b, c, a, c, d };
              std::copy(ids, ids + 6, f);
              m[0] = m[2] = lo;
              m[1] = m[3] = hi;
            }
            else
            {
              f[0] = a;
              f[1] = b;
              f[2] = c;
              f[3] = d;
              m[0] = lo;
              m[1] = hi;
            }
            ++q;
          });
      }
    });
  report(1.0);
  return out;
}
} // namespace biomesh
