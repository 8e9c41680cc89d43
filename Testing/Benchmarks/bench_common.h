#pragma once
// A small harness for the side-by-side benchmarks: best-of-N wall time, peak memory, and
// a table row per input size with the ratio to the stock VTK / TetGen counterpart.
#include <vtkBioMeshPhantomSource.h>
#include <vtkBioMeshStairStepSurface.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>

#include <sys/resource.h>

#include "surface_mesh.h"
#include "vtkBioMeshConvert.h"

namespace bench
{
inline double seconds(const std::function<void()>& fn, int reps)
{
  double best = 1e300;
  for (int r = 0; r < reps; ++r)
  {
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    best =
      std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

/// Peak resident set of this process so far, MiB (monotonic: run sizes in increasing order).
inline double peak_rss_mb()
{
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_maxrss) / 1024.0;
}

inline double child_peak_rss_mb()
{
  struct rusage ru;
  getrusage(RUSAGE_CHILDREN, &ru);
  return double(ru.ru_maxrss) / 1024.0;
}

/// Parses --quick (smallest size only, one repetition: the ctest smoke run) and selects the
/// STDThread backend unless VTK_SMP_BACKEND_IN_USE says otherwise.
struct Options
{
  bool quick = false;
  int reps = 3;
};

inline Options init(int argc, char** argv, const char* title, const char* growth)
{
  Options o;
  for (int i = 1; i < argc; ++i)
  {
    if (std::strcmp(argv[i], "--quick") == 0)
    {
      o.quick = true;
      o.reps = 1;
    }
  }
  if (!std::getenv("VTK_SMP_BACKEND_IN_USE"))
    vtkSMPTools::SetBackend("STDThread");
  std::printf("# %s\n# SMP backend %s, %d threads; best of %d runs\n# growth: %s\n", title,
    vtkSMPTools::GetBackend(), vtkSMPTools::GetEstimatedNumberOfThreads(), o.reps, growth);
  return o;
}

/// The stair-step surface of the n^3 torso phantom (the benchmarks' common input).
inline vtkSmartPointer<vtkPolyData> torso_stair_step(int n)
{
  vtkNew<vtkBioMeshPhantomSource> src;
  src->SetDimensions(n, n, n);
  vtkNew<vtkBioMeshStairStepSurface> ss;
  ss->SetInputConnection(src->GetOutputPort());
  ss->Update();
  vtkSmartPointer<vtkPolyData> pd = vtkSmartPointer<vtkPolyData>::New();
  pd->ShallowCopy(ss->GetOutput());
  return pd;
}

/// `pd` as a Core surface (the benchmarks' inputs are valid surfaces).
inline biomesh::SurfaceMesh surface_of(vtkPolyData* pd)
{
  biomesh::SurfaceMesh s;
  std::string err;
  biomesh::vtkconv::polydata_to_surface(pd, s, err);
  return s;
}
} // namespace bench
