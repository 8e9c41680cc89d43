#pragma once
// Conforming refinement of marked tetrahedra by longest-edge bisection with propagation
// (Rivara's longest-edge propagation path): a marked tet is bisected across its longest edge;
// every tet sharing that edge is split too, after first bisecting its own longer edges, so the
// mesh never has hanging nodes. Interfaces and the boundary stay exactly where they are (new
// nodes are edge midpoints); children keep their parent's material.
#include <array>
#include <cstdint>
#include <vector>

#include "param_ranges.h"
#include "progress.h"
#include "volume_mesh.h"

namespace biomesh
{
/// Which tets to refine and how much. A tet is marked when any criterion holds.
struct TetRefineParams
{
  /// Tets of these materials.
  std::vector<int32_t> materials;
  /// Spheres (x, y, z, radius): tets with a node or their centroid inside.
  std::vector<std::array<double, 4>> near;
  /// Per-cell marks of the input (non-zero = refine); empty: none.
  std::vector<uint8_t> marked;
  /// Levels: each level halves the longest edge of every marked tet: its descendants are
  /// bisected until none has an edge longer than half the tet's longest edge. Default 1.
  int levels = 1;
  static constexpr ParamRange NumberOfLevels = ranges::closed("NumberOfLevels", 0, 8);
  /// 0 (default): levels halve the longest edge as above. 1-3: instead bisect each marked tet
  /// (and its marked descendants) this many times per level (3: volume / 8).
  int bisections_per_level = 0;
  static constexpr ParamRange BisectionsPerLevel = ranges::closed("BisectionsPerLevel", 0, 3);

  /// Throws InvalidInputError naming the property and its range for any value outside it
  /// (param_ranges.h).
  void validate() const;
};

/// What refine_tets() did.
struct TetRefineReport
{
  int64_t cells_in = 0, cells_out = 0, points_out = 0;
  int64_t marked = 0;     ///< tets marked at the first level
  int64_t bisections = 0; ///< edges split (each splits every tet around it)
};

/// Refines `mesh` (tets with materials). Deterministic: edges are ordered by length, ties by
/// their node ids. Volumes per material are kept exactly (up to rounding), no tet inverts.
/// \throw InvalidInputError non-tets, missing materials, ids out of range, bad parameters.
/// `parent` (optional) receives, per output tet, the input tet it lies in.
VolumeMesh refine_tets(const VolumeMesh& mesh, const TetRefineParams& params,
  TetRefineReport* report = nullptr, const ProgressFn& progress = {},
  std::vector<int64_t>* parent = nullptr);
} // namespace biomesh
