// Decimation in blocks on all threads (decimate_in_blocks, decimate_internal.h).
#include "decimate_internal.h"

#include <chrono>

namespace biomesh
{
namespace decimate_detail
{
namespace
{
void add_counts(DecimateReport& to, const DecimateReport& r)
{
  to.collapses += r.collapses;
  to.rejected_thickness += r.rejected_thickness;
  to.flips += r.flips;
  to.relaxed_moves += r.relaxed_moves;
  to.valence3_removed += r.valence3_removed;
  to.rejected_topology += r.rejected_topology;
  to.rejected_normal += r.rejected_normal;
  to.rejected_angle += r.rejected_angle;
  to.rejected_intersection += r.rejected_intersection;
  to.rejected_length += r.rejected_length;
  to.rejected_error += r.rejected_error;
  to.rejected_wedge += r.rejected_wedge;
  to.max_error_used = std::max(to.max_error_used, r.max_error_used);
}

// Seam vertices and the vertices within this many edges of them are free in the seam pass.
constexpr int kSeamRings = 3;
} // namespace

// The automatic block count: one block under kSerialFaces triangles, else two per
// kPairFaces begun, at most 8 (the count must not depend on the threads: the result depends
// on it).
constexpr int64_t kSerialFaces = 100000, kPairFaces = 800000;

int block_count(const SurfaceMesh& s, const DecimateParams& p)
{
  if (p.blocks > 0)
    return p.blocks;
  const int64_t f = s.face_count();
  if (f < kSerialFaces)
    return 1;
  return int(std::min<int64_t>(8, 2 * ((f + kPairFaces - 1) / kPairFaces)));
}

// The axis the slabs are cut across: the one with the most voxels (the points' box over the voxel
// spacing), or the longest when the spacing is unknown. The longest axis in millimetres was the
// rule before: on a CT with thick slices it can be the axis with the fewest voxels, and slabs
// across it left far more triangles below the angle bound than the serial decimation, up to
// 60 mm from the seams (a thorax at 0.7 x 0.7 x 2.5 mm, 96x96x111 voxels, four slabs: 9,402
// across z, 876 across x, 1,358 across y, 2,397 serial). Cutting across only the finest-spaced
// axes was tried and dropped: the thorax at 128x128x111 and 2.8 x 2.8 x 2.5 mm was then cut
// across z and its tets ended at SJ 0.156 instead of 0.208. (Measuring the spacing from the
// faired surface was tried too: fairing shortens the in-plane edges of curved walls, so an
// isotropic torso measured 0.78, 0.78, 1.0 and a 3 x 1 x 1 volume 1.5, 1.0, 1.0.) Not solved:
// that 96x96x111 thorax has more voxels along z (111) than along x (96), so this rule still cuts
// it across z (9,402 in four slabs); the 256x256x111 copy and the 512 go across x.
int cut_axis(const SurfaceMesh& s, const std::array<double, 3>& spacing)
{
  double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
  for (int64_t v = 0; v < s.point_count(); ++v)
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], s.points[size_t(3 * v + k)]);
      hi[k] = std::max(hi[k], s.points[size_t(3 * v + k)]);
    }
  const bool known = spacing[0] > 0 && spacing[1] > 0 && spacing[2] > 0;
  int axis = 0;
  double most = -1;
  for (int k = 0; k < 3; ++k)
  {
    const double n = (hi[k] - lo[k]) / (known ? spacing[size_t(k)] : 1.0);
    if (n > most)
    {
      most = n;
      axis = k;
    }
  }
  return axis;
}

