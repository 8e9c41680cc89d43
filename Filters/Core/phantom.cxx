#include "phantom.h"

#include <cstdlib>

#include <vector>

#include <string>

#include <sstream>

#include <algorithm>
#include <cmath>

#include "errors.h"
#include "memory_budget.h"
#include "parallel.h"

namespace biomesh
{
namespace
{
struct Ellipsoid
{
  double c[3];
  double r[3];
  bool contains(const double u[3]) const
  {
    double s = 0;
    for (int a = 0; a < 3; ++a)
    {
      const double d = (u[a] - c[a]) / r[a];
      s += d * d;
    }
    return s <= 1.0;
  }
};

// Distance from p to segment ab, all in physical coordinates.
double segment_distance(const double p[3], const double a[3], const double b[3])
{
  double ab[3], ap[3];
  double abab = 0, apab = 0;
  for (int i = 0; i < 3; ++i)
  {
    ab[i] = b[i] - a[i];
    ap[i] = p[i] - a[i];
    abab += ab[i] * ab[i];
    apab += ap[i] * ab[i];
  }
  const double t = abab > 0 ? std::clamp(apab / abab, 0.0, 1.0) : 0.0;
  double d2 = 0;
  for (int i = 0; i < 3; ++i)
  {
    const double d = ap[i] - t * ab[i];
    d2 += d * d;
  }
  return std::sqrt(d2);
}

int32_t torso_label(const double u[3])
{
  // Soft tissue: elliptic cylinder with flat caps (sharp rims make corners for the mesher).
  const double ex = u[0] / 0.9, ey = u[1] / 0.62;
  if (ex * ex + ey * ey > 1.0 || std::abs(u[2]) > 0.9)
  {
    return 0;
  }
  int32_t l = 1;
  static const Ellipsoid lungL{ { -0.40, 0.02, 0.12 }, { 0.30, 0.40, 0.55 } };
  static const Ellipsoid lungR{ { 0.40, 0.02, 0.12 }, { 0.30, 0.40, 0.55 } };
  static const Ellipsoid heart{ { 0.0, -0.12, -0.05 }, { 0.26, 0.24, 0.30 } };
  static const Ellipsoid blood{ { 0.0, -0.12, -0.05 }, { 0.13, 0.12, 0.15 } };
  if (lungL.contains(u) || lungR.contains(u))
  {
    l = 2;
  }
  // The heart is drawn over the lungs, so it shares an interface with each of them.
  if (heart.contains(u))
  {
    l = 3;
  }
  if (blood.contains(u))
  {
    l = 5;
  }
  const double sx = u[0] / 0.08, sy = (u[1] - 0.45) / 0.08;
  if (sx * sx + sy * sy <= 1.0 && std::abs(u[2]) <= 0.85)
  {
    l = 4;
  }
  return l;
}

// The Thorax phantom (PhantomType::Thorax), in the box-normalized coordinates u of
// make_phantom(): x across, y front (-) to back (+), z along the body.
namespace thorax
{
// Body: elliptic cylinders with flat caps, skin and fat outside, muscle inside.
constexpr double body_cy = 0.02, fat_rx = 0.92, fat_ry = 0.66, fat_z = 0.96;
constexpr double muscle_rx = 0.86, muscle_ry = 0.60, muscle_z = 0.90;
// Ribs: pairs along the ellipse (rib_rx, rib_ry) about (0, body_cy), from the angle rib_phi0
// (measured from the back, next to the spine) to rib_phi1 (in front, short of the sternum);
// each drops by rib_drop towards the front; rib m sits at z = rib_z0 - m rib_pitch at its back
// end. Cross-section: half thickness rib_half_r across the ellipse (u of x and y: 4.1 voxels
// thick at 512 voxels across, 1.02 at 128), half height rib_half_z along z.
constexpr double rib_rx = 0.78, rib_ry = 0.52, rib_phi0 = 0.22, rib_phi1 = 2.6;
constexpr double rib_z0 = 0.62, rib_pitch = 0.17, rib_drop = 0.14;
constexpr double rib_half_r = 0.008, rib_half_z = 0.03;
constexpr int rib_pairs = 8;
// Spine: vertebral bodies (a cylinder about (0, spine_cy)) with a spinous process behind, cut
// into vertebrae of spine_pitch along z with discs of muscle spine_gap high between them.
constexpr double spine_cy = 0.40, spine_r = 0.085, spine_z = 0.86, spine_pitch = 0.17,
                 spine_gap = 0.035;
constexpr double process_half_x = 0.03, process_y0 = 0.44, process_y1 = 0.54;
// Sternum: a flat bar in front.
constexpr double sternum_half_x = 0.07, sternum_y0 = -0.54, sternum_y1 = -0.48, sternum_z0 = -0.45,
                 sternum_z1 = 0.55;
// Aorta: a tube of aorta_r along a polyline: up out of the heart, over the arch, down beside
// the spine.
constexpr double aorta_r = 0.045;
constexpr double aorta[5][3] = { { 0.03, -0.08, 0.12 }, { 0.03, -0.08, 0.45 },
  { -0.04, 0.08, 0.62 }, { -0.13, 0.24, 0.50 }, { -0.13, 0.26, -0.80 } };

bool in_ellipse(double x, double y, double rx, double ry)
{
  return (x / rx) * (x / rx) + (y / ry) * (y / ry) <= 1.0;
}

bool in_rib(const double u[3])
{
  const double X = u[0] / rib_rx, Y = (u[1] - body_cy) / rib_ry;
  const double rho = std::sqrt(X * X + Y * Y);
  if (rho < 0.9 || rho > 1.1)
    return false;
  // Distance across the ellipse to first order: (rho - 1) / |grad rho|.
  const double g = std::sqrt((X / rib_rx) * (X / rib_rx) + (Y / rib_ry) * (Y / rib_ry)) / rho;
  const double dr = (rho - 1.0) / g;
  if (std::abs(dr) > rib_half_r)
    return false;
  const double phi = std::atan2(std::abs(X), Y); // 0 at the back, pi in front
  if (phi < rib_phi0 || phi > rib_phi1)
    return false;
  // Height of this point's rib at its back end; the nearest rib.
  const double z = u[2] + rib_drop * (phi - rib_phi0) / (rib_phi1 - rib_phi0);
  const double m = std::round((rib_z0 - z) / rib_pitch);
  if (m < 0 || m >= rib_pairs)
    return false;
  const double dz = z - (rib_z0 - m * rib_pitch);
  return (dr / rib_half_r) * (dr / rib_half_r) + (dz / rib_half_z) * (dz / rib_half_z) <= 1.0;
}

bool in_spine(const double u[3])
{
  if (std::abs(u[2]) > spine_z)
    return false;
  const double t = (u[2] + spine_z) / spine_pitch;
  const double f = (t - std::floor(t)) * spine_pitch; // height within this vertebra's pitch
  if (f < 0.5 * spine_gap || f > spine_pitch - 0.5 * spine_gap)
    return false;
  const double dy = u[1] - spine_cy;
  return u[0] * u[0] + dy * dy <= spine_r * spine_r ||
         (std::abs(u[0]) <= process_half_x && u[1] >= process_y0 && u[1] <= process_y1);
}

bool in_aorta(const double u[3])
{
  // The tube's box (the closest point of a segment lies in the segment's box).
  if (u[0] < -0.13 - aorta_r || u[0] > 0.03 + aorta_r || u[1] < -0.08 - aorta_r ||
      u[1] > 0.26 + aorta_r || u[2] < -0.80 - aorta_r || u[2] > 0.62 + aorta_r)
    return false;
  for (int s = 0; s + 1 < 5; ++s)
    if (segment_distance(u, aorta[s], aorta[s + 1]) <= aorta_r)
      return true;
  return false;
}
} // namespace thorax

int32_t thorax_label(const double u[3])
{
  using namespace thorax;
  const double y = u[1] - body_cy;
  if (std::abs(u[2]) > fat_z || !in_ellipse(u[0], y, fat_rx, fat_ry))
    return 0;
  if (std::abs(u[2]) > muscle_z || !in_ellipse(u[0], y, muscle_rx, muscle_ry))
    return 1;
  int32_t l = 2;
  static const Ellipsoid lungA{ { -0.41, 0.03, 0.10 }, { 0.27, 0.34, 0.60 } };
  static const Ellipsoid lungB{ { 0.41, 0.03, 0.10 }, { 0.27, 0.34, 0.60 } };
  // The heart over both lungs (it shares an interface with each), its two blood pools inside.
  static const Ellipsoid heart{ { 0.08, -0.15, -0.10 }, { 0.28, 0.24, 0.30 } };
  static const Ellipsoid leftVentricle{ { 0.17, -0.15, -0.12 }, { 0.10, 0.10, 0.17 } };
  static const Ellipsoid rightVentricle{ { -0.05, -0.20, -0.10 }, { 0.09, 0.08, 0.16 } };
  if (lungA.contains(u))
    l = 3;
  else if (lungB.contains(u))
    l = 4;
  if (heart.contains(u))
  {
    l = 5;
    if (leftVentricle.contains(u))
      l = 6;
    else if (rightVentricle.contains(u))
      l = 7;
  }
  if (in_aorta(u))
    l = 8;
  if (in_spine(u))
    l = 9;
  if (std::abs(u[0]) <= sternum_half_x && u[1] >= sternum_y0 && u[1] <= sternum_y1 &&
      u[2] >= sternum_z0 && u[2] <= sternum_z1)
    l = 10;
  if (in_rib(u))
    l = 11;
  return l;
}

// The Head phantom (PhantomType::Head), in the box-normalized coordinates u of make_phantom():
// four shells about one centre, their radii along each direction from it set by smooth
// functions of the direction, so that the thicknesses vary (the shells are not concentric).
namespace head
{
constexpr double centre[3] = { 0.0, 0.03, -0.04 }, radii[3] = { 0.78, 0.90, 0.84 };
} // namespace head

int32_t head_label(const double u[3])
{
  using namespace head;
  double q[3], r2 = 0;
  for (int a = 0; a < 3; ++a)
  {
    q[a] = (u[a] - centre[a]) / radii[a];
    r2 += q[a] * q[a];
  }
  if (r2 > 1.0)
    return 0;
  const double r = std::sqrt(r2);
  if (!(r > 0))
    return 4;
  const double d[3] = { q[0] / r, q[1] / r, q[2] / r };
  const HeadShells t = head_shells_at(d);
  if (r > 1.0 - t.scalp)
    return 1;
  if (r > 1.0 - t.scalp - t.skull)
    return 2;
  if (r > 1.0 - t.scalp - t.skull - t.csf)
    return 3;
  return 4;
}

int32_t spheres_label(const double p[3], const double c[3], const std::array<double, 3>& r)
{
  double d2 = 0;
  for (int a = 0; a < 3; ++a)
  {
    d2 += (p[a] - c[a]) * (p[a] - c[a]);
  }
  if (d2 <= r[2] * r[2])
  {
    return 3;
  }
  if (d2 <= r[1] * r[1])
  {
    return 2;
  }
  if (d2 <= r[0] * r[0])
  {
    return 1;
  }
  return 0;
}

uint32_t lcg(uint32_t& s)
{
  s = s * 1664525u + 1013904223u;
  return s >> 8;
}

// Uniform in [lo, hi) from the generator.
double uniform(uint32_t& s, double lo, double hi)
{
  return lo + (hi - lo) * double(lcg(s)) / double(1u << 24);
}

// Index fraction of voxel i on an axis of n voxels: its centre's position in (0, 1).
double frac(int64_t i, int64_t n)
{
  return (double(i) + 0.5) / double(n);
}

bool in_range(double f, double lo, double hi)
{
  return f >= lo && f <= hi;
}

// The first voxel index at fraction f of an axis of n voxels.
int64_t at_frac(double f, int64_t n)
{
  return int64_t(std::floor(f * double(n)));
}

// Voxel index (i, j, k) on a grid of dims n, for the phantoms defined on voxel indices.
struct VoxelContext
{
  int64_t n[3];
  int64_t nmin;
};

bool in_tissue_box(const VoxelContext& c, const int64_t x[3], double lo, double hi)
{
  for (int a = 0; a < 3; ++a)
    if (!in_range(frac(x[a], c.n[a]), lo, hi))
      return false;
  return true;
}

// Height of the Thin phantom's dome (label 2) over column (i, j); -1 outside its disc.
int64_t thin_dome_height(const VoxelContext& c, int64_t i, int64_t j)
{
  const double dx = frac(i, c.n[0]) - 0.5, dy = frac(j, c.n[1]) - 0.5;
  const double r2 = (dx * dx + dy * dy) / (0.35 * 0.35);
  if (r2 > 1)
    return -1;
  return int64_t(std::floor(double(c.n[2]) * (0.72 + 0.08 * r2)));
}

int32_t thin_label(const VoxelContext& c, const int64_t x[3])
{
  if (!in_tissue_box(c, x, 0.06, 0.94))
    return 0;
  const int64_t i = x[0], j = x[1], k = x[2];
  const double fx = frac(i, c.n[0]), fy = frac(j, c.n[1]), fz = frac(k, c.n[2]);
  // 2: the dome, filled up to the highest 4-neighbour column so that it is 6-connected.
  if (const int64_t h = thin_dome_height(c, i, j); h >= 0 && k >= h)
  {
    int64_t top = h;
    const int64_t nb[4][2] = { { i - 1, j }, { i + 1, j }, { i, j - 1 }, { i, j + 1 } };
    for (const auto& q : nb)
      top = std::max(top, thin_dome_height(c, q[0], q[1]));
    if (k <= top)
      return 2;
  }
  const bool zBand = in_range(fz, 0.12, 0.62);
  // 3: two voxels thick across x.
  const int64_t i3 = at_frac(0.25, c.n[0]);
  if (zBand && (i == i3 || i == i3 + 1) && in_range(fy, 0.2, 0.8))
    return 3;
  // 4: three voxels thick across y.
  const int64_t j4 = at_frac(0.7, c.n[1]);
  if (zBand && j >= j4 && j <= j4 + 2 && in_range(fx, 0.4, 0.85))
    return 4;
  // 5 and 6: tubes along z, one voxel and 2x2 voxels across.
  const int64_t jt = at_frac(0.3, c.n[1]);
  if (zBand && i == at_frac(0.55, c.n[0]) && j == jt)
    return 5;
  const int64_t i6 = at_frac(0.75, c.n[0]);
  if (zBand && (i == i6 || i == i6 + 1) && (j == jt || j == jt + 1))
    return 6;
  // 7: a tube three voxels across along a diagonal of the x-z plane.
  const double a[3] = { 0.4 * double(c.n[0]), double(at_frac(0.48, c.n[1])),
    0.15 * double(c.n[2]) };
  const double b[3] = { 0.85 * double(c.n[0]), a[1], 0.6 * double(c.n[2]) };
  const double p[3] = { double(i), double(j), double(k) };
  if (segment_distance(p, a, b) <= 1.5)
    return 7;
  return 1;
}

// Octant (0..7: bit 0 x, bit 1 y, bit 2 z) of voxel x about the voxel corner `centre` if x lies
// in the box [centre - size, centre + size) on every axis, else -1.
int octant_in_box(const int64_t x[3], const int64_t centre[3], const int64_t size[3])
{
  int o = 0;
  for (int a = 0; a < 3; ++a)
  {
    const int64_t d = x[a] - centre[a];
    if (d < -size[a] || d >= size[a])
      return -1;
    if (d >= 0)
      o |= 1 << a;
  }
  return o;
}

int32_t contacts_label(const VoxelContext& c, const int64_t x[3])
{
  if (!in_tissue_box(c, x, 0.06, 0.94))
    return 0;
  const int64_t s = std::max<int64_t>(2, std::llround(0.14 * double(c.nmin)));
  auto centre = [&](double fx, double fy, double fz, int64_t out[3])
  {
    out[0] = at_frac(fx, c.n[0]);
    out[1] = at_frac(fy, c.n[1]);
    out[2] = at_frac(fz, c.n[2]);
  };
  int64_t m[3];
  // 2: quadrants (-,-) and (+,+) of a 2s x 2s box, s high: one label, an edge contact.
  {
    centre(0.3, 0.3, 0.5, m);
    const int64_t size[3] = { s, s, (s + 1) / 2 };
    const int o = octant_in_box(x, m, size);
    if (o >= 0 && ((o & 3) == 0 || (o & 3) == 3))
      return 2;
  }
  // 3 and 4: the same with two labels.
  {
    centre(0.7, 0.3, 0.5, m);
    const int64_t size[3] = { s, s, (s + 1) / 2 };
    const int o = octant_in_box(x, m, size);
    if (o >= 0 && (o & 3) == 0)
      return 3;
    if (o >= 0 && (o & 3) == 3)
      return 4;
  }
  // 5 and 6: octants (-,-,-) and (+,+,+): a corner contact.
  {
    centre(0.3, 0.7, 0.5, m);
    const int64_t size[3] = { s, s, s };
    const int o = octant_in_box(x, m, size);
    if (o == 0)
      return 5;
    if (o == 7)
      return 6;
  }
  // 7: a 3x3x3 checkerboard of cubes of side cs, the even cells 7.
  {
    const int64_t cs = std::max<int64_t>(2, std::llround(0.06 * double(c.nmin)));
    centre(0.7, 0.7, 0.5, m);
    int64_t sum = 0;
    bool inside = true;
    for (int a = 0; a < 3 && inside; ++a)
    {
      const int64_t d = x[a] - (m[a] - (3 * cs) / 2);
      if (d < 0 || d >= 3 * cs)
        inside = false;
      else
        sum += d / cs;
    }
    if (inside)
      return sum % 2 == 0 ? 7 : 1;
  }
  // 8: two cubes of one label meeting at a corner.
  {
    const int64_t s8 = std::max<int64_t>(2, std::llround(0.1 * double(c.nmin)));
    centre(0.5, 0.5, 0.82, m);
    const int64_t size[3] = { s8, s8, s8 };
    const int o = octant_in_box(x, m, size);
    if (o == 0 || o == 7)
      return 8;
  }
  return 1;
}

int32_t junctions_label(const VoxelContext& c, const int64_t x[3])
{
  if (!in_tissue_box(c, x, 0.04, 0.96))
    return 0;
  const double p[3] = { double(x[0]), double(x[1]), double(x[2]) };
  // 2..9: the octants of a ball about the centre of the voxel at fractions (0.28, 0.5, 0.5).
  {
    const double r = 0.19 * double(c.nmin);
    const double m[3] = { double(at_frac(0.28, c.n[0])), double(at_frac(0.5, c.n[1])),
      double(at_frac(0.5, c.n[2])) };
    double d2 = 0;
    int o = 0;
    for (int a = 0; a < 3; ++a)
    {
      d2 += (p[a] - m[a]) * (p[a] - m[a]);
      // Voxels from index m on go to the upper side: the eight parts meet at the lower corner
      // of voxel m.
      if (p[a] >= m[a])
        o |= 1 << a;
    }
    if (d2 <= r * r)
      return 2 + o;
  }
  // 10..13: a ball shared among four tetrahedral sites, nearest site after a smooth warp.
  {
    const double r = 0.2 * double(c.nmin);
    const double m[3] = { 0.72 * double(c.n[0]), 0.5 * double(c.n[1]), 0.5 * double(c.n[2]) };
    double d2 = 0;
    double q[3];
    for (int a = 0; a < 3; ++a)
      d2 += (p[a] - m[a]) * (p[a] - m[a]);
    if (d2 <= r * r)
    {
      const double pi = 3.14159265358979323846;
      for (int a = 0; a < 3; ++a)
      {
        const int b = (a + 1) % 3;
        q[a] = (p[a] - m[a]) / r + 0.06 * std::sin(pi * (p[b] - m[b]) / r);
      }
      static const double sites[4][3] = { { 1, 1, 1 }, { 1, -1, -1 }, { -1, 1, -1 },
        { -1, -1, 1 } };
      int best = 0;
      double bestD = 1e300;
      for (int t = 0; t < 4; ++t)
      {
        double e = 0;
        for (int a = 0; a < 3; ++a)
          e += (q[a] - 0.5 * sites[t][a]) * (q[a] - 0.5 * sites[t][a]);
        if (e < bestD)
        {
          bestD = e;
          best = t;
        }
      }
      return 10 + best;
    }
  }
  return 1;
}

// One Gaussian bump of a Random phantom's field, in voxel index units.
struct Bump
{
  double c[3];
  double inv2r2; // 1 / (2 r^2)
  double w;
};

// The bumps of each label of a Random phantom (labels 1..size()).
std::vector<std::vector<Bump>> random_bumps(const VoxelContext& c, uint32_t seed, bool fine)
{
  uint32_t s = seed ? seed : 1u;
  for (int warm = 0; warm < 4; ++warm)
    lcg(s);
  const int labels = fine ? 6 : 4 + int(s % 3u);
  const int perLabel = fine ? 24 : 6;
  const double rlo = fine ? 0.04 : 0.12, rhi = fine ? 0.1 : 0.3;
  std::vector<std::vector<Bump>> out(static_cast<size_t>(labels));
  for (auto& bumps : out)
    for (int b = 0; b < perLabel; ++b)
    {
      Bump u;
      for (int a = 0; a < 3; ++a)
        u.c[a] = uniform(s, 0.0, double(c.n[a]));
      const double r = uniform(s, rlo, rhi) * double(c.nmin);
      u.inv2r2 = 1.0 / (2.0 * r * r);
      u.w = uniform(s, 0.6, 1.0);
      bumps.push_back(u);
    }
  return out;
}

int32_t random_label(
  const std::vector<std::vector<Bump>>& bumps, const int64_t x[3], double threshold)
{
  const double p[3] = { double(x[0]), double(x[1]), double(x[2]) };
  int32_t best = 0;
  double bestF = threshold;
  for (size_t l = 0; l < bumps.size(); ++l)
  {
    double f = 0;
    for (const Bump& b : bumps[l])
    {
      double d2 = 0;
      for (int a = 0; a < 3; ++a)
        d2 += (p[a] - b.c[a]) * (p[a] - b.c[a]);
      const double e = d2 * b.inv2r2;
      if (e < 30)
        f += b.w * std::exp(-e);
    }
    if (f >= bestF)
    {
      bestF = f;
      best = int32_t(l + 1);
    }
  }
  return best;
}
} // namespace

HeadShells head_shells_at(const double d[3])
{
  // d: the unit direction in the scaled frame (x left-right, y front - to back +, z up).
  HeadShells t;
  t.scalp = 0.07 + 0.04 * std::max(0.0, -d[2]);                               // thicker below
  t.skull = 0.055 + 0.05 * (1.0 - d[0] * d[0]) + 0.015 * std::max(0.0, d[1]); // thin at temples
  t.csf = 0.06 + 0.025 * std::max(0.0, d[2]) + 0.01 * std::max(0.0, -d[1]);
  return t;
}

std::array<double, 3> phantom_centre(const PhantomParams& p)
{
  std::array<double, 3> c;
  for (int a = 0; a < 3; ++a)
  {
    c[a] = p.origin[a] + 0.5 * (p.dims[a] - 1) * p.spacing[a];
  }
  return c;
}

std::array<double, 3> nested_sphere_radii(const PhantomParams& p)
{
  double h = 1e300;
  for (int a = 0; a < 3; ++a)
  {
    h = std::min(h, 0.5 * p.dims[a] * p.spacing[a]);
  }
  return { 0.85 * h, 0.55 * h, 0.3 * h };
}

BallsGeometry balls_geometry(const PhantomParams& p)
{
  double h = 1e300;
  for (int a = 0; a < 3; ++a)
    h = std::min(h, 0.5 * p.dims[a] * p.spacing[a]);
  return { phantom_centre(p), 0.9 * h, 0.4 * h, 0.25 * h };
}

namespace
{
// "A" or "AxBxC" as three numbers; every part must be a whole number token.
bool parse_triple(const std::string& s, double v[3])
{
  std::vector<double> parts;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, 'x'))
  {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size())
      return false;
    parts.push_back(x);
  }
  // getline drops a trailing empty item ("10x10x10x"): count the separators too.
  if (size_t(std::count(s.begin(), s.end(), 'x')) + 1 != parts.size())
    return false;
  if (parts.size() == 1)
    parts = { parts[0], parts[0], parts[0] };
  if (parts.size() != 3)
    return false;
  std::copy(parts.begin(), parts.end(), v);
  return true;
}
} // namespace

