// Phantom source beside vtkImageEllipsoidSource (VTK's closest synthetic label source: one
// ellipsoid per run; the torso has 7 shapes, so VTK is run 7 times to draw as many).
#include <vtkBioMeshPhantomSource.h>
#include <vtkImageData.h>
#include <vtkImageEllipsoidSource.h>
#include <vtkNew.h>

#include "bench_common.h"

int main(int argc, char** argv)
{
  const bench::Options o =
    bench::init(argc, argv, "phantom source (torso) vs 7 runs of vtkImageEllipsoidSource",
      "time and memory O(voxels): one label byte per voxel, shapes tested per voxel centre");
  std::vector<int> sizes = { 128, 256, 384 };
  if (o.quick)
    sizes = { 32 };
  std::printf("%-8s %12s %10s %12s %12s %8s %9s\n", "n^3", "voxels", "ours s", "Mvox/s", "VTK x7 s",
    "ratio", "peak MiB");
  for (int n : sizes)
  {
    vtkNew<vtkBioMeshPhantomSource> src;
    src->SetDimensions(n, n, n);
    const double tOurs = bench::seconds(
      [&]
      {
        src->Modified();
        src->Update();
      },
      o.reps);
    vtkNew<vtkImageEllipsoidSource> e;
    e->SetWholeExtent(0, n - 1, 0, n - 1, 0, n - 1);
    e->SetCenter(n / 2.0, n / 2.0, n / 2.0);
    e->SetRadius(n / 3.0, n / 4.0, n / 5.0);
    e->SetOutputScalarTypeToUnsignedChar();
    const double tVtk = bench::seconds(
      [&]
      {
        for (int k = 0; k < 7; ++k)
        {
          e->Modified();
          e->Update();
        }
      },
      o.reps);
    const double voxels = double(n) * n * n;
    std::printf("%-8d %12.0f %10.3f %12.1f %12.3f %8.2f %9.0f\n", n, voxels, tOurs,
      voxels / tOurs / 1e6, tVtk, tOurs / tVtk, bench::peak_rss_mb());
  }
  std::printf("# ratio = ours / VTK\n");
  return 0;
}
