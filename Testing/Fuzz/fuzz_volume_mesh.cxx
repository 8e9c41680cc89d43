// Arbitrary small tet or hex meshes (any node ids, any labels, degenerate and inverted cells)
// through quality, improvement, refinement and every writer. Bad input must be refused with an
// exception of the project's own types; files are written to a scratch directory.
#include <cstdint>
#include <string>
#include <unistd.h>

#include "errors.h"
#include "fuzz_common.h"
#include "hex_refine.h"
#include "improve_mesh.h"
#include "memory_budget.h"
#include "mesh_export.h"
#include "quality.h"
#include "tet_refine.h"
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
    catch (const MemoryLimitError&)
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
  const uint8_t refine = b.next();
  if (refine & 1)
  {
    // Marks from a material, a sphere around a node, or every cell; both hex schemes. A small
    // memory budget keeps the fuzzer's inputs from asking for millions of cells.
    static const bool budget = []
    {
      set_memory_limit_bytes(int64_t(256) << 20);
      return true;
    }();
    (void)budget;
    const int32_t label = int32_t((refine >> 1) & 3);
    const double* x = m.points.data() + 3 * ((refine >> 3) % np);
    const int levels = 1 + ((refine >> 5) & 1);
    if (m.verts_per_cell == 8)
    {
      HexRefineParams p;
      p.levels = levels;
      p.scheme = static_cast<HexRefineScheme>((refine >> 6) % 3);
      if (refine & 0x80)
        p.near = { { x[0], x[1], x[2], 1.5 } };
      else
        p.materials = { label };
      guarded([&] { (void)refine_hexes(m, p); });
    }
    else
    {
      TetRefineParams p;
      p.levels = levels;
      if (refine & 0x80)
        p.near = { { x[0], x[1], x[2], 1.5 } };
      else
        p.marked.assign(size_t(nc), 1);
      guarded([&] { (void)refine_tets(m, p); });
    }
  }
  static const std::string dir = []
  {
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
