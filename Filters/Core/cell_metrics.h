#pragma once
// Mean-ratio quality of tets and hexes (Knupp, "Algebraic mesh quality metrics",
// SIAM J. Sci. Comput. 23, 2001) and its derivatives, as mesh improvement optimises them,
// and the count of inverted cells.
#include <cstdint>

#include "volume_mesh.h"

namespace biomesh
{
/// Mean ratio of a tet (Knupp): 3 det(S)^(2/3) / |S|_F^2 with S the Jacobian relative to the
/// regular tet; 1 for a regular tet, 0 when flat, negative when inverted.
double tet_mean_ratio(const double p[4][3]);
/// Mean ratio of a hex: the average of its eight corner mean ratios (relative to a cube);
/// negative when some corner is inverted.
double hex_mean_ratio(const double p[8][3]);
/// The hex's inverse mean ratio (average over the corners of 1 / corner mean ratio; infinite
/// when a corner is inverted) and, added to grad, its analytic gradient with respect to node
/// `which` (0..7).
double hex_inverse_mean_ratio_and_gradient(const double p[8][3], int which, double grad[3]);
/// The tet's inverse mean ratio raised to `power` (what shape optimisation sums), its gradient
/// and its Hessian (upper triangle xx xy xz yy yz zz) with respect to corner `which` (0..3):
/// the derivatives the Newton steps use. +inf when the tet is not positive.
double tet_inverse_mean_ratio_power_hessian(
  const double p[4][3], int which, int power, double grad[3], double hess[6]);
/// Number of cells with a non-positive corner Jacobian (tets: non-positive volume; hexes:
/// any of the eight corner tets). \throw InvalidInputError bad node ids.
int64_t count_inverted(const VolumeMesh& mesh);
} // namespace biomesh
