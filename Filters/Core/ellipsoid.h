#pragma once
// A triangulated ellipsoid with optional bumps: the test and demo surface of the hex layer
// insertion (vtkBioMeshEllipsoidSource).
#include <array>
#include <cstdint>

#include "surface_mesh.h"

namespace biomesh
{
/// A closed, outward-oriented triangulated ellipsoid with optional bumps (radius scaled by
/// 1 + amplitude * sin(f x) sin(f y) sin(f z) on the unit sphere), from a subdivided
/// icosahedron (20 * 4^subdivisions triangles). `materials` = (outside, inside).
SurfaceMesh bumpy_ellipsoid(const std::array<double, 3>& centre, const std::array<double, 3>& radii,
  double amplitude = 0.0, double frequency = 3.0, int subdivisions = 4, int32_t inside = 1,
  int32_t outside = 0);
} // namespace biomesh
