#include "coexplore/trail_set.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace coexplore
{

TrailSet::TrailSet(double spacing) : spacing_(spacing)
{
  if (!(spacing > 0.0) || !std::isfinite(spacing))
    throw std::invalid_argument("trail spacing must be a finite length > 0 (m), got " + std::to_string(spacing));
}

uint64_t TrailSet::squareOf(double x, double y) const
{
  // Clamped like pointToCell's cells: a point this far out is outside every map anyway.
  const double limit = 2147483647.0;
  const auto index = [&](double v) {
    return static_cast<uint32_t>(static_cast<int32_t>(std::max(-limit, std::min(limit, std::floor(v / spacing_)))));
  };
  return (static_cast<uint64_t>(index(x)) << 32) | static_cast<uint64_t>(index(y));
}

bool TrailSet::add(double x, double y)
{
  if (!std::isfinite(x) || !std::isfinite(y))
    return false;
  if (!squares_.insert(squareOf(x, y)).second)
    return false;
  points_.push_back({ x, y });
  return true;
}

void TrailSet::clear()
{
  points_.clear();
  squares_.clear();
}

}  // namespace coexplore
