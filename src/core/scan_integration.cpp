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

template <typename Visit>
void ScanIntegrator::forEachDiscCell(const MutableGridView& map, double x, double y, double radius, Visit&& visit) const
{
  const double cx = geometry_.toCellX(x), cy = geometry_.toCellY(y);
  const double rc = radius / geometry_.resolution;
  const int r0 = static_cast<int>(std::floor(cy - rc)), r1 = static_cast<int>(std::floor(cy + rc));
  const int c0 = static_cast<int>(std::floor(cx - rc)), c1 = static_cast<int>(std::floor(cx + rc));
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c)
    {
      if (!map.contains(r, c))
        continue;
      const double ddx = c + 0.5 - cx, ddy = r + 0.5 - cy;
      if (ddx * ddx + ddy * ddy > rc * rc)
        continue;
      visit(r, c);
    }
}

template <typename T, typename Free, typename Hit>
void ScanIntegrator::traceScan(int height, int width, double x, double y, double yaw, const T* ranges,
                               std::size_t range_count, double tolerance, const uint8_t* unmapped, Free&& free,
                               Hit&& hit) const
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
  auto contains = [height, width](int row, int col) { return row >= 0 && col >= 0 && row < height && col < width; };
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
      while (ray.entry() < max_cells && contains(ray.row(), ray.col()))
      {
        free(ray.row(), ray.col());
        ray.advance();
      }
      continue;
    }
    const double end = static_cast<double>(r) / res + tolerance;
    const bool mapped = unmapped == nullptr || unmapped[k] == 0;
    while (contains(ray.row(), ray.col()))
    {
      if (ray.exit() > end)
      {
        if (mapped)
          hit(ray.row(), ray.col());
        break;
      }
      free(ray.row(), ray.col());
      ray.advance();
    }
  }
}

template <typename T>
std::size_t ScanIntegrator::integrateImpl(MutableGridView map, double x, double y, double yaw, const T* ranges,
                                          std::size_t range_count, std::vector<uint32_t>* changed_cells,
                                          double tolerance)
{
  std::size_t changed = 0;
  const std::size_t w = static_cast<std::size_t>(map.width);
  auto set = [&](int8_t& v, int8_t value, int row, int col) {
    v = value;
    ++changed;
    if (changed_cells)
      changed_cells->push_back(static_cast<uint32_t>(static_cast<std::size_t>(row) * w + static_cast<std::size_t>(col)));
  };
  traceScan(
      map.height, map.width, x, y, yaw, ranges, range_count, tolerance, nullptr,
      [&](int row, int col) {
        int8_t& v = map.at(row, col);
        if (v < 0)
          set(v, kMapFree, row, col);
      },
      [&](int row, int col) {
        int8_t& v = map.at(row, col);
        if (v != kMapOccupied)
          set(v, kMapOccupied, row, col);
      });
  return changed;
}

std::size_t ScanIntegrator::integrateLogOdds(LogOddsGridView log_odds, MutableGridView map, const LogOddsModel& model,
                                             double x, double y, double yaw, const double* ranges,
                                             std::size_t range_count, std::vector<CellChange>* changes,
                                             const uint8_t* unmapped)
{
  return integrateLogOddsImpl(log_odds, map, model, x, y, yaw, ranges, range_count, changes, kDoubleHitTolerance,
                              unmapped);
}

std::size_t ScanIntegrator::integrateLogOdds(LogOddsGridView log_odds, MutableGridView map, const LogOddsModel& model,
                                             double x, double y, double yaw, const float* ranges,
                                             std::size_t range_count, std::vector<CellChange>* changes,
                                             const uint8_t* unmapped)
{
  return integrateLogOddsImpl(log_odds, map, model, x, y, yaw, ranges, range_count, changes, kFloatHitTolerance,
                              unmapped);
}

namespace
{
constexpr uint8_t kMarkCrossed = 1;
constexpr uint8_t kMarkHit = 2;

void checkSameShape(const LogOddsGridView& log_odds, const MutableGridView& map)
{
  if (log_odds.height != map.height || log_odds.width != map.width)
    throw std::invalid_argument("log-odds grid of shape " + std::to_string(log_odds.height) + "x" +
                                std::to_string(log_odds.width) + " does not match the map's " +
                                std::to_string(map.height) + "x" + std::to_string(map.width));
}
}  // namespace

