// BioMesh Remesh beside VTK's closest stock tool for making a dense surface coarser and better
// shaped, vtkQuadricDecimation, asked for the same number of output triangles, on the surface
// nets surfaces of the torso phantom. VTK's filter works on one surface and ignores materials
// (it may open or merge sheets); ours keeps the partition. Both are timed, and the triangle
// quality of both outputs is printed (smallest angle, share of triangles with all angles >= 30).
#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkQuadricDecimation.h>

#include <cmath>
#include <cstdio>

#include "bench_common.h"
#include "phantom.h"
#include "remesh.h"
#include "surface_nets.h"

using namespace biomesh;

namespace
{
struct Angles
{
  double min = 180, good = 0;
};

Angles angles(const std::vector<double>& P, const std::vector<int64_t>& T)
{
  Angles a;
  const size_t nt = T.size() / 3;
  int64_t good = 0;
  for (size_t f = 0; f < nt; ++f)
  {
    double m = 180;
    for (int i = 0; i < 3; ++i)
    {
      const double* p = &P[3 * size_t(T[3 * f + size_t(i)])];
      const double* q = &P[3 * size_t(T[3 * f + size_t((i + 1) % 3)])];
      const double* r = &P[3 * size_t(T[3 * f + size_t((i + 2) % 3)])];
      const double u[3] = { q[0] - p[0], q[1] - p[1], q[2] - p[2] };
      const double v[3] = { r[0] - p[0], r[1] - p[1], r[2] - p[2] };
      const double c[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0] };
      m = std::min(m, std::atan2(std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]),
                        u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) *
                        180.0 / M_PI);
    }
    a.min = std::min(a.min, m);
    good += m >= 30;
  }
  a.good = nt ? double(good) / double(nt) : 0;
  return a;
}
} // namespace

int main(int argc, char** argv)
{
  const bench::Options o = bench::init(argc, argv,
    "BioMesh Remesh (edge 2 voxels) vs vtkQuadricDecimation to the same triangle count (torso "
    "surface nets)",
    "time O(triangles x iterations) (8 rounds of split / collapse / flip / relax, each with an "
    "intersection check of the changed faces); memory ~600 bytes per input triangle");
  std::vector<int> sizes = { 64, 128 };
  if (o.quick)
    sizes = { 32 };
  std::printf("%-10s %9s %9s %9s %10s %8s %8s %10s %8s %8s %8s %8s\n", "torso", "tris in",
    "tris out", "ours s", "tris/s", "min ang", ">=30 %", "VTK QD s", "min ang", ">=30 %", "ratio",
    "peak MiB");
  for (int n : sizes)
  {
    PhantomParams pp;
    pp.dims = { n, n, n };
    const SurfaceMesh nets = surface_nets(make_phantom(pp), {});
    RemeshParams rp;
    rp.target_edge = 2.0;
    SurfaceMesh out;
    const double t = bench::seconds([&] { out = remesh(nets, rp); }, 1);
    vtkNew<vtkPolyData> pd;
    vtkNew<vtkPoints> pts;
    for (int64_t i = 0; i < nets.point_count(); ++i)
      pts->InsertNextPoint(&nets.points[size_t(3 * i)]);
    vtkNew<vtkCellArray> tris;
    for (int64_t f = 0; f < nets.face_count(); ++f)
    {
      const vtkIdType ids[3] = { nets.faces[size_t(3 * f)], nets.faces[size_t(3 * f + 1)],
        nets.faces[size_t(3 * f + 2)] };
      tris->InsertNextCell(3, ids);
    }
    pd->SetPoints(pts);
    pd->SetPolys(tris);
    vtkNew<vtkQuadricDecimation> qd;
    qd->SetInputData(pd);
    qd->SetTargetReduction(1.0 - double(out.face_count()) / double(nets.face_count()));
    const double tv = bench::seconds(
      [&]
      {
        qd->Modified();
        qd->Update();
      },
      1);
    std::vector<double> vp;
    std::vector<int64_t> vt;
    vtkPolyData* q = qd->GetOutput();
    for (vtkIdType i = 0; i < q->GetNumberOfPoints(); ++i)
    {
      double x[3];
      q->GetPoint(i, x);
      vp.insert(vp.end(), x, x + 3);
    }
    vtkIdType npts;
    const vtkIdType* ids;
    for (q->GetPolys()->InitTraversal(); q->GetPolys()->GetNextCell(npts, ids);)
      if (npts == 3)
        vt.insert(vt.end(), ids, ids + 3);
    const Angles a = angles(out.points, out.faces), b = angles(vp, vt);
    std::printf("%4d^3 %13lld %9lld %9.2f %10.0f %8.1f %8.1f %10.2f %8.1f %8.1f %8.2f %8.0f\n", n,
      (long long)nets.face_count(), (long long)out.face_count(), t, double(nets.face_count()) / t,
      a.min, 100 * a.good, tv, b.min, 100 * b.good, t / tv, bench::peak_rss_mb());
  }
  std::printf("# ratio = ours / VTK time (VTK ignores the materials and does not remesh: its "
              "angles show it)\n");
  return 0;
}
