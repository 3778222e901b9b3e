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

/** One sample of a ray from a cell's centre: the cell it falls in, relative to the start cell. */
struct RayStep
{
  int dr, dc;     ///< offset of the cell (when exact)
  bool exact;     ///< false: too near a cell edge to tell without the start (x_r, x_c given)
  double x_r, x_c;  ///< the sample's offset from the centre, as the plain loop computes it
};

/** Distance from a cell edge beyond which floor(row + 0.5 + x) == row + floor(0.5 + x) for every
 * row of a grid (the rounding of the sum is far below this for coordinates up to 2^24). */
constexpr double kEdgeMargin = 1e-6;

/**
 * The samples of each ray (s = 1..max_steps at kViewRayStep) as cell offsets, independent of the
 * start cell: the start cell itself and repeats of the previous cell dropped (the loop would
 * skip or re-mark them), samples within kEdgeMargin of a cell edge kept for exact evaluation.
 */
std::vector<std::vector<RayStep>> rayTables(const std::vector<double>& ray_dr, const std::vector<double>& ray_dc,
                                            int max_steps)
{
  std::vector<std::vector<RayStep>> rays(ray_dr.size());
  for (std::size_t j = 0; j < ray_dr.size(); ++j)
  {
    bool have_last = false;
    int last_dr = 0, last_dc = 0;
    for (int s = 1; s <= max_steps; ++s)
    {
      const double d = s * kViewRayStep;
      const double xr = d * ray_dr[j], xc = d * ray_dc[j];
      const double tr = 0.5 + xr, tc = 0.5 + xc;
      const bool exact = std::abs(tr - std::round(tr)) > kEdgeMargin && std::abs(tc - std::round(tc)) > kEdgeMargin;
      if (!exact)
      {
        rays[j].push_back(RayStep{ 0, 0, false, xr, xc });
        have_last = false;
        continue;
      }
      const int dr = static_cast<int>(std::floor(tr)), dc = static_cast<int>(std::floor(tc));
      if ((dr == 0 && dc == 0) || (have_last && dr == last_dr && dc == last_dc))
        continue;
      rays[j].push_back(RayStep{ dr, dc, true, xr, xc });
      have_last = true;
      last_dr = dr;
      last_dc = dc;
    }
  }
  return rays;
}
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
  const std::vector<std::vector<RayStep>> rays = rayTables(ray_dr, ray_dc, max_steps);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
    {
      const std::size_t i = truth.index(r, c);
      if (!cspace.reachableCell(r, c))
        continue;
      out[i] = 1;
      // A line from a reachable cell to a cell outside the reachable set leaves that set for the
      // last time at a boundary cell, which sees the rest of the line: rays from boundary cells
      // only, each stopped when it enters the reachable set again (another boundary cell casts on).
      bool boundary = false;
      for (int k = 0; k < 8 && !boundary; ++k)
      {
        const int rr = r + kDr[k], cc = c + kDc[k];
        boundary = truth.contains(rr, cc) && !cspace.reachableCell(rr, cc) && !solid_grid[truth.index(rr, cc)];
      }
      if (!boundary)
        continue;
      const double r0 = r + 0.5, c0 = c + 0.5;
      for (const std::vector<RayStep>& ray : rays)
        for (const RayStep& step : ray)
        {
          int rr, cc;
          if (step.exact)
          {
            rr = r + step.dr;
            cc = c + step.dc;
          }
          else
          {
            // Near a cell edge the rounding of r0 + x depends on r0: computed as the plain loop
            // computes it.
            rr = static_cast<int>(std::floor(r0 + step.x_r));
            cc = static_cast<int>(std::floor(c0 + step.x_c));
            if (rr == r && cc == c)
              continue;
          }
          if (!truth.contains(rr, cc))
            break;
          const std::size_t k = truth.index(rr, cc);
          if (solid_grid[k] || cspace.reachableCell(rr, cc))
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
