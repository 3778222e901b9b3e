/**
 * @file scan_integration.h
 * @brief Mapping with known poses (the simulator's SLAM stand-in): integrates lidar scans into
 * an occupancy grid, free along each beam and occupied at its hit.
 *
 * Two update rules share one beam traversal:
 * - monotone (ScanIntegrator::integrate, fidelity `ideal`): unknown -> free -> occupied, never
 *   back. Free marks only turn unknown cells free; a hit makes its cell occupied whatever it
 *   held. So a wall once seen stays closed under range noise, and integrating several robots'
 *   scans into one grid gives exactly the cell-wise maximum of their separate maps (the map
 *   merge), in any order.
 * - log-odds (ScanIntegrator::integrateLogOdds, fidelity `stage`), as gmapping / slam_toolbox /
 *   octomap: every cell keeps a clamped log-odds of occupancy; per scan each cell a beam ended in
 *   gets the hit increment and each other cell a beam crossed the miss increment (once per scan
 *   however many beams touched it, a hit winning over a miss, as octomap's computeUpdate), and
 *   its -1/0/100 value follows from two thresholds. So an obstacle that moved away is erased by
 *   the beams that later pass where it stood. Beams flagged `unmapped` (returned by a teammate:
 *   the robot filter) map the cells before their range and no hit.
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

/** @brief Map value of cells with no (or undecided) evidence. */
constexpr int8_t kMapUnknown = -1;

/** @brief Fixed-point scale of stored log-odds: kLogOddsScale units per unit of log-odds. */
constexpr int kLogOddsScale = 1000;

/**
 * @brief The log-odds sensor model, in fixed point (kLogOddsScale units per unit of log-odds):
 * integers make every update exact and reproducible, and int16 cells halve the memory of float.
 *
 * A cell starts at 0 (p = 0.5, unknown). Its value is kMapOccupied when log_odds >=
 * occupied_threshold, kMapFree when log_odds <= free_threshold, kMapUnknown in between.
 */
struct LogOddsModel
{
  int hit = 850;                  ///< added per scan to a cell a beam ends in (> 0)
  int miss = -400;                ///< added per scan to a cell beams only cross (< 0)
  int min = -2000;                ///< clamping bound below (<= free_threshold)
  int max = 3500;                 ///< clamping bound above (>= occupied_threshold)
  int free_threshold = -100;      ///< free at or below (< 0)
  int occupied_threshold = 100;   ///< occupied at or above (> 0)

  /** @throws std::invalid_argument naming the first inconsistent field */
  void validate() const;
  /** @brief The map value (-1 / 0 / 100) of a log-odds. */
  int8_t classify(int log_odds) const
  {
    return log_odds >= occupied_threshold ? kMapOccupied : (log_odds <= free_threshold ? kMapFree : kMapUnknown);
  }
  /** @brief @p log_odds plus @p delta, clamped to [min, max]. */
  int16_t add(int log_odds, int delta) const
  {
    const int v = log_odds + delta;
    return static_cast<int16_t>(v < min ? min : (v > max ? max : v));
  }
};

/** @brief Non-owning writable view of a row-major log-odds grid (int16, LogOddsModel units). */
struct LogOddsGridView
{
  int16_t* data = nullptr;
  int height = 0;
  int width = 0;
};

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

  /**
   * @brief Integrates one scan with the log-odds rule (file comment) into @p log_odds and keeps
   * @p map (same shape) equal to model.classify(log_odds) on every cell it touches.
   *
   * The beams are traced exactly as by integrate(); the cells they reach are collected first
   * (a reusable mark buffer, cleared again afterwards), then each is updated once.
   * @param changes when given, every cell whose map value changed is appended (with its values)
   * @param unmapped when given, range_count flags: a beam flagged non-zero is a return that is no
   *        obstacle of the map (a teammate's disc: the robot filter, docs/mapping.md); the cells it
   *        leaves before its range get the miss as usual, the cell it ends in gets nothing
   * @return the number of cells whose map value changed
   */
  std::size_t integrateLogOdds(LogOddsGridView log_odds, MutableGridView map, const LogOddsModel& model, double x,
                               double y, double yaw, const double* ranges, std::size_t range_count,
                               std::vector<CellChange>* changes = nullptr, const uint8_t* unmapped = nullptr);
  /** @brief Same with float ranges (sensor_msgs/LaserScan); see kFloatHitTolerance. */
  std::size_t integrateLogOdds(LogOddsGridView log_odds, MutableGridView map, const LogOddsModel& model, double x,
                               double y, double yaw, const float* ranges, std::size_t range_count,
                               std::vector<CellChange>* changes = nullptr, const uint8_t* unmapped = nullptr);

  /**
   * @brief The log-odds counterpart of markDiscFree(): the robot stands there, so every cell whose
   * centre lies within @p radius metres of (x, y) gets log-odds model.min (certainly free, as
   * costmap_2d's footprint clearing), whatever it held. Returns the number of map values changed.
   */
  std::size_t clearDiscLogOdds(LogOddsGridView log_odds, MutableGridView map, const LogOddsModel& model, double x,
                               double y, double radius, std::vector<CellChange>* changes = nullptr) const;

  const LidarConfig& config() const { return config_; }
  const GridGeometry& geometry() const { return geometry_; }

private:
  template <typename T>
  std::size_t integrateImpl(MutableGridView map, double x, double y, double yaw, const T* ranges,
                            std::size_t range_count, std::vector<uint32_t>* changed, double tolerance);
  template <typename T>
  std::size_t integrateLogOddsImpl(LogOddsGridView log_odds, MutableGridView map, const LogOddsModel& model, double x,
                                   double y, double yaw, const T* ranges, std::size_t range_count,
                                   std::vector<CellChange>* changes, double tolerance, const uint8_t* unmapped);
  /** Calls visit(row, col) for every cell of @p map whose centre lies within @p radius m of (x, y). */
  template <typename Visit>
  void forEachDiscCell(const MutableGridView& map, double x, double y, double radius, Visit&& visit) const;
  /** Calls free(row, col) for every cell a beam crosses and hit(row, col) for the cell it ends in
   * (not for beams flagged in @p unmapped, when given). */
  template <typename T, typename Free, typename Hit>
  void traceScan(int height, int width, double x, double y, double yaw, const T* ranges, std::size_t range_count,
                 double tolerance, const uint8_t* unmapped, Free&& free, Hit&& hit) const;

  GridGeometry geometry_;
  LidarConfig config_;
  std::vector<double> cos_offsets_, sin_offsets_;
  std::vector<uint8_t> marks_;      ///< per cell: 0 untouched, 1 crossed, 2 hit in the current scan
  std::vector<uint32_t> touched_;   ///< cells marked in the current scan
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
