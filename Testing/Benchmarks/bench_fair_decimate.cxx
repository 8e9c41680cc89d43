// Surface improvement beside VTK's stock filters on the same torso stair-step surfaces:
//   Fair vs vtkWindowedSincPolyDataFilter (vertex-iterations per second, same iterations),
//   Decimate vs vtkQuadricDecimation (triangles removed per second, same 90 % target).
// VTK's filters run on the same multi-material surface but know nothing of materials: the
// smoother moves every vertex (junctions drift), the decimator drops `Materials` and may
// break the partition; ours keep both, and check intersections.
#include <vtkBioMeshPhantomSource.h>
#include <vtkBioMeshStairStepSurface.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkQuadricDecimation.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include "bench_common.h"
#include "decimate.h"
#include "fair.h"
#include "vtkBioMeshConvert.h"

int main(int argc, char** argv)
{
  const bench::Options o = bench::init(argc, argv,
    "Fair vs vtkWindowedSincPolyDataFilter; Decimate (90 %) vs vtkQuadricDecimation (90 %)",
    "fair: O(vertices x iterations) + one intersection check O(F); decimate: O(F log F) "
    "(heap) with local topology/geometry/intersection checks; memory O(F): adjacency lists, "
    "a quadric per vertex, a uniform grid of faces");
  std::vector<int> sizes = { 64, 96, 128 };
  if (o.quick)
    sizes = { 32 };
  const int iterations = 30;
  std::printf("%-6s %9s %8s %10s %12s %10s %12s %8s | %8s %10s %12s %10s %8s %9s\n", "torso",
    "faces", "fair s", "Mvit/s", "windsinc s", "Mvit/s", "", "ratio", "dec s", "removed/s",
    "vtkQD s", "removed/s", "ratio", "peak MiB");
  for (int n : sizes)
  {
    vtkNew<vtkBioMeshPhantomSource> src;
    src->SetDimensions(n, n, n);
    vtkNew<vtkBioMeshStairStepSurface> ss;
    ss->SetInputConnection(src->GetOutputPort());
    ss->Update();
    vtkPolyData* pd = ss->GetOutput();
    biomesh::SurfaceMesh s;
    std::string err;
    biomesh::vtkconv::polydata_to_surface(pd, s, err);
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

    biomesh::DecimateParams dp;
    dp.target_reduction = 0.9;
    biomesh::SurfaceMesh dec;
    const double tDec = bench::seconds([&] { dec = biomesh::decimate(faired, dp); }, o.reps);
    vtkNew<vtkPolyData> fairedPd;
    biomesh::vtkconv::surface_to_polydata(faired, fairedPd);
    vtkNew<vtkQuadricDecimation> qd;
    qd->SetInputData(fairedPd);
    qd->SetTargetReduction(0.9);
    qd->VolumePreservationOn();
    vtkIdType qdFaces = 0;
    const double tQd = bench::seconds(
      [&]
      {
        qd->Modified();
        qd->Update();
        qdFaces = qd->GetOutput()->GetNumberOfPolys();
      },
      o.reps);
    const double removedOurs = double(faired.face_count() - dec.face_count());
    const double removedVtk = double(faired.face_count() - qdFaces);
    std::printf(
      "%-6d %9lld %8.3f %10.2f %12.3f %10.2f %12s %8.2f | %8.3f %10.0f %12.3f %10.0f %8.2f %9.0f\n",
      n, (long long)s.face_count(), tFair, vit / tFair / 1e6, tWs, vit / tWs / 1e6, "", tFair / tWs,
      tDec, removedOurs / tDec, tQd, removedVtk / tQd, tDec / tQd, bench::peak_rss_mb());
  }
  std::printf("# ratio = ours / VTK in time (below 1: ours is faster)\n");
  return 0;
}
