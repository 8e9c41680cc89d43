#pragma once
// Writing tet and hex meshes for solvers: Gmsh MSH 4.1 / 2.2, Abaqus .inp, Medit .mesh, TetGen
// .node/.ele/.face, and one closed surface per material (STL, OFF) for boundary elements.
// Every format carries the materials (volume groups) and the boundary and interface faces.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "param_ranges.h"
#include "surface_mesh.h"
#include "volume_mesh.h"

namespace biomesh
{
/// A boundary or interface face of a volume mesh. The vertices are ordered so that the face
/// normal points out of `cell`; `lo`/`hi` are the materials on either side, smaller first, with
/// kOutside for the outside of the mesh (outer boundary faces: lo = kOutside, hi = the
/// cell's material). `side` is the face's index in the cell (VTK face numbering).
struct MeshFace
{
  std::vector<int64_t> verts; ///< 3 (tets) or 4 (hexes)
  int32_t lo, hi;
  int64_t cell;
  int side;
};
constexpr int32_t kOutside = -2147483647 - 1;

/// The outer boundary and every interface between two materials, sorted by (lo, hi, cell).
std::vector<MeshFace> mesh_faces(const VolumeMesh& mesh);

/// Duplicates the nodes on the interfaces between the given material pairs: the cells of the
/// larger label of each pair get their own copies, so the two sides can separate (contact,
/// jump conditions). Returns the number of nodes added.
int64_t split_interface_nodes(
  VolumeMesh& mesh, const std::vector<std::pair<int32_t, int32_t>>& pairs);

/// The Gmsh format versions the writer writes.
inline constexpr double kMshVersions[] = { 2.2, 4.1 };

/// Options shared by the writers.
struct ExportOptions
{
  /// Gmsh: 4.1 (default) or 2.2 (one of kMshVersions; the range holds both).
  double msh_version = 4.1;
  static constexpr ParamRange MshVersion = ranges::closed("MshVersion", 2.2, 4.1);
  /// Name of a material in group names: "material_<label>" unless given here.
  std::vector<std::pair<int32_t, std::string>> names;

  /// Throws InvalidInputError naming the property and its range for any value outside it
  /// (param_ranges.h), and for a Gmsh version other than 2.2 and 4.1.
  void validate() const;
};

/// Writers. Each throws InvalidInputError for options outside their ranges
/// (ExportOptions::validate()) and meshes it cannot hold (hexes in TetGen format, empty meshes),
/// and std::runtime_error when the file cannot be written (the message names
/// the path and the system's reason).
void write_gmsh(const VolumeMesh& mesh, const std::string& path, const ExportOptions& o = {});
void write_abaqus(const VolumeMesh& mesh, const std::string& path, const ExportOptions& o = {});
void write_medit(const VolumeMesh& mesh, const std::string& path, const ExportOptions& o = {});
/// Writes BASE.node, BASE.ele and BASE.face for `path` = BASE.node (or BASE.ele/.face/.poly).
void write_tetgen(const VolumeMesh& mesh, const std::string& path, const ExportOptions& o = {});

/// The closed, outward-oriented triangulated boundary of one material (interfaces included,
/// quads split), with `materials` = (label, the label across) per face.
SurfaceMesh material_surface(const VolumeMesh& mesh, int32_t label);
/// The triangulated interface between materials lo and hi (or the outer boundary part of
/// material hi for lo = kOutside), oriented out of lo's side (out of hi for the boundary),
/// `materials` = (lo, hi) per face. Throws InvalidInputError when there is no such face.
SurfaceMesh interface_surface(const VolumeMesh& mesh, int32_t lo, int32_t hi);
/// Binary STL or ASCII OFF of a surface, chosen by the extension of `path`.
void write_surface(const SurfaceMesh& surface, const std::string& path);

/// Name of a material group ("material_3", or the given name).
std::string material_name(int32_t label, const ExportOptions& o);
/// Name of a boundary ("boundary_material_3") or interface ("interface_material_1_material_3")
/// group, for `lo`/`hi` as in MeshFace.
std::string pair_name(int32_t lo, int32_t hi, const ExportOptions& o);

/// Exodus II (through VTK's bundled exodusII library): one named element block per material,
/// one side set and one node set per boundary / interface group.
void write_exodus(const VolumeMesh& mesh, const std::string& path, const ExportOptions& o = {});
} // namespace biomesh
