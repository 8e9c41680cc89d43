#include "cell_metrics.h"

#include <cmath>
#include <vector>

#include "cell_metrics_kernels.h"
#include "parallel.h"

namespace biomesh
{
using namespace metrics;

double tet_mean_ratio(const double p[4][3])
{
  // No threshold: never pruned, the full mean ratio.
  return tet_mean_ratio_above(p, 0.0);
}

double hex_mean_ratio(const double p[8][3])
{
  double s = 0;
  bool inverted = false;
  for (int c = 0; c < 8; ++c)
  {
    const double q = corner_mean_ratio(p, c);
    inverted |= !(q > 0);
    s += std::abs(q);
  }
  return inverted ? -s / 8.0 : s / 8.0;
}

double tet_inverse_mean_ratio_power_hessian(
  const double p[4][3], int which, int power, double grad[3], double hess[6])
{
  std::vector<StarTet> star(1);
  make_star_tet(p, which, star[0]);
  return star_hessian(star, { 0, 0, 0 }, grad, hess, power);
}

double hex_inverse_mean_ratio_and_gradient(const double p[8][3], int which, double grad[3])
{
  return hex_inverse_mean_ratio_grad(p, which, grad);
}

int64_t count_inverted(const VolumeMesh& m)
{
  validate_cells(m);
  const int nv = m.verts_per_cell;
  // In parallel: a count per fixed chunk of cells, summed.
  const int64_t grain = 16384;
  std::vector<int64_t> part(size_t((m.cell_count() + grain - 1) / grain), 0);
  parallel_for(m.cell_count(), grain,
    [&](int64_t b, int64_t e)
    {
      int64_t n = 0;
      for (int64_t c = b; c < e; ++c)
      {
        if (nv == 4)
        {
          const int64_t* v = m.cells.data() + 4 * c;
          n += !(tet_signed_volume(m.points.data() + 3 * v[0], m.points.data() + 3 * v[1],
                   m.points.data() + 3 * v[2], m.points.data() + 3 * v[3]) > 0);
        }
        else
        {
          double p[8][3];
          for (int i = 0; i < 8; ++i)
            for (int a = 0; a < 3; ++a)
              p[i][a] = m.points[size_t(3 * m.cells[size_t(8 * c + i)] + a)];
          bool bad = false;
          for (int k = 0; k < 8; ++k)
            bad |= !(corner_det(p, k) > 0);
          n += bad;
        }
      }
      part[size_t(b / grain)] = n;
    });
  int64_t n = 0;
  for (int64_t x : part)
    n += x;
  return n;
}
} // namespace biomesh
