// BioMesh Quality beside vtkMeshQuality on the same tet meshes. vtkMeshQuality computes one
// measure per run; ours computes six (scaled Jacobian, aspect ratio, shape, volume, min and
// max dihedral) plus the per-material table and histogram. We time vtkMeshQuality for the
// four measures it shares with us (four runs).
#include <vtkBioMeshPhantomSource.h>
#include <vtkBioMeshQuality.h>
#include <vtkBioMeshStairStepSurface.h>
#include <vtkBioMeshTetrahedralize.h>
#include <vtkMeshQuality.h>
#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>

#include "bench_common.h"

int main(int argc, char** argv)
{
  const bench::Options o = bench::init(argc, argv,
    "BioMesh Quality (6 metrics + tables) vs vtkMeshQuality (4 runs: scaled Jacobian, aspect "
    "ratio, shape, volume)",
    "time O(cells), parallel over cells; memory: 6 doubles per cell for the arrays plus one "
    "CellMetrics (48 bytes) per cell while computing");
  std::vector<int> sizes = { 48, 80, 128 };
  if (o.quick)
    sizes = { 24 };
  std::printf("%-8s %10s %10s %12s %12s %8s %9s\n", "torso", "tets", "ours s", "Mcells/s",
    "vtkMQ x4 s", "ratio", "peak MiB");
  for (int n : sizes)
  {
    vtkNew<vtkBioMeshPhantomSource> src;
    src->SetDimensions(n, n, n);
    vtkNew<vtkBioMeshStairStepSurface> ss;
    ss->SetInputConnection(src->GetOutputPort());
    vtkNew<vtkBioMeshTetrahedralize> tet;
    tet->SetInputConnection(ss->GetOutputPort());
    tet->Update();
    vtkUnstructuredGrid* mesh = tet->GetOutput();
    vtkNew<vtkBioMeshQuality> q;
    q->SetInputData(mesh);
    const double tOurs = bench::seconds(
      [&]
      {
        q->Modified();
        q->Update();
      },
      o.reps);
    vtkNew<vtkMeshQuality> mq;
    mq->SetInputData(mesh);
    const double tVtk = bench::seconds(
      [&]
      {
        mq->SetTetQualityMeasureToScaledJacobian();
        mq->Update();
        mq->SetTetQualityMeasureToAspectRatio();
        mq->Update();
        mq->SetTetQualityMeasureToShape();
        mq->Update();
        mq->SetTetQualityMeasureToVolume();
        mq->Update();
      },
      o.reps);
    const double cells = double(mesh->GetNumberOfCells());
    std::printf("%-8d %10.0f %10.3f %12.2f %12.3f %8.2f %9.0f\n", n, cells, tOurs,
      cells / tOurs / 1e6, tVtk, tOurs / tVtk, bench::peak_rss_mb());
  }
  std::printf("# ratio = ours / vtkMeshQuality (below 1: ours is faster)\n");
  return 0;
}
