#pragma once
// Runs TetGen 1.5 on plain arrays, optionally contained in a child process.
//
// TetGen as Debian ships it aborts the process on some invalid inputs (failed assertions,
// e.g. on intersecting facets with -p), and may throw an int or run out of memory on others.
// In "isolated" mode the library call happens in a fork()ed child: the child builds the
// tetgenio structures, runs TetGen with its stdout/stderr captured, and streams the result
// through an anonymous memory file; the parent never executes TetGen code, so no TetGen
// failure can take it down. The child gets optional CPU-time and address-space limits.
#include <cstdint>
#include <string>
#include <vector>

#include "progress.h"

namespace biomesh
{
/// A piecewise linear complex of triangles, with what TetGen's region, hole and -i lists take.
struct TetGenInput
{
  std::vector<double> points;       ///< x,y,z per point
  std::vector<int> triangles;       ///< 3 point ids per facet (zero-based)
  std::vector<int> facet_markers;   ///< one per triangle (TetGen keeps it on the subfaces)
  std::vector<double> regions;      ///< x,y,z,attribute,max volume per region seed
  std::vector<double> holes;        ///< x,y,z per hole seed
  std::vector<double> extra_points; ///< x,y,z per point to insert (-i)
  /// A previous mesh to refine (-r): tets (4 per), their attributes and volume bounds (-a:
  /// one per tet, negative = none), and its boundary faces with markers. Empty otherwise.
  std::vector<int> tets;
  std::vector<double> tet_attributes;
  std::vector<double> tet_volumes;
  std::vector<int> trifaces;
  std::vector<int> triface_markers;
};

/// TetGen's output arrays, zero-based.
struct TetGenOutput
{
  std::vector<double> points;
  std::vector<int> tets;              ///< 4 per tet
  std::vector<double> tet_attributes; ///< one per tet when -A is given, else empty
  std::vector<int> trifaces; ///< 3 per boundary/interface face (or intersecting face with -d)
  std::vector<int> triface_markers; ///< one per triface
  std::vector<int> adjacent_tets;   ///< 2 per triface with -nn (unreliable on the hull: verify)
};

/// Limits for one run.
struct TetGenLimits
{
  bool isolate = true;      ///< run in a child process (see file comment)
  double seconds = 0;       ///< wall-clock limit, 0 = none (isolated runs only)
  int64_t memory_bytes = 0; ///< address-space limit of the child, 0 = none (isolated runs only)
};

/// How a run ended.
struct TetGenStatus
{
  bool ok = false;
  int tetgen_code = 0; ///< TetGen's error code when it threw (1 memory, 3 self-intersection...)
  int signal = 0;      ///< signal that killed the child (SIGABRT for a failed assertion)
  bool timed_out = false;
  bool cancelled = false;
  std::string log; ///< what TetGen printed (isolated runs only)
  double seconds = 0;

  /// One-line description of a failure ("TetGen found a self-intersection", ...).
  std::string describe() const;
};

/// Runs tetrahedralize(switches, ...) on `in`; fills `out` on success. Never throws for a
/// TetGen failure (status.ok is false instead); throws CancelledError if progress says stop.
TetGenStatus run_tetgen(const std::string& switches, const TetGenInput& in, TetGenOutput& out,
  const TetGenLimits& limits = {}, const ProgressFn& progress = {});
} // namespace biomesh
