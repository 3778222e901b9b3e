/**
 * @file frontier_cycle.h
 * @brief One planning tick's frontier work: extraction, robot-to-frontier wavefront distances and
 * dropping frontiers no robot can reach. frontier_node and the in-process engine both call it.
 */
#ifndef COEXPLORE_FRONTIER_CYCLE_H
#define COEXPLORE_FRONTIER_CYCLE_H

#include <vector>

#include "coexplore/coarse_grid.h"
#include "coexplore/frontier_search.h"
#include "coexplore/wavefront.h"

namespace coexplore
{

/** @brief Parameters of a frontier cycle. */
struct FrontierCycleOptions
{
  std::size_t min_size = 10;                           ///< frontiers with fewer cells are dropped
  int occupied_threshold = kDefaultOccupiedThreshold;  ///< values >= this are occupied
  int distance_downsample = 1;                         ///< 1 = full resolution (see coarse_grid.h)
};

/** @brief Result of a frontier cycle. */
struct FrontierCycleResult
{
  std::vector<GridFrontier> frontiers;
  /** Row-major robots x frontiers, in fine cells, +infinity when unreachable. */
  std::vector<double> distances;
};

/**
 * @brief Runs frontier extraction and distances with reusable buffers.
 *
 * A robot whose cell lies outside the grid, or is occupied, gets an all-infinite row. A frontier
 * is dropped when no robot reaches it, but only if at least one robot has a usable cell: with no
 * usable robot at all the frontiers are kept (with infinite distances), so a transient pose loss
 * never looks like the end of the exploration.
 */
class FrontierCycle
{
public:
  explicit FrontierCycle(FrontierCycleOptions options = FrontierCycleOptions());

  /** @brief Computes frontiers and distances for robots at @p robot_cells. */
  void run(const GridView& grid, const std::vector<Cell>& robot_cells, FrontierCycleResult& result);

  /** @brief True when a robot at @p cell can start a wave on @p grid. */
  bool usableRobotCell(const GridView& grid, const Cell& cell) const;

  const FrontierCycleOptions& options() const { return options_; }

private:
  FrontierCycleOptions options_;
  FrontierSearch search_;
  Wavefront wavefront_;
  CoarseGrid coarse_;
  std::vector<Cell> targets_;
  std::vector<double> row_;
};

/**
 * @brief Distances from sources to targets on a grid downsampled by @p factor, in fine cells.
 * Uses @p coarse and @p wavefront as reusable buffers.
 */
void coarseDistances(const GridView& grid, const std::vector<Cell>& sources, const std::vector<Cell>& targets,
                     int factor, CoarseGrid& coarse, Wavefront& wavefront, std::vector<double>& out);

}  // namespace coexplore

#endif  // COEXPLORE_FRONTIER_CYCLE_H
