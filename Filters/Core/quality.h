#pragma once
// Element quality after Verdict (Stimpson, Ernst, Knupp, Pebay, Thompson: "The Verdict
// Geometric Quality Library", SAND2007-1751), plus dihedral angles computed from face
// normals (this VTK's vtkMeshQuality "minimum angle" is not the minimum dihedral angle).
#include <cstdint>
#include <string>
#include <vector>

#include "param_ranges.h"
#include "volume_mesh.h"

namespace biomesh
{
/// Metrics of one cell. For a regular tet: scaled Jacobian 1, aspect ratio 1, shape 1,
/// dihedral angles acos(1/3) = 70.53 degrees; for a cube: scaled Jacobian 1, aspect ratio 1,
/// shape 1, dihedral 90. Inverted cells have negative scaled Jacobian and volume.
struct CellMetrics
{
  double scaled_jacobian = 0; ///< Verdict scaled Jacobian, in [-1, 1]
  double aspect_ratio = 0;    ///< tets: Verdict aspect ratio; hexes: max aspect Frobenius (>= 1)
  double shape = 0;           ///< Verdict shape, in [0, 1] (0 for inverted cells)
  double volume = 0;          ///< signed volume
  double min_dihedral = 0;    ///< smallest dihedral angle, degrees
  double max_dihedral = 0;    ///< largest dihedral angle, degrees
};

/// Metric names in the order of CellMetrics, as used for arrays and tables.
const std::vector<std::string>& metric_names();
/// Value of metric `i` (index into metric_names()).
double metric_value(const CellMetrics& m, int i);

/// Tetrahedron p0..p3 in VTK order.
CellMetrics tet_metrics(const double p[4][3]);
/// Verdict scaled Jacobian of a tet, clamped to [-1, 1].
double tet_scaled_jacobian(const double p[4][3]);
/// Verdict scaled Jacobian of a hex (corners and centre), clamped to [-1, 1].
double hex_scaled_jacobian(const double p[8][3]);
/// Smallest and largest dihedral angle of a tet in degrees (0 and 180 when a face is
/// degenerate); the same for a tet and its mirror image.
void tet_dihedral_range(const double p[4][3], double& lo, double& hi);
/// Hexahedron p0..p7 in VTK order; dihedral angles are those between adjacent faces, measured
/// at the 12 edges from the faces' mean planes.
CellMetrics hex_metrics(const double p[8][3]);

/// Metrics of every cell (parallel over cells).
std::vector<CellMetrics> mesh_quality(const VolumeMesh& mesh);

/// Low / average / high of one metric over a set of cells.
struct MetricSummary
{
  std::string metric;
  bool all = true;      ///< over all cells, or over one material
  int32_t material = 0; ///< when !all
  int64_t cells = 0;
  double minimum = 0, average = 0, maximum = 0;
};

/// Summaries of every metric, first over all cells, then per material in increasing label
/// order (the form of the BioMesh3D paper's quality tables). `material` may be empty.
std::vector<MetricSummary> summarize_quality(
  const std::vector<CellMetrics>& metrics, const std::vector<int32_t>& material);

/// The bins of the scaled Jacobian histograms (BioMesh Quality's and BioMesh Labels To Tets'
/// HistogramBins, biomesh3d --bins).
inline constexpr ParamRange kHistogramBins = ranges::closed("HistogramBins", 1, 10000);

/// Histogram with `bins` equal bins (in kHistogramBins) over [lo, hi]; values outside are
/// counted in the end bins.
std::vector<int64_t> histogram(const std::vector<double>& values, int bins, double lo, double hi);
} // namespace biomesh
