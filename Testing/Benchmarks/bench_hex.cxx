// Hex meshing: (1) hexes from labels beside vtkThreshold on the same image (the stock way to
// get one hex per kept voxel: a vtkUnstructuredGrid of voxels), (2) layer insertion along a
// bumpy ellipsoid in regular grids up to 1 M hexes, with the marking stage against ~100 k
// triangles timed beside vtkCellLocator's intersection tests of the same hex edges, and, run
// first, (0) the hex improvement (the improvement and the worst-cell pass of layer insertion) on 1
// and 2 threads, alternating, each run in a child process so that its peak resident set is its own.
// `--improve-only` runs (0) alone; `--pairs N` sets its number of 1/2-thread pairs (default 3).
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellLocator.h>
#include <vtkDataObject.h>
#include <vtkDataSetAttributes.h>
#include <vtkGenericCell.h>
#include <vtkImageData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSphereSource.h>
#include <vtkThreshold.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench_common.h"
#include "ellipsoid.h"
#include "hex_from_labels.h"
#include "hex_layer_insertion.h"
#include "phantom.h"
#include "quality.h"

using namespace biomesh;

namespace
{
// FNV-1a over the bytes of the output mesh: equal hashes on 1 and 2 threads show the result
// does not depend on the thread count.
uint64_t mesh_hash(const VolumeMesh& m)
{
  uint64_t h = 1469598103934665603ULL;
  auto add = [&h](const void* p, size_t n)
  {
    const unsigned char* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i)
      h = (h ^ b[i]) * 1099511628211ULL;
  };
  add(m.points.data(), m.points.size() * sizeof(double));
  add(m.cells.data(), m.cells.size() * sizeof(int64_t));
  add(m.material.data(), m.material.size() * sizeof(int32_t));
  return h;
}

struct ImproveRun
{
  double improve = 0, worst = 0, total = 0; // wall seconds
  double peak_mb = 0;                       // the child's peak resident set (wait4)
  double min_sj = 0;
  int64_t hexes = 0, out_hexes = 0;
  uint64_t hash = 0;
  bool ok = false;
};

