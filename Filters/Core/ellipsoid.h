#pragma once
// A triangulated ellipsoid with optional bumps: the test and demo surface of the hex layer
// insertion (vtkBioMeshEllipsoidSource).
#include <array>
#include <cstdint>

#include "param_ranges.h"
#include "surface_mesh.h"

namespace biomesh
{
/// Parameters of bumpy_ellipsoid().
struct EllipsoidParams
{
  std::array<double, 3> centre{ 0, 0, 0 };
  static constexpr ParamRange Center = ranges::finite("Center");
  std::array<double, 3> radii{ 10, 8, 7 };
  static constexpr ParamRange Radii = ranges::above("Radii", 0);
  /// Bump height as a fraction of the radius. Default 0 (a plain ellipsoid).
  double amplitude = 0.0;
  static constexpr ParamRange BumpAmplitude = ranges::open("BumpAmplitude", -0.9, 0.9);
  /// Angular frequency f of the bumps (sin(f x) on the unit sphere). Default 3.
  double frequency = 3.0;
  static constexpr ParamRange BumpFrequency = ranges::finite("BumpFrequency");
  /// Subdivisions of the icosahedron (20 * 4^subdivisions triangles). Default 4.
  int subdivisions = 4;
  static constexpr ParamRange Subdivisions = ranges::closed("Subdivisions", 0, 8);
  /// The labels inside and outside (they must differ). Defaults 1 and 0.
  int32_t inside = 1, outside = 0;

  /// Throws InvalidInputError naming the property and its range for any value outside it, or
  /// for equal labels (param_ranges.h).
  void validate() const;
};

/// A closed, outward-oriented triangulated ellipsoid with optional bumps (radius scaled by
/// 1 + amplitude * sin(f x) sin(f y) sin(f z) on the unit sphere), from a subdivided
/// icosahedron (20 * 4^subdivisions triangles). `materials` = (outside, inside).
/// \throw InvalidInputError parameters outside their ranges (EllipsoidParams::validate()).
SurfaceMesh bumpy_ellipsoid(const std::array<double, 3>& centre, const std::array<double, 3>& radii,
  double amplitude = 0.0, double frequency = 3.0, int subdivisions = 4, int32_t inside = 1,
  int32_t outside = 0);

inline SurfaceMesh bumpy_ellipsoid(const EllipsoidParams& p)
{
  return bumpy_ellipsoid(
    p.centre, p.radii, p.amplitude, p.frequency, p.subdivisions, p.inside, p.outside);
}
} // namespace biomesh
