#pragma once
// Local thickness of the material layers of a multi-material surface: how far, across each
// face, the nearest facing sheet lies. Surface simplification uses it as a sizing field, so
// that a layer thinner than the triangles around it (a 1-3 voxel membrane, the tissue between
// a lung and the skin) is not bridged by tets far flatter than the layer.
#include <cstdint>
#include <vector>

#include "param_ranges.h"
#include "surface_mesh.h"

namespace biomesh
{
/// Parameters of face_thickness().
struct ThicknessParams
{
  /// Rays longer than this (surface units) are not followed: faces with nothing facing them
  /// within it get +infinity. Must be above 0. Default 1.
  double max_distance = 1.0;
  static constexpr ParamRange MaximumDistance = ranges::above("MaximumDistance", 0);
  /// A hit face counts only when its normal is within this angle (degrees) of the ray, either
  /// way: the other wall of a layer faces back along the ray, while the neighbouring faces of
  /// a concave bend (hit at short range) stand across it. Default 45.
  double facing_angle = 45.0;
  static constexpr ParamRange FacingAngle = ranges::closed("FacingAngle", 0, 90);

  /// Throws InvalidInputError naming the property and its range for any value outside it
  /// (param_ranges.h).
  void validate() const;
};

/// For each triangle: the distance from its centroid, along its normal in both directions, to
/// the first other triangle that faces it (see ThicknessParams::facing_angle), or +infinity
/// when none lies within max_distance. Triangles sharing a vertex with the face are skipped
/// (they meet it at its own edges). Deterministic; runs in parallel over the faces.
/// \throw InvalidInputError for faces that are not triangles or parameters outside their ranges
/// (ThicknessParams::validate()).
std::vector<double> face_thickness(const SurfaceMesh& s, const ThicknessParams& p);

/// Per point: the smallest thickness of the faces around it (+infinity for points on none).
std::vector<double> point_thickness(const SurfaceMesh& s, const std::vector<double>& faceThickness);
} // namespace biomesh