bool parse_phantom_spec(const std::string& spec, PhantomParams& params, std::string& error)
{
  if (spec.rfind("phantom:", 0) != 0)
  {
    error = "a phantom spec starts with 'phantom:'";
    return false;
  }
  std::vector<std::string> parts;
  std::stringstream in(spec.substr(8));
  std::string item;
  while (std::getline(in, item, ':'))
    parts.push_back(item);
  if (parts.empty() || parts.size() > 3 ||
      size_t(std::count(spec.begin() + 8, spec.end(), ':')) + 1 != parts.size())
  {
    error = "phantom spec is phantom:NAME[:DIMS[:SPACING]], e.g. phantom:torso:96 or "
            "phantom:liver:438x353x165:0.8x0.8x1.5";
    return false;
  }
  PhantomParams p;
  const std::string& name = parts[0];
  if (name == "torso")
    p.type = PhantomType::Torso;
  else if (name == "spheres")
    p.type = PhantomType::NestedSpheres;
  else if (name == "liver")
    p.type = PhantomType::Liver;
  else if (name == "balls")
    p.type = PhantomType::Balls;
  else if (name == "thin")
    p.type = PhantomType::Thin;
  else if (name == "contacts")
    p.type = PhantomType::Contacts;
  else if (name == "junctions")
    p.type = PhantomType::Junctions;
  else if (name == "random")
    p.type = PhantomType::Random;
  else if (name == "random_fine")
    p.type = PhantomType::RandomFine;
  else if (name == "thorax")
    p.type = PhantomType::Thorax;
  else if (name == "head")
    p.type = PhantomType::Head;
  else
  {
    error = "unknown phantom '" + name + "' (" + phantom_names + ")";
    return false;
  }
  const auto n0 = phantom_default_dims(p.type);
  double d[3] = { double(n0[0]), double(n0[1]), double(n0[2]) }, s[3] = { 1, 1, 1 };
  if (parts.size() > 1 && !parse_triple(parts[1], d))
  {
    error = "phantom dimensions '" + parts[1] + "' are not N or NXxNYxNZ";
    return false;
  }
  if (parts.size() > 2 && !parse_triple(parts[2], s))
  {
    error = "phantom spacing '" + parts[2] + "' is not S or SXxSYxSZ";
    return false;
  }
  // (Only for dimensions in range: a huge one would overflow the conversion to integers; the
  // range check below refuses it.)
  auto inRange = [](double x) { return x >= 1 && x <= 100000; };
  if (parts.size() <= 2 && inRange(d[0]) && inRange(d[1]) && inRange(d[2]))
  {
    const auto s0 = phantom_default_spacing(
      p.type, { int64_t(std::floor(d[0])), int64_t(std::floor(d[1])), int64_t(std::floor(d[2])) });
    std::copy(s0.begin(), s0.end(), s);
  }
  for (int i = 0; i < 3; ++i)
  {
    if (!(d[i] >= 1 && d[i] <= 100000) || d[i] != std::floor(d[i]) || !(s[i] > 0) ||
        !std::isfinite(s[i]))
    {
      error = "phantom dimensions must be whole numbers 1..100000 and spacing positive and finite";
      return false;
    }
    p.dims[size_t(i)] = int64_t(d[i]);
    p.spacing[size_t(i)] = s[i];
  }
  params = p;
  return true;
}

