// Fairing beside VTK's stock smoother on the same torso stair-step surfaces: Fair (Taubin,
// materials kept, intersections checked) vs vtkWindowedSincPolyDataFilter, in vertex-iterations
// per second at the same number of passes. VTK's filter runs on the same multi-material surface
// but knows nothing of materials: it moves every vertex (junctions drift) and checks nothing.
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include "bench_common.h"
#include "fair.h"
#include "vtkBioMeshConvert.h"

int main(int argc, char** argv)
{
  const bench::Options o = bench::init(argc, argv, "Fair vs vtkWindowedSincPolyDataFilter",
    "O(vertices x iterations) + one intersection check O(F) and the volume restoration O(V); "
    "memory O(F): adjacency lists, a uniform grid of faces");
  std::vector<int> sizes = { 64, 96, 128 };
  if (o.quick)
    sizes = { 32 };
  const int iterations = 30;
  std::printf("%-6s %9s %8s %10s %12s %10s %8s %9s\n", "torso", "faces", "fair s", "Mvit/s",
    "windsinc s", "Mvit/s", "ratio", "peak MiB");
  for (int n : sizes)
  {
    const vtkSmartPointer<vtkPolyData> pd = bench::torso_stair_step(n);
    const biomesh::SurfaceMesh s = bench::surface_of(pd);
    biomesh::FairParams fp;
    fp.iterations = iterations;
    biomesh::SurfaceMesh faired;
    const double tFair = bench::seconds([&] { faired = biomesh::fair(s, fp); }, o.reps);
    vtkNew<vtkWindowedSincPolyDataFilter> ws;
    ws->SetInputData(pd);
    ws->SetNumberOfIterations(2 * iterations); // Taubin runs two passes per iteration
    ws->NonManifoldSmoothingOn();
    ws->BoundarySmoothingOff();
    const double tWs = bench::seconds(
      [&]
      {
        ws->Modified();
        ws->Update();
      },
      o.reps);
    const double vit = double(s.point_count()) * iterations * 2;
    std::printf("%-6d %9lld %8.3f %10.2f %12.3f %10.2f %8.2f %9.0f\n", n, (long long)s.face_count(),
      tFair, vit / tFair / 1e6, tWs, vit / tWs / 1e6, tFair / tWs, bench::peak_rss_mb());
  }
  std::printf("# ratio = ours / VTK in time (below 1: ours is faster)\n");
  return 0;
}
