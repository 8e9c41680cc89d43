#pragma once
// Synthetic label volumes for tests, demos and benchmarks.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "label_volume.h"

namespace biomesh
{
enum class PhantomType
{
  /// Three concentric spheres inside background 0: labels 1 (outer shell), 2, 3 (core).
  NestedSpheres = 0,
  /// A torso: air 0, soft tissue 1, two lungs 2 (one label, two components), heart 3 touching
  /// both lungs (lung-heart-tissue triple curves), spine bone 4, blood pool 5 inside the heart.
  Torso = 1,
  /// A liver-like organ 1 with a bent vessel 2 running through it and a handful of stray
  /// single voxels 3 in the background; meant for large anisotropic volumes.
  Liver = 2,
  /// Two balls 2 and 3 that overlap and share an interface disc (the plane between their
  /// centres), inside a larger ball 1: sheets, a junction circle where 1, 2 and 3 meet, and
  /// known geometry (balls_geometry()) for accuracy tests.
  Balls = 3,
  /// Thin structures of known voxel thickness (defined on voxel indices, so they stay 1-3
  /// voxels thick at any size; positions scale with the volume) inside a tissue box 1 (voxels
  /// whose index fraction (i + 0.5) / n lies in [0.06, 0.94] on every axis), background 0:
  /// 2, a curved sheet one voxel thick: the dome k = floor(nz (0.72 + 0.08 r^2 / 0.35^2)) over
  ///    the disc r <= 0.35, r the distance of (fx, fy) from (0.5, 0.5), each column filled up
  ///    to its highest 4-neighbour so that the sheet is 6-connected (one voxel per column, two
  ///    at the steps; slope < 0.5 for cubic dims);
  /// 3, a flat sheet two voxels thick (i = floor(0.25 nx) and the next; fy in [0.2, 0.8], fz in
  ///    [0.12, 0.62]);
  /// 4, a flat sheet three voxels thick (j = floor(0.7 ny) .. + 2; fx in [0.4, 0.85], fz in
  ///    [0.12, 0.62]);
  /// 5, a straight tube one voxel across (i = floor(0.55 nx), j = floor(0.3 ny), fz in
  ///    [0.12, 0.62]);
  /// 6, a straight tube 2x2 voxels across (i = floor(0.75 nx) + {0, 1}, j = floor(0.3 ny) +
  ///    {0, 1}, same fz);
  /// 7, a diagonal tube three voxels across: voxel centres within 1.5 voxels (index units) of
  ///    the segment from (0.4 nx, floor(0.48 ny), 0.15 nz) to (0.85 nx, floor(0.48 ny),
  ///    0.6 nz).
  /// Tissue separates any two of them (none touches another or the background, even at a
  /// corner). Every thin label is one 6-connected component; phantom_thin_labels() lists them.
  Thin = 4,
  /// Materials that touch only diagonally (voxels sharing an edge or a corner, no face), inside
  /// a tissue box 1 (as Thin's) in background 0; blocks of side s = max(2, round(0.14 n_min)):
  /// 2, two blocks of one label meeting along a z edge only (quadrants (-,-) and (+,+) of a
  ///    2s x 2s x s box centred at fractions (0.3, 0.3, 0.5)): two 6-components and a
  ///    non-manifold edge of the label's boundary;
  /// 3 and 4, two blocks of different labels meeting along a z edge only (the same arrangement
  ///    centred at (0.7, 0.3, 0.5); the other two quadrants are tissue);
  /// 5 and 6, two cubes of side s meeting at one corner only (octants (-,-,-) and (+,+,+) about
  ///    (0.3, 0.7, 0.5));
  /// 7, a 3x3x3 checkerboard of cubes of side c = max(2, round(0.06 n_min)) about (0.7, 0.7,
  ///    0.5): the cells whose index sum is even are 7, the others tissue, so the 14 cubes of 7
  ///    touch each other only along edges (14 components);
  /// 8, two cubes of side max(2, round(0.1 n_min)) of one label meeting at a corner only, about
  ///    (0.5, 0.5, 0.82): a non-manifold vertex.
  /// The tissue has two components: the checkerboard's centre cell is tissue enclosed by 7 on
  /// its faces, touching the rest of the tissue along edges only.
  Contacts = 5,
  /// Four or more materials meeting at points and along curves, inside a tissue box 1 (voxel
  /// index fractions in [0.04, 0.96]) in background 0:
  /// 2..9, a ball of radius 0.19 n_min (index units) about the centre of voxel m =
  ///    floor((0.28, 0.5, 0.5) n), split into octants at the lower faces of voxel m (label 2 +
  ///    x + 2y + 4z, the bits set for indices >= m): eight labels meet at that voxel's lower
  ///    corner, four along each axis through it, three with the tissue along the ball's great
  ///    circles;
  /// 10..13, a ball of radius 0.2 n_min about (0.72, 0.5, 0.5) divided among four sites at the
  ///    corners of a regular tetrahedron (each voxel takes its nearest site after a smooth warp
  ///    of 0.06 radius), so four labels meet at one point, three along each of four curved
  ///    junction curves and, with the tissue, along the ball's surface.
  Junctions = 6,
  /// A plausible random segmentation: L = 4 + seed % 3 foreground labels 1..L, each the sum of
  /// 6 Gaussian bumps (random centres in the volume, radii 0.12-0.3 of the smallest extent,
  /// weights 0.6-1); a voxel takes the label of the largest sum when that sum is at least
  /// 0.35, else background 0. Smooth blobs with interfaces, triple curves and points.
  Random = 7,
  /// The same with finer, harsher structure: 6 labels, 24 bumps each of radii 0.04-0.1 of the
  /// smallest extent, threshold 0.3: small blobs, thin necks and diagonal contacts.
  RandomFine = 8,
  /// A thorax of 11 tissues in the spirit of a 512x512x111 CT (0.7x0.7x2.5 mm: the spacing
  /// phantom_default_spacing() gives at that size), shapes relative to the box (normalized
  /// coordinates, x across, y front to back, z along the body), background 0:
  /// 1, skin and fat: a shell about 0.06 of the half extent thick around
  /// 2, muscle: the chest wall and the soft tissue between the organs;
  /// 3 and 4, two lungs (x < 0 and x > 0);
  /// 5, the myocardium, drawn over both lungs (an interface with each), around
  /// 6 and 7, the blood pools of two ventricles (each touching the myocardium only);
  /// 8, the aorta: a tube 0.045 of the half extent in radius up out of the heart, over an arch
  ///    and down beside the spine;
  /// 9, the spine: vertebral bodies with spinous processes, one component per vertebra (discs
  ///    of muscle between);
  /// 10, the sternum, a flat bar in front;
  /// 11, eight pairs of ribs, curved tubes along an ellipse inside the chest wall, sloping down
  ///    to the front, each its own component: thin, 0.008 of the half extent across (4.1 voxels
  ///    thick at 512 voxels across, 2 at 256, 1 at 128: at 128 the 6-connected voxels of a rib
  ///    break where it runs diagonally, its 26-connected ones do not) and 0.06 of the half extent
  ///    along z (3.3 slices at 111).
  Thorax = 9,
  /// A head of four nested shells for EEG / MEG forward models, background 0: scalp 1, skull
  /// 2, cerebrospinal fluid 3, brain 4. The shells share a centre, (0, 0.03, -0.04), and the
  /// scaled frame of the scalp's ellipsoid (radii 0.78, 0.90, 0.84: x across, y front to back, z
  /// up); along a unit direction d of that frame their thicknesses, as fractions of the
  /// ellipsoid's radius there, are head_shells_at(d): the scalp 0.07-0.11 (thicker below), the
  /// skull 0.055 at the temples (d = +-x) to 0.12 at the top and back, the CSF 0.06-0.095. So the
  /// shells are not concentric and the skull is thin in places: at 64^3 1.3-1.4 voxels at the
  /// temples and 2.5-3 voxels at the top (about 6 mm to 13 mm at a head's 22 cm length).
  Head = 10,
};

/// The names parse_phantom_spec() takes, for messages.
inline constexpr const char* phantom_names =
  "torso, spheres, liver, balls, thin, contacts, junctions, random, random_fine, thorax or head";

/// Physical size of the Thorax phantom's box at its default spacing (mm): 512x512x111 voxels of
/// 0.7x0.7x2.5 mm.
inline constexpr std::array<double, 3> thorax_extent_mm{ 358.4, 358.4, 277.5 };

/// Parameters of make_phantom().
struct PhantomParams
{
  PhantomType type = PhantomType::Torso;
  /// (named ...Range: a member PhantomType would hide the enum.)
  static constexpr ParamRange PhantomTypeRange = ranges::closed("PhantomType", 0, 10);
  /// Voxels per axis. Default 64^3.
  std::array<int64_t, 3> dims{ 64, 64, 64 };
  static constexpr ParamRange Dimensions = ranges::closed("Dimensions", 1, 100000);
  /// Voxel size per axis (any unit, e.g. mm). Default 1.
  std::array<double, 3> spacing{ 1, 1, 1 };
  static constexpr ParamRange Spacing = ranges::above("Spacing", 0);
  /// Centre of voxel (0,0,0). Default 0.
  std::array<double, 3> origin{ 0, 0, 0 };
  static constexpr ParamRange Origin = ranges::finite("Origin");
  /// Seed for the random parts (the Liver phantom's stray voxels, the Random phantoms).
  /// Default 1.
  uint32_t seed = 1;

