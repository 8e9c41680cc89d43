// Stair-step surface beside vtkDiscreteFlyingEdges3D (VTK's fastest multi-label extractor)
// on the same label volumes. Both produce one surface for all labels; flying edges gives
// smooth-ish per-label contours with duplicated interfaces, we give each interface once.
#include <vtkBioMeshPhantomSource.h>
#include <vtkBioMeshStairStepSurface.h>
#include <vtkDiscreteFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>

#include "bench_common.h"

int main(int argc, char** argv)
{
  const bench::Options o = bench::init(argc, argv,
    "stair-step surface vs vtkDiscreteFlyingEdges3D (torso phantom, 5 labels; liver 4 labels)",
    "time O(voxels) (two passes over the labels, one per output face); memory: labels + "
    "1.6 bits per voxel corner + output (~O(surface) = O(voxels^(2/3)))");
  struct Size
  {
    int type, nx, ny, nz;
    double sx, sy, sz;
  };
  std::vector<Size> sizes = { { 1, 64, 64, 64, 1, 1, 1 }, { 1, 128, 128, 128, 1, 1, 1 },
    { 1, 256, 256, 256, 1, 1, 1 }, { 2, 438, 353, 165, 0.8, 0.8, 1.5 } };
  if (o.quick)
    sizes.resize(1);
  std::printf("%-20s %10s %10s %12s %10s %12s %10s %8s %9s\n", "volume", "voxels", "ours s",
    "ours Mvox/s", "faces", "VTK DFE s", "DFE tris", "ratio", "peak MiB");
  for (const Size& s : sizes)
  {
    vtkNew<vtkBioMeshPhantomSource> src;
    src->SetPhantomType(s.type);
    src->SetDimensions(s.nx, s.ny, s.nz);
    src->SetSpacing(s.sx, s.sy, s.sz);
    src->Update();
    vtkImageData* img = src->GetOutput();
    const double voxels = double(s.nx) * s.ny * s.nz;

    vtkNew<vtkBioMeshStairStepSurface> ours;
    ours->SetInputData(img);
    vtkIdType faces = 0;
    const double tOurs = bench::seconds(
      [&]
      {
        ours->Modified();
        ours->Update();
        faces = ours->GetOutput()->GetNumberOfCells();
      },
      o.reps);

    vtkNew<vtkDiscreteFlyingEdges3D> dfe;
    dfe->SetInputData(img);
    dfe->GenerateValues(s.type == 1 ? 5 : 3, 1, s.type == 1 ? 5 : 3);
    dfe->ComputeNormalsOff();
    dfe->ComputeGradientsOff();
    dfe->ComputeScalarsOn();
    vtkIdType tris = 0;
    const double tDfe = bench::seconds(
      [&]
      {
        dfe->Modified();
        dfe->Update();
        tris = dfe->GetOutput()->GetNumberOfCells();
      },
      o.reps);
    char name[64];
    std::snprintf(
      name, sizeof name, "%s %dx%dx%d", s.type == 1 ? "torso" : "liver", s.nx, s.ny, s.nz);
    std::printf("%-20s %10.0f %10.3f %12.1f %10lld %12.3f %10lld %8.2f %9.0f\n", name, voxels,
      tOurs, voxels / tOurs / 1e6, (long long)faces, tDfe, (long long)tris, tOurs / tDfe,
      bench::peak_rss_mb());
  }
  std::printf("# ratio = ours / VTK (below 1: ours is faster)\n");
  return 0;
}
