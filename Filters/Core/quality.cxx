#include "quality.h"
#include "triangle_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "verdict.h"

#include "errors.h"
#include "memory_budget.h"
#include "parallel.h"

namespace biomesh
{
namespace
{
using geom::kPi;

void sub(const double* a, const double* b, double* r)
{
  r[0] = a[0] - b[0];
  r[1] = a[1] - b[1];
  r[2] = a[2] - b[2];
}
void cross(const double* a, const double* b, double* r)
{
  r[0] = a[1] * b[2] - a[2] * b[1];
  r[1] = a[2] * b[0] - a[0] * b[2];
  r[2] = a[0] * b[1] - a[1] * b[0];
}
double dot(const double* a, const double* b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
bool normalize(double* a)
{
  const double n = std::sqrt(dot(a, a));
  if (!(n > 0))
    return false;
  a[0] /= n;
  a[1] /= n;
  a[2] /= n;
  return true;
}
// Dihedral angle in degrees between two faces with outward unit normals n1, n2.
double dihedral(const double* n1, const double* n2)
{
  const double c = std::clamp(-dot(n1, n2), -1.0, 1.0);
  return std::acos(c) * 180.0 / kPi;
}
double clamp_verdict(double v)
{
  // Verdict returns +-VERDICT_DBL_MAX for degenerate cells; keep them finite but extreme.
  if (!std::isfinite(v))
    return 1e30;
  return std::clamp(v, -1e30, 1e30);
}
} // namespace

const std::vector<std::string>& metric_names()
{
  static const std::vector<std::string> names = { "ScaledJacobian", "AspectRatio", "Shape",
    "Volume", "MinDihedralAngle", "MaxDihedralAngle" };
  return names;
}

double metric_value(const CellMetrics& m, int i)
{
  switch (i)
  {
    case 0:
      return m.scaled_jacobian;
    case 1:
      return m.aspect_ratio;
    case 2:
      return m.shape;
    case 3:
      return m.volume;
    case 4:
      return m.min_dihedral;
    default:
      return m.max_dihedral;
  }
}

double tet_scaled_jacobian(const double p[4][3])
{
  return clamp_verdict(verdict::tet_scaled_jacobian(4, p));
}

double hex_scaled_jacobian(const double p[8][3])
{
  return clamp_verdict(verdict::hex_scaled_jacobian(8, p));
}

void tet_dihedral_range(const double p[4][3], double& lo, double& hi)
{
  // Outward normals of the faces opposite each vertex (for positive orientation; an inverted
  // tet gets all of them inward, which leaves every dot product and angle unchanged).
  static const int face[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
  double n[4][3];
  bool ok = true;
  for (int f = 0; f < 4; ++f)
  {
    double u[3], v[3];
    sub(p[face[f][1]], p[face[f][0]], u);
    sub(p[face[f][2]], p[face[f][0]], v);
    cross(u, v, n[f]);
    ok &= normalize(n[f]);
  }
  lo = 0;
  hi = 180;
  if (!ok)
    return;
  // Edge (i,j) lies on the faces opposite the other two vertices k, l.
  // The angle falls as -n_k.n_l rises: two arc cosines (of the largest and smallest cosine)
  // instead of six (the worst-cell passes of the improvement evaluate this for every tet).
  double cmax = -2, cmin = 2;
  int kmax = 0, lmax = 1, kmin = 0, lmin = 1;
  for (int k = 0; k < 4; ++k)
  {
    for (int l = k + 1; l < 4; ++l)
    {
      const double c = std::clamp(-dot(n[k], n[l]), -1.0, 1.0);
      if (c > cmax)
      {
        cmax = c;
        kmax = k;
        lmax = l;
      }
      if (c < cmin)
      {
        cmin = c;
        kmin = k;
        lmin = l;
      }
    }
  }
  lo = dihedral(n[kmax], n[lmax]);
  hi = dihedral(n[kmin], n[lmin]);
}

CellMetrics tet_metrics(const double p[4][3])
{
  CellMetrics m;
  m.scaled_jacobian = tet_scaled_jacobian(p);
  m.aspect_ratio = clamp_verdict(verdict::tet_aspect_ratio(4, p));
  m.shape = clamp_verdict(verdict::tet_shape(4, p));
  m.volume = tet_signed_volume(p[0], p[1], p[2], p[3]);
  tet_dihedral_range(p, m.min_dihedral, m.max_dihedral);
  return m;
}

CellMetrics hex_metrics(const double p[8][3])
{
  CellMetrics m;
  m.scaled_jacobian = clamp_verdict(verdict::hex_scaled_jacobian(8, p));
  m.aspect_ratio = clamp_verdict(verdict::hex_max_aspect_frobenius(8, p));
  m.shape = clamp_verdict(verdict::hex_shape(8, p));
  m.volume = clamp_verdict(verdict::hex_volume(8, p));
  // Faces as quads with outward orientation for VTK's ordering.
  static const int face[6][4] = { { 0, 3, 2, 1 }, { 4, 5, 6, 7 }, { 0, 1, 5, 4 }, { 1, 2, 6, 5 },
    { 2, 3, 7, 6 }, { 3, 0, 4, 7 } };
  double n[6][3];
  bool ok = true;
  for (int f = 0; f < 6; ++f)
  {
    // Mean plane normal of a quad: cross product of its diagonals.
    double d1[3], d2[3];
    sub(p[face[f][2]], p[face[f][0]], d1);
    sub(p[face[f][3]], p[face[f][1]], d2);
    cross(d1, d2, n[f]);
    ok &= normalize(n[f]);
  }
  if (!ok)
  {
    m.min_dihedral = 0;
    m.max_dihedral = 180;
    return m;
  }
  double lo = 180, hi = 0;
  for (int a = 0; a < 6; ++a)
  {
    for (int b = a + 1; b < 6; ++b)
    {
      // Adjacent faces share two vertices.
      int shared = 0;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          shared += face[a][i] == face[b][j];
      if (shared == 2)
      {
        const double d = dihedral(n[a], n[b]);
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
    }
  }
  m.min_dihedral = lo;
  m.max_dihedral = hi;
  return m;
}

std::vector<CellMetrics> mesh_quality(const VolumeMesh& mesh)
{
  const int nv = mesh.verts_per_cell;
  if (nv != 4 && nv != 8)
  {
    throw InvalidInputError("quality metrics need tetrahedra or hexahedra");
  }
  validate_cells(mesh);
  const int64_t n = mesh.cell_count();
  check_memory(
    "quality of " + std::to_string(n) + " cells", double(n) * double(sizeof(CellMetrics)));
  std::vector<CellMetrics> out(static_cast<size_t>(n));
  parallel_for(n, 4096,
    [&](int64_t b, int64_t e)
    {
      double p[8][3];
      for (int64_t c = b; c < e; ++c)
      {
        for (int i = 0; i < nv; ++i)
        {
          const double* q = mesh.points.data() + 3 * mesh.cells[size_t(c * nv + i)];
          p[i][0] = q[0];
          p[i][1] = q[1];
          p[i][2] = q[2];
        }
        out[size_t(c)] = nv == 4 ? tet_metrics(p) : hex_metrics(p);
      }
    });
  return out;
}

std::vector<MetricSummary> summarize_quality(
  const std::vector<CellMetrics>& metrics, const std::vector<int32_t>& material)
{
  const auto& names = metric_names();
  std::vector<MetricSummary> out;
  std::map<int32_t, std::vector<size_t>> groups;
  if (material.size() == metrics.size())
  {
    for (size_t c = 0; c < metrics.size(); ++c)
      groups[material[c]].push_back(c);
  }
  auto summarize = [&](int i, const std::vector<size_t>* cells, bool all, int32_t label)
  {
    MetricSummary s;
    s.metric = names[size_t(i)];
    s.all = all;
    s.material = label;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0;
    const size_t count = cells ? cells->size() : metrics.size();
    for (size_t k = 0; k < count; ++k)
    {
      const double v = metric_value(metrics[cells ? (*cells)[k] : k], i);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      sum += v;
    }
    s.cells = int64_t(count);
    if (count)
    {
      s.minimum = lo;
      s.maximum = hi;
      s.average = sum / double(count);
    }
    out.push_back(s);
  };
  for (int i = 0; i < int(names.size()); ++i)
    summarize(i, nullptr, true, 0);
  for (const auto& g : groups)
    for (int i = 0; i < int(names.size()); ++i)
      summarize(i, &g.second, false, g.first);
  return out;
}

std::vector<int64_t> histogram(const std::vector<double>& values, int bins, double lo, double hi)
{
  check_range("Quality", kHistogramBins, bins);
  if (bins < 1 || !(hi > lo))
  {
    throw InvalidInputError("histogram needs at least one bin and a non-empty range");
  }
  std::vector<int64_t> h(size_t(bins), 0);
  const double w = (hi - lo) / bins;
  for (double v : values)
  {
    int b = std::isfinite(v) ? int(std::floor((v - lo) / w)) : (v > 0 ? bins - 1 : 0);
    h[size_t(std::clamp(b, 0, bins - 1))]++;
  }
  return h;
}
} // namespace biomesh
