#include "coexplore/sight_bound.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace coexplore
{

double sightRaySpacing(double range)
{
  // |centre - p| <= sqrt(1/2); the angular error (half the spacing) times the range uses the rest
  // of one cell, with a 1 % margin so that "within one cell" is strict.
  const double slack = 1.0 - std::sqrt(0.5);
  return range > 0.0 ? 0.99 * 2.0 * slack / range : 2.0 * M_PI;
}

void minimumInSight(const uint8_t* solid, const double* value, int height, int width,
                    const std::vector<uint32_t>& targets, double range, double penetration,
                    std::vector<double>& out)
{
  if (height <= 0 || width <= 0)
    throw std::invalid_argument("grid must not be empty");
  if (!(range >= 0.0) || !std::isfinite(range) || !(penetration >= 0.0) || !std::isfinite(penetration))
    throw std::invalid_argument("range and penetration must be finite numbers >= 0");
  const std::size_t cells = static_cast<std::size_t>(height) * static_cast<std::size_t>(width);
  const double inf = std::numeric_limits<double>::infinity();
  // core solid: the cell and its 8 neighbours solid (off-grid counts as solid)
  std::vector<uint8_t> core(cells, 0);
  auto is_solid = [&](int r, int c) {
    return r < 0 || c < 0 || r >= height || c >= width ||
           solid[static_cast<std::size_t>(r) * static_cast<std::size_t>(width) + static_cast<std::size_t>(c)];
  };
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < width; ++c)
    {
      bool all = true;
      for (int dr = -1; dr <= 1 && all; ++dr)
        for (int dc = -1; dc <= 1 && all; ++dc)
          all = is_solid(r + dr, c + dc);
      core[static_cast<std::size_t>(r) * width + c] = all ? 1 : 0;
    }
  // minimum of value over each 5 x 5 block (separable)
  std::vector<double> rows_min(cells, inf), block(cells, inf);
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < width; ++c)
    {
      double m = inf;
      for (int dc = -2; dc <= 2; ++dc)
        if (c + dc >= 0 && c + dc < width)
          m = std::min(m, value[static_cast<std::size_t>(r) * width + (c + dc)]);
      rows_min[static_cast<std::size_t>(r) * width + c] = m;
    }
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < width; ++c)
    {
      double m = inf;
      for (int dr = -2; dr <= 2; ++dr)
        if (r + dr >= 0 && r + dr < height)
          m = std::min(m, rows_min[static_cast<std::size_t>(r + dr) * width + c]);
      block[static_cast<std::size_t>(r) * width + c] = m;
    }
  const double spacing = sightRaySpacing(range);
  const int n_dirs = std::max(8, static_cast<int>(std::ceil(2.0 * M_PI / spacing)));
  std::vector<double> cos_d(static_cast<std::size_t>(n_dirs)), sin_d(static_cast<std::size_t>(n_dirs));
  for (int k = 0; k < n_dirs; ++k)
  {
    const double a = 2.0 * M_PI * k / n_dirs;
    cos_d[static_cast<std::size_t>(k)] = std::cos(a);
    sin_d[static_cast<std::size_t>(k)] = std::sin(a);
  }
  // a ray is within one cell of every segment up to range; march half a cell beyond it so that
  // a position at the segment's end is within 1.5 cells of a marched point
  const double reach = range + 0.5;
  out.assign(targets.size(), inf);
  for (std::size_t t = 0; t < targets.size(); ++t)
  {
    const std::size_t target = targets[t];
    if (target >= cells)
      throw std::invalid_argument("target cell index out of range");
    const double cx = static_cast<double>(target % static_cast<std::size_t>(width)) + 0.5;
    const double cy = static_cast<double>(target / static_cast<std::size_t>(width)) + 0.5;
    double best = block[target];
    for (int k = 0; k < n_dirs; ++k)
    {
      const double dx = cos_d[static_cast<std::size_t>(k)], dy = sin_d[static_cast<std::size_t>(k)];
      double stop = reach;
      // march by adding the direction (truncating a shifted positive number is floor)
      double x = cx + dx + 4.0, y = cy + dy + 4.0;
      for (double s = 1.0; s <= stop; s += 1.0, x += dx, y += dy)
      {
        int col = static_cast<int>(x) - 4, row = static_cast<int>(y) - 4;
        if (row < -2 || col < -2 || row >= height + 2 || col >= width + 2)
          break;  // no robot stands beyond the grid edge
        // off the grid: the nearest grid cell's block covers the cells within 1.5 cells
        row = std::min(std::max(row, 0), height - 1);
        col = std::min(std::max(col, 0), width - 1);
        const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col);
        if (core[i] && stop > s + penetration)
          stop = s + penetration;
        if (block[i] < best)
          best = block[i];
      }
    }
    out[t] = best;
  }
}

}  // namespace coexplore
