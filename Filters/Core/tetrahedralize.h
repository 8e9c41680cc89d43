#pragma once
// Conforming multi-material tetrahedral meshing of a multi-material surface with TetGen 1.5.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "param_ranges.h"
#include "progress.h"
#include "surface_mesh.h"
#include "volume_mesh.h"

namespace biomesh
{
/// Parameters of tetrahedralize(). Each maps onto a TetGen switch.
struct TetrahedralizeParams
{
  /// Radius-edge ratio bound (-q): refine until every tet's circumradius / shortest edge is at
  /// most this. 0 disables quality refinement. Default 1.414 (TetGen's recommended bound).
  double radius_edge_ratio = 1.414;
  static constexpr ParamRange RadiusEdgeRatio = ranges::closed("RadiusEdgeRatio", 0, 100);
  /// Minimum dihedral angle bound in degrees (-q.../angle); 0 leaves TetGen's default. Default 0.
  double min_dihedral = 0.0;
  static constexpr ParamRange MinDihedralAngle = ranges::closed_open("MinDihedralAngle", 0, 70);
  /// Maximum tet volume for every material (-a), in the surface's units cubed; 0 = none.
  double max_volume = 0.0;
  static constexpr ParamRange MaxVolume = ranges::at_least("MaxVolume", 0);
  /// When > 0 and max_volume is 0: max_volume becomes the volume of a regular tet whose edge
  /// is this factor times the mean edge of the input surface, so that the inside is meshed at
  /// about the surface's resolution (better-shaped tets than Delaunay grading up to organ
  /// size). Default 0 (off); the command line and the ParaView filter use 1.6.
  double interior_edge_factor = 0.0;
  static constexpr ParamRange InteriorEdgeFactor = ranges::closed("InteriorEdgeFactor", 0, 1000);
  /// Seed the inside with a body-centred cubic (BCC) lattice of points wherever one global
  /// bound sets the size (max_volume, or the one interior_edge_factor gives) and no
  /// per-material sizes or bounds are set: the points (isolated PLC vertices, at least
  /// lattice_clearance x spacing from every face) give well-shaped tets (BCC tets: dihedral
  /// angles 60 and 90 degrees), and TetGen's Delaunay refinement works only in the layer along
  /// the surface. Dropped where the electrode sizing field is finer than the spacing and near
  /// extra points. Default true.
  bool interior_lattice = true;
  /// Lattice cube edge as a multiple of the edge of the regular tet whose volume is the bound
  /// (default 0.95: the lattice's tets have 0.6 of the bound's volume).
  double lattice_spacing = 0.95;
  static constexpr ParamRange LatticeSpacing = ranges::closed("LatticeSpacing", 0.05, 10);
  /// Lattice points closer than this multiple of the spacing to a face are dropped (default
  /// 0.8).
  double lattice_clearance = 0.8;
  static constexpr ParamRange LatticeClearance = ranges::closed("LatticeClearance", 0.25, 10);
  /// Maximum tet volume per material label, overriding max_volume for those labels (0: none).
  std::map<int32_t, double> max_volume_per_material;
  static constexpr ParamRange MaterialMaxVolume = ranges::at_least("MaterialMaxVolume", 0);
  /// Keep the input surface unsplit (-Y): boundary and interface triangles are not refined,
  /// so the surface mesh is exactly the tet mesh's boundary. Default false.
  bool keep_boundary = false;
  /// Extra points (x,y,z triples) that become mesh nodes, e.g. electrode positions; given to
  /// TetGen as isolated PLC vertices. Points outside every material are dropped with the
  /// exterior.
  std::vector<double> extra_points;
  static constexpr ParamRange ExtraPoints = ranges::finite("ExtraPoints");
  /// Electrodes: a point that becomes a mesh node and a sphere around it (radius) whose tets
  /// get edges no longer than `size`. Outside, the size grows linearly with the distance from
  /// the sphere (slope gradation - 1), so neighbouring tets differ in size by about the
  /// gradation; TetGen refines to that sizing field (per-tet volume bounds, -ra), then
  /// longest-edge bisection enforces the edge bound inside the spheres exactly.
  struct Electrode
  {
    double x, y, z, radius, size;
  };
  std::vector<Electrode> electrodes;
  static constexpr ParamRange ElectrodeCentre = ranges::finite("ElectrodeCentre");
  static constexpr ParamRange ElectrodeRadius = ranges::above("ElectrodeRadius", 0);
  static constexpr ParamRange ElectrodeSize = ranges::above("ElectrodeSize", 0);
  /// Target edge length per material label: TetGen refines that material's tets to it
  /// (volume bounds of regular tets of that edge), and the sizing field grades from it into
  /// the neighbouring materials by the gradation (a node's size is at most a neighbour's plus
  /// (gradation - 1) times their distance).
  std::map<int32_t, double> size_per_material;
  static constexpr ParamRange MaterialSize = ranges::above("MaterialSize", 0);
  /// Growth of the electrode and material sizing fields away from where they are set.
  /// Default 1.3.
  double gradation = 1.3;
  static constexpr ParamRange Gradation = ranges::open_closed("Gradation", 1, 10);
  /// Label of empty space: regions found to carry it (enclosed pockets) stay empty. Default 0.
  int32_t background = 0;
  /// Run TetGen in a child process so that its crashes, aborts and exit() calls cannot take
  /// the host process down. Default true.
  bool isolate = true;
  /// Wall-clock limit for each TetGen run in seconds (isolated runs only); 0 = none.
  double time_limit = 0.0;
  static constexpr ParamRange TimeLimit = ranges::at_least("TimeLimit", 0);
  /// Address-space limit for the TetGen child in bytes (isolated runs only); 0 = none. Its
  /// range is stated in MiB, as BioMesh Tetrahedralize's MemoryLimitMB sets it.
  int64_t memory_limit = 0;
  static constexpr ParamRange MemoryLimitMB = ranges::at_least("MemoryLimitMB", 0);

