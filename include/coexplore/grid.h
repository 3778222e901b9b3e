/**
 * @file grid.h
 * @brief Occupancy-grid view and cell helpers shared by the ROS-free core.
 *
 * Grids follow nav_msgs/OccupancyGrid: flat row-major int8 data, row 0 at the map origin's y,
 * -1 (any negative value) unknown, 0..100 occupancy. A cell is occupied when its value is
 * >= occupied_threshold (65 by default) and free when 0 <= value < occupied_threshold.
 */
#ifndef COEXPLORE_GRID_H
#define COEXPLORE_GRID_H

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace coexplore
{

/** @brief Default occupancy value at and above which a cell counts as occupied. */
constexpr int kDefaultOccupiedThreshold = 65;

/** @brief A grid cell as (row, col). */
struct Cell
{
  int row = 0;
  int col = 0;
};

inline bool operator==(const Cell& a, const Cell& b) { return a.row == b.row && a.col == b.col; }

/**
 * @brief One cell of a map that changed value: flat index, value before and after. Lists of
 * these carry a robot map's changes into the team map's merge and the merge's changes into the
 * inflation layer (see map_merge.h), so neither is recomputed over the whole grid.
 */
struct CellChange
{
  uint32_t index = 0;
  int8_t before = -1;
  int8_t after = -1;
};

/**
 * @brief Non-owning view of a row-major occupancy grid.
 */
struct GridView
{
  const int8_t* data = nullptr;
  int height = 0;  ///< number of rows
  int width = 0;   ///< number of columns

  GridView() = default;
  GridView(const int8_t* d, int h, int w) : data(d), height(h), width(w)
  {
    if (h < 0 || w < 0)
      throw std::invalid_argument("grid shape must be non-negative, got " + std::to_string(h) + "x" +
                                  std::to_string(w));
    if (h * static_cast<long>(w) > 0 && d == nullptr)
      throw std::invalid_argument("grid data is null for a non-empty grid");
  }

  /** @brief Number of cells. */
  std::size_t size() const { return static_cast<std::size_t>(height) * static_cast<std::size_t>(width); }
  /** @brief Flat row-major index of (row, col). */
  std::size_t index(int row, int col) const
  {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col);
  }
  /** @brief True when (row, col) lies inside the grid. */
  bool contains(int row, int col) const { return row >= 0 && col >= 0 && row < height && col < width; }
  bool contains(const Cell& c) const { return contains(c.row, c.col); }
  int8_t at(int row, int col) const { return data[index(row, col)]; }
};

/** @brief True for unknown values (negative). */
inline bool isUnknown(int8_t v) { return v < 0; }
/** @brief True for free values: 0 <= v < occupied_threshold. */
inline bool isFree(int8_t v, int occupied_threshold) { return v >= 0 && v < occupied_threshold; }
/** @brief True for occupied values: v >= occupied_threshold. */
inline bool isOccupied(int8_t v, int occupied_threshold) { return v >= occupied_threshold; }

}  // namespace coexplore

#endif  // COEXPLORE_GRID_H
