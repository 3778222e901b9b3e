/**
 * @file frontier_search.h
 * @brief Frontier extraction: free cells with an unknown 4-neighbour, grouped by 8-connectivity
 * (diagonal neighbours only when they do not touch across an occupied corner).
 */
#ifndef COEXPLORE_FRONTIER_SEARCH_H
#define COEXPLORE_FRONTIER_SEARCH_H

#include <cstdint>
#include <vector>

#include "coexplore/grid.h"

namespace coexplore
{

/**
 * @brief One frontier in grid cells: a connected group of frontier cells.
 *
 * Cells are in row-major order. The centroid is the mean of the cells (row, col); the goal is
 * the frontier cell nearest to the centroid (ties: the first in row-major order), and so is the
 * target. FrontierCycle with a footprint moves the goal to a viewpoint of the target (or of
 * another frontier cell, which then becomes the target).
 */
struct GridFrontier
{
  std::vector<Cell> cells;
  double centroid_row = 0.0;
  double centroid_col = 0.0;
  Cell goal;
  Cell target;

  /** @brief Number of cells. */
  std::size_t size() const { return cells.size(); }
};

/**
 * @brief Extracts frontiers from occupancy grids, reusing its buffers across calls.
 *
 * Frontiers are returned in the row-major order of their first cell, so the result is a pure
 * function of the grid.
 */
class FrontierSearch
{
public:
  /** @brief @param occupied_threshold values >= this are occupied. */
  explicit FrontierSearch(int occupied_threshold = kDefaultOccupiedThreshold);

  /**
   * @brief Finds all frontiers with at least @p min_size cells.
   * @param grid the occupancy grid
   * @param min_size frontiers with fewer cells are dropped (0 and 1 keep all)
   */
  std::vector<GridFrontier> find(const GridView& grid, std::size_t min_size);

  /** @brief True when (row, col) is a frontier cell of @p grid. */
  bool isFrontierCell(const GridView& grid, int row, int col) const;

  int occupiedThreshold() const { return occupied_threshold_; }

private:
  void markFrontierCells(const GridView& grid);

  int occupied_threshold_;
  std::vector<uint8_t> mask_;       ///< 0 = not frontier, 1 = frontier, 2 = already grouped
  std::vector<std::size_t> stack_;  ///< flood-fill work list
  std::vector<int8_t> border_;      ///< a known row: the neighbours beyond the first and last rows
};

/** @brief Fills centroid and goal of @p f from its cells (cells must be non-empty). */
void computeCentroidAndGoal(GridFrontier& f);

}  // namespace coexplore

#endif  // COEXPLORE_FRONTIER_SEARCH_H