// One layer insertion of case (sub, h) on `threads` threads in a child process.
ImproveRun improve_run(int sub, double h, int threads)
{
  int fd[2];
  ImproveRun r;
  if (pipe(fd) != 0)
    return r;
  const pid_t pid = fork();
  if (pid == 0)
  {
    close(fd[0]);
    vtkSMPTools::Initialize(threads);
    ImproveRun c;
    const SurfaceMesh s = bumpy_ellipsoid({ 0, 0, 0 }, { 20, 16, 14 }, 0.06, 3.0, sub, 1, 0);
    const VolumeMesh grid = regular_hex_grid({ -24, -20, -18 }, { 24, 20, 18 }, h);
    LayerInsertionReport rep;
    LayerInsertionResult out;
    c.total = bench::seconds([&] { out = insert_hex_layers(grid, s, {}, &rep); }, 1);
    c.improve = rep.seconds_improve;
    c.worst = rep.seconds_worst_cells;
    c.min_sj = rep.min_scaled_jacobian;
    c.hexes = grid.cell_count();
    c.out_hexes = out.mesh.cell_count();
    c.hash = mesh_hash(out.mesh);
    c.ok = true;
    const ssize_t w = write(fd[1], &c, sizeof c);
    _exit(w == ssize_t(sizeof c) ? 0 : 1);
  }
  close(fd[1]);
  if (pid < 0)
  {
    close(fd[0]);
    return r;
  }
  ImproveRun got;
  const bool read_ok = read(fd[0], &got, sizeof got) == ssize_t(sizeof got);
  close(fd[0]);
  int status = 0;
  struct rusage ru;
  wait4(pid, &status, 0, &ru);
  if (read_ok && WIFEXITED(status) && WEXITSTATUS(status) == 0)
  {
    r = got;
    r.peak_mb = double(ru.ru_maxrss) / 1024.0;
  }
  return r;
}

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// (0) The hex improvement on 1 and 2 threads: `pairs` alternating runs (1, 2, 1, 2, ...) of
// each case; medians of the improvement's wall time (improvement + worst-cell pass), their
// ratio, and the peak resident set per grid hex.
int improve_section(bool quick, int pairs)
{
  struct Case
  {
    int sub;
    double h;
  };
  // 20 k / 82 k triangles; 0.55 M / 1.08 M grid hexes.
  std::vector<Case> cases = { { 5, 0.5 }, { 6, 0.4 } };
  if (quick)
    cases = { { 3, 1.0 } };
  std::printf("\n(0) hex improvement (improve + worst-cell pass) on 1 and 2 threads, %d "
              "alternating pair(s), each run in its own process\n",
    pairs);
  std::printf("%-6s %9s %9s | %9s %9s %7s | %9s %9s | %8s %8s %8s %8s | %7s %s\n", "tris", "hexes",
    "out hexes", "impr 1t", "impr 2t", "ratio", "total 1t", "total 2t", "peak1 MB", "peak2 MB",
    "B/hex 1t", "B/hex 2t", "minSJ", "same mesh");
  bool allSame = true;
  for (const Case& c : cases)
  {
    std::vector<double> i1, i2, t1, t2, p1, p2;
    std::vector<double> ratio;
    ImproveRun last;
    bool same = true;
    uint64_t hash = 0;
    for (int k = 0; k < pairs; ++k)
    {
      const ImproveRun a = improve_run(c.sub, c.h, 1);
      const ImproveRun b = improve_run(c.sub, c.h, 2);
      if (!a.ok || !b.ok)
      {
        std::printf("case sub %d h %.2f: a run failed\n", c.sub, c.h);
        return 1;
      }
      std::printf("    pair %d: 1 thread %.2f s (improve %.2f + worst %.2f), 2 threads %.2f s "
                  "(improve %.2f + worst %.2f), ratio %.2f\n",
        k + 1, a.total, a.improve, a.worst, b.total, b.improve, b.worst,
        (a.improve + a.worst) / (b.improve + b.worst));
      i1.push_back(a.improve + a.worst);
      i2.push_back(b.improve + b.worst);
      ratio.push_back(i1.back() / i2.back());
      t1.push_back(a.total);
      t2.push_back(b.total);
      p1.push_back(a.peak_mb);
      p2.push_back(b.peak_mb);
      if (k == 0)
        hash = a.hash;
      same &= a.hash == hash && b.hash == hash;
      last = a;
    }
    allSame &= same;
    const double hx = double(last.hexes);
    std::printf("%-6lld %9lld %9lld | %9.2f %9.2f %7.2f | %9.2f %9.2f | %8.0f %8.0f %8.0f %8.0f | "
                "%7.3f %s\n",
      (long long)(20LL << (2 * c.sub)), (long long)last.hexes, (long long)last.out_hexes,
      median(i1), median(i2), median(ratio), median(t1), median(t2), median(p1), median(p2),
      median(p1) * 1048576.0 / hx, median(p2) * 1048576.0 / hx, last.min_sj, same ? "yes" : "NO");
  }
  return allSame ? 0 : 1;
}
} // namespace