// Decimation in blocks, on all threads: the faces are cut into `blocks` slabs of about equal
// count across the cut axis (cut_axis(); by their centroids); each slab is decimated (all
// passes, the finish included) with the vertices it shares with another slab held, in
// parallel; then one pass over the merged surface decimates the seams: only the seam vertices
// and those within kSeamRings edges of them are free there. Thickness and median edge are the
// whole input's. The result depends on the block count, never on the thread count. `src` gets
// the output points' input ids.
SurfaceMesh decimate_in_blocks(const SurfaceMesh& s, const DecimateParams& q, int blocks,
  int64_t target, const WholeInput& whole, DecimateReport& r, std::vector<int64_t>& src,
  PassTimes& times, const ProgressRange& prog)
{
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const std::vector<double>& thickness = whole.thickness;
  const std::vector<decimate_detail::Quadric>& q0 = whole.quadrics;
  const double medianEdge = whole.median_edge;
  const int64_t nf = s.face_count(), nv = s.point_count();
  const bool finishing = q.finish_angle > q.min_angle;
  const int axis = cut_axis(s, q.voxel_spacing);
  r.block_axis = axis;
  std::vector<double> c(static_cast<size_t>(nf));
  for (int64_t f = 0; f < nf; ++f)
    c[size_t(f)] = (s.points[size_t(3 * s.faces[size_t(3 * f)] + axis)] +
                     s.points[size_t(3 * s.faces[size_t(3 * f + 1)] + axis)] +
                     s.points[size_t(3 * s.faces[size_t(3 * f + 2)] + axis)]) /
                   3.0;
  std::vector<double> cuts;
  {
    std::vector<double> sorted = c;
    for (int b = 1; b < blocks; ++b)
    {
      const auto k = std::ptrdiff_t(int64_t(b) * nf / blocks);
      std::nth_element(sorted.begin(), sorted.begin() + k, sorted.end());
      cuts.push_back(sorted[size_t(k)]);
    }
    std::sort(cuts.begin(), cuts.end());
  }
  std::vector<int> faceBlock(static_cast<size_t>(nf));
  std::vector<int> firstBlock(size_t(nv), -1);
  std::vector<char> seam(size_t(nv), 0), pin(size_t(nv), 0);
  for (int64_t id : q.pinned)
    pin[size_t(id)] = 1;
  for (int64_t f = 0; f < nf; ++f)
  {
    const int b = int(std::upper_bound(cuts.begin(), cuts.end(), c[size_t(f)]) - cuts.begin());
    faceBlock[size_t(f)] = b;
    for (int i = 0; i < 3; ++i)
    {
      const int64_t v = s.faces[size_t(3 * f + i)];
      if (firstBlock[size_t(v)] < 0)
        firstBlock[size_t(v)] = b;
      else if (firstBlock[size_t(v)] != b)
        seam[size_t(v)] = 1;
    }
  }
  struct Block
  {
    SurfaceMesh in, out;
    std::vector<int64_t> ids, src; // in's points' input ids; out's points' ids in `in`
    DecimateParams p;
    std::vector<double> thickness;
    std::vector<decimate_detail::Quadric> quadrics; // in's, then out's
    DecimateReport r;
  };
  std::vector<Block> B(static_cast<size_t>(blocks));
  {
    std::vector<int64_t> local(size_t(nv), -1);
    for (int b = 0; b < blocks; ++b)
    {
      Block& k = B[size_t(b)];
      k.p = q;
      k.p.pinned.clear();
      for (int64_t f = 0; f < nf; ++f)
      {
        if (faceBlock[size_t(f)] != b)
          continue;
        for (int i = 0; i < 3; ++i)
        {
          const int64_t v = s.faces[size_t(3 * f + i)];
          if (local[size_t(v)] < 0)
          {
            local[size_t(v)] = int64_t(k.ids.size());
            k.ids.push_back(v);
          }
          k.in.faces.push_back(local[size_t(v)]);
        }
        k.in.materials.push_back(s.materials[size_t(2 * f)]);
        k.in.materials.push_back(s.materials[size_t(2 * f + 1)]);
      }
      for (size_t i = 0; i < k.ids.size(); ++i)
      {
        const int64_t v = k.ids[i];
        k.in.points.insert(
          k.in.points.end(), s.points.begin() + 3 * v, s.points.begin() + 3 * v + 3);
        if (seam[size_t(v)] || pin[size_t(v)])
          k.p.pinned.push_back(int64_t(i));
        if (!thickness.empty())
          k.thickness.push_back(thickness[size_t(v)]);
        k.quadrics.push_back(q0[size_t(v)]);
        local[size_t(v)] = -1;
      }
    }
  }
  release_free_memory();
  times.setup += seconds_since(t0);
  const auto t1 = Clock::now();
  parallel_for(blocks, 1,
    [&](int64_t b0, int64_t b1)
    {
      for (int64_t b = b0; b < b1; ++b)
      {
        Block& k = B[size_t(b)];
        if (k.in.face_count() == 0)
          continue;
        DecimatorSetup setup;
        setup.thickness = k.thickness.empty() ? nullptr : &k.thickness;
        setup.median_edge = medianEdge;
        setup.quadrics = &k.quadrics;
        const int64_t target =
          int64_t(std::ceil(double(k.in.face_count()) * (1.0 - q.target_reduction)));
        Decimator d(k.in, k.p, k.r, setup);
        k.in = SurfaceMesh(); // copied by the decimator
        // (No progress from the workers: a caller's callback need not be thread-safe.)
        const ProgressFn none;
        d.run(target, ProgressRange(none));
        clean_up(d, k.p, k.r);
        if (finishing)
          finish(d, k.p, k.r);
        k.out = d.result();
        k.src = d.result_sources();
        k.quadrics = d.result_quadrics();
      }
    });
  times.collapse += seconds_since(t1);
  prog(0.8);
  const auto t2 = Clock::now();
  // The merged surface: the surviving input points in input order (seam points once: held in
  // every block, they are where the input has them), then the blocks' faces in block order.
  std::vector<int64_t> merged(size_t(nv), -1);
  std::vector<double> where(size_t(3 * nv));
  for (const Block& k : B)
    for (size_t j = 0; j < k.src.size(); ++j)
    {
      const int64_t v = k.ids[size_t(k.src[j])];
      merged[size_t(v)] = 0;
      std::copy(k.out.points.begin() + 3 * std::ptrdiff_t(j),
        k.out.points.begin() + 3 * std::ptrdiff_t(j) + 3, where.begin() + 3 * v);
    }
  SurfaceMesh m;
  std::vector<int64_t> mergedSrc;
  std::vector<decimate_detail::Quadric> mergedQ;
  for (int64_t v = 0; v < nv; ++v)
    if (merged[size_t(v)] == 0)
    {
      merged[size_t(v)] = int64_t(mergedSrc.size());
      mergedSrc.push_back(v);
      mergedQ.push_back(q0[size_t(v)]);
      m.points.insert(m.points.end(), where.begin() + 3 * v, where.begin() + 3 * v + 3);
    }
  for (Block& k : B)
  {
    // Each block adds what it merged into a point (its quadric less the starting one).
    for (size_t j = 0; j < k.src.size(); ++j)
    {
      const int64_t v = k.ids[size_t(k.src[j])];
      auto& q = mergedQ[size_t(merged[size_t(v)])].q;
      for (int i = 0; i < 10; ++i)
        q[i] += k.quadrics[j].q[i] - q0[size_t(v)].q[i];
    }
    for (int64_t id : k.out.faces)
      m.faces.push_back(merged[size_t(k.ids[size_t(k.src[size_t(id)])])]);
    m.materials.insert(m.materials.end(), k.out.materials.begin(), k.out.materials.end());
    add_counts(r, k.r);
    k = Block();
  }
  // What the workers freed goes back too: later stages allocate on this thread.
  release_free_memory();
  // The seam pass: free only near the seams (and never the caller's pins).
  const int64_t mv = m.point_count();
  std::vector<int> ring(size_t(mv), -1);
  std::vector<int64_t> front;
  for (int64_t v = 0; v < mv; ++v)
    if (seam[size_t(mergedSrc[size_t(v)])])
    {
      ring[size_t(v)] = 0;
      front.push_back(v);
    }
  const auto rings = vertex_rings(m);
  for (int level = 1; level <= kSeamRings; ++level)
  {
    std::vector<int64_t> next;
    for (int64_t v : front)
      for (int64_t w : rings[size_t(v)])
        if (ring[size_t(w)] < 0)
        {
          ring[size_t(w)] = level;
          next.push_back(w);
        }
    front.swap(next);
  }
  DecimateParams p2 = q;
  p2.pinned.clear();
  std::vector<double> thickness2;
  for (int64_t v = 0; v < mv; ++v)
  {
    const int64_t g = mergedSrc[size_t(v)];
    if (ring[size_t(v)] < 0 || pin[size_t(g)])
      p2.pinned.push_back(v);
    if (!thickness.empty())
      thickness2.push_back(thickness[size_t(g)]);
  }
  DecimatorSetup setup;
  setup.thickness = thickness2.empty() ? nullptr : &thickness2;
  setup.median_edge = medianEdge;
  setup.quadrics = &mergedQ;
  DecimateReport r2;
  Decimator d(m, p2, r2, setup);
  times.setup += seconds_since(t2);
  const auto t3 = Clock::now();
  d.run(target, ProgressRange(prog.sub(0.8, 0.95)));
  times.collapse += seconds_since(t3);
  const auto t4 = Clock::now();
  clean_up(d, p2, r2);
  if (finishing)
    finish(d, p2, r2);
  add_counts(r, r2);
  SurfaceMesh out = d.result();
  src = d.result_sources();
  for (int64_t& v : src)
    v = mergedSrc[size_t(v)];
  times.cleanup += seconds_since(t4);
  return out;
}
} // namespace decimate_detail
} // namespace biomesh
