/**
 * @file grid_traversal.h
 * @brief Exact traversal of the cells a segment crosses (Amanatides & Woo), as the lidar's ray
 * caster (ray_casting.h) walks its beams: the line-of-sight test of viewpoints and of achievable
 * coverage, so both see what the lidar sees.
 */
#ifndef COEXPLORE_GRID_TRAVERSAL_H
#define COEXPLORE_GRID_TRAVERSAL_H

#include <cmath>
#include <limits>

namespace coexplore
{

/**
 * @brief Visits the cells a segment from (@p r0, @p c0) (continuous row/col, cell units) along
 * the unit direction (@p dr, @p dc) crosses, for @p length cells, the start cell first, until
 * @p visit(row, col) returns false. At an exact corner crossing the column steps first.
 */
template <class Visit>
void traverseCells(double r0, double c0, double dr, double dc, double length, Visit&& visit)
{
  const double inf = std::numeric_limits<double>::infinity();
  int r = static_cast<int>(std::floor(r0)), c = static_cast<int>(std::floor(c0));
  const int sr = dr > 0.0 ? 1 : -1, sc = dc > 0.0 ? 1 : -1;
  const double step_r = dr != 0.0 ? 1.0 / std::abs(dr) : inf;
  const double step_c = dc != 0.0 ? 1.0 / std::abs(dc) : inf;
  double next_r = dr != 0.0 ? (sr > 0 ? r + 1 - r0 : r0 - r) * step_r : inf;
  double next_c = dc != 0.0 ? (sc > 0 ? c + 1 - c0 : c0 - c) * step_c : inf;
  if (!visit(r, c))
    return;
  while (true)
  {
    double t;
    if (next_r < next_c)
    {
      t = next_r;
      r += sr;
      next_r += step_r;
    }
    else
    {
      t = next_c;
      c += sc;
      next_c += step_c;
    }
    if (t > length || !visit(r, c))
      return;
  }
}

}  // namespace coexplore

#endif  // COEXPLORE_GRID_TRAVERSAL_H
