#pragma once
// Material wedges around the edges of a multi-material surface.
//
// Around every edge the faces that hold it cut space into sectors, each filled by one label.
// The sector's angle (its "wedge") bounds the tets that will fill it: every tet of that material
// on the edge has a dihedral angle at the edge no larger than the wedge, so a tet mesh whose
// smallest dihedral angle is D needs every material wedge >= D (the surface is kept as it is,
// TetGen -Y). A wedge near 0 is a fold: a material squeezed to nothing (a 2-voxel label flattened
// by smoothing), which TetGen sees as two facets that nearly overlap and fails on, or meshes into
// regions that need two labels. The stages that move the surface (fairing, decimation) keep every
// wedge above a floor; the surface check refuses folds.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "param_ranges.h"
#include "surface_mesh.h"

namespace biomesh
{

/// Smallest sector angles allowed around an edge.
struct WedgeFloor
{
  /// Smallest wedge of a material sector, degrees. Default 20: the quality floor of the tets is
  /// at most this (see above); stair-step surfaces have 90 degrees everywhere.
  double material_deg = 20.0;
  static constexpr ParamRange MinimumWedgeAngle = ranges::closed_open("MinimumWedgeAngle", 0, 120);
  /// Smallest wedge of a background sector (not meshed, but a fold there still makes two facets
  /// nearly overlap for TetGen), degrees. Default 1.
  double background_deg = 1.0;
  static constexpr ParamRange MinimumBackgroundWedgeAngle =
    ranges::closed_open("MinimumBackgroundWedgeAngle", 0, 120);
  /// The label of empty space. Default 0.
  int32_t background = 0;

  /// Throws InvalidInputError "<who>: <property> must be ..." for an angle outside its range.
  void validate(const char* who) const;
};

/// One face around an edge (a, b): its third vertex, its normal (any length, by the face's own
/// vertex order) and its labels (normal from m0 into m1, as in SurfaceMesh).
struct FanFace
{
  double apex[3];
  double normal[3];
  int32_t m0, m1;
};

/// The smallest sector angle around edge (a, b) divided by the floor that applies to the sector's
/// label: >= 1 where every wedge is wide enough, 0 for a fold or a degenerate face. An edge with
/// a single face (open surface) gives +inf.
double fan_wedge_ratio(
  const double a[3], const double b[3], const FanFace* faces, int count, const WedgeFloor& floor);

/// The smallest material wedge around edge (a, b) in degrees (360 when no sector is a material).
double fan_min_material_wedge(
  const double a[3], const double b[3], const FanFace* faces, int count, int32_t background);

/// Edges of a triangle surface with the faces that hold them (CSR), built once and evaluated for
/// any positions of the same points (the stages that move vertices keep the connectivity).
class EdgeFans
{
public:
  explicit EdgeFans(const SurfaceMesh& s);
  /// From edges (a < b, sorted) with their faces in CSR form, e.g. SurfaceFeatures' own.
  EdgeFans(std::vector<std::array<int64_t, 2>> edges, std::vector<int64_t> offsets,
    std::vector<int64_t> faces);

  int64_t edge_count() const { return int64_t(Edges.size()); }
  const std::vector<std::array<int64_t, 2>>& edges() const { return Edges; }

  /// fan_wedge_ratio() of edge e with the faces of `s` at `points` (x,y,z per point).
  double ratio(int64_t e, const SurfaceMesh& s, const double* points, const WedgeFloor& f) const;
  /// fan_min_material_wedge() of edge e.
  double min_material_wedge(
    int64_t e, const SurfaceMesh& s, const double* points, int32_t background) const;

  /// Indices of the edges whose ratio is below 1, ascending (parallel, deterministic).
  std::vector<int64_t> thin_edges(
    const SurfaceMesh& s, const double* points, const WedgeFloor& f) const;
  /// Per edge, its ratio (parallel).
  std::vector<double> ratios(const SurfaceMesh& s, const double* points, const WedgeFloor& f) const;
  /// The smallest material wedge of the surface in degrees, and the edge where it is (-1: none).
  double smallest_material_wedge(
    const SurfaceMesh& s, const double* points, int32_t background, int64_t* where = nullptr) const;

  /// Faces of edge e.
  const int64_t* faces_begin(int64_t e) const { return Faces.data() + Offsets[size_t(e)]; }
  const int64_t* faces_end(int64_t e) const { return Faces.data() + Offsets[size_t(e + 1)]; }

private:
  int fill(int64_t e, const SurfaceMesh& s, const double* points, std::vector<FanFace>& fan) const;

  std::vector<std::array<int64_t, 2>> Edges; // a < b
  std::vector<int64_t> Offsets;              // Edges.size() + 1
  std::vector<int64_t> Faces;
};

} // namespace biomesh
