// improve_mesh(): checks the input, numbers the nodes along a Morton curve (tets, full method),
// runs the passes of the improver (improve/) in the order of the chosen method and reports
// the quality before and after.
#include "improve_mesh.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "errors.h"
#include "improve/improver.h"
#include "memory_budget.h"
#include "parallel.h"
#include "radix_sort.h"

namespace biomesh
{
namespace
{
using improve::Improver;
using improve::MortonFrame;
using metrics::kInf;

// The smallest and mean mean ratio and the inverted cells, in parallel: a minimum and a sum
// per fixed chunk of cells, the sums added in chunk order (the same figures on any thread
// count).
void summarize(const VolumeMesh& m, double& mn, double& mean, int64_t& inverted)
{
  const int nv = m.verts_per_cell;
  const int64_t grain = 8192;
  const size_t chunks = size_t((m.cell_count() + grain - 1) / grain);
  std::vector<double> lo(chunks, kInf), sum(chunks, 0.0);
  parallel_for(m.cell_count(), grain,
    [&](int64_t b, int64_t e)
    {
      double w = kInf, s = 0;
      for (int64_t c = b; c < e; ++c)
      {
        double q;
        if (nv == 4)
        {
          double p[4][3];
          for (int i = 0; i < 4; ++i)
            for (int a = 0; a < 3; ++a)
              p[i][a] = m.points[size_t(3 * m.cells[size_t(4 * c + i)] + a)];
          q = tet_mean_ratio(p);
        }
        else
        {
          double p[8][3];
          for (int i = 0; i < 8; ++i)
            for (int a = 0; a < 3; ++a)
              p[i][a] = m.points[size_t(3 * m.cells[size_t(8 * c + i)] + a)];
          q = hex_mean_ratio(p);
        }
        w = std::min(w, q);
        s += q;
      }
      lo[size_t(b / grain)] = w;
      sum[size_t(b / grain)] = s;
    });
  mn = kInf;
  double s = 0;
  for (size_t k = 0; k < chunks; ++k)
  {
    mn = std::min(mn, lo[k]);
    s += sum[k];
  }
  inverted = count_inverted(m);
  mean = m.cell_count() ? s / double(m.cell_count()) : 0;
}
} // namespace

VolumeMesh improve_mesh(
  const VolumeMesh& mesh, const ImproveParams& p, ImproveReport* report, const ProgressFn& progress)
{
  p.validate();
  ProgressRange prog(progress);
  if (mesh.verts_per_cell != 4 && mesh.verts_per_cell != 8)
    throw InvalidInputError("mesh improvement needs tetrahedra or hexahedra");
  if (mesh.cell_count() == 0)
    throw InvalidInputError("the mesh has no cells");
  validate_cells(mesh, true); // node ids in range, one material per cell
  for (size_t i = 0; i < mesh.points.size(); ++i)
    if (!std::isfinite(mesh.points[i]))
      throw InvalidInputError("node " + std::to_string(i / 3) + " has a non-finite coordinate");
  // Cells that repeat a node, or tet faces shared by more than two tets, are not a mesh the
  // improvement can work on (found by fuzzing: edge removal read past its ring).
  {
    validate_distinct_nodes(mesh);
    const int nvc = mesh.verts_per_cell;
    auto overlap = [](int64_t a, int64_t b, int64_t c)
    {
      return InvalidInputError("the face (" + std::to_string(a) + ", " + std::to_string(b) + ", " +
                               std::to_string(c) +
                               ") is shared by more than two tets: the cells overlap");
    };
    // Up to 2^21 nodes a sorted face packs into one 64-bit key that sorts as the triple does
    // (the sort of 1.6 M triples was ~0.3 s on the liver; packed keys sort ~3x faster).
    if (nvc != 4)
    {
      // Hexes: no face test here.
    }
    else if (mesh.point_count() <= (int64_t(1) << 21))
    {
      std::vector<uint64_t> keys;
      keys.reserve(size_t(4 * mesh.cell_count()));
      for (int64_t c = 0; c < mesh.cell_count(); ++c)
      {
        const int64_t* q = mesh.cells.data() + 4 * c;
        for (int i = 0; i < 4; ++i)
        {
          std::array<int64_t, 3> f = { q[(i + 1) % 4], q[(i + 2) % 4], q[(i + 3) % 4] };
          std::sort(f.begin(), f.end());
          keys.push_back(uint64_t(f[0]) << 42 | uint64_t(f[1]) << 21 | uint64_t(f[2]));
        }
      }
      radix_sort(keys);
      const uint64_t m21 = (uint64_t(1) << 21) - 1;
      for (size_t i = 2; i < keys.size(); ++i)
        if (keys[i] == keys[i - 2])
          throw overlap(
            int64_t(keys[i] >> 42), int64_t((keys[i] >> 21) & m21), int64_t(keys[i] & m21));
    }
    else
    {
      std::vector<std::array<int64_t, 3>> faces;
      for (int64_t c = 0; c < mesh.cell_count(); ++c)
      {
        const int64_t* q = mesh.cells.data() + 4 * c;
        for (int i = 0; i < 4; ++i)
        {
          std::array<int64_t, 3> f = { q[(i + 1) % 4], q[(i + 2) % 4], q[(i + 3) % 4] };
          std::sort(f.begin(), f.end());
          faces.push_back(f);
        }
      }
      std::sort(faces.begin(), faces.end());
      for (size_t i = 2; i < faces.size(); ++i)
        if (faces[i] == faces[i - 2])
          throw overlap(faces[i][0], faces[i][1], faces[i][2]);
    }
  }
  // Positions (x3), node states, node-cell lists, colouring, per-cell quality: ~40 bytes per
  // cell corner and ~150 per node.
  check_memory("improving " + std::to_string(mesh.cell_count()) + " cells",
    40.0 * double(mesh.cell_count()) * mesh.verts_per_cell + 150.0 * double(mesh.point_count()));
  if (p.iterations < 0)
    throw InvalidInputError("iterations must be at least 0");
  if (!(p.surface_envelope >= 0) || !std::isfinite(p.surface_envelope))
    throw InvalidInputError("the surface envelope must be a finite length of at least 0");
  if (!(p.envelope_volume_budget >= 0 && p.envelope_volume_budget <= 1))
    throw InvalidInputError("the envelope's volume budget must be a fraction in [0, 1]");
  for (int64_t id : p.pinned)
    if (id < 0 || id >= mesh.point_count())
      throw InvalidInputError("pinned point id " + std::to_string(id) + " is out of range");
  for (int64_t id : p.projected)
    if (id < 0 || id >= mesh.point_count())
      throw InvalidInputError("projected point id " + std::to_string(id) + " is out of range");
  if (!p.projected.empty() && !p.project)
    throw InvalidInputError("projected points need a projection function");
  for (int64_t c : p.cells)
    if (c < 0 || c >= mesh.cell_count())
      throw InvalidInputError("cell id " + std::to_string(c) + " is out of range");
  ImproveReport local;
  ImproveReport& r = report ? *report : local;
  r = ImproveReport();
  summarize(mesh, r.min_quality_before, r.mean_quality_before, r.inverted_before);
  // Tets under the full method: the nodes are numbered along a Morton curve for the run (the
  // Improver orders the cells too) and put back in their order afterwards (new nodes follow).
  // In TetGen's order neighbouring nodes are far apart in memory, and gathering a node's star
  // missed the cache on nearly every cell and point.
  const bool renumber =
    mesh.verts_per_cell == 4 && p.method == ImproveMethod::Full && p.topological;
  const int64_t np0 = mesh.point_count();
  std::vector<int64_t> oldOf; // run's node id -> input node id
  ImproveParams runParams;
  VolumeMesh sorted;
  if (renumber)
  {
    const MortonFrame frame(mesh.points);
    std::vector<std::pair<uint64_t, int64_t>> key(static_cast<size_t>(np0));
    for (int64_t i = 0; i < np0; ++i)
      key[size_t(i)] = { frame.code(mesh.points.data() + 3 * i), i };
    radix_sort_by_first(key); // the keys' second members are the node ids, in order
    oldOf.resize(size_t(np0));
    std::vector<int64_t> newOf(static_cast<size_t>(np0));
    sorted.verts_per_cell = 4;
    sorted.points.resize(mesh.points.size());
    for (int64_t k = 0; k < np0; ++k)
    {
      const int64_t o = key[size_t(k)].second;
      oldOf[size_t(k)] = o;
      newOf[size_t(o)] = k;
      std::copy(mesh.points.begin() + 3 * o, mesh.points.begin() + 3 * o + 3,
        sorted.points.begin() + 3 * k);
    }
    sorted.cells.resize(mesh.cells.size());
    for (size_t i = 0; i < mesh.cells.size(); ++i)
      sorted.cells[i] = newOf[size_t(mesh.cells[i])];
    sorted.material = mesh.material;
    runParams = p;
    for (int64_t& id : runParams.pinned)
      id = newOf[size_t(id)];
    for (int64_t& id : runParams.projected)
      id = newOf[size_t(id)];
  }
  Improver imp(renumber ? sorted : mesh, renumber ? runParams : p, r, renumber);
  sorted = VolumeMesh(); // the Improver has its copy
  if (r.free_nodes + r.sliding_nodes == 0)
    throw InvalidInputError("every node is fixed (pinned, on the boundary or outside the selected "
                            "materials): nothing to improve");
  prog(0.05);
  switch (p.method)
  {
    case ImproveMethod::Laplacian:
      imp.laplacian(p.iterations);
      break;
    case ImproveMethod::SmartLaplacian:
      imp.smart_laplacian(p.iterations);
      break;
    case ImproveMethod::Untangle:
      imp.untangle_robust(std::max(p.iterations, 1) * 5);
      break;
    case ImproveMethod::Shape:
      if (count_inverted(imp.m) > 0)
        r.note = "shape optimisation needs an untangled mesh: inverted cells are left as they are";
      imp.shape(p.iterations);
      break;
    case ImproveMethod::Full:
    {
      if (count_inverted(imp.m) > 0)
        imp.untangle_robust(std::max(p.iterations, 1) * 5);
      const int rounds = std::max(1, p.iterations / 6);
      auto clock = [] { return std::chrono::steady_clock::now(); };
      // Sweeps: 2 first, 1 per round, 1 at the end. Each visit takes one Newton step (free
      // nodes) or up to three gradient steps, and the fewer sweeps cost little quality (torso
      // 128^3 average scaled Jacobian 0.6598 -> 0.6581 with 4 / 2 / 2 sweeps; liver 0.708 ->
      // 0.707) for 2.3-2.5 s less CPU on the liver's 369 k tets.
      auto t0 = clock();
      imp.shape(2);
      r.seconds_smoothing += seconds_since(t0);
      for (int round = 0; round < rounds; ++round)
      {
        int64_t changes = 0;
        if (p.topological && imp.tets)
        {
          t0 = clock();
          changes += imp.flip_pass();
          changes += imp.insert_pass(0.3);
          changes += imp.split_pass(0.5);
          r.seconds_topology += seconds_since(t0);
        }
        // Later rounds weigh the worst cells more.
        imp.power = round == 0 ? 1 : 4;
        t0 = clock();
        imp.shape(1);
        r.seconds_smoothing += seconds_since(t0);
        prog(0.1 + 0.85 * double(round + 1) / double(rounds));
        // Tets: stop when the flips found nothing; hexes (no flips): run every round.
        if (imp.tets && changes == 0 && round > 0)
          break;
      }
      imp.power = 1;
      if (imp.tets)
      {
        t0 = clock();
        // A last average-weighted smoothing, then the worst cells on the measures users see.
        imp.shape(1);
        r.seconds_smoothing += seconds_since(t0);
        t0 = clock();
        // Up to 16 rounds while cells below the bound remain: smoothing and splits of the worst
        // cells, then (only while some are left) a flip pass over the cells around them, which
        // frees nodes that the smoothing had boxed in. Rounds stop once two rounds in a row
        // mend fewer than a tenth of the cells left under the bound (where the worst cells
        // cannot be mended, e.g. at jagged junction curves, the flips would only cost time; a
        // single poor round is not enough: next to the flat caps of the torso seeded with the
        // interior lattice, the first round mended 3 of 168 cells and the next ones 63, 22,
        // 24, 26 and 15). The bound,
        // 0.52 in split_quality (scaled Jacobian 0.208, 18.7 degrees), lies a little above the
        // figures users are promised (0.2, 18) so that cells the rounds leave just under it
        // still meet them.
        // A round also counts as good when it lifted the worst cell (by 0.01 of the measure,
        // 0.4 degrees or 0.004 of scaled Jacobian): the worst-cell moves and the envelope may
        // lift the minimum while the count stays.
        const double bound = 0.52;
        int64_t bad = imp.count_below(bound);
        auto worst_now = [&]
        {
          const std::vector<double> q = imp.split_qualities();
          double w = kInf;
          for (int64_t t = 0; t < imp.m.cell_count(); ++t)
            if (imp.active[size_t(t)])
              w = std::min(w, q[size_t(t)]);
          return w;
        };
        double worst = worst_now();
        bool poor = false; // the previous round mended fewer than a tenth
        for (int k = 0; k < 16 && bad > 0; ++k)
        {
          int64_t changes = imp.maxmin_pass(bound);
          if (p.topological)
          {
            changes += imp.split_pass(bound);
            if (imp.count_below(bound) > 0)
            {
              const std::vector<char> near = imp.cells_near_below(bound);
              changes += imp.flip_pass(&near);
            }
          }
          const int64_t left = imp.count_below(bound);
          const double worstNow = worst_now();
          const bool poorNow = 10 * left > 9 * bad && !(worstNow > worst + 0.01);
          if (changes == 0 || (poor && poorNow))
            break;
          poor = poorNow;
          bad = left;
          worst = worstNow;
        }
        imp.maxmin_pass(bound);
        r.seconds_worst += seconds_since(t0);
      }
      break;
    }
  }
  summarize(imp.m, r.min_quality_after, r.mean_quality_after, r.inverted_after);
  prog(1.0);
  VolumeMesh out = std::move(imp.m);
  if (renumber)
  {
    std::vector<double> pts(out.points.size());
    for (int64_t k = 0; k < out.point_count(); ++k)
    {
      const int64_t to = k < np0 ? oldOf[size_t(k)] : k;
      std::copy(out.points.begin() + 3 * k, out.points.begin() + 3 * k + 3, pts.begin() + 3 * to);
    }
    out.points.swap(pts);
    for (int64_t& id : out.cells)
      if (id < np0)
        id = oldOf[size_t(id)];
  }
  return out;
}
} // namespace biomesh
