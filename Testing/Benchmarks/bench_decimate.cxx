// Decimation beside VTK's stock decimator on the same faired torso surfaces (the pipeline's
// input to decimation): Decimate vs vtkQuadricDecimation, in triangles removed per second at the
// same 90 % target. VTK's filter runs on the same multi-material surface but knows nothing of
// materials: it drops `Materials` and may break the partition; ours keeps both, the junction
// curves, the volumes and a surface without intersections. Ours runs serially (Blocks 1) and in
// two blocks on the threads (Blocks 2, which the default gives from 100,000 to 800,000 triangles);
// each figure is the best of `reps` runs.
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkQuadricDecimation.h>

#include "bench_common.h"
#include "decimate.h"
#include "fair.h"
#include "vtkBioMeshConvert.h"

int main(int argc, char** argv)
{
  const bench::Options o =
    bench::init(argc, argv, "Decimate (90 %) vs vtkQuadricDecimation (90 %) on the faired surface",
      "O(F log F) (heap) with local topology/geometry/intersection checks; memory O(F): adjacency "
      "lists, a quadric per vertex, a uniform grid of faces");
  std::vector<int> sizes = { 64, 96, 128, 192 };
  if (o.quick)
    sizes = { 32 };
  std::printf("%-6s %9s %8s %8s %10s %10s %12s %10s %8s %8s %9s\n", "torso", "faces", "serial s",
    "2 blk s", "removed/s", "(2 blk)", "vtkQD s", "removed/s", "ratio", "(2 blk)", "peak MiB");
  for (int n : sizes)
  {
    const biomesh::SurfaceMesh s = bench::surface_of(bench::torso_stair_step(n));
    biomesh::FairParams fp;
    fp.iterations = 30;
    const biomesh::SurfaceMesh faired = biomesh::fair(s, fp); // untimed: the input
    biomesh::DecimateParams dp;
    dp.target_reduction = 0.9;
    dp.blocks = 1;
    biomesh::DecimateParams dp2 = dp;
    dp2.blocks = 2;
    biomesh::SurfaceMesh dec, dec2;
    const double tDec = bench::seconds([&] { dec = biomesh::decimate(faired, dp); }, o.reps);
    const double tDec2 = bench::seconds([&] { dec2 = biomesh::decimate(faired, dp2); }, o.reps);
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
    const double removedOurs2 = double(faired.face_count() - dec2.face_count());
    const double removedVtk = double(faired.face_count() - qdFaces);
    std::printf("%-6d %9lld %8.3f %8.3f %10.0f %10.0f %12.3f %10.0f %8.2f %8.2f %9.0f\n", n,
      (long long)faired.face_count(), tDec, tDec2, removedOurs / tDec, removedOurs2 / tDec2, tQd,
      removedVtk / tQd, tDec / tQd, tDec2 / tQd, bench::peak_rss_mb());
  }
  std::printf("# ratio = ours / VTK in time (below 1: ours is faster)\n");
  return 0;
}
