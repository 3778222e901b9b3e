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
  : height_(world.height), width_(world.width), geometry_(geometry), solid_(world.size())
{
  if (!(geometry.resolution > 0.0) || !std::isfinite(geometry.resolution))
    throw std::invalid_argument("resolution must be a positive number of metres per cell, got " +
                                std::to_string(geometry.resolution));
  const std::size_t n = world.size();
  for (std::size_t i = 0; i < n; ++i)
    solid_[i] = isFree(world.data[i], occupied_threshold) ? 0 : 1;
}

double RayCaster::castCells(double cx, double cy, double dx, double dy, double max_cells) const
{
  GridRay ray(cx, cy, dx, dy);
  if (solid(ray.row(), ray.col()))
    return 0.0;
  while (true)
  {
    ray.advance();
    if (ray.entry() > max_cells)
      return max_cells;
    const int r = ray.row(), c = ray.col();
    if (r < 0 || c < 0 || r >= height_ || c >= width_)
      return max_cells;  // the grid is convex: a ray that left it never comes back
    if (solid_[static_cast<std::size_t>(r) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(c)])
      return ray.entry();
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