  /// Throws InvalidInputError naming the property and its range for any value outside it
  /// (param_ranges.h).
  void validate() const;
};

/// The volume bound that interior_edge_factor gives on surface s: the volume of a regular tet
/// whose edge is edge_factor times the mean edge of s (0 for an empty surface or factor).
double interior_max_volume(const SurfaceMesh& s, double edge_factor);

/// Points of a body-centred cubic lattice (cube edge `spacing`: the cube corners and centres,
/// the corners offset from the low corner of s's bounding box by (1/pi, 1/e, (sqrt 2 - 1) / 2)
/// of a cell, up to its high corner) that lie inside some material of s
/// other than `background` (by the parity of the crossings of each lattice row with the faces
/// between a material and the background; rows that meet such a face's edge or vertex within
/// rounding stay empty) and at least `clearance` from every face. x,y,z triples, ordered by
/// sublattice, then z, y, x: deterministic.
std::vector<double> interior_lattice_points(
  const SurfaceMesh& s, int32_t background, double spacing, double clearance);

/// What tetrahedralize() found and did, for reports.
struct TetrahedralizeReport
{
  /// Each connected region of each material: its label and a point inside it (the centroid
  /// of its largest tet, i.e. the region seed one would give TetGen).
  struct Region
  {
    int32_t label;
    double seed[3];
    double volume; ///< volume of the region
  };
  std::vector<Region> regions;
  int64_t holes = 0;          ///< enclosed background regions left empty
  int64_t lattice_points = 0; ///< interior lattice points given to TetGen (0: none)
  double lattice_spacing = 0; ///< their cube edge (0: no lattice)
  std::string switches;       ///< TetGen switches used (and of the -ra refinement, if any)
  double seconds_mesh = 0;
  /// Electrodes: tets with a node inside a sphere, the longest of their edges over that
  /// electrode's size (<= 1), bisection rounds needed after TetGen, and the tets a uniform
  /// mesh of the smallest electrode size would need (mesh volume / mean volume of the tets in
  /// the spheres of that size).
  int64_t electrode_tets = 0;
  double electrode_max_edge_ratio = 0;
  int electrode_bisection_rounds = 0;
  double uniform_equivalent_tets = 0;
};

/// Tetrahedralizes the space enclosed by a multi-material surface: a constrained Delaunay
/// tetrahedralization (Si, TetGen 1.5) that conforms to every input face, with the label of the
/// material on each side of it. Regions are found automatically, without seeds from the user:
/// TetGen numbers every connected region the surface bounds (-AA), which is one region per
/// connected component of each material; each region's label follows from the `materials`
/// pairs of its bounding faces, propagated across faces from the exterior (so face
/// orientation does not matter and a material's components each get their label); enclosed
/// regions of the background (pockets) are removed. Per-material volume bounds are then met by
/// refining with a per-tet volume list (-ra), as TetGen's own per-region bounds are not.
///
/// Output: tets with positive volume (VTK ordering), `material` = the original label values;
/// the first surface().point_count() points are the input points, unchanged.
///
/// \throw InvalidInputError empty surface, non-finite points, bad faces, labels inconsistent.
/// \throw TopologyError a material's boundary is open (the message names the edge).
/// \throw SolverError TetGen failed, crashed, or timed out; the message names the
///        intersecting faces and their location when TetGen's -d check finds them.
VolumeMesh tetrahedralize(const SurfaceMesh& surface, const TetrahedralizeParams& params,
  TetrahedralizeReport* report = nullptr, const ProgressFn& progress = {});

/// Conforming longest-edge bisection (refine_tets) of every tet with a node in an electrode's
/// sphere whose longest edge exceeds that electrode's size, in rounds until none does (at most
/// 60). tetrahedralize() runs it on TetGen's mesh; run it again after anything that moves nodes
/// or flips edges (mesh improvement can lengthen edges inside the spheres). Bisection only adds
/// nodes: electrode nodes stay nodes. Fills the report's electrode fields.
void enforce_electrode_sizes(
  VolumeMesh& m, const TetrahedralizeParams& p, TetrahedralizeReport* report = nullptr);

/// The electrode sizing field at x: the smallest over electrodes of size + (gradation - 1) *
/// (distance beyond the sphere); +inf without electrodes.
double electrode_size_at(const TetrahedralizeParams& params, const double x[3]);

/// TetGen switches of the meshing run.
std::string tetgen_switches(const TetrahedralizeParams& params);
} // namespace biomesh