LabelVolume make_phantom(const PhantomParams& p)
{
  p.validate();
  LabelVolume v;
  v.dims = p.dims;
  v.spacing = p.spacing;
  v.origin = p.origin;
  for (int a = 0; a < 3; ++a)
  {
    if (p.dims[a] <= 0 || !(p.spacing[a] > 0))
    {
      throw InvalidInputError("phantom dimensions and spacing must be positive");
    }
  }
  const int64_t n = v.voxel_count();
  if (n > (int64_t(1) << 34))
  {
    throw MemoryLimitError("phantom of " + std::to_string(n) + " voxels is too large");
  }
  check_memory("a phantom of " + std::to_string(n) + " voxels", 4.0 * double(n));
  v.labels.assign(size_t(n), 0);
  const auto c = phantom_centre(p);
  double h[3];
  for (int a = 0; a < 3; ++a)
  {
    h[a] = 0.5 * p.dims[a] * p.spacing[a];
  }
  const auto radii = nested_sphere_radii(p);
  const BallsGeometry balls = balls_geometry(p);

  // Liver vessel: two segments in physical coordinates, radius 2.5 % of the smallest extent.
  const double hmin = std::min({ h[0], h[1], h[2] });
  const double vr = 0.05 * hmin;
  double va[3], vb[3], vc[3];
  const double ua[3] = { -0.75, -0.2, 0.3 }, ub[3] = { 0.0, 0.15, -0.05 },
               uc[3] = { 0.6, -0.1, -0.35 };
  for (int a = 0; a < 3; ++a)
  {
    va[a] = c[a] + ua[a] * h[a];
    vb[a] = c[a] + ub[a] * h[a];
    vc[a] = c[a] + uc[a] * h[a];
  }
  // The vessel's bounding box, widened by a little more than its radius: voxels outside it are
  // farther than the radius from both segments (the closest point of a segment lies in the
  // segment's box), so their two distances need not be computed (they were ~60 % of the liver
  // phantom's label computation in a profile; the labels are the same byte for byte).
  double vlo[3], vhi[3];
  for (int a = 0; a < 3; ++a)
  {
    const double margin = 1.001 * vr + 1e-9 * (2.0 * h[a] + std::abs(c[a]));
    vlo[a] = std::min({ va[a], vb[a], vc[a] }) - margin;
    vhi[a] = std::max({ va[a], vb[a], vc[a] }) + margin;
  }
  static const Ellipsoid liverA{ { -0.1, 0.0, 0.0 }, { 0.6, 0.45, 0.5 } };
  static const Ellipsoid liverB{ { 0.35, 0.1, -0.1 }, { 0.35, 0.3, 0.35 } };

  const int64_t nx = p.dims[0], ny = p.dims[1], nz = p.dims[2];
  // The phantoms defined on voxel indices (Thin, Contacts, Junctions, Random*).
  const VoxelContext grid{ { nx, ny, nz }, std::min({ nx, ny, nz }) };
  std::vector<std::vector<Bump>> bumps;
  if (p.type == PhantomType::Random || p.type == PhantomType::RandomFine)
    bumps = random_bumps(grid, p.seed, p.type == PhantomType::RandomFine);
  const double bumpThreshold = p.type == PhantomType::RandomFine ? 0.3 : 0.35;
  parallel_for(nz, 1,
    [&](int64_t k0, int64_t k1)
    {
      for (int64_t k = k0; k < k1; ++k)
      {
        for (int64_t j = 0; j < ny; ++j)
        {
          int32_t* row = v.labels.data() + v.index(0, j, k);
          for (int64_t i = 0; i < nx; ++i)
          {
            const double pt[3] = { p.origin[0] + i * p.spacing[0], p.origin[1] + j * p.spacing[1],
              p.origin[2] + k * p.spacing[2] };
            const double u[3] = { (pt[0] - c[0]) / h[0], (pt[1] - c[1]) / h[1],
              (pt[2] - c[2]) / h[2] };
            switch (p.type)
            {
              case PhantomType::NestedSpheres:
                row[i] = spheres_label(pt, c.data(), radii);
                break;
              case PhantomType::Torso:
                row[i] = torso_label(u);
                break;
              case PhantomType::Thorax:
                row[i] = thorax_label(u);
                break;
              case PhantomType::Head:
                row[i] = head_label(u);
                break;
              case PhantomType::Balls:
              {
                double d0 = 0, d2 = 0, d3 = 0;
                for (int a = 0; a < 3; ++a)
                {
                  const double x = pt[a] - c[a];
                  const double s2 = a == 0 ? x + balls.offset : x;
                  const double s3 = a == 0 ? x - balls.offset : x;
                  d0 += x * x;
                  d2 += s2 * s2;
                  d3 += s3 * s3;
                }
                const double r2 = balls.inner_radius * balls.inner_radius;
                int32_t l = d0 <= balls.outer_radius * balls.outer_radius ? 1 : 0;
                if (d2 <= r2 || d3 <= r2)
                  l = pt[0] < c[0] ? 2 : 3; // the overlap is split by the plane x = centre
                row[i] = l;
                break;
              }
              case PhantomType::Liver:
              {
                int32_t l = (liverA.contains(u) || liverB.contains(u)) ? 1 : 0;
                const bool nearVessel = pt[0] >= vlo[0] && pt[0] <= vhi[0] && pt[1] >= vlo[1] &&
                                        pt[1] <= vhi[1] && pt[2] >= vlo[2] && pt[2] <= vhi[2];
                if (nearVessel &&
                    std::min(segment_distance(pt, va, vb), segment_distance(pt, vb, vc)) <= vr)
                {
                  l = 2;
                }
                row[i] = l;
                break;
              }
              case PhantomType::Thin:
              case PhantomType::Contacts:
              case PhantomType::Junctions:
              case PhantomType::Random:
              case PhantomType::RandomFine:
              {
                const int64_t x[3] = { i, j, k };
                row[i] = p.type == PhantomType::Thin        ? thin_label(grid, x)
                         : p.type == PhantomType::Contacts  ? contacts_label(grid, x)
                         : p.type == PhantomType::Junctions ? junctions_label(grid, x)
                                                            : random_label(bumps, x, bumpThreshold);
                break;
              }
            }
          }
        }
      }
    });

  if (p.type == PhantomType::Liver)
  {
    // Stray voxels in the background, away from everything else (all 26 neighbours are 0).
    uint32_t s = p.seed ? p.seed : 1u;
    int placed = 0;
    for (int attempt = 0; attempt < 10000 && placed < liver_stray_voxel_count; ++attempt)
    {
      const int64_t i = 1 + int64_t(lcg(s) % uint32_t(std::max<int64_t>(nx - 2, 1)));
      const int64_t j = 1 + int64_t(lcg(s) % uint32_t(std::max<int64_t>(ny - 2, 1)));
      const int64_t k = 1 + int64_t(lcg(s) % uint32_t(std::max<int64_t>(nz - 2, 1)));
      if (i >= nx - 1 || j >= ny - 1 || k >= nz - 1)
      {
        continue;
      }
      bool clear = true;
      for (int dk = -2; dk <= 2 && clear; ++dk)
        for (int dj = -2; dj <= 2 && clear; ++dj)
          for (int di = -2; di <= 2 && clear; ++di)
          {
            const int64_t a = i + di, b = j + dj, cc = k + dk;
            if (a >= 0 && b >= 0 && cc >= 0 && a < nx && b < ny && cc < nz && v.at(a, b, cc) != 0)
            {
              clear = false;
            }
          }
      if (clear)
      {
        v.labels[size_t(v.index(i, j, k))] = 3;
        ++placed;
      }
    }
  }
  return v;
}