  /// Throws InvalidInputError naming the property and its range for any value outside it
  /// (param_ranges.h).
  void validate() const;
};

/// Shapes are defined in normalized coordinates u = (p - centre) / half_extent, where centre
/// and half_extent are those of the volume's bounding box of voxel boxes; a voxel takes the
/// label of the shape containing its centre (later shapes override earlier ones). Thin,
/// Contacts, Junctions and the Random phantoms are defined on voxel indices instead (their
/// thicknesses and contacts are in voxels, whatever the spacing).
/// Multithreaded over slices; deterministic.
LabelVolume make_phantom(const PhantomParams& params);

/// Parses a phantom spec as the command line takes it: "phantom:NAME[:DIMS[:SPACING]]" with
/// NAME torso|spheres|liver|balls|thin|contacts|junctions|random|random_fine|thorax|head, DIMS "N"
/// or "NXxNYxNZ" (1..100000 each; default phantom_default_dims()), SPACING "S" or "SXxSYxSZ"
/// (positive, finite; default phantom_default_spacing() of the dims). Returns false with a
/// message in `error` otherwise.
bool parse_phantom_spec(const std::string& spec, PhantomParams& params, std::string& error);

/// Physical radii of the NestedSpheres phantom's spheres (labels 1, 2, 3), centred on the
/// volume: fractions 0.85, 0.55, 0.3 of the smallest half extent.
std::array<double, 3> nested_sphere_radii(const PhantomParams& params);

/// Physical centre of the volume's bounding box.
std::array<double, 3> phantom_centre(const PhantomParams& params);

/// Analytic description of the Balls phantom, physical units: outer ball (centre, radius
/// outer_radius), inner balls of radius inner_radius at centre -/+ offset along x; their
/// shared disc lies in the plane x = centre x.
struct BallsGeometry
{
  std::array<double, 3> centre;
  double outer_radius, inner_radius, offset;
};
BallsGeometry balls_geometry(const PhantomParams& params);

/// The Head phantom's shell thicknesses along a unit direction d of its scaled frame, as
/// fractions of the scalp ellipsoid's radius along d (PhantomType::Head).
struct HeadShells
{
  double scalp, skull, csf;
};
HeadShells head_shells_at(const double d[3]);

/// Labels of the phantom's structures that are 1-3 voxels thick by construction (Thin: 2..7;
/// the Liver phantom's single stray voxels: 3); empty for the others.
std::vector<int32_t> phantom_thin_labels(PhantomType type);

/// The largest label the phantom can hold (its labels lie in 0..this).
int32_t phantom_max_label(PhantomType type);

/// The size a phantom spec without DIMS gets: 64^3; 48^3 for Thin, Contacts, Junctions and the
/// Random ones; 64x64x56 for Thorax.
std::array<int64_t, 3> phantom_default_dims(PhantomType type);

/// The spacing a phantom spec without SPACING gets: 1 on every axis; for Thorax the spacing that
/// makes its box thorax_extent_mm (0.7x0.7x2.5 mm at 512x512x111, 2.8x2.8x2.5 at 128x128x111).
std::array<double, 3> phantom_default_spacing(PhantomType type, const std::array<int64_t, 3>& dims);

/// Number of stray voxels the Liver phantom places (label 3).
constexpr int liver_stray_voxel_count = 7;
} // namespace biomesh
