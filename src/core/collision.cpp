#include "coexplore/collision.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace coexplore
{

FootprintChecker::FootprintChecker(const GridView& world, const GridGeometry& geometry, int occupied_threshold)
  : height_(world.height), width_(world.width), geometry_(geometry), solid_(world.size())
{
  geometry.validate();
  const std::size_t n = world.size();
  for (std::size_t i = 0; i < n; ++i)
    solid_[i] = isFree(world.data[i], occupied_threshold) ? 0 : 1;
}

bool FootprintChecker::collides(double x, double y, double radius) const
{
  const double cx = geometry_.toCellX(x), cy = geometry_.toCellY(y);
  if (!std::isfinite(cx) || !std::isfinite(cy))
    return true;
  if (!(radius > 0.0))
    return solid(static_cast<int>(std::floor(cy)), static_cast<int>(std::floor(cx)));
  const double rc = radius / geometry_.resolution;
  const double rc2 = rc * rc;
  const int r0 = static_cast<int>(std::floor(cy - rc)), r1 = static_cast<int>(std::floor(cy + rc));
  const int c0 = static_cast<int>(std::floor(cx - rc)), c1 = static_cast<int>(std::floor(cx + rc));
  for (int r = r0; r <= r1; ++r)
  {
    // Distance from the centre to the row band [r, r + 1].
    const double dy = std::max({ r - cy, 0.0, cy - (r + 1) });
    if (dy * dy >= rc2)
      continue;
    for (int c = c0; c <= c1; ++c)
    {
      if (!solid(r, c))
        continue;
      const double dx = std::max({ c - cx, 0.0, cx - (c + 1) });
      if (dx * dx + dy * dy < rc2)
        return true;
    }
  }
  return false;
}

}  // namespace coexplore
