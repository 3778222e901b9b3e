#include "coexplore/scan_integration.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace coexplore
{

ScanIntegrator::ScanIntegrator(const GridGeometry& geometry, const LidarConfig& config)
  : geometry_(geometry), config_(config)
{
  geometry.validate();
  config_.validate();
  beamOffsets(config_, cos_offsets_, sin_offsets_);
}

std::size_t ScanIntegrator::integrate(MutableGridView map, double x, double y, double yaw, const double* ranges,
                                      std::size_t range_count, std::vector<uint32_t>* changed_cells)
{
  return integrateImpl(map, x, y, yaw, ranges, range_count, changed_cells, kDoubleHitTolerance);
}

std::size_t ScanIntegrator::integrate(MutableGridView map, double x, double y, double yaw, const float* ranges,
                                      std::size_t range_count, std::vector<uint32_t>* changed_cells)
{
  return integrateImpl(map, x, y, yaw, ranges, range_count, changed_cells, kFloatHitTolerance);
}

template <typename T>
std::size_t ScanIntegrator::integrateImpl(MutableGridView map, double x, double y, double yaw, const T* ranges,
                                          std::size_t range_count, std::vector<uint32_t>* changed_cells,
                                          double tolerance)
{
  if (range_count != cos_offsets_.size())
    throw std::invalid_argument("scan has " + std::to_string(range_count) + " ranges, the lidar has " +
                                std::to_string(cos_offsets_.size()) + " beams");
  const double res = geometry_.resolution;
  const double cx = geometry_.toCellX(x), cy = geometry_.toCellY(y);
  const double cyaw = std::cos(yaw), syaw = std::sin(yaw);
  const T range_min = static_cast<T>(config_.range_min);
  const T range_max = static_cast<T>(config_.range_max);
  const double max_cells = config_.range_max / res;
  std::size_t changed = 0;
  const std::size_t w = static_cast<std::size_t>(map.width);
  auto set = [&](int8_t& v, int8_t value, int row, int col) {
    v = value;
    ++changed;
    if (changed_cells)
      changed_cells->push_back(static_cast<uint32_t>(static_cast<std::size_t>(row) * w + static_cast<std::size_t>(col)));
  };
  for (std::size_t k = 0; k < range_count; ++k)
  {
    const T r = ranges[k];
    if (std::isnan(r) || r < range_min)
      continue;
    double dx, dy;
    beamDirection(cyaw, syaw, cos_offsets_[k], sin_offsets_[k], dx, dy);
    GridRay ray(cx, cy, dx, dy);
    if (r >= range_max)
    {
      while (ray.entry() < max_cells && map.contains(ray.row(), ray.col()))
      {
        int8_t& v = map.at(ray.row(), ray.col());
        if (v < 0)
          set(v, kMapFree, ray.row(), ray.col());
        ray.advance();
      }
      continue;
    }
    const double end = static_cast<double>(r) / res + tolerance;
    while (map.contains(ray.row(), ray.col()))
    {
      int8_t& v = map.at(ray.row(), ray.col());
      if (ray.exit() > end)
      {
        if (v != kMapOccupied)
          set(v, kMapOccupied, ray.row(), ray.col());
        break;
      }
      if (v < 0)
        set(v, kMapFree, ray.row(), ray.col());
      ray.advance();
    }
  }
  return changed;
}

std::size_t ScanIntegrator::markDiscFree(MutableGridView map, double x, double y, double radius,
                                         std::vector<uint32_t>* changed_cells) const
{
  const double cx = geometry_.toCellX(x), cy = geometry_.toCellY(y);
  const double rc = radius / geometry_.resolution;
  const int r0 = static_cast<int>(std::floor(cy - rc)), r1 = static_cast<int>(std::floor(cy + rc));
  const int c0 = static_cast<int>(std::floor(cx - rc)), c1 = static_cast<int>(std::floor(cx + rc));
  std::size_t changed = 0;
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c)
    {
      if (!map.contains(r, c))
        continue;
      const double ddx = c + 0.5 - cx, ddy = r + 0.5 - cy;
      if (ddx * ddx + ddy * ddy > rc * rc)
        continue;
      int8_t& v = map.at(r, c);
      if (v < 0)
      {
        v = kMapFree;
        ++changed;
        if (changed_cells)
          changed_cells->push_back(static_cast<uint32_t>(static_cast<std::size_t>(r) * static_cast<std::size_t>(map.width) +
                                                         static_cast<std::size_t>(c)));
      }
    }
  return changed;
}

std::size_t mergeCells(const int8_t* source, MutableGridView merged, const std::vector<uint32_t>& cells,
                       std::vector<uint32_t>* newly_occupied)
{
  std::size_t changed = 0;
  for (uint32_t i : cells)
  {
    const int8_t v = source[i];
    int8_t& m = merged.data[i];
    if (v > m)
    {
      if (newly_occupied && v >= kMapOccupied && m < kMapOccupied)
        newly_occupied->push_back(i);
      m = v;
      ++changed;
    }
  }
  return changed;
}

}  // namespace coexplore
