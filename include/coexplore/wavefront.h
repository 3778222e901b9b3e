/**
 * @file wavefront.h
 * @brief Wavefront (Dijkstra) distances on occupancy grids: 8-connected, cost 1 straight and
 * about sqrt(2) diagonal, no cutting of occupied corners, early stop once all targets are reached.
 *
 * Costs are integers (70 per straight step, 99 per diagonal step), so a bucket queue (Dial's
 * algorithm) replaces the binary heap; 99/70 = 1.414286 overestimates sqrt(2) by 0.005 %, which
 * bounds the relative error of every returned distance. One padded array holds both the
 * distances and the obstacles (small sentinel values), so the hot loop touches a single array.
 */
#ifndef COEXPLORE_WAVEFRONT_H
#define COEXPLORE_WAVEFRONT_H

#include <cstdint>
#include <limits>
#include <vector>

#include "coexplore/grid.h"

namespace coexplore
{

/** @brief Integer cost of a straight step. */
constexpr uint32_t kStraightCost = 70;
/** @brief Integer cost of a diagonal step (approximates 70 * sqrt(2)). */
constexpr uint32_t kDiagonalCost = 99;
/** @brief Largest relative error of a wavefront distance against exact sqrt(2) diagonals. */
constexpr double kWavefrontRelativeError = 99.0 / 70.0 / 1.4142135623730951 - 1.0;

/** @brief Which cells a wave may enter. */
struct TraversalOptions
{
  int occupied_threshold = kDefaultOccupiedThreshold;  ///< values >= this block the wave
  bool unknown_is_traversable = false;                 ///< let the wave enter unknown cells
};

/**
 * @brief Wavefront propagation with reusable buffers.
 *
 * A wave enters traversable cells only (free, and unknown when allowed). A source may sit on
 * any non-occupied cell (a robot's own cell may still be unknown); a source on an occupied cell
 * reaches nothing. A diagonal step may not cut an occupied corner: it is allowed unless one of
 * the two cells it passes between is occupied (unknown ones do not block it, so a staircase of
 * free cells traced by a single lidar beam stays connected). Unreachable targets get +infinity.
 * Distances are in cells.
 */
class Wavefront
{
public:
  explicit Wavefront(TraversalOptions options = TraversalOptions());

  /**
   * @brief Distances from each source to each target.
   * @param out resized to sources.size() * targets.size(), row-major (source, target)
   * @throws std::out_of_range when a source or target lies outside the grid
   */
  void distances(const GridView& grid, const std::vector<Cell>& sources, const std::vector<Cell>& targets,
                 std::vector<double>& out);

  /**
   * @brief Distances from one source to targets, stopping once all targets are settled.
   * @param out resized to targets.size()
   */
  void distancesFrom(const GridView& grid, const Cell& source, const std::vector<Cell>& targets,
                     std::vector<double>& out);

  /**
   * @brief Full distance field from the nearest of several sources (multi-source wave).
   * @param out resized to grid.size(), row-major, +infinity where unreachable
   */
  void field(const GridView& grid, const std::vector<Cell>& sources, std::vector<float>& out);

  /**
   * @brief The complete wave from @p source (not stopped early), kept for distanceTo(),
   * reached() and further searches with distancesKept().
   * @throws std::out_of_range when @p source lies outside the grid
   */
  void completeFrom(const GridView& grid, const Cell& source);

  /** @brief After completeFrom(): the distance to @p c in cells (+infinity when unreached), the
   * value distancesFrom() gives for target @p c. @p c must lie inside the grid. */
  double distanceTo(const Cell& c) const
  {
    const uint32_t d = dist_[padded(c)];
    return d != kInfinity && d >= kOrigin ? (d - kOrigin) * (1.0 / kStraightCost)
                                          : std::numeric_limits<double>::infinity();
  }

  /** @brief After completeFrom(): true when the wave reached the cell with padded index @p p
   * (the layout of paddedIndex()). */
  bool reached(std::size_t p) const { return dist_[p] != kInfinity && dist_[p] >= kOrigin; }

  /** @brief Padded index of (row, col): the layout reached() and ConfigurationSpace share. */
  std::size_t paddedIndex(int row, int col) const { return padded(Cell{ row, col }); }

  /**
   * @brief distances() on the grid of the last completeFrom() (its template is reused: the grid
   * must not have changed since).
   */
  void distancesKept(const GridView& grid, const std::vector<Cell>& sources, const std::vector<Cell>& targets,
                     std::vector<double>& out);

  const TraversalOptions& options() const { return options_; }

  /** @brief Number of cells settled by the last propagation (for benchmarks). */
  std::size_t lastSettledCount() const { return settled_; }

private:
  static constexpr uint32_t kInfinity = std::numeric_limits<uint32_t>::max();
  /** Value of occupied cells (and of the padding border): never entered, block diagonal corners. */
  static constexpr uint32_t kOccupied = 0;
  /** Value of other cells the wave may not enter (unknown): they do not block corners. */
  static constexpr uint32_t kClosed = 1;
  /** Distances are stored offset so that values below kOrigin can mark cells. */
  static constexpr uint32_t kOrigin = 2;
  /** Bucket steps between two checks of whether every target is settled (one straight step). */
  static constexpr uint32_t kTargetCheckInterval = kStraightCost;

  bool traversable(int8_t v) const
  {
    return (v >= 0 && v < options_.occupied_threshold) || (options_.unknown_is_traversable && v < 0);
  }
  /** Padded index: the grid is surrounded by a one-cell border the wave never enters. */
  std::size_t padded(const Cell& c) const
  {
    return static_cast<std::size_t>(c.row + 1) * padded_width_ + static_cast<std::size_t>(c.col + 1);
  }
  /** Builds template_: kInfinity on enterable cells, kOccupied / kClosed elsewhere, kOccupied border. */
  void buildTemplate(const GridView& grid);
  /** Runs Dial's algorithm from the seeded buckets; stops once every pending target is settled. */
  void propagate();
  /** Starts the wave at @p source (on any non-occupied cell, enterable or not). */
  void seed(const GridView& grid, const Cell& source);
  /** distances(), building the template first only when @p build (else the kept one). */
  void searchAll(const GridView& grid, const std::vector<Cell>& sources, const std::vector<Cell>& targets,
                 std::vector<double>& out, bool build);
  /** One early-stopping search; template_ must already describe @p grid. */
  void searchFrom(const GridView& grid, const Cell& source, const std::vector<Cell>& targets,
                  std::vector<double>& out);

  TraversalOptions options_;
  std::size_t padded_width_ = 0;
  std::vector<uint32_t> template_;              ///< padded layout, kInfinity, kClosed or kOccupied
  std::vector<uint32_t> dist_;                  ///< padded layout, kOrigin + integer cost
  std::vector<uint32_t> pending_targets_;       ///< padded indices of targets not yet settled
  std::vector<std::vector<uint32_t>> buckets_;  ///< circular bucket queue, kDiagonalCost + 1 buckets
  std::size_t settled_ = 0;
};

}  // namespace coexplore

#endif  // COEXPLORE_WAVEFRONT_H