template <typename T>
std::size_t ScanIntegrator::integrateLogOddsImpl(LogOddsGridView log_odds, MutableGridView map,
                                                 const LogOddsModel& model, double x, double y, double yaw,
                                                 const T* ranges, std::size_t range_count,
                                                 std::vector<CellChange>* changes, double tolerance,
                                                 const uint8_t* unmapped)
{
  checkSameShape(log_odds, map);
  const std::size_t w = static_cast<std::size_t>(map.width);
  const std::size_t n = static_cast<std::size_t>(map.height) * w;
  if (marks_.size() != n)
    marks_.assign(n, 0);
  touched_.clear();
  // Collect first: a cell crossed by many beams (near the robot) is updated once per scan.
  traceScan(
      map.height, map.width, x, y, yaw, ranges, range_count, tolerance, unmapped,
      [&](int row, int col) {
        const std::size_t i = static_cast<std::size_t>(row) * w + static_cast<std::size_t>(col);
        if (marks_[i] == 0)
        {
          marks_[i] = kMarkCrossed;
          touched_.push_back(static_cast<uint32_t>(i));
        }
      },
      [&](int row, int col) {
        const std::size_t i = static_cast<std::size_t>(row) * w + static_cast<std::size_t>(col);
        if (marks_[i] == 0)
          touched_.push_back(static_cast<uint32_t>(i));
        marks_[i] = kMarkHit;
      });
  std::size_t changed = 0;
  for (uint32_t i : touched_)
  {
    int16_t& l = log_odds.data[i];
    l = model.add(l, marks_[i] == kMarkHit ? model.hit : model.miss);
    marks_[i] = 0;
    const int8_t value = model.classify(l);
    int8_t& v = map.data[i];
    if (v != value)
    {
      if (changes)
        changes->push_back(CellChange{ i, v, value });
      v = value;
      ++changed;
    }
  }
  return changed;
}

std::size_t ScanIntegrator::clearDiscLogOdds(LogOddsGridView log_odds, MutableGridView map, const LogOddsModel& model,
                                             double x, double y, double radius, std::vector<CellChange>* changes) const
{
  checkSameShape(log_odds, map);
  const int8_t value = model.classify(model.min);
  std::size_t changed = 0;
  forEachDiscCell(map, x, y, radius, [&](int r, int c) {
    const std::size_t i = static_cast<std::size_t>(r) * static_cast<std::size_t>(map.width) + static_cast<std::size_t>(c);
    log_odds.data[i] = static_cast<int16_t>(model.min);
    int8_t& v = map.data[i];
    if (v != value)
    {
      if (changes)
        changes->push_back(CellChange{ static_cast<uint32_t>(i), v, value });
      v = value;
      ++changed;
    }
  });
  return changed;
}

void LogOddsModel::validate() const
{
  auto fail = [](const std::string& what) { throw std::invalid_argument("log-odds model: " + what); };
  const int limit = 32767;
  if (hit <= 0 || hit > limit)
    fail("hit must be > 0, got " + std::to_string(hit));
  if (miss >= 0 || miss < -limit)
    fail("miss must be < 0, got " + std::to_string(miss));
  if (free_threshold >= 0)
    fail("free_threshold must be < 0 (a cell never seen, at 0, is unknown), got " + std::to_string(free_threshold));
  if (occupied_threshold <= 0)
    fail("occupied_threshold must be > 0 (a cell never seen, at 0, is unknown), got " +
         std::to_string(occupied_threshold));
  if (min > free_threshold || min < -limit)
    fail("min must lie in [-32767, free_threshold] (else no cell is ever free), got " + std::to_string(min));
  if (max < occupied_threshold || max > limit)
    fail("max must lie in [occupied_threshold, 32767] (else no cell is ever occupied), got " + std::to_string(max));
}

std::size_t ScanIntegrator::markDiscFree(MutableGridView map, double x, double y, double radius,
                                         std::vector<uint32_t>* changed_cells) const
{
  std::size_t changed = 0;
  forEachDiscCell(map, x, y, radius, [&](int r, int c) {
    int8_t& v = map.at(r, c);
    if (v < 0)
    {
      v = kMapFree;
      ++changed;
      if (changed_cells)
        changed_cells->push_back(static_cast<uint32_t>(static_cast<std::size_t>(r) * static_cast<std::size_t>(map.width) +
                                                       static_cast<std::size_t>(c)));
    }
  });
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
