#include "tet_blocks.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "cell_metrics.h"
#include "errors.h"
#include "parallel.h"

namespace biomesh
{
int BlockPartition::block_of_slice(int64_t s) const
{
  return int(std::upper_bound(cuts.begin(), cuts.end(), s) - cuts.begin());
}

int BlockPartition::block_of_label(int32_t v) const
{
  if (v == background)
    return -1;
  return int((int64_t(v) - int64_t(min_label)) / stride);
}

int32_t BlockPartition::original_label(int32_t v) const
{
  if (v == background)
    return v;
  return int32_t(int64_t(v) - int64_t(block_of_label(v)) * stride);
}

int32_t BlockPartition::block_label(int32_t l, int b) const
{
  if (l == background)
    return l;
  return int32_t(int64_t(l) + int64_t(b) * stride);
}

namespace
{
// Label of voxel (slice s along axis a, in-plane position u, v).
template <typename T>
struct SliceAccess
{
  const LabelView<T>& L;
  int a, u, v; // the axis and the two in-plane axes
  int64_t stride[3];
  explicit SliceAccess(const LabelView<T>& l, int axis)
    : L(l)
    , a(axis)
    , u((axis + 1) % 3)
    , v((axis + 2) % 3)
  {
    stride[0] = 1;
    stride[1] = l.dims[0];
    stride[2] = l.dims[0] * l.dims[1];
  }
  int32_t at(int64_t s, int64_t i, int64_t j) const
  {
    return int32_t(L.labels[s * stride[a] + i * stride[u] + j * stride[v]]);
  }
};
} // namespace

template <typename T>
BlockPartition plan_blocks(const LabelView<T>& labels, int blocks, int32_t background)
{
  if (blocks < 1)
    throw InvalidInputError("the block count must be at least 1, got " + std::to_string(blocks));
  BlockPartition part;
  part.background = background;
  // Across the axis with the most voxels (the last of equals: z slices are contiguous).
  int axis = 2;
  for (int k = 1; k >= 0; --k)
    if (labels.dims[size_t(k)] > labels.dims[size_t(axis)])
      axis = k;
  part.axis = axis;
  const SliceAccess<T> acc(labels, axis);
  const int64_t n = labels.dims[size_t(axis)];
  const int64_t nu = labels.dims[size_t(acc.u)], nv = labels.dims[size_t(acc.v)];

  // Label range (with the background, which stays as it is in every block).
  int64_t lo = background, hi = background;
  std::vector<int64_t> fg(size_t(n), 0);
  for (int64_t s = 0; s < n; ++s)
    for (int64_t j = 0; j < nv; ++j)
      for (int64_t i = 0; i < nu; ++i)
      {
        const int32_t l = acc.at(s, i, j);
        lo = std::min<int64_t>(lo, l);
        hi = std::max<int64_t>(hi, l);
        fg[size_t(s)] += l != background;
      }
  part.min_label = int32_t(lo);
  part.stride = hi - lo + 1;
  blocks = int(std::min<int64_t>(blocks, n / 4));
  if (blocks > 1 && hi + int64_t(blocks - 1) * part.stride > std::numeric_limits<int32_t>::max())
    throw InvalidInputError("the labels span " + std::to_string(part.stride) +
                            " values: " + std::to_string(blocks) +
                            " block copies of them do not fit in 32-bit labels");
  if (blocks <= 1)
    return part;

  std::vector<int64_t> cum(size_t(n) + 1, 0);
  for (int64_t s = 0; s < n; ++s)
    cum[size_t(s) + 1] = cum[size_t(s)] + fg[size_t(s)];
  const int64_t total = cum[size_t(n)];
  // The cost of a cut before slice c: seam pixels (the same material on both sides) with an
  // interface parallel to the plane within two voxels on either side.
  auto cost = [&](int64_t c)
  {
    int64_t bad = 0;
    for (int64_t j = 0; j < nv; ++j)
      for (int64_t i = 0; i < nu; ++i)
      {
        const int32_t m = acc.at(c, i, j);
        if (m == background || acc.at(c - 1, i, j) != m)
          continue;
        bool parallel = false;
        for (int64_t d = 1; d <= 2 && !parallel; ++d)
        {
          if (c - 1 - d >= 0 && acc.at(c - 1 - d, i, j) != m)
            parallel = true;
          if (c + d < n && acc.at(c + d, i, j) != m)
            parallel = true;
        }
        bad += parallel;
      }
    return bad;
  };
  const int64_t minThick = 4;
  const int64_t window = std::max<int64_t>(1, n / (8 * blocks));
  int64_t prev = 0;
  for (int k = 1; k < blocks; ++k)
  {
    // The balanced plane: where the foreground count crosses k / blocks of the total (by
    // slices when there is no foreground).
    int64_t c0;
    if (total > 0)
    {
      const int64_t target = (total * k + blocks / 2) / blocks;
      c0 = int64_t(std::lower_bound(cum.begin(), cum.end(), target) - cum.begin());
    }
    else
      c0 = (n * k + blocks / 2) / blocks;
    const int64_t lowest = prev + minThick, highest = n - minThick * (blocks - k);
    if (lowest > highest)
      break;
    c0 = std::clamp(c0, lowest, highest);
    int64_t best = c0, bestCost = cost(c0);
    for (int64_t d = 1; d <= window; ++d)
      for (const int64_t c : { c0 - d, c0 + d })
      {
        if (c < lowest || c > highest)
          continue;
        const int64_t cc = cost(c);
        if (cc < bestCost)
        {
          best = c;
          bestCost = cc;
        }
      }
    part.cuts.push_back(best);
    prev = best;
  }
  return part;
}

template <typename T>
LabelVolume block_labels(const LabelView<T>& labels, const BlockPartition& part)
{
  LabelVolume out;
  out.dims = labels.dims;
  out.spacing = labels.spacing;
  out.origin = labels.origin;
  out.labels.resize(size_t(labels.voxel_count()));
  const int64_t nx = labels.dims[0], nxy = labels.dims[0] * labels.dims[1];
  parallel_for(labels.dims[2], 1,
    [&](int64_t k0, int64_t k1)
    {
      for (int64_t k = k0; k < k1; ++k)
        for (int64_t j = 0; j < labels.dims[1]; ++j)
          for (int64_t i = 0; i < nx; ++i)
          {
            const int64_t idx = i + nx * j + nxy * k;
            const int64_t s = part.axis == 0 ? i : part.axis == 1 ? j : k;
            out.labels[size_t(idx)] =
              part.block_label(int32_t(labels.labels[idx]), part.block_of_slice(s));
          }
    });
  return out;
}

VolumeMesh tetrahedralize_blocks(const SurfaceMesh& s, const TetrahedralizeParams& params,
  const BlockPartition& part, TetrahedralizeReport* report, BlockTetReport* blockReport,
  const ProgressFn& progress, int only)
{
  if (s.verts_per_face != 3)
    throw InvalidInputError("tetrahedralize: the surface must be made of triangles");
  if (!params.electrodes.empty() || !params.extra_points.empty())
    throw InvalidInputError("block meshing does not take electrodes or extra points");
  ProgressRange prog(progress);
  const int nb = part.blocks();
  const int32_t bg = part.background;
  if (only >= nb)
    throw InvalidInputError("block " + std::to_string(only + 1) +
                            " asked for, but the volume is cut into " + std::to_string(nb));

  // One size for every block's inside: that of the whole surface.
  TetrahedralizeParams base = params;
  base.keep_boundary = true;
  if (base.interior_edge_factor > 0 && base.max_volume == 0)
    base.max_volume = interior_max_volume(s, base.interior_edge_factor);
  base.interior_edge_factor = 0;

  // Which blocks' parts of the surface use each point (a part: the faces with one of the
  // block's labels on a side): its seam points are those of two blocks' parts, also where two
  // blocks touch only at a point or an edge. The merged mesh's surface points: those a face
  // uses, in the surface's order.
  const int64_t np = s.point_count();
  std::vector<int> loBlock(size_t(np), nb), hiBlock(size_t(np), -1);
  int64_t seamFaces = 0;
  for (int64_t f = 0; f < s.face_count(); ++f)
  {
    const int32_t m0 = s.materials[size_t(2 * f)], m1 = s.materials[size_t(2 * f + 1)];
    const int b0 = part.block_of_label(m0), b1 = part.block_of_label(m1);
    if (b0 >= 0 && b1 >= 0 && b0 != b1 && part.original_label(m0) == part.original_label(m1))
      ++seamFaces;
    for (const int b : { b0, b1 })
      if (b >= 0)
        for (int i = 0; i < 3; ++i)
        {
          const int64_t g = s.faces[size_t(3 * f + i)];
          loBlock[size_t(g)] = std::min(loBlock[size_t(g)], b);
          hiBlock[size_t(g)] = std::max(hiBlock[size_t(g)], b);
        }
  }
  std::vector<int64_t> mergedOf(size_t(np), -1);
  VolumeMesh out;
  for (int64_t g = 0; g < np; ++g)
    if (hiBlock[size_t(g)] >= 0)
    {
      mergedOf[size_t(g)] = out.point_count();
      out.points.insert(out.points.end(), s.points.begin() + 3 * g, s.points.begin() + 3 * g + 3);
    }

  // Each block's part of the surface, for the blocks to mesh, with the other blocks' labels as
  // empty space (the face turned where that changes which label is the smaller).
  std::vector<SurfaceMesh> subs(static_cast<size_t>(nb));
  std::vector<std::vector<int64_t>> globalOf(static_cast<size_t>(nb));
  std::vector<int64_t> localOf(size_t(np), -1);
  for (int b = only >= 0 ? only : 0; b < (only >= 0 ? only + 1 : nb); ++b)
  {
    SurfaceMesh& sub = subs[size_t(b)];
    std::fill(localOf.begin(), localOf.end(), -1);
    for (int64_t f = 0; f < s.face_count(); ++f)
    {
      const int32_t m0 = s.materials[size_t(2 * f)], m1 = s.materials[size_t(2 * f + 1)];
      const int b0 = part.block_of_label(m0), b1 = part.block_of_label(m1);
      if (b0 != b && b1 != b)
        continue;
      const int32_t n0 = b0 == b ? m0 : bg, n1 = b1 == b ? m1 : bg;
      int64_t ids[3];
      for (int i = 0; i < 3; ++i)
      {
        const int64_t g = s.faces[size_t(3 * f + i)];
        if (localOf[size_t(g)] < 0)
        {
          localOf[size_t(g)] = int64_t(globalOf[size_t(b)].size());
          globalOf[size_t(b)].push_back(g);
          sub.points.insert(
            sub.points.end(), s.points.begin() + 3 * g, s.points.begin() + 3 * g + 3);
        }
        ids[i] = localOf[size_t(g)];
      }
      if (n0 < n1)
      {
        sub.faces.insert(sub.faces.end(), { ids[0], ids[1], ids[2] });
        sub.materials.insert(sub.materials.end(), { n0, n1 });
      }
      else
      {
        sub.faces.insert(sub.faces.end(), { ids[0], ids[2], ids[1] });
        sub.materials.insert(sub.materials.end(), { n1, n0 });
      }
    }
  }

  std::vector<VolumeMesh> meshes(static_cast<size_t>(nb));
  std::vector<TetrahedralizeReport> reps(static_cast<size_t>(nb));
  std::vector<double> seconds(size_t(nb), 0);
  auto run = [&](int b)
  {
    TetrahedralizeParams pb = base;
    pb.max_volume_per_material.clear();
    pb.size_per_material.clear();
    for (const auto& kv : params.max_volume_per_material)
      pb.max_volume_per_material[part.block_label(kv.first, b)] = kv.second;
    for (const auto& kv : params.size_per_material)
      pb.size_per_material[part.block_label(kv.first, b)] = kv.second;
    const std::string where =
      "block " + std::to_string(b + 1) + " of " + std::to_string(nb) + " (slices " +
      std::to_string(b == 0 ? 0 : part.cuts[size_t(b - 1)]) + " to " +
      (b + 1 < nb ? std::to_string(part.cuts[size_t(b)] - 1) : std::string("the last")) +
      " along " + "xyz"[part.axis] + "): ";
    const auto t0 = std::chrono::steady_clock::now();
    try
    {
      if (subs[size_t(b)].face_count() > 0)
        meshes[size_t(b)] = tetrahedralize(subs[size_t(b)], pb, &reps[size_t(b)]);
    }
    catch (const TopologyError& e)
    {
      throw TopologyError(where + e.what());
    }
    catch (const SolverError& e)
    {
      throw SolverError(where + e.what());
    }
    catch (const InvalidInputError& e)
    {
      throw InvalidInputError(where + e.what());
    }
    seconds[size_t(b)] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const auto t0 = std::chrono::steady_clock::now();
  if (only >= 0)
    run(only);
  else if (base.isolate)
    parallel_for(nb, 1,
      [&](int64_t b0, int64_t b1)
      {
        for (int64_t b = b0; b < b1; ++b)
          run(int(b));
      });
  else
    for (int b = 0; b < nb; ++b)
    {
      run(b); // TetGen in this process: one run at a time
      prog(double(b + 1) / nb);
    }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Merge by the surface's point ids; the blocks' inner points follow in block order.
  if (blockReport)
  {
    blockReport->block_tets.assign(size_t(nb), 0);
    blockReport->block_seconds = seconds;
    blockReport->seam_faces = seamFaces;
  }
  TetrahedralizeReport merged;
  if (only >= 0)
  {
    // One block alone: its mesh with the input labels, its nodes' ids in the merged numbering
    // (-1 for its inner nodes), and its seam nodes.
    VolumeMesh m = std::move(meshes[size_t(only)]);
    for (int32_t& l : m.material)
      l = part.original_label(l);
    const std::vector<int64_t>& gl = globalOf[size_t(only)];
    if (blockReport)
    {
      blockReport->block_tets[size_t(only)] = m.cell_count();
      blockReport->merged_ids.assign(size_t(m.point_count()), -1);
      for (size_t i = 0; i < gl.size(); ++i)
      {
        const int64_t g = gl[i];
        blockReport->merged_ids[i] = mergedOf[size_t(g)];
        if (loBlock[size_t(g)] != hiBlock[size_t(g)])
        {
          blockReport->seam_nodes.push_back(int64_t(i));
          blockReport->seam_neighbours.push_back(
            loBlock[size_t(g)] == only ? hiBlock[size_t(g)] : loBlock[size_t(g)]);
        }
      }
      blockReport->merged_surface_points = out.point_count();
    }
    merged = reps[size_t(only)];
    for (TetrahedralizeReport::Region& reg : merged.regions)
      reg.label = part.original_label(reg.label);
    merged.seconds_mesh = wall;
    if (report)
      *report = merged;
    prog(1.0);
    return m;
  }
  for (int b = 0; b < nb; ++b)
  {
    const VolumeMesh& m = meshes[size_t(b)];
    const std::vector<int64_t>& gl = globalOf[size_t(b)];
    const int64_t nsurf = int64_t(gl.size());
    const int64_t offset = out.point_count() - nsurf;
    out.points.insert(out.points.end(), m.points.begin() + 3 * nsurf, m.points.end());
    out.cells.reserve(out.cells.size() + m.cells.size());
    for (const int64_t id : m.cells)
    {
      out.cells.push_back(id < nsurf ? mergedOf[size_t(gl[size_t(id)])] : id + offset);
    }
    for (const int32_t l : m.material)
      out.material.push_back(part.original_label(l));
    if (blockReport)
      blockReport->block_tets[size_t(b)] = m.cell_count();
    const TetrahedralizeReport& r = reps[size_t(b)];
    for (TetrahedralizeReport::Region reg : r.regions)
    {
      reg.label = part.original_label(reg.label);
      merged.regions.push_back(reg);
    }
    merged.holes += r.holes;
    merged.lattice_points += r.lattice_points;
    merged.lattice_spacing = std::max(merged.lattice_spacing, r.lattice_spacing);
    if (merged.switches.empty())
      merged.switches = r.switches;
  }
  merged.seconds_mesh = wall;
  if (blockReport)
    for (int64_t g = 0; g < np; ++g)
      if (hiBlock[size_t(g)] >= 0 && loBlock[size_t(g)] != hiBlock[size_t(g)])
        blockReport->seam_nodes.push_back(mergedOf[size_t(g)]);
  if (report)
    *report = merged;
  prog(1.0);
  return out;
}

namespace
{
// A part of a tet mesh (some of its cells) as a mesh of its own, and where its nodes come from.
struct MeshPart
{
  VolumeMesh mesh;
  std::vector<int64_t> global; // part node -> mesh node
  std::vector<int64_t> held;   // part nodes that stay
};

// The cells `cells` of m as a part; a node stays where `held` marks it (any non-zero value).
MeshPart extract_part(const VolumeMesh& m, const std::vector<int64_t>& cells,
  const std::vector<char>& held, std::vector<int64_t>& localOf)
{
  MeshPart part;
  for (const int64_t c : cells)
  {
    for (int k = 0; k < 4; ++k)
    {
      const int64_t g = m.cells[size_t(4 * c + k)];
      if (localOf[size_t(g)] < 0)
      {
        localOf[size_t(g)] = int64_t(part.global.size());
        part.global.push_back(g);
        part.mesh.points.insert(
          part.mesh.points.end(), m.points.begin() + 3 * g, m.points.begin() + 3 * g + 3);
        if (held[size_t(g)])
          part.held.push_back(localOf[size_t(g)]);
      }
      part.mesh.cells.push_back(localOf[size_t(g)]);
    }
    part.mesh.material.push_back(m.material[size_t(c)]);
  }
  for (const int64_t g : part.global)
    localOf[size_t(g)] = -1;
  return part;
}

// Improves the parts on the SMP threads (each part's improvement on one thread).
void improve_parts(
  std::vector<MeshPart>& parts, const ImproveParams& params, std::vector<ImproveReport>& reports)
{
  reports.assign(parts.size(), ImproveReport());
  parallel_for(int64_t(parts.size()), 1,
    [&](int64_t b0, int64_t b1)
    {
      for (int64_t b = b0; b < b1; ++b)
      {
        MeshPart& part = parts[size_t(b)];
        if (part.mesh.cell_count() == 0)
          continue;
        ImproveParams pb = params;
        pb.pinned = part.held;
        pb.cells.clear();
        part.mesh = improve_mesh(part.mesh, pb, &reports[size_t(b)]);
      }
    });
}

// Puts improved parts back into m: their moved nodes where they were (held ones did not move),
// their new nodes after m's, in part order, their cells in place of `cellsOf[part]`.
VolumeMesh merge_parts(const VolumeMesh& m, const std::vector<MeshPart>& parts,
  const std::vector<std::vector<int64_t>>& cellsOf)
{
  VolumeMesh out;
  out.points = m.points;
  std::vector<char> replaced(size_t(m.cell_count()), 0);
  for (const auto& cs : cellsOf)
    for (const int64_t c : cs)
      replaced[size_t(c)] = 1;
  for (int64_t c = 0; c < m.cell_count(); ++c)
    if (!replaced[size_t(c)])
    {
      out.cells.insert(out.cells.end(), m.cells.begin() + 4 * c, m.cells.begin() + 4 * c + 4);
      out.material.push_back(m.material[size_t(c)]);
    }
  for (const MeshPart& part : parts)
  {
    const int64_t nOld = int64_t(part.global.size());
    if (nOld == 0)
      continue;
    for (int64_t i = 0; i < nOld; ++i)
      std::copy(part.mesh.points.begin() + 3 * i, part.mesh.points.begin() + 3 * i + 3,
        out.points.begin() + 3 * part.global[size_t(i)]);
    const int64_t offset = out.point_count() - nOld;
    out.points.insert(
      out.points.end(), part.mesh.points.begin() + 3 * nOld, part.mesh.points.end());
    for (const int64_t id : part.mesh.cells)
      out.cells.push_back(id < nOld ? part.global[size_t(id)] : id + offset);
    out.material.insert(out.material.end(), part.mesh.material.begin(), part.mesh.material.end());
  }
  return out;
}

void add_improve_counts(ImproveReport& to, const ImproveReport& r)
{
  to.moves += r.moves;
  to.flips23 += r.flips23;
  to.edge_removals += r.edge_removals;
  to.insertions += r.insertions;
  to.edge_splits += r.edge_splits;
  to.envelope_moves += r.envelope_moves;
  to.envelope_max_offset = std::max(to.envelope_max_offset, r.envelope_max_offset);
  to.seconds_smoothing += r.seconds_smoothing;
  to.seconds_topology += r.seconds_topology;
  to.seconds_worst += r.seconds_worst;
}
} // namespace

MeshBand seam_band(
  const VolumeMesh& mesh, const std::vector<int64_t>& seeds, const std::vector<char>& alsoHeld)
{
  const int64_t np = mesh.point_count();
  std::vector<char> near(size_t(np), 0);
  for (const int64_t v : seeds)
    if (v >= 0 && v < np)
      near[size_t(v)] = 1;
  for (int ring = 0; ring < 2; ++ring)
  {
    std::vector<char> next = near;
    for (int64_t c = 0; c < mesh.cell_count(); ++c)
    {
      const int64_t* t = mesh.cells.data() + 4 * c;
      if (near[size_t(t[0])] || near[size_t(t[1])] || near[size_t(t[2])] || near[size_t(t[3])])
        for (int k = 0; k < 4; ++k)
          next[size_t(t[k])] = 1;
    }
    near.swap(next);
  }
  MeshBand band;
  std::vector<char> outside(size_t(np), 0);
  for (int64_t c = 0; c < mesh.cell_count(); ++c)
  {
    const int64_t* t = mesh.cells.data() + 4 * c;
    if (near[size_t(t[0])] && near[size_t(t[1])] && near[size_t(t[2])] && near[size_t(t[3])])
      band.cells.push_back(c);
    else
      for (int k = 0; k < 4; ++k)
        outside[size_t(t[k])] = 1;
  }
  std::vector<int64_t> index(size_t(np), -1);
  for (const int64_t c : band.cells)
    for (int k = 0; k < 4; ++k)
    {
      const int64_t v = mesh.cells[size_t(4 * c + k)];
      if (index[size_t(v)] < 0)
      {
        index[size_t(v)] = int64_t(band.nodes.size());
        band.nodes.push_back(v);
        band.held.push_back(
          outside[size_t(v)] || (size_t(v) < alsoHeld.size() && alsoHeld[size_t(v)]) ? 1 : 0);
      }
    }
  return band;
}

VolumeMesh improve_blocks(const VolumeMesh& mesh, const BlockTetReport& blocks,
  const ImproveParams& params, ImproveReport* report, const ProgressFn& progress)
{
  ProgressRange prog(progress);
  const int nb = int(blocks.block_tets.size());
  int64_t total = 0;
  for (const int64_t n : blocks.block_tets)
    total += n;
  if (nb < 2 || total != mesh.cell_count() || mesh.verts_per_cell != 4 || !params.cells.empty() ||
      !params.materials.empty() || !params.projected.empty())
    return improve_mesh(mesh, params, report, progress);
  const int64_t np = mesh.point_count();
  std::vector<char> held(size_t(np), 0);
  for (const int64_t v : blocks.seam_nodes)
    if (v >= 0 && v < np)
      held[size_t(v)] = 1;
  for (const int64_t v : params.pinned)
    if (v >= 0 && v < np)
      held[size_t(v)] = 1;
  std::vector<int64_t> localOf(size_t(np), -1);

  // 1. Each block's tets as a mesh of its own, improved with the seam nodes held.
  std::vector<std::vector<int64_t>> cellsOf(static_cast<size_t>(nb));
  {
    int64_t c = 0;
    for (int b = 0; b < nb; ++b)
      for (int64_t k = 0; k < blocks.block_tets[size_t(b)]; ++k)
        cellsOf[size_t(b)].push_back(c++);
  }
  std::vector<MeshPart> parts;
  for (int b = 0; b < nb; ++b)
    parts.push_back(extract_part(mesh, cellsOf[size_t(b)], held, localOf));
  std::vector<ImproveReport> reps;
  improve_parts(parts, params, reps);
  VolumeMesh merged = merge_parts(mesh, parts, cellsOf);
  parts.clear();
  prog(0.8);

  // 2. The seam pass: the tets within two rings of the seam nodes, as one part whose nodes stay
  // where tets outside it use them (the seam nodes and their first ring move).
  const int64_t nm = merged.point_count();
  std::vector<char> pinnedMask(size_t(nm), 0);
  for (const int64_t v : params.pinned)
    if (v >= 0 && v < nm)
      pinnedMask[size_t(v)] = 1;
  const MeshBand sb = seam_band(merged, blocks.seam_nodes, pinnedMask);
  std::vector<std::vector<int64_t>> band{ sb.cells };
  std::vector<char> outside(size_t(nm), 0);
  for (size_t i = 0; i < sb.nodes.size(); ++i)
    outside[size_t(sb.nodes[i])] = sb.held[i];
  localOf.assign(size_t(nm), -1);
  std::vector<MeshPart> seam;
  seam.push_back(extract_part(merged, band[0], outside, localOf));
  std::vector<ImproveReport> seamRep;
  improve_parts(seam, params, seamRep);
  VolumeMesh out = merge_parts(merged, seam, band);
  if (report)
  {
    *report = seamRep[0];
    report->inverted_before = 0;
    for (const ImproveReport& r : reps)
    {
      add_improve_counts(*report, r);
      report->inverted_before += r.inverted_before;
    }
    report->inverted_after = count_inverted(out);
  }
  prog(1.0);
  return out;
}

#define BIOMESH_TET_BLOCKS(T)                                                                      \
  template BlockPartition plan_blocks<T>(const LabelView<T>&, int, int32_t);                       \
  template LabelVolume block_labels<T>(const LabelView<T>&, const BlockPartition&);
BIOMESH_TET_BLOCKS(int8_t)
BIOMESH_TET_BLOCKS(uint8_t)
BIOMESH_TET_BLOCKS(int16_t)
BIOMESH_TET_BLOCKS(uint16_t)
BIOMESH_TET_BLOCKS(int32_t)
#undef BIOMESH_TET_BLOCKS
} // namespace biomesh
