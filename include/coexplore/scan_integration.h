/**
 * @file scan_integration.h
 * @brief Mapping with known poses (the simulator's SLAM stand-in): integrates lidar scans into
 * an occupancy grid, free along each beam and occupied at its hit.
 *
 * Updates are monotone: unknown -> free -> occupied, never back. Free marks only turn unknown
 * cells free; a hit makes its cell occupied whatever it held. So a wall once seen stays closed
 * under range noise, and integrating several robots' scans into one grid gives exactly the
 * cell-wise maximum of their separate maps (the map merge), in any order.
 */
#ifndef COEXPLORE_SCAN_INTEGRATION_H
#define COEXPLORE_SCAN_INTEGRATION_H

#include <cstddef>
#include <cstdint>
#include <vector>

#include "coexplore/grid.h"
#include "coexplore/ray_casting.h"

namespace coexplore
{

/** @brief Map value written for cells a beam crosses. */
constexpr int8_t kMapFree = 0;
/** @brief Map value written for the cell a beam ends in. */
constexpr int8_t kMapOccupied = 100;

/** @brief Non-owning writable view of a row-major occupancy grid. */
struct MutableGridView
{
  int8_t* data = nullptr;
  int height = 0;
  int width = 0;

  bool contains(int row, int col) const { return row >= 0 && col >= 0 && row < height && col < width; }
  int8_t& at(int row, int col)
  {
    return data[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col)];
  }
};

/**
 * @brief Integrates scans into occupancy grids of one geometry.
 *
 * Beam k of a scan is traced with GridRay exactly as RayCaster cast it. A reading r:
 * - NaN or r < range_min: invalid, ignored;
 * - r >= range_max (also +inf): no return, the cells the beam enters before range_max turn free;
 * - otherwise a hit: the cells the beam leaves before r turn free and the cell it is in just
 *   after r becomes occupied. Cells outside the grid are skipped (the beam stops there).
 */
class ScanIntegrator
{
public:
  ScanIntegrator(const GridGeometry& geometry, const LidarConfig& config);

  /**
   * @brief Integrates one scan taken at (x, y, yaw) in the map frame.
   * @param ranges config.beam_count readings in metres
   * @param changed when given, the flat index of every cell whose value changed is appended
   * @return the number of cells whose value changed
   */
  std::size_t integrate(MutableGridView map, double x, double y, double yaw, const double* ranges,
                        std::size_t range_count, std::vector<uint32_t>* changed = nullptr);
  /** @brief Same with float ranges (sensor_msgs/LaserScan); see kFloatHitTolerance. */
  std::size_t integrate(MutableGridView map, double x, double y, double yaw, const float* ranges,
                        std::size_t range_count, std::vector<uint32_t>* changed = nullptr);

  /**
   * @brief Marks unknown cells whose centres lie within @p radius metres of (x, y) free: the robot
   * stands there, so its footprint is free whatever the lidar saw. Returns the number changed
   * (appending their flat indices to @p changed when given).
   */
  std::size_t markDiscFree(MutableGridView map, double x, double y, double radius,
                           std::vector<uint32_t>* changed = nullptr) const;

  const LidarConfig& config() const { return config_; }
  const GridGeometry& geometry() const { return geometry_; }

private:
  template <typename T>
  std::size_t integrateImpl(MutableGridView map, double x, double y, double yaw, const T* ranges,
                            std::size_t range_count, std::vector<uint32_t>* changed, double tolerance);

  GridGeometry geometry_;
  LidarConfig config_;
  std::vector<double> cos_offsets_, sin_offsets_;
};

/**
 * @brief Incremental map merge: raises each listed cell of @p merged to the cell-wise maximum of
 * itself and @p source (unknown < free < occupied), the same as numpy.maximum on those cells.
 * @param cells flat indices (e.g. the cells an integration changed in @p source)
 * @param newly_occupied when given, cells that became occupied in @p merged are appended
 * @return the number of cells of @p merged that changed
 */
std::size_t mergeCells(const int8_t* source, MutableGridView merged, const std::vector<uint32_t>& cells,
                       std::vector<uint32_t>* newly_occupied = nullptr);

/**
 * @brief Tolerance (cells) for locating a hit cell: the hit cell is the first cell the beam
 * leaves beyond range + tolerance. A range cast by RayCaster ends exactly on the hit cell's
 * boundary; with double ranges the rounding is ~1e-13 cells.
 */
constexpr double kDoubleHitTolerance = 1e-9;
/**
 * @brief The same for float ranges: float32 rounding of a 10.6 m range at 0.05 m/cell is below
 * 2e-5 cells. A beam that clips a solid cell's corner by less than this is mapped one cell late.
 */
constexpr double kFloatHitTolerance = 1e-4;

}  // namespace coexplore

#endif  // COEXPLORE_SCAN_INTEGRATION_H
