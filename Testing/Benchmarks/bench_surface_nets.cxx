// Surface nets beside VTK 9.2's closest pipeline for smooth multi-label surfaces:
// vtkDiscreteFlyingEdges3D (one contour per label, interfaces twice) followed by
// vtkWindowedSincPolyDataFilter (20 iterations), on the same label volumes.
// (vtkSurfaceNets3D only arrived in VTK 9.3.)
#include <vtkBioMeshPhantomSource.h>
#include <vtkBioMeshSurfaceNets.h>
#include <vtkDiscreteFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include "bench_common.h"
#include "label_volume.h"
#include "surface_nets.h"
#include "vtkBioMeshConvert.h"

int main(int argc, char** argv)
{
  const bench::Options o = bench::init(argc, argv,
    "BioMesh Surface Nets vs vtkDiscreteFlyingEdges3D + vtkWindowedSincPolyDataFilter (torso 5 "
    "labels; liver 4 labels)",
    "time: extraction O(voxels), relaxation O(boundary vertices x iterations) = "
    "O(voxels^(2/3) x 64), intersection check O(triangles); memory: int32 labels + stair-step "
    "surface + ~100 bytes per vertex (O(voxels^(2/3)))");
  struct Size
  {
    int type, nx, ny, nz;
    double sx, sy, sz;
  };
  std::vector<Size> sizes = { { 1, 64, 64, 64, 1, 1, 1 }, { 1, 128, 128, 128, 1, 1, 1 },
    { 1, 256, 256, 256, 1, 1, 1 }, { 2, 438, 353, 165, 0.8, 0.8, 1.5 } };
  if (o.quick)
    sizes.resize(1);
  std::printf("%-18s %10s %8s %8s %8s %8s %8s %10s %9s %10s %8s %8s\n", "volume", "voxels",
    "ours s", "extract", "relax", "tri", "check", "Mvox/s", "tris", "DFE+WS s", "ratio",
    "peak MiB");
  for (const Size& s : sizes)
  {
    vtkNew<vtkBioMeshPhantomSource> src;
    src->SetPhantomType(s.type);
    src->SetDimensions(s.nx, s.ny, s.nz);
    src->SetSpacing(s.sx, s.sy, s.sz);
    src->Update();
    vtkImageData* img = src->GetOutput();
    const double voxels = double(s.nx) * s.ny * s.nz;
    biomesh::LabelVolume v;
    std::string err;
    biomesh::vtkconv::image_to_labels(img, img->GetPointData()->GetScalars(), false, v, err);
    biomesh::SurfaceNetsReport rep;
    biomesh::SurfaceMesh out;
    const double tOurs = bench::seconds([&] { out = biomesh::surface_nets(v, {}, &rep); }, o.reps);

    vtkNew<vtkDiscreteFlyingEdges3D> dfe;
    dfe->SetInputData(img);
    dfe->GenerateValues(s.type == 1 ? 5 : 3, 1, s.type == 1 ? 5 : 3);
    dfe->ComputeNormalsOff();
    dfe->ComputeGradientsOff();
    dfe->ComputeScalarsOn();
    vtkNew<vtkWindowedSincPolyDataFilter> ws;
    ws->SetInputConnection(dfe->GetOutputPort());
    ws->SetNumberOfIterations(20);
    ws->SetPassBand(0.1);
    ws->NormalizeCoordinatesOn();
    const double tVtk = bench::seconds(
      [&]
      {
        dfe->Modified();
        ws->Update();
      },
      o.reps);
    char name[64];
    std::snprintf(
      name, sizeof name, "%s %dx%dx%d", s.type == 1 ? "torso" : "liver", s.nx, s.ny, s.nz);
    std::printf("%-18s %10.0f %8.3f %8.3f %8.3f %8.3f %8.3f %10.1f %9lld %10.3f %8.2f %8.0f\n",
      name, voxels, tOurs, rep.seconds_extract, rep.seconds_relax, rep.seconds_triangulate,
      rep.seconds_check, voxels / tOurs / 1e6, (long long)out.face_count(), tVtk, tOurs / tVtk,
      bench::peak_rss_mb());
    std::printf(
      "    %lld vertices (%lld on junction curves, %lld corners), %lld relaxations undone; "
      "VTK: %lld triangles (interfaces twice)\n",
      (long long)rep.vertices, (long long)rep.curve_vertices, (long long)rep.corners,
      (long long)rep.reverted_vertices, (long long)ws->GetOutput()->GetNumberOfCells());
  }
  std::printf("# ratio = ours / VTK (below 1: ours is faster)\n");
  return 0;
}
