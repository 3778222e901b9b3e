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
// Lines shorter than this (cells) are tried straight to each nearby reachable cell first.
constexpr double kNearReach = 3.0;
constexpr std::size_t kMaxRays = 720;

struct Offset
{
  int dr, dc;
};

/** True when the sampled line from the centre of (r0, c0) to the centre of (r1, c1) crosses no solid cell. */
bool clearLine(const std::vector<uint8_t>& solid, int width, int r0, int c0, int r1, int c1)
{
  const double dr = r1 - r0, dc = c1 - c0;
  const double len = std::sqrt(dr * dr + dc * dc);
  const int steps = static_cast<int>(std::ceil(len / kViewRayStep));
  for (int s = 1; s < steps; ++s)
  {
    const double t = static_cast<double>(s) / steps;
    const int rr = static_cast<int>(std::floor(r0 + 0.5 + t * dr));
    const int cc = static_cast<int>(std::floor(c0 + 0.5 + t * dc));
    if (solid[static_cast<std::size_t>(rr) * static_cast<std::size_t>(width) + static_cast<std::size_t>(cc)])
      return false;
  }
  return true;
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
  std::vector<uint8_t> solid(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    solid[i] = !isFree(truth.data[i], occupied_threshold);
    solid_grid[i] = solid[i] ? kConfigurationBlocked : 0;
  }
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

  std::vector<Offset> near;
  const int nr = static_cast<int>(std::ceil(radius + kNearReach));
  for (int dr = -nr; dr <= nr; ++dr)
    for (int dc = -nr; dc <= nr; ++dc)
      if (dr * dr + dc * dc <= (radius + kNearReach) * (radius + kNearReach))
        near.push_back(Offset{ dr, dc });
  std::stable_sort(near.begin(), near.end(),
                   [](const Offset& a, const Offset& b) { return a.dr * a.dr + a.dc * a.dc < b.dr * b.dr + b.dc * b.dc; });
  const std::size_t n_rays =
      std::min(kMaxRays, std::max<std::size_t>(16, static_cast<std::size_t>(std::ceil(kTwoPi * range))));
  std::vector<double> ray_dr(n_rays), ray_dc(n_rays);
  for (std::size_t k = 0; k < n_rays; ++k)
  {
    ray_dr[k] = std::sin(kTwoPi * static_cast<double>(k) / static_cast<double>(n_rays));
    ray_dc[k] = std::cos(kTwoPi * static_cast<double>(k) / static_cast<double>(n_rays));
  }
  std::vector<uint8_t> alive(n_rays);
  const int max_steps = static_cast<int>(std::floor(range / kViewRayStep + 1e-9));
  const double near_limit = std::min(range, radius + kNearReach);

  std::size_t count = 0;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
    {
      const std::size_t i = truth.index(r, c);
      if (!candidates[i])
        continue;
      if (out[i])
      {
        ++count;
        continue;
      }
      if (cspace.reachable(i))
      {
        out[i] = 1;
        ++count;
        continue;
      }
      if (solid[i])
        continue;  // a solid candidate is "seen" as a hit only; coverage counts free cells
      bool seen = false;
      // Near a reachable cell (the band along walls the disc's centre cannot enter): a straight line.
      for (const Offset& o : near)
      {
        if (std::sqrt(static_cast<double>(o.dr * o.dr + o.dc * o.dc)) > near_limit)
          break;
        const int rr = r + o.dr, cc = c + o.dc;
        if (!truth.contains(rr, cc) || !cspace.reachable(truth.index(rr, cc)))
          continue;
        if (clearLine(solid, w, r, c, rr, cc))
        {
          seen = true;
          break;
        }
      }
      // Deeper: a fan of rays from the cell; the first one to meet a reachable cell wins, and
      // every cell it crossed is visible from there too.
      if (!seen)
      {
        std::fill(alive.begin(), alive.end(), 1);
        std::size_t n_alive = n_rays;
        const double r0 = r + 0.5, c0 = c + 0.5;
        for (int s = 1; s <= max_steps && n_alive > 0 && !seen; ++s)
        {
          const double d = s * kViewRayStep;
          for (std::size_t j = 0; j < n_rays; ++j)
          {
            if (!alive[j])
              continue;
            const int rr = static_cast<int>(std::floor(r0 + d * ray_dr[j]));
            const int cc = static_cast<int>(std::floor(c0 + d * ray_dc[j]));
            if (!truth.contains(rr, cc) || solid[truth.index(rr, cc)])
            {
              alive[j] = 0;
              --n_alive;
              continue;
            }
            if (cspace.reachable(truth.index(rr, cc)))
            {
              seen = true;
              for (int b = 1; b < s; ++b)
              {
                const int br = static_cast<int>(std::floor(r0 + b * kViewRayStep * ray_dr[j]));
                const int bc = static_cast<int>(std::floor(c0 + b * kViewRayStep * ray_dc[j]));
                out[truth.index(br, bc)] = 1;  // counted when the scan reaches it (if a candidate)
              }
              break;
            }
          }
        }
      }
      if (seen)
      {
        out[i] = 1;
        ++count;
      }
    }
  // Cells marked by a line behind the scan position were counted above only if reached later;
  // recount exactly.
  count = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    out[i] = out[i] && candidates[i];
    count += out[i];
  }
  return count;
}

}  // namespace coexplore
