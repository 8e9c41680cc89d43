// BioMesh Tetrahedralize beside a direct TetGen call on the same stair-step surfaces.
// The direct call is what a user would write: one in-process tetrahedralize("pq1.414") with
// no regions (so no materials) and no protection against TetGen crashes. Ours adds the
// region numbering (-AA) and labelling, the child process and the conversion to VTK.
#define TETLIBRARY
#include <tetgen.h>

#include <vtkBioMeshDecimate.h>
#include <vtkBioMeshFair.h>
#include <vtkBioMeshTetrahedralize.h>
#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>

#include <string>
#include <vector>

#include "tetrahedralize.h"
#include "vtkBioMeshConvert.h"

#include "bench_common.h"

namespace
{
int direct_tetgen(vtkPolyData* pd, const std::string& switches = "pzQq1.414")
{
  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = int(pd->GetNumberOfPoints());
  in.pointlist = new REAL[size_t(3 * in.numberofpoints)];
  for (int i = 0; i < in.numberofpoints; ++i)
    pd->GetPoint(i, in.pointlist + 3 * i);
  const int nf = int(pd->GetNumberOfPolys());
  in.numberoffacets = nf;
  in.facetlist = new tetgenio::facet[size_t(nf)];
  vtkNew<vtkIdList> ids;
  for (int f = 0; f < nf; ++f)
  {
    pd->GetPolys()->GetCellAtId(f, ids);
    tetgenio::facet& fc = in.facetlist[f];
    fc.numberofpolygons = 1;
    fc.polygonlist = new tetgenio::polygon[1];
    fc.numberofholes = 0;
    fc.holelist = nullptr;
    fc.polygonlist[0].numberofvertices = 3;
    fc.polygonlist[0].vertexlist = new int[3];
    for (int i = 0; i < 3; ++i)
      fc.polygonlist[0].vertexlist[i] = int(ids->GetId(i));
  }
  std::vector<char> sw(switches.begin(), switches.end());
  sw.push_back('\0');
  tetrahedralize(sw.data(), &in, &out);
  return out.numberoftetrahedra;
}
} // namespace

int main(int argc, char** argv)
{
  const bench::Options o = bench::init(argc, argv,
    "BioMesh Tetrahedralize vs one direct in-process TetGen -pq1.414 call (torso stair-step "
    "surfaces)",
    "TetGen's CDT + refinement is O(n log n) in output tets in practice; ours adds the region "
    "labelling (O(tets)), a fork (copy-on-write) and streaming the mesh back (O(tets)); memory: "
    "TetGen's ~0.6 kB per output tet lives in the child process, the parent holds the result");
  std::vector<int> sizes = { 48, 64, 96, 128 };
  if (o.quick)
    sizes = { 24 };
  const int reps = o.quick ? 1 : 1; // TetGen runs are long and stable; one each
  std::printf("%-10s %10s %10s %10s %12s %12s %10s %8s %9s %9s\n", "torso", "triangles", "ours s",
    "tets", "us/tet", "direct s", "tets", "ratio", "peak MiB", "child MiB");
  for (int n : sizes)
  {
    const vtkSmartPointer<vtkPolyData> pd = bench::torso_stair_step(n);
    vtkNew<vtkBioMeshTetrahedralize> tet;
    tet->SetInputData(pd);
    vtkIdType ours = 0;
    const double tOurs = bench::seconds(
      [&]
      {
        tet->Modified();
        tet->Update();
        ours = tet->GetOutput()->GetNumberOfCells();
      },
      reps);
    int direct = 0;
    const double tDirect = bench::seconds([&] { direct = direct_tetgen(pd); }, reps);
    std::printf("%-10d %10lld %10.3f %10lld %12.2f %12.3f %10d %8.2f %9.0f %9.0f\n", n,
      (long long)pd->GetNumberOfCells(), tOurs, (long long)ours, 1e6 * tOurs / double(ours),
      tDirect, direct, tOurs / tDirect, bench::peak_rss_mb(), bench::child_peak_rss_mb());
  }
  std::printf("# ratio = ours / direct TetGen (the price of materials and crash safety)\n");

  // The pipeline's case: faired, decimated surfaces kept as they are (-Y), the inside bounded
  // by the volume of a regular tet of 1.6 x the mean surface edge. Ours with the interior
  // lattice (default), ours without, and the direct call with the same switches and bound.
  std::printf("\n%-10s %10s %10s %10s %10s %10s %10s %10s %10s %9s %9s\n", "decimated", "triangles",
    "lattice", "s", "tets", "no-lat s", "tets", "direct s", "tets", "lat/dir", "lat/nolat");
  for (int n : sizes)
  {
    vtkNew<vtkBioMeshFair> fair;
    fair->SetInputData(bench::torso_stair_step(n));
    vtkNew<vtkBioMeshDecimate> dec;
    dec->SetInputConnection(fair->GetOutputPort());
    dec->Update();
    vtkPolyData* pd = dec->GetOutput();
    double sec[2] = { 0, 0 };
    vtkIdType tets[2] = { 0, 0 };
    double points = 0;
    for (int lattice = 1; lattice >= 0; --lattice)
    {
      vtkNew<vtkBioMeshTetrahedralize> tet;
      tet->SetInputData(pd);
      tet->SetKeepBoundary(true);
      tet->SetInteriorEdgeFactor(1.6);
      tet->SetInteriorLattice(lattice != 0);
      sec[lattice] = bench::seconds(
        [&]
        {
          tet->Modified();
          tet->Update();
          tets[lattice] = tet->GetOutput()->GetNumberOfCells();
        },
        reps);
      if (lattice)
        points = tet->GetOutput()->GetFieldData()->GetArray("InteriorLattice")->GetComponent(0, 0);
    }
    biomesh::SurfaceMesh sm;
    std::string error;
    if (!biomesh::vtkconv::polydata_to_surface(pd, sm, error))
    {
      std::fprintf(stderr, "decimated surface: %s\n", error.c_str());
      return 1;
    }
    const std::string sw = "pzQq1.414Ya" + std::to_string(biomesh::interior_max_volume(sm, 1.6));
    int direct = 0;
    const double tDirect = bench::seconds([&] { direct = direct_tetgen(pd, sw); }, reps);
    std::printf("%-10d %10lld %10.0f %10.3f %10lld %10.3f %10lld %10.3f %10d %9.2f %9.2f\n", n,
      (long long)pd->GetNumberOfPolys(), points, sec[1], (long long)tets[1], sec[0],
      (long long)tets[0], tDirect, direct, sec[1] / tDirect, sec[1] / sec[0]);
  }
  std::printf(
    "# lat/dir = ours with the interior lattice / the direct TetGen call with the same bound "
    "(no lattice, no materials); lat/nolat = with / without the lattice\n");
  return 0;
}
