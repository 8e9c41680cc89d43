// Arbitrary small tet or hex meshes (any node ids, any labels, degenerate and inverted cells)
// through quality, improvement and every writer. Bad input must be refused with an exception
// of the project's own types; files are written to a scratch directory.
#include <cstdint>
#include <string>
#include <unistd.h>

#include "errors.h"
#include "fuzz_common.h"
#include "mesh_export.h"
#include "mesh_improvement.h"
#include "quality.h"
#include "volume_mesh.h"

using namespace biomesh;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  fuzz::Bytes b{ data, size };
  VolumeMesh m;
  m.verts_per_cell = (b.next() & 1) ? 8 : 4;
  const int np = 4 + b.next() % 27;
  for (int i = 0; i < 3 * np; ++i)
    m.points.push_back(double(b.next() % 5));
  const int nc = 1 + b.next() % 12;
  for (int c = 0; c < nc * m.verts_per_cell; ++c)
  {
    const uint8_t x = b.next();
    m.cells.push_back(x == 255 ? np + 3 : int64_t(x % np));
  }
  for (int c = 0; c < nc; ++c)
    m.material.push_back(b.next() % 4);
  const uint8_t which = b.next();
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
    catch (const SolverError&)
    {
    }
  };
  guarded([&] { (void)mesh_quality(m); });
  guarded([&] { (void)count_inverted(m); });
  if (which & 1)
  {
    ImproveParams p;
    p.iterations = 2;
    guarded([&] { (void)improve_mesh(m, p); });
  }
  static const std::string dir = [] {
    char t[] = "/tmp/biomesh_fuzz_XXXXXX";
    const char* d = mkdtemp(t);
    return std::string(d ? d : "/tmp");
  }();
  if (which & 2)
    guarded([&] { write_gmsh(m, dir + "/m.msh"); });
  if (which & 4)
    guarded([&] { write_abaqus(m, dir + "/m.inp"); });
  if (which & 8)
    guarded([&] { write_medit(m, dir + "/m.mesh"); });
  if (which & 16)
    guarded([&] { write_tetgen(m, dir + "/m"); });
  if (which & 32)
    guarded([&] { write_exodus(m, dir + "/m.exo"); });
  if (which & 64)
    guarded(
      [&]
      {
        for (int32_t l = 0; l < 4; ++l)
          (void)material_surface(m, l);
      });
  return 0;
}
