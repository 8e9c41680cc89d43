// Arbitrary small label volumes through the volume stages: stair-step surface, surface nets,
// resampling, hexes from labels, fair and decimate. Bad input may throw InvalidInputError;
// anything else (crash, other exception, broken partition) is a finding.
#include <cstdint>
#include <map>

#include "decimate.h"
#include "errors.h"
#include "fair.h"
#include "fuzz_common.h"
#include "hex_from_labels.h"
#include "label_volume.h"
#include "parallel.h"
#include "stair_step_surface.h"
#include "surface_check.h"
#include "surface_nets.h"
#include "surface_topology.h"

using namespace biomesh;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  fuzz::Bytes b{ data, size };
  LabelVolume v;
  v.dims = { 1 + b.next() % 7, 1 + b.next() % 7, 1 + b.next() % 7 };
  const int labels = 1 + b.next() % 6;
  const uint8_t sp = b.next();
  v.spacing = { 0.25 + (sp & 3), 0.5 + ((sp >> 2) & 3), 1.0 + ((sp >> 4) & 3) };
  v.labels.resize(size_t(v.voxel_count()));
  for (auto& l : v.labels)
    l = b.next() % labels;
  try
  {
    StairStepParams p;
    p.background = 0;
    p.square_faces = SquareFaces::Off; // the voxel faces, one per nets quad (compared below)
    const SurfaceMesh s = stair_step_surface(v, p);
    if (s.face_count() > 0 && !surface_topology(s).closed_and_oriented())
      fuzz::broken("stair-step surface not closed and oriented");
    p.square_faces = SquareFaces::On;
    const SurfaceMesh cut = stair_step_surface(v, p);
    if (cut.face_count() > 0 && !surface_topology(cut).closed_and_oriented())
      fuzz::broken("stair-step surface with square faces not closed and oriented");
    SurfaceNetsParams np;
    np.iterations = 1 + b.next() % 8;
    const SurfaceMesh nets = surface_nets(v, np);
    if (nets.face_count() != s.face_count())
      fuzz::broken("surface nets and stair-step face counts differ");
    if (nets.face_count() > 0 && !find_intersections(nets).empty())
      fuzz::broken("surface nets intersect");
    ResampleParams rp;
    rp.factor = 1 + b.next() % 3;
    const LabelVolume r = resample_majority(v, rp);
    if (r.voxel_count() <= 0)
      fuzz::broken("resampling emptied the volume");
    try
    {
      const VolumeMesh h = hex_from_labels(v);
      if (h.cell_count() <= 0)
        fuzz::broken("hex from labels returned no cells without an error");
    }
    catch (const InvalidInputError&)
    {
    }
    if (s.face_count() > 0)
    {
      const SurfaceMesh f = fair(s, {});
      if (!find_intersections(f).empty())
        fuzz::broken("fair made triangles intersect");
      DecimateParams dp;
      dp.target_reduction = 0.5;
      const SurfaceMesh d = decimate(f, dp);
      if (!surface_topology(d).closed_and_oriented())
        fuzz::broken("decimation broke the partition");
      if (!find_intersections(d).empty())
        fuzz::broken("decimation made triangles intersect");
    }
  }
  catch (const InvalidInputError&)
  {
  }
  return 0;
}
