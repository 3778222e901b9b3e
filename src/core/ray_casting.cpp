#include "coexplore/ray_casting.h"

#include <stdexcept>
#include <string>

namespace coexplore
{

void LidarConfig::validate() const
{
  if (beam_count < 1)
    throw std::invalid_argument("lidar beam_count must be >= 1, got " + std::to_string(beam_count));
  if (!(fov >= 0.0 && fov <= 2.0 * M_PI))
    throw std::invalid_argument("lidar fov must be in [0, 2 pi] radians, got " + std::to_string(fov));
  if (!(range_min >= 0.0) || !std::isfinite(range_min))
    throw std::invalid_argument("lidar range_min must be a finite number >= 0, got " + std::to_string(range_min));
  if (!(range_max > range_min) || !std::isfinite(range_max))
    throw std::invalid_argument("lidar range_max must be finite and > range_min, got " + std::to_string(range_max));
}

void beamOffsets(const LidarConfig& config, std::vector<double>& cos_offsets, std::vector<double>& sin_offsets)
{
  const std::size_t n = static_cast<std::size_t>(config.beam_count);
  cos_offsets.resize(n);
  sin_offsets.resize(n);
  const double a0 = config.angleMin(), da = config.angleIncrement();
  for (std::size_t k = 0; k < n; ++k)
  {
    const double a = a0 + static_cast<double>(k) * da;
    cos_offsets[k] = std::cos(a);
    sin_offsets[k] = std::sin(a);
  }
}

RayCaster::RayCaster(const GridView& world, const GridGeometry& geometry, int occupied_threshold)
  : height_(world.height), width_(world.width), geometry_(geometry)
{
  geometry.validate();
  mask_.assign(static_cast<std::size_t>(height_ + 2) * static_cast<std::size_t>(width_ + 2), kOutside);
  for (int r = 0; r < height_; ++r)
    for (int c = 0; c < width_; ++c)
      mask_[paddedIndex(r, c)] = isFree(world.at(r, c), occupied_threshold) ? kOpen : kSolid;
}

double RayCaster::castCells(double cx, double cy, double dx, double dy, double max_cells) const
{
  // GridRay's traversal with a linear index into the padded mask: no bounds checks per step.
  // The arithmetic (t_max += t_delta, ties to x) is GridRay's exactly, so ScanIntegrator, which
  // uses GridRay, walks the very same cells.
  const GridRay ray(cx, cy, dx, dy);
  const int r0 = ray.row(), c0 = ray.col();
  if (r0 < 0 || c0 < 0 || r0 >= height_ || c0 >= width_)
    return max_cells;  // a sensor outside the grid sees nothing
  std::ptrdiff_t index = static_cast<std::ptrdiff_t>(paddedIndex(r0, c0));
  if (mask_[static_cast<std::size_t>(index)] == kSolid)
    return 0.0;
  const std::ptrdiff_t step_x = ray.stepCol();
  const std::ptrdiff_t step_y = static_cast<std::ptrdiff_t>(ray.stepRow()) * (width_ + 2);
  double t_max_x = ray.tMaxX(), t_max_y = ray.tMaxY();
  const double t_delta_x = ray.tDeltaX(), t_delta_y = ray.tDeltaY();
  const uint8_t* mask = mask_.data();
  while (true)
  {
    double t;
    if (t_max_x <= t_max_y)
    {
      t = t_max_x;
      t_max_x += t_delta_x;
      index += step_x;
    }
    else
    {
      t = t_max_y;
      t_max_y += t_delta_y;
      index += step_y;
    }
    if (t > max_cells)
      return max_cells;
    const uint8_t v = mask[index];
    if (v != kOpen)
      return v == kSolid ? t : max_cells;  // kOutside: the ray left the (convex) grid
  }
}

double RayCaster::castBeam(double x, double y, double angle, double max_range) const
{
  const double res = geometry_.resolution;
  const double max_cells = max_range / res;
  const double t = castCells(geometry_.toCellX(x), geometry_.toCellY(y), std::cos(angle), std::sin(angle), max_cells);
  return t >= max_cells ? max_range : t * res;
}

void RayCaster::cacheDirections(const LidarConfig& config)
{
  if (have_cache_ && cached_config_.beam_count == config.beam_count && cached_config_.fov == config.fov)
    return;
  config.validate();
  beamOffsets(config, cos_offsets_, sin_offsets_);
  cached_config_ = config;
  have_cache_ = true;
}

void RayCaster::scan(double x, double y, double yaw, const LidarConfig& config, std::vector<double>& ranges)
{
  scanImpl(x, y, yaw, config, ranges);
}

void RayCaster::scan(double x, double y, double yaw, const LidarConfig& config, std::vector<float>& ranges)
{
  scanImpl(x, y, yaw, config, ranges);
}

template <typename T>
void RayCaster::scanImpl(double x, double y, double yaw, const LidarConfig& config, std::vector<T>& ranges)
{
  cacheDirections(config);
  const std::size_t n = static_cast<std::size_t>(config.beam_count);
  ranges.resize(n);
  const double res = geometry_.resolution;
  const double cx = geometry_.toCellX(x), cy = geometry_.toCellY(y);
  const double max_cells = config.range_max / res;
  const double cyaw = std::cos(yaw), syaw = std::sin(yaw);
  for (std::size_t k = 0; k < n; ++k)
  {
    double dx, dy;
    beamDirection(cyaw, syaw, cos_offsets_[k], sin_offsets_[k], dx, dy);
    const double t = castCells(cx, cy, dx, dy, max_cells);
    ranges[k] = t >= max_cells ? static_cast<T>(config.range_max) : hitRange<T>(t, res, config.range_max);
  }
}

}  // namespace coexplore
