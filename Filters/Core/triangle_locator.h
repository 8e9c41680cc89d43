#pragma once
// Closest-point, side and segment queries on a triangle surface: the projection target of the
// hex layer insertion and of the remesher's sheets.
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "surface_mesh.h"

namespace biomesh
{
/// Generalised winding number at x of the triangles `faces` of s (solid angle / 4 pi, Van
/// Oosterom and Strackee). O(faces).
double winding_number(
  const SurfaceMesh& s, const std::vector<int64_t>& faces, const std::array<double, 3>& x);

/// Closest-point, side and segment queries on a triangle surface (uniform grid of buckets).
/// Read-only after construction, so queries may run in parallel.
class TriangleLocator
{
public:
  explicit TriangleLocator(const SurfaceMesh& triangles);
  /// Closest surface point to x; the face it lies on in *face, the surface normal there in
  /// *normal (the face's, or the angle-weighted pseudo-normal at an edge or a vertex, so that
  /// dot(x - closest, normal) has the sign of the side x is on).
  std::array<double, 3> closest(const std::array<double, 3>& x, int64_t* face = nullptr,
    std::array<double, 3>* normal = nullptr) const;
  /// Does the closed segment ab touch the surface?
  bool segment_hits(const std::array<double, 3>& a, const std::array<double, 3>& b) const;
  /// Does a surface vertex lie in the box [lo, hi]?
  bool vertex_in_box(const std::array<double, 3>& lo, const std::array<double, 3>& hi) const;
  /// Generalised winding number at x (1 inside a closed outward surface, 0 outside, -1 inside
  /// an inward one; fractional for open surfaces). O(triangles).
  double winding_number(const std::array<double, 3>& x) const;
  const std::array<double, 3>& lower() const { return Lo; }
  const std::array<double, 3>& upper() const { return Hi; }

private:
  void cell_range(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
    std::array<int64_t, 3>& a, std::array<int64_t, 3>& b) const;
  const SurfaceMesh& S;
  std::array<double, 3> Lo{}, Hi{}, Origin{};
  double Cell = 1;
  std::array<int64_t, 3> N{ 1, 1, 1 };
  std::vector<int64_t> Off, Ids;
  std::vector<std::array<double, 3>> FaceNormal, VertexNormal;
  std::vector<std::pair<std::pair<int64_t, int64_t>, std::array<double, 3>>> EdgeNormal; // sorted
};
} // namespace biomesh
