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
};

/// Parameters of make_phantom().
struct PhantomParams
{
  PhantomType type = PhantomType::Torso;
  /// Voxels per axis. Default 64^3.
  std::array<int64_t, 3> dims{ 64, 64, 64 };
  /// Voxel size per axis (any unit, e.g. mm). Default 1.
  std::array<double, 3> spacing{ 1, 1, 1 };
  /// Centre of voxel (0,0,0). Default 0.
  std::array<double, 3> origin{ 0, 0, 0 };
  /// Seed for the random parts (the Liver phantom's stray voxels). Default 1.
  uint32_t seed = 1;
};

/// Shapes are defined in normalized coordinates u = (p - centre) / half_extent, where centre
/// and half_extent are those of the volume's bounding box of voxel boxes; a voxel takes the
/// label of the shape containing its centre (later shapes override earlier ones).
/// Multithreaded over slices; deterministic.
LabelVolume make_phantom(const PhantomParams& params);

/// Parses a phantom spec as the command line takes it: "phantom:NAME[:DIMS[:SPACING]]" with
/// NAME torso|spheres|liver|balls, DIMS "N" or "NXxNYxNZ" (1..100000 each), SPACING "S" or
/// "SXxSYxSZ" (positive, finite). Returns false with a message in `error` otherwise.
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

/// Number of stray voxels the Liver phantom places (label 3).
constexpr int liver_stray_voxel_count = 7;
} // namespace biomesh