int main(int argc, char** argv)
{
  bool improveOnly = false;
  int pairs = 3;
  for (int i = 1; i < argc; ++i)
  {
    if (std::strcmp(argv[i], "--improve-only") == 0)
      improveOnly = true;
    else if (std::strcmp(argv[i], "--pairs") == 0 && i + 1 < argc)
      pairs = std::max(1, std::atoi(argv[++i]));
  }
  const bench::Options o = bench::init(argc, argv,
    "BioMesh Hex From Labels vs vtkThreshold; BioMesh Hex Layer Insertion (stages; marking vs "
    "vtkCellLocator)",
    "hex from labels O(voxels), ~92 bytes per hex + 1 bit per grid corner; layer insertion: "
    "marking O(hexes near the surface x triangles per bucket), flood fill and sides O(hexes), "
    "improvement O(hexes within 3 rings of the surface x sweeps); peak memory ~0.5 kB per grid "
    "hex (the grid, its copy with layers, the improvement state of the band; ~1 kB before)");
  if (o.quick)
    pairs = 1;
  // First, while this process has started no threads (the children fork from it).
  const int improveStatus = improve_section(o.quick, pairs);
  if (improveOnly)
    return improveStatus;
  // (1) Hexes from labels.
  std::vector<int> sizes = { 64, 128, 256 };
  if (o.quick)
    sizes = { 32 };
  std::printf("\n%-14s %10s %10s %10s %10s %8s %10s\n", "torso", "hexes", "ours s", "Mhex/s",
    "vtkThresh s", "ratio", "peak MiB");
  for (int n : sizes)
  {
    PhantomParams pp;
    pp.dims = { n, n, n };
    const LabelVolume v = make_phantom(pp);
    VolumeMesh m;
    const double t = bench::seconds([&] { m = hex_from_labels(v); }, o.reps);
    vtkNew<vtkImageData> img;
    img->SetDimensions(n + 1, n + 1, n + 1);
    vtkNew<vtkIntArray> a;
    a->SetName("labels");
    a->SetNumberOfValues(v.voxel_count());
    for (int64_t i = 0; i < v.voxel_count(); ++i)
      a->SetValue(i, v.labels[size_t(i)]);
    img->GetCellData()->SetScalars(a);
    vtkNew<vtkThreshold> th;
    th->SetInputData(img);
    th->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "labels");
    th->SetLowerThreshold(0.5);
    th->SetUpperThreshold(1e9);
    th->SetThresholdFunction(vtkThreshold::THRESHOLD_BETWEEN);
    const double ts = bench::seconds(
      [&]
      {
        th->Modified();
        th->Update();
      },
      o.reps);
    std::printf("%4d^3 %18lld %10.3f %10.2f %10.3f %8.2f %10.0f\n", n, (long long)m.cell_count(), t,
      double(m.cell_count()) / t / 1e6, ts, t / ts, bench::peak_rss_mb());
  }
  // (1b) The ellipsoid source beside vtkSphereSource (the VTK counterpart at a similar resolution).
  std::printf("\n%-14s %10s %10s %12s %12s %8s\n", "ellipsoid", "triangles", "ours s",
    "vtkSphere s", "VTK tris", "ratio");
  for (int sub : o.quick ? std::vector<int>{ 3 } : std::vector<int>{ 5, 7 })
  {
    SurfaceMesh e;
    const double te = bench::seconds(
      [&] {
        e = bumpy_ellipsoid({ 0, 0, 0 }, { 20, 16, 14 }, 0.06, 3.0, sub, 1, 0);
      },
      o.reps);
    // A UV sphere of resolution sqrt(n) in both angles (about 2n triangles: twice ours).
    const int res = int(std::sqrt(double(e.face_count())));
    vtkNew<vtkSphereSource> sp;
    sp->SetThetaResolution(res);
    sp->SetPhiResolution(res);
    const double tv = bench::seconds(
      [&]
      {
        sp->Modified();
        sp->Update();
      },
      o.reps);
    std::printf("subdiv %-7d %10lld %10.4f %12.4f %12lld %8.2f\n", sub, (long long)e.face_count(),
      te, tv, (long long)sp->GetOutput()->GetNumberOfCells(), te / tv);
  }
  // (2) Layer insertion.
  struct Case
  {
    int sub;
    double h;
  };
  std::vector<Case> cases = { { 5, 0.5 },
    { 7, 0.25 } }; // 20 k / 330 k triangles; 0.55 M / 4.4 M hexes
  if (o.quick)
    cases = { { 3, 1.0 } };
  std::printf("\n%-8s %9s %9s %8s %8s %8s %8s %8s %8s %8s %9s %8s %9s\n", "tris", "hexes", "layers",
    "check", "mark", "sides", "manif", "layers", "improve", "total", "hex/s", "minSJ",
    "vtkLoc mark");
  for (const Case& c : cases)
  {
    const SurfaceMesh s = bumpy_ellipsoid({ 0, 0, 0 }, { 20, 16, 14 }, 0.06, 3.0, c.sub, 1, 0);
    const VolumeMesh grid = regular_hex_grid({ -24, -20, -18 }, { 24, 20, 18 }, c.h);
    LayerInsertionReport r;
    LayerInsertionResult out;
    LayerInsertionParams p;
    const double t = bench::seconds([&] { out = insert_hex_layers(grid, s, p, &r); }, 1);
    double minSJ = 1;
    for (const CellMetrics& cm : mesh_quality(out.mesh))
      minSJ = std::min(minSJ, cm.scaled_jacobian);
    // The stock counterpart of the marking: vtkCellLocator::IntersectWithLine per hex edge.
    vtkNew<vtkPolyData> pd;
    vtkNew<vtkPoints> pts;
    for (int64_t i = 0; i < s.point_count(); ++i)
      pts->InsertNextPoint(&s.points[size_t(3 * i)]);
    vtkNew<vtkCellArray> tris;
    for (int64_t f = 0; f < s.face_count(); ++f)
    {
      const vtkIdType ids[3] = { s.faces[size_t(3 * f)], s.faces[size_t(3 * f + 1)],
        s.faces[size_t(3 * f + 2)] };
      tris->InsertNextCell(3, ids);
    }
    pd->SetPoints(pts);
    pd->SetPolys(tris);
    vtkNew<vtkCellLocator> cl;
    cl->SetDataSet(pd);
    cl->BuildLocator();
    const int edges[12][2] = { { 0, 1 }, { 1, 2 }, { 2, 3 }, { 3, 0 }, { 4, 5 }, { 5, 6 }, { 6, 7 },
      { 7, 4 }, { 0, 4 }, { 1, 5 }, { 2, 6 }, { 3, 7 } };
    int64_t hits = 0;
    const double tl = bench::seconds(
      [&]
      {
        hits = 0;
        double tt, x[3], pc[3];
        int sub;
        for (int64_t h = 0; h < grid.cell_count(); ++h)
        {
          bool hit = false;
          for (int e = 0; e < 12 && !hit; ++e)
          {
            double a[3], b[3];
            for (int k = 0; k < 3; ++k)
            {
              a[k] = grid.points[size_t(3 * grid.cells[size_t(8 * h + edges[e][0])] + k)];
              b[k] = grid.points[size_t(3 * grid.cells[size_t(8 * h + edges[e][1])] + k)];
            }
            hit = cl->IntersectWithLine(a, b, 0.0, tt, x, pc, sub) != 0;
          }
          hits += hit;
        }
      },
      1);
    std::printf("%-8lld %9lld %9lld %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f %9.0f %8.3f %8.2f "
                "(%lld vs %lld cut)\n",
      (long long)s.face_count(), (long long)grid.cell_count(), (long long)(2 * r.interface_quads),
      r.seconds_check, r.seconds_mark, r.seconds_sides, r.seconds_manifold, r.seconds_layers,
      r.seconds_improve, t, double(grid.cell_count()) / t, minSJ, tl, (long long)r.intersected,
      (long long)hits);
    std::printf("    improvement: %lld sweeps (%.2f s shape), %lld inverted before, %lld free + "
                "%lld sliding nodes\n",
      (long long)r.improve.sweeps, r.improve.seconds_smoothing,
      (long long)r.inverted_before_improvement, (long long)r.improve.free_nodes,
      (long long)r.improve.sliding_nodes);
    std::printf("    marking: ours %.3f s vs vtkCellLocator %.3f s, ratio %.2f; peak %.0f MiB\n",
      r.seconds_mark, tl, r.seconds_mark / tl, bench::peak_rss_mb());
  }
  return improveStatus;
}
