#pragma once
// The mean-ratio kernels of cell_metrics and the improvement (improve/), inline: they are
// the inner loops of shape optimisation. Private to Filters/Core (not installed).
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "triangle_geometry.h"

namespace biomesh
{
namespace metrics
{
using geom::kInf;
using geom::V3;

// Regular tet reference: W columns e1, (1/2, sqrt(3)/2, 0), (1/2, sqrt(3)/6, sqrt(2/3));
// Winv is its inverse (upper triangular).
inline const double kWinv[3][3] = { { 1.0, -1.0 / std::sqrt(3.0), -1.0 / std::sqrt(6.0) },
  { 0.0, 2.0 / std::sqrt(3.0), -1.0 / std::sqrt(6.0) }, { 0.0, 0.0, std::sqrt(1.5) } };

// Cube root of x >= 0: a bit-level first guess (within ~3 %) and three Halley steps (cubic
// convergence: 3e-2 -> 3e-5 -> 3e-14 -> round-off). About 3x faster than std::cbrt here, where
// it is the inner loop of shape optimisation (std::cbrt took 16 % of the liver pipeline's CPU
// time).
inline double cbrt_nonneg(double x)
{
  if (!(x > 0))
    return 0.0;
  uint64_t i;
  std::memcpy(&i, &x, sizeof i);
  i = i / 3 + 0x2A9F7893782DA1CEull;
  double y;
  std::memcpy(&y, &i, sizeof y);
  for (int k = 0; k < 3; ++k)
  {
    const double y3 = y * y * y;
    y = y * (y3 + 2.0 * x) / (2.0 * y3 + x);
  }
  return y;
}

// The cofactor matrix of a (cof = det(a) a^-T).
inline void cofactors(const double a[3][3], double cof[3][3])
{
  cof[0][0] = a[1][1] * a[2][2] - a[1][2] * a[2][1];
  cof[0][1] = a[1][2] * a[2][0] - a[1][0] * a[2][2];
  cof[0][2] = a[1][0] * a[2][1] - a[1][1] * a[2][0];
  cof[1][0] = a[0][2] * a[2][1] - a[0][1] * a[2][2];
  cof[1][1] = a[0][0] * a[2][2] - a[0][2] * a[2][0];
  cof[1][2] = a[0][1] * a[2][0] - a[0][0] * a[2][1];
  cof[2][0] = a[0][1] * a[1][2] - a[0][2] * a[1][1];
  cof[2][1] = a[0][2] * a[1][0] - a[0][0] * a[1][2];
  cof[2][2] = a[0][0] * a[1][1] - a[0][1] * a[1][0];
}

inline double det3(const double a[3][3])
{
  return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
         a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
         a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
}

// T = A * Winv where A has columns p1-p0, p2-p0, p3-p0 (A[row][col]). Winv is upper triangular
// with a unit first entry: the products with its zeros and the one are left out (the sums are
// the full products' bit for bit).
inline void tet_T(const double p[4][3], double T[3][3])
{
  for (int r = 0; r < 3; ++r)
  {
    const double a0 = p[1][r] - p[0][r], a1 = p[2][r] - p[0][r], a2 = p[3][r] - p[0][r];
    T[r][0] = a0;
    T[r][1] = a0 * kWinv[0][1] + a1 * kWinv[1][1];
    T[r][2] = a0 * kWinv[0][2] + a1 * kWinv[1][2] + a2 * kWinv[2][2];
  }
}

// tet_mean_ratio(p) when it exceeds thr; otherwise a value <= thr (-1 when the test
// 27 det^2 < thr^3 |T|^6, with a 1e-9 margin, shows it without the cube root; never for
// thr <= 0, which gives the mean ratio itself).
inline double tet_mean_ratio_above(const double p[4][3], double thr)
{
  double T[3][3];
  tet_T(p, T);
  const double d = det3(T);
  double f2 = 0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      f2 += T[r][c] * T[r][c];
  if (!(f2 > 0))
    return 0;
  if (thr > 0)
  {
    const double rhs = thr * thr * thr * f2 * f2 * f2 * (1 - 1e-9);
    if (std::isfinite(rhs) && 27.0 * d * d < rhs)
      return -1.0;
  }
  const double q = 3.0 * cbrt_nonneg(d * d) / f2;
  return d > 0 ? q : (d < 0 ? -q : 0.0);
}

// Inverse mean ratio |T|^2 / (3 det(T)^(2/3)) and its gradient with respect to the 4 vertices
// (grad may be null). Returns +inf for det <= 0.
inline double tet_inverse_mean_ratio(const double p[4][3], double grad[4][3])
{
  double T[3][3];
  tet_T(p, T);
  const double d = det3(T);
  if (!(d > 0))
    return kInf;
  double f2 = 0;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      f2 += T[r][c] * T[r][c];
  const double d23 = cbrt_nonneg(d * d);
  const double mu = f2 / (3.0 * d23);
  if (grad)
  {
    // d mu / dT = 2/(3 d^(2/3)) (T - |T|^2/3 T^-T)
    double inv[3][3]; // inverse of T
    inv[0][0] = (T[1][1] * T[2][2] - T[1][2] * T[2][1]) / d;
    inv[0][1] = (T[0][2] * T[2][1] - T[0][1] * T[2][2]) / d;
    inv[0][2] = (T[0][1] * T[1][2] - T[0][2] * T[1][1]) / d;
    inv[1][0] = (T[1][2] * T[2][0] - T[1][0] * T[2][2]) / d;
    inv[1][1] = (T[0][0] * T[2][2] - T[0][2] * T[2][0]) / d;
    inv[1][2] = (T[0][2] * T[1][0] - T[0][0] * T[1][2]) / d;
    inv[2][0] = (T[1][0] * T[2][1] - T[1][1] * T[2][0]) / d;
    inv[2][1] = (T[0][1] * T[2][0] - T[0][0] * T[2][1]) / d;
    inv[2][2] = (T[0][0] * T[1][1] - T[0][1] * T[1][0]) / d;
    double G[3][3];
    const double s = 2.0 / (3.0 * d23);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        G[r][c] = s * (T[r][c] - f2 / 3.0 * inv[c][r]);
    // d mu / dA = G * Winv^T ; column c of dA is the gradient for vertex c+1 (Winv's zeros
    // and one left out, as in tet_T).
    for (int r = 0; r < 3; ++r)
    {
      grad[1][r] = G[r][0] + G[r][1] * kWinv[0][1] + G[r][2] * kWinv[0][2];
      grad[2][r] = G[r][1] * kWinv[1][1] + G[r][2] * kWinv[1][2];
      grad[3][r] = G[r][2] * kWinv[2][2];
    }
    for (int r = 0; r < 3; ++r)
      grad[0][r] = -(grad[1][r] + grad[2][r] + grad[3][r]);
  }
  return mu;
}

// Hex corners: for corner i, its three neighbours ordered so that the corner tet is positive
// for a VTK hexahedron.
inline const int kHexCorner[8][4] = { { 0, 1, 3, 4 }, { 1, 2, 0, 5 }, { 2, 3, 1, 6 },
  { 3, 0, 2, 7 }, { 4, 7, 5, 0 }, { 5, 4, 6, 1 }, { 6, 5, 7, 2 }, { 7, 6, 4, 3 } };

inline double corner_det(const double p[8][3], int c)
{
  const int* k = kHexCorner[c];
  double A[3][3];
  for (int r = 0; r < 3; ++r)
    for (int j = 0; j < 3; ++j)
      A[r][j] = p[k[j + 1]][r] - p[k[0]][r];
  return det3(A);
}

// Mean ratio of a corner with a cube as reference: 3 det^(2/3) / |A|^2.
inline double corner_mean_ratio(const double p[8][3], int c)
{
  const int* k = kHexCorner[c];
  double A[3][3], f2 = 0;
  for (int r = 0; r < 3; ++r)
    for (int j = 0; j < 3; ++j)
    {
      A[r][j] = p[k[j + 1]][r] - p[k[0]][r];
      f2 += A[r][j] * A[r][j];
    }
  const double d = det3(A);
  if (!(f2 > 0))
    return 0;
  const double m = 3.0 * cbrt_nonneg(d * d) / f2;
  return d > 0 ? m : -m;
}

// Inverse mean ratio of a hex (average of its corners' f2 / (3 det^(2/3))) and its gradient
// with respect to node `which` (added to g): d(mu)/dA = 2A / (3 det^(2/3)) - (2/3) mu A^-T.
inline double hex_inverse_mean_ratio_grad(
  const double p[8][3], int which, double g[3], int cornerPower = 1)
{
  double s = 0;
  double acc[3] = { 0, 0, 0 };
  for (int c = 0; c < 8; ++c)
  {
    const int* k = kHexCorner[c];
    double A[3][3], f2 = 0;
    for (int r = 0; r < 3; ++r)
      for (int j = 0; j < 3; ++j)
      {
        A[r][j] = p[k[j + 1]][r] - p[k[0]][r];
        f2 += A[r][j] * A[r][j];
      }
    const double d = det3(A);
    if (!(d > 0) || !(f2 > 0))
      return kInf;
    const double d23 = cbrt_nonneg(d * d);
    const double mu = f2 / (3.0 * d23);
    // With cornerPower k the corner counts as mu^k (weighing the worst corner), gradient
    // k mu^(k-1) d(mu).
    double muk = mu;
    for (int e = 1; e < cornerPower; ++e)
      muk *= mu;
    const double dk = double(cornerPower) * muk / mu;
    s += muk;
    int col = -2; // which column the node is in: -1 the corner itself, 0..2 an edge end
    if (k[0] == which)
      col = -1;
    for (int j = 0; j < 3; ++j)
      if (k[j + 1] == which)
        col = j;
    if (col == -2)
      continue;
    // Cofactors: A^-T = cof(A) / det.
    double cof[3][3];
    cofactors(A, cof);
    const double a = dk * 2.0 / (3.0 * d23), b = dk * 2.0 / 3.0 * mu / d;
    for (int r = 0; r < 3; ++r)
    {
      if (col >= 0)
        acc[r] += a * A[r][col] - b * cof[r][col];
      else
        for (int j = 0; j < 3; ++j)
          acc[r] -= a * A[r][j] - b * cof[r][j];
    }
  }
  for (int r = 0; r < 3; ++r)
    g[r] += acc[r] / 8.0;
  return s / 8.0;
}

// One tet around a node, as a function of the node's offset y from where it was when the star
// was gathered: T(y) = T0 + y r^T (T = A Winv is affine in any one corner; r is Winv's row sum
// for corner 0, negated, or its row for corner k), so det T(y) = d0 + g.y with g = cof(T0) r,
// and |T(y)|^2 = c0 + 2 h.y + rr |y|^2 with h = T0 r. A trial position then costs 11
// multiply-adds and a cube root per tet instead of the corners' differences, the product with
// Winv, the determinant and the norm (the line search evaluates each star ~11 times).
struct StarTet
{
  double g[3], h[3], d0, c0, rr;
};

// Fills st for the tet p (corners) whose corner `which` moves.
inline void make_star_tet(const double p[4][3], int which, StarTet& st)
{
  double T[3][3];
  tet_T(p, T);
  // r = s^T Winv with s = (-1, -1, -1) for corner 0, the unit vector e_k for corner k.
  double r[3];
  for (int c = 0; c < 3; ++c)
  {
    if (which == 0)
      r[c] = -(kWinv[0][c] + kWinv[1][c] + kWinv[2][c]);
    else
      r[c] = kWinv[which - 1][c];
  }
  double cof[3][3];
  cofactors(T, cof);
  st.d0 = det3(T);
  st.c0 = 0;
  for (int a = 0; a < 3; ++a)
  {
    st.g[a] = cof[a][0] * r[0] + cof[a][1] * r[1] + cof[a][2] * r[2];
    st.h[a] = T[a][0] * r[0] + T[a][1] * r[1] + T[a][2] * r[2];
    st.c0 += T[a][0] * T[a][0] + T[a][1] * T[a][1] + T[a][2] * T[a][2];
  }
  st.rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
}

// One star tet at offset y (yy = |y|^2): d = det T(y), d23 = d^(2/3) and q, its inverse mean
// ratio. False when the tet is not positive or q is not finite (the star's objective is then
// +inf, as tet_inverse_mean_ratio's callers had it).
inline bool star_term(const StarTet& st, const V3& y, double yy, double& d, double& d23, double& q)
{
  d = st.d0 + st.g[0] * y[0] + st.g[1] * y[1] + st.g[2] * y[2];
  if (!(d > 0))
    return false;
  const double f2 = st.c0 + 2.0 * (st.h[0] * y[0] + st.h[1] * y[1] + st.h[2] * y[2]) + st.rr * yy;
  d23 = cbrt_nonneg(d * d);
  q = f2 / (3.0 * d23);
  return std::isfinite(q);
}

// q^power, with w = power q^(power-1), the factor of its derivative: d(q^power) = w dq.
inline double powered(double q, int power, double& w)
{
  if (power == 1)
  {
    w = 1;
    return q;
  }
  double qp = q;
  for (int k = 2; k < power; ++k)
    qp *= q;
  w = power * qp;
  return qp * q;
}

// Tets: the sum of (inverse mean ratio)^power over a node's star with the node at offset y
// from its gathered position (power 1 optimises the average, larger powers weigh the worst
// cell more, an approximation of max-min); the bound as in node_objective.
inline double star_objective(
  const std::vector<StarTet>& star, const V3& y, V3* grad, double bound, int power)
{
  double f = 0;
  double g[3] = { 0, 0, 0 };
  const double yy = y[0] * y[0] + y[1] * y[1] + y[2] * y[2];
  for (const StarTet& st : star)
  {
    double d, d23, q;
    if (!star_term(st, y, yy, d, d23, q))
      return kInf;
    // dq/dy = 2 (h + rr y) / (3 d^(2/3)) - (2/3) q g / d.
    double gt[3] = { 0, 0, 0 };
    if (grad)
    {
      const double s1 = 2.0 / (3.0 * d23), s2 = 2.0 / 3.0 * q / d;
      for (int a = 0; a < 3; ++a)
        gt[a] = s1 * (st.h[a] + st.rr * y[size_t(a)]) - s2 * st.g[a];
    }
    double w;
    f += powered(q, power, w);
    if (grad)
      for (int a = 0; a < 3; ++a)
        g[a] += w * gt[a];
    else if (f >= bound)
      return kInf;
  }
  if (grad)
    *grad = { g[0], g[1], g[2] };
  return f;
}

// The star objective, its gradient and its Hessian at offset y (power as in star_objective;
// +inf when a tet is not positive). Per tet, with u = h + rr y, s1 = 2 / (3 d^(2/3)):
//   grad q = s1 u - (2/3) (q / d) g,
//   hess q = s1 rr I - (2 s1 / (3 d)) (u g^T + g u^T) + (10 q / (9 d^2)) g g^T,
// and for q^p: p q^(p-1) hess q + p (p-1) q^(p-2) grad q grad q^T. The inverse mean ratio is
// convex in a free corner where the tets are positive (Munson 2007), so the Hessian is
// positive semidefinite there; where its Cholesky factorisation fails the callers take
// gradient steps, and a step is only ever accepted when the objective drops.
inline double star_hessian(
  const std::vector<StarTet>& star, const V3& y, double grad[3], double H[6], int power)
{
  double f = 0;
  for (int a = 0; a < 3; ++a)
    grad[a] = 0;
  for (int k = 0; k < 6; ++k)
    H[k] = 0;
  const double yy = y[0] * y[0] + y[1] * y[1] + y[2] * y[2];
  for (const StarTet& st : star)
  {
    double d, d23, q;
    if (!star_term(st, y, yy, d, d23, q))
      return kInf;
    const double s1 = 2.0 / (3.0 * d23), s2 = 2.0 / 3.0 * q / d;
    double u[3], gq[3];
    for (int a = 0; a < 3; ++a)
    {
      u[a] = st.h[a] + st.rr * y[size_t(a)];
      gq[a] = s1 * u[a] - s2 * st.g[a];
    }
    const double cI = s1 * st.rr, cUG = 2.0 * s1 / (3.0 * d), cGG = 10.0 * q / (9.0 * d * d);
    double w;
    f += powered(q, power, w);
    const double w2 = power == 1 ? 0.0 : (power - 1) * w / q; // power (power-1) q^(power-2)
    static const int ia[6] = { 0, 0, 0, 1, 1, 2 }, ib[6] = { 0, 1, 2, 1, 2, 2 };
    for (int k = 0; k < 6; ++k)
    {
      const int a = ia[k], b = ib[k];
      const double hq =
        (a == b ? cI : 0.0) - cUG * (u[a] * st.g[b] + st.g[a] * u[b]) + cGG * st.g[a] * st.g[b];
      H[k] += w * hq + w2 * gq[a] * gq[b];
    }
    for (int a = 0; a < 3; ++a)
      grad[a] += w * gq[a];
  }
  return f;
}

} // namespace metrics
} // namespace biomesh
