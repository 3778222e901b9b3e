#include "coexplore/achievable.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "coexplore/configuration_space.h"

namespace coexplore
{

namespace
{
constexpr double kTwoPi = 6.283185307179586;
constexpr std::size_t kMaxRays = 720;
constexpr int kDr[8] = { -1, 1, 0, 0, -1, -1, 1, 1 };
constexpr int kDc[8] = { 0, 0, -1, 1, -1, 1, -1, 1 };
}  // namespace

std::size_t visibleFromReachable(const GridView& truth, const std::vector<Cell>& starts, double radius, double range,
                                 const std::vector<uint8_t>& candidates, std::vector<uint8_t>& out,
                                 int occupied_threshold)
{
  if (candidates.size() != truth.size())
    throw std::invalid_argument("candidates must have one entry per grid cell");
  if (!(range >= 0.0) || !std::isfinite(range))
    throw std::invalid_argument("range must be a finite number of cells >= 0");
  const std::size_t n = truth.size();
  const int h = truth.height, w = truth.width;
  // Solid cells: occupied and unknown (the world's convention); the configuration space is built
  // on the same, so unknown cells inflate like walls.
  std::vector<int8_t> solid_grid(n);
  for (std::size_t i = 0; i < n; ++i)
    solid_grid[i] = isFree(truth.data[i], occupied_threshold) ? 0 : kConfigurationBlocked;
  const GridView sg(solid_grid.data(), h, w);
  ConfigurationSpace cspace(occupied_threshold);
  cspace.build(sg, radius);
  std::vector<Cell> seeds;
  for (const Cell& s : starts)
  {
    Cell c;
    if (cspace.seed(s, c))
      seeds.push_back(c);
  }
  cspace.flood(seeds);
  out.assign(n, 0);

  const std::size_t n_rays =
      std::min(kMaxRays, std::max<std::size_t>(16, static_cast<std::size_t>(std::ceil(kTwoPi * range))));
  std::vector<double> ray_dr(n_rays), ray_dc(n_rays);
  for (std::size_t k = 0; k < n_rays; ++k)
  {
    ray_dr[k] = std::sin(kTwoPi * static_cast<double>(k) / static_cast<double>(n_rays));
    ray_dc[k] = std::cos(kTwoPi * static_cast<double>(k) / static_cast<double>(n_rays));
  }
  const int max_steps = static_cast<int>(std::floor(range / kViewRayStep + 1e-9));
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
    {
      const std::size_t i = truth.index(r, c);
      if (!cspace.reachable(i))
        continue;
      out[i] = 1;
      // A line from a reachable cell to a cell outside the reachable set leaves that set for the
      // last time at a boundary cell, which sees the rest of the line: rays from boundary cells
      // only, each stopped when it enters the reachable set again (another boundary cell casts on).
      bool boundary = false;
      for (int k = 0; k < 8 && !boundary; ++k)
      {
        const int rr = r + kDr[k], cc = c + kDc[k];
        boundary = truth.contains(rr, cc) && !cspace.reachable(truth.index(rr, cc)) && !solid_grid[truth.index(rr, cc)];
      }
      if (!boundary)
        continue;
      const double r0 = r + 0.5, c0 = c + 0.5;
      for (std::size_t j = 0; j < n_rays; ++j)
        for (int s = 1; s <= max_steps; ++s)
        {
          const double d = s * kViewRayStep;
          const int rr = static_cast<int>(std::floor(r0 + d * ray_dr[j]));
          const int cc = static_cast<int>(std::floor(c0 + d * ray_dc[j]));
          if (rr == r && cc == c)
            continue;
          if (!truth.contains(rr, cc))
            break;
          const std::size_t k = truth.index(rr, cc);
          if (solid_grid[k] || cspace.reachable(k))
            break;
          out[k] = 1;
        }
    }
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    out[i] = out[i] && candidates[i];
    count += out[i];
  }
  return count;
}

}  // namespace coexplore
