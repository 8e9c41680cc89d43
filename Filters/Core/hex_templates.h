#pragma once
// Conformal hexahedral 3-refinement templates (after Schneiders 1996, "Refining quadrilateral and
// hexahedral element meshes"; the template set used by octree / convex-set refinement).
//
// A hex's corners are "marked". The supported mark sets are: none, one corner (node template,
// 4 sub-hexes), the two corners of one edge (edge template, 11), the four corners of one face
// (face template, 22) and all eight (27 sub-hexes, a 3x3x3 split), in every orientation: 28 of
// the 256 masks. The templates are built once in a canonical orientation and carried to the
// other masks by the 48 symmetries of the cube.
//
// Parameter space: the unit cube [0,1]^3 with corners in VTK hexahedron order
//   0=(0,0,0) 1=(1,0,0) 2=(1,1,0) 3=(0,1,0) 4=(0,0,1) 5=(1,0,1) 6=(1,1,1) 7=(0,1,1);
// bit i of a mask is corner i. Template points are exact integers in units of 1/den.
//
// Conformity: the split a template induces on a cube face depends only on which of that face's
// corners are marked (0: unsplit; 1: the corner square [0,1/3]^2 plus two quads meeting along
// the diagonal from (1/3,1/3) to (1,1); 2 adjacent, the edge v = 0 marked: the squares
// [i/3,(i+1)/3]x[0,1/3] along it plus four quads, a 3-to-1 transition to the unsplit opposite
// edge through (1/3,2/3) and (2/3,2/3); 4: the 3x3 grid), and an edge is split in thirds when
// both ends are marked, at 1/3 from the marked end when one is, not at all otherwise. So
// neighbouring hexes refined by these templates share their face splits exactly: no hanging
// nodes. Deterministic: each mask always gets the same sub-hexes in the same order.
#include <array>
#include <vector>

namespace biomesh
{
/// Parametric point in units of 1/den (den = HexSubdivision::den).
struct HexTemplatePoint
{
  int u, v, w;
};

inline bool operator==(const HexTemplatePoint& a, const HexTemplatePoint& b)
{
  return a.u == b.u && a.v == b.v && a.w == b.w;
}

inline bool operator<(const HexTemplatePoint& a, const HexTemplatePoint& b)
{
  if (a.u != b.u)
    return a.u < b.u;
  if (a.v != b.v)
    return a.v < b.v;
  return a.w < b.w;
}

/// The denominator of every template's coordinates.
constexpr int kHexTemplateDen = 36;

/// Sub-hexes of the unit cube, each in VTK order with positive orientation.
struct HexSubdivision
{
  int den = kHexTemplateDen;
  std::vector<std::array<HexTemplatePoint, 8>> hexes;
};

enum class HexTemplateKind
{
  Unsupported = -1,
  None = 0, ///< no corner marked: the cube itself
  Node = 1, ///< one corner
  Edge = 2, ///< the two ends of one edge
  Face = 4, ///< the four corners of one face
  Full = 8  ///< all eight: 3x3x3
};

/// Which configuration a corner mask (bit i = corner i marked, bits above 7 must be clear) is.
HexTemplateKind hex_template_kind(unsigned mask);

/// Is this corner mask one of the supported configurations (in any orientation)?
bool hex_template_supported(unsigned mask);

/// Sub-hexes for a supported mask, in the cube's parameter space. The tables are built on first
/// use (thread-safe) and live for the program's lifetime.
/// \throw std::invalid_argument for an unsupported mask.
const HexSubdivision& hex_template(unsigned mask);

/// The trilinear image of a template point in the hex with the given corners (VTK order).
std::array<double, 3> hex_template_map(
  const std::array<std::array<double, 3>, 8>& corners, const HexTemplatePoint& p, int den);
} // namespace biomesh
