#include "coexplore/ray_casting.h"

#include <algorithm>
#include <stdexcept>

#include "coexplore/bodies.h"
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

RayCaster::RayCaster(const GridView& world, const GridGeometry& geometry, int occupied_threshold,
                     bool edge_is_wall)
  : height_(world.height), width_(world.width), geometry_(geometry), edge_is_wall_(edge_is_wall)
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
      // kOutside: the ray left the (convex) grid, through a wall only if the edge is one.
      return v == kSolid || edge_is_wall_ ? t : max_cells;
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
  scanImpl(x, y, yaw, config, ranges, nullptr, -1, nullptr);
}

void RayCaster::scan(double x, double y, double yaw, const LidarConfig& config, std::vector<float>& ranges)
{
  scanImpl(x, y, yaw, config, ranges, nullptr, -1, nullptr);
}

void RayCaster::scan(double x, double y, double yaw, const LidarConfig& config, std::vector<double>& ranges,
                     const DiscBodies* bodies, int exclude, std::vector<int32_t>* returned_by)
{
  scanImpl(x, y, yaw, config, ranges, bodies, exclude, returned_by);
}

void RayCaster::scan(double x, double y, double yaw, const LidarConfig& config, std::vector<float>& ranges,
                     const DiscBodies* bodies, int exclude, std::vector<int32_t>* returned_by)
{
  scanImpl(x, y, yaw, config, ranges, bodies, exclude, returned_by);
}

void RayCaster::castBodies(double cx, double cy, double yaw, const LidarConfig& config, double max_cells,
                           const DiscBodies& bodies, int exclude)
{
  const std::size_t n = static_cast<std::size_t>(config.beam_count);
  limits_.assign(n, max_cells);
  limit_bodies_.assign(n, -1);
  const double res = geometry_.resolution;
  const double a0 = config.angleMin(), inc = config.angleIncrement();
  const double cyaw = std::cos(yaw), syaw = std::sin(yaw);
  const long last = static_cast<long>(n) - 1;
  for (std::size_t j = 0; j < bodies.size(); ++j)
  {
    const int body = static_cast<int>(j);
    if (body == exclude)
      continue;
    const double bx = geometry_.toCellX(bodies.x(body)), by = geometry_.toCellY(bodies.y(body));
    const double radius = bodies.radius(body) / res;
    const double ox = bx - cx, oy = by - cy;
    const double d = std::hypot(ox, oy);
    if (d - radius > max_cells || !(radius > 0.0))
      continue;  // out of range (a disc of radius 0 is never hit)
    // The exact entry into this disc along beams k0..k1, kept where it is the nearest so far.
    const auto hitBeams = [&](long k0, long k1) {
      for (long k = k0; k <= k1; ++k)
      {
        const std::size_t b = static_cast<std::size_t>(k);
        double dx, dy;
        beamDirection(cyaw, syaw, cos_offsets_[b], sin_offsets_[b], dx, dy);
        const double entry = rayDiscEntry(cx, cy, dx, dy, bx, by, radius);
        if (entry < limits_[b])
        {
          limits_[b] = entry;
          limit_bodies_[b] = body;
        }
      }
    };
    // Beams whose offset lies in the disc's angular sector [bearing - half, bearing + half], with
    // one beam of margin on each side against rounding; hitBeams' exact test decides.
    if (d > radius && inc > 0.0)
    {
      const double half = std::asin(std::min(1.0, radius / d));
      double lo = std::atan2(oy, ox) - yaw - half - a0;
      lo = std::fmod(lo, 2.0 * M_PI);
      if (lo < 0.0)
        lo += 2.0 * M_PI;
      // The sector starts at lo (in [0, 2 pi)) past the first beam; it may also wrap to lo - 2 pi.
      for (const double start : { lo, lo - 2.0 * M_PI })
      {
        const double first = std::ceil(start / inc) - 1.0, end = std::floor((start + 2.0 * half) / inc) + 1.0;
        if (end < 0.0 || first > static_cast<double>(last))
          continue;
        hitBeams(std::max(0L, static_cast<long>(first)), std::min(last, static_cast<long>(end)));
      }
    }
    else
      hitBeams(0, last);  // the sensor inside or on a disc, or a single beam: every beam
  }
}

template <typename T>
void RayCaster::scanImpl(double x, double y, double yaw, const LidarConfig& config, std::vector<T>& ranges,
                         const DiscBodies* bodies, int exclude, std::vector<int32_t>* returned_by)
{
  cacheDirections(config);
  const std::size_t n = static_cast<std::size_t>(config.beam_count);
  ranges.resize(n);
  if (returned_by)
    returned_by->assign(n, -1);
  const double res = geometry_.resolution;
  const double cx = geometry_.toCellX(x), cy = geometry_.toCellY(y);
  const double max_cells = config.range_max / res;
  const double cyaw = std::cos(yaw), syaw = std::sin(yaw);
  const bool with_bodies = bodies != nullptr && bodies->size() > 0;
  if (with_bodies)
    castBodies(cx, cy, yaw, config, max_cells, *bodies, exclude);
  for (std::size_t k = 0; k < n; ++k)
  {
    double dx, dy;
    beamDirection(cyaw, syaw, cos_offsets_[k], sin_offsets_[k], dx, dy);
    // A disc hit shortens the grid traversal: the grid is cast only up to it.
    const double t = castCells(cx, cy, dx, dy, with_bodies ? limits_[k] : max_cells);
    ranges[k] = t >= max_cells ? static_cast<T>(config.range_max) : hitRange<T>(t, res, config.range_max);
    // No grid cell before the disc entry: the disc returned the beam.
    if (returned_by && with_bodies && limits_[k] < max_cells && t >= limits_[k])
      (*returned_by)[k] = limit_bodies_[k];
  }
}

}  // namespace coexplore
