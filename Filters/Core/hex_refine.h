#pragma once
// Conformal refinement of marked hexahedra, the two schemes of the BioMesh3D paper:
//  - convex: the marked nodes are grown until every hex's marked corners form a configuration
//    a template exists for (none, one corner, one edge, one face, all eight), then each hex is
//    replaced by its template (Schneiders-style 3-refinement: a fully marked hex splits 27:1,
//    the templates around it make the transition). Cost linear in the mesh size.
//  - node: recursive dicing around marked nodes with the one-node template (a hex with one
//    marked corner splits into 4: a cube of a third of the size at the corner and three hexes
//    joining it to the far faces), applied to each marked corner in turn, smallest node id
//    first. No convexity needed, so sparse marks stay sparse; less regular.
//  - automatic: the paper's rule, convex when the grown ("convex hull") node set is less than
//    twice the marked set, else node.
// Both are conformal: the split of a face depends only on the face's nodes and marks, and new
// nodes on edges and faces are keyed by the ids of the nodes they derive from.
#include <array>
#include <cstdint>
#include <vector>

#include "param_ranges.h"
#include "progress.h"
#include "volume_mesh.h"

namespace biomesh
{
enum class HexRefineScheme
{
  Automatic = 0,
  Convex = 1,
  Node = 2
};

/// Which hexes (nodes) to refine and how. A hex is marked when any criterion holds; the
/// refinement marks nodes: every node of a marked hex, and every node inside a sphere.
struct HexRefineParams
{
  std::vector<int32_t> materials; ///< hexes of these materials
  std::vector<std::array<double, 4>>
    near; ///< spheres (x, y, z, radius): nodes inside, hexes whose centre is inside
  std::vector<uint8_t> marked; ///< per input cell, non-zero = refine; empty: none
  int levels = 1;              ///< repeat; children inherit their parent's cell mark
  static constexpr ParamRange NumberOfLevels = ranges::closed("NumberOfLevels", 0, 4);
  HexRefineScheme scheme = HexRefineScheme::Automatic;
  static constexpr ParamRange Scheme = ranges::closed("Scheme", 0, 2);

  /// Throws InvalidInputError naming the property and its range for any value outside it
  /// (param_ranges.h).
  void validate() const;
};

struct HexRefineReport
{
  int64_t cells_in = 0, cells_out = 0, points_out = 0;
  int64_t marked_nodes = 0; ///< at the first level
  int64_t grown_nodes = 0;  ///< after convex growth at the first level (computed for every scheme)
  HexRefineScheme used = HexRefineScheme::Convex; ///< the scheme the first level used
};

struct HexRefineResult
{
  VolumeMesh mesh;
  std::vector<int64_t> parent; ///< per output cell: the input cell it lies in
};

/// Refines `mesh` (hexes with materials). Children keep their parent's material (and `parent`
/// lets callers carry any other cell data). Deterministic.
/// \throw InvalidInputError non-hexes, missing materials, bad ids or parameters;
/// MemoryLimitError when the output would exceed the memory budget (checked before allocating).
HexRefineResult refine_hexes(const VolumeMesh& mesh, const HexRefineParams& params,
  HexRefineReport* report = nullptr, const ProgressFn& progress = {});

/// Grows a node mark set until every hex's marked corners form a supported template
/// configuration (none, one corner, the two ends of one edge, the four of one face, all). Returns
/// the grown marks (one byte per node). Exposed for tests and the automatic rule.
std::vector<uint8_t> grow_hex_marks_convex(const VolumeMesh& mesh, std::vector<uint8_t> nodeMarks);
} // namespace biomesh