std::vector<int32_t> phantom_thin_labels(PhantomType type)
{
  switch (type)
  {
    case PhantomType::Thin:
      return { 2, 3, 4, 5, 6, 7 };
    case PhantomType::Liver:
      return { 3 };
    default:
      return {};
  }
}

int32_t phantom_max_label(PhantomType type)
{
  switch (type)
  {
    case PhantomType::NestedSpheres:
      return 3;
    case PhantomType::Torso:
      return 5;
    case PhantomType::Liver:
      return 3;
    case PhantomType::Balls:
      return 3;
    case PhantomType::Thin:
      return 7;
    case PhantomType::Contacts:
      return 8;
    case PhantomType::Junctions:
      return 13;
    case PhantomType::Random:
      return 6;
    case PhantomType::RandomFine:
      return 6;
    case PhantomType::Thorax:
      return 11;
    case PhantomType::Head:
      return 4;
  }
  return 0;
}

std::array<int64_t, 3> phantom_default_dims(PhantomType type)
{
  switch (type)
  {
    case PhantomType::Thorax:
      return { 64, 64, 56 };
    case PhantomType::Thin:
    case PhantomType::Contacts:
    case PhantomType::Junctions:
    case PhantomType::Random:
    case PhantomType::RandomFine:
      return { 48, 48, 48 };
    default:
      return { 64, 64, 64 };
  }
}

std::array<double, 3> phantom_default_spacing(PhantomType type, const std::array<int64_t, 3>& dims)
{
  if (type != PhantomType::Thorax)
    return { 1, 1, 1 };
  std::array<double, 3> s;
  for (int a = 0; a < 3; ++a)
    s[size_t(a)] = thorax_extent_mm[size_t(a)] / double(std::max<int64_t>(1, dims[size_t(a)]));
  return s;
}
} // namespace biomesh
