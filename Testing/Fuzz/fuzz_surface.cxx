// Arbitrary small triangle surfaces (points on a small integer lattice, any face ids, any
// labels) through the surface stages: topology, check, fair, decimate, remesh, hole filling
// and editing. They must refuse bad input with InvalidInputError / TopologyError, never crash.
#include <cstdint>

#include "decimate.h"
#include "errors.h"
#include "fair.h"
#include "fill_holes.h"
#include "fuzz_common.h"
#include "remesh.h"
#include "surface_check.h"
#include "surface_edit.h"
#include "surface_features.h"
#include "surface_topology.h"

using namespace biomesh;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  fuzz::Bytes b{ data, size };
  SurfaceMesh s;
  s.verts_per_face = 3;
  const int np = 3 + b.next() % 24;
  for (int i = 0; i < 3 * np; ++i)
    s.points.push_back(double(int(b.next() % 9) - 4) * 0.5);
  const int nf = 1 + b.next() % 40;
  for (int f = 0; f < nf; ++f)
  {
    for (int i = 0; i < 3; ++i)
    {
      const uint8_t x = b.next();
      s.faces.push_back(x == 255 ? -1 : int64_t(x % (np + 1))); // sometimes out of range
    }
    const int32_t a = b.next() % 4, c = b.next() % 4;
    s.materials.push_back(a);
    s.materials.push_back(c);
  }
  const uint8_t which = b.next();
  try
  {
    (void)surface_topology(s);
  }
  catch (const InvalidInputError&)
  {
  }
  auto guarded = [&](auto&& f)
  {
    try
    {
      f();
    }
    catch (const InvalidInputError&)
    {
    }
    catch (const TopologyError&)
    {
    }
  };
  guarded([&] { (void)check_surface(s); });
  guarded([&] { (void)classify_surface(s); });
  if (which & 1)
    guarded([&] { (void)fair(s, {}); });
  if (which & 2)
  {
    DecimateParams dp;
    dp.target_reduction = 0.5;
    guarded([&] { (void)decimate(s, dp); });
  }
  if (which & 4)
  {
    RemeshParams rp;
    rp.target_edge = 0.5 + (which >> 4) * 0.25;
    rp.iterations = 2;
    guarded(
      [&]
      {
        const SurfaceMesh r = remesh(s, rp);
        if (!find_intersections(r).empty() && find_intersections(s).empty())
          fuzz::broken("remesh made an intersection-free surface intersect");
      });
  }
  if (which & 8)
    guarded([&] { (void)fill_holes(s, {}); });
  return 0;
}
