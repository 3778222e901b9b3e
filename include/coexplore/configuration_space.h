/**
 * @file configuration_space.h
 * @brief The robot's configuration space on an occupancy grid: the cells where its disc fits,
 * which of them the robots can reach, and from where a frontier can be seen.
 *
 * The footprint test is the navigation's own: a cell is *inscribed* when its centre lies closer
 * than the footprint radius to an occupied cell's square (InflationLayer, path_planner.h), and
 * the planner never enters inscribed cells. The configuration-space grid is the map with every
 * inscribed cell turned occupied, so a Wavefront on it follows the planner's graph: the same
 * cells, 8-connected with the same integer step costs, no diagonal step past an impassable
 * corner. Its distance is the length of the planner's shortest path through known free space
 * (to within kWavefrontRelativeError); the planner's own path can be longer, since it pays
 * extra near walls (inflated_cost_factor), or shorter, since it may cut through unknown cells
 * (unknown_cost_factor > 0). test/gtest/test_configuration_space.cpp compares the two on random
 * maps.
 */
#ifndef COEXPLORE_CONFIGURATION_SPACE_H
#define COEXPLORE_CONFIGURATION_SPACE_H

#include <cstdint>
#include <memory>
#include <vector>

#include "coexplore/block_graph.h"
#include "coexplore/grid.h"
#include "coexplore/path_planner.h"
#include "coexplore/wavefront.h"

namespace coexplore
{

/** @brief Value inscribed cells get in the configuration-space grid (occupied). */
constexpr int8_t kConfigurationBlocked = 100;
/** @brief A robot whose cell is not in the configuration space starts from the nearest cell that
 * is, within the footprint radius plus this many cells (it stands pressed against a wall). */
constexpr double kEscapeMargin = 2.0;
/** @brief Step (cells) of the rays that look for a viewpoint. */
constexpr double kViewRayStep = 0.5;

/**
 * @brief Configuration-space grid, reachability and viewpoints, with reusable buffers.
 *
 * Usage per planning tick: build(), seed() each robot, flood() from the seeds, then viewpoint()
 * per frontier and Wavefront distances on view().
 */
class ConfigurationSpace
{
public:
  explicit ConfigurationSpace(int occupied_threshold = kDefaultOccupiedThreshold);

  /** @brief Builds from @p grid with a footprint of @p radius cells (an own inflation layer,
   * rebuilt from the grid). */
  void build(const GridView& grid, double radius);
  /** @brief Builds from @p grid taking the inscribed cells from @p layer (same shape; e.g. the
   * navigation's incrementally kept layer, whose inscribed radius is the footprint's). */
  void build(const GridView& grid, const InflationLayer& layer);

  /** @brief The configuration-space grid: the map with inscribed cells occupied. */
  GridView view() const { return GridView(cells_.data(), height_, width_); }

  /** @brief True when a robot may stand at @p index: known free and not inscribed. */
  bool enterable(std::size_t index) const { return isFree(cells_[index], occupied_threshold_); }

  /**
   * @brief The cell a robot at @p robot starts from: its own when enterable, else the nearest
   * enterable cell within radius() + kEscapeMargin (ties in a fixed offset order).
   * @return false when there is none (or @p robot lies outside the grid)
   */
  bool seed(const Cell& robot, Cell& out) const;

  /** @brief Marks every cell reachable from @p seeds (enterable cells, 8-connected, no
   * diagonal step past an occupied or inscribed corner: the Wavefront's graph on view()). */
  void flood(const std::vector<Cell>& seeds);

  /**
   * @brief flood() with the component of @p seeds[0] taken from @p wave, a complete wave
   * (Wavefront::completeFrom) from seeds[0] on view(): the same graph, so the same cells; only
   * seeds it did not reach are flooded. Saves a pass over the reachable area when the first
   * robot's complete wave is needed anyway (FrontierCycle).
   */
  void flood(const std::vector<Cell>& seeds, const Wavefront& wave);

  /**
   * @brief flood() answered by @p graph, a BlockGraph updated on view() and flooded from the
   * same seeds (BlockGraph::flood): the same cells by construction, without a pass over the
   * grid. reachable() reads the graph until the next build() or flood(); it must outlive that.
   */
  void floodFrom(const BlockGraph& graph);

  /** @brief True when the last flood() reached the cell with flat index @p index. */
  bool reachable(std::size_t index) const
  {
    return reachableCell(static_cast<int>(index / static_cast<std::size_t>(width_)),
                         static_cast<int>(index % static_cast<std::size_t>(width_)));
  }
  /** @brief True when the last flood() reached cell (row, col) (inside the grid). */
  bool reachableCell(int row, int col) const
  {
    return graph_ ? graph_->reached(row, col) : state_[padded(row, col)] == kStateReached;
  }

  /**
   * @brief A reachable cell from which a beam through frontier cell @p target reveals unknown
   * space: rays from the target's centre (one per cell of circumference at @p view_distance,
   * stepping kViewRayStep cells) whose continuation on the other side of the target runs through
   * known free cells into an unknown one (not into a wall); the first reachable cell such a ray
   * meets across known free cells of @p grid (inscribed ones included: the lidar sees past
   * them), nearest first, rays in angle order breaking ties, and from whose centre the same
   * holds along the exact line through the target's centre (a ray that only grazes a cell does
   * not make it a viewpoint: the robot stands at centres). The target itself when reachable
   * (a robot standing on a frontier cell sees its unknown neighbour).
   * @param view_distance cells (both for the ray and for its continuation)
   * @return false when there is none within @p view_distance
   */
  bool viewpoint(const GridView& grid, const Cell& target, double view_distance, Cell& out);

  double radius() const { return radius_; }
  int occupiedThreshold() const { return occupied_threshold_; }

private:
  void applyLevels(const GridView& grid, const uint8_t* levels, double radius);
  void prepareRays(double view_distance);
  /** True when the line from the centre of @p from through the centre of @p target crosses
   * known free cells only (the lidar's exact traversal, GridRay) and, beyond the target, meets
   * an unknown cell before a wall within @p view_distance. */
  bool seesPast(const GridView& grid, const Cell& from, const Cell& target, double view_distance) const;
  /** seesPast() from @p from and from each of its reachable 8-neighbours (a robot stops within
   * about a cell of its goal). */
  bool seesPastAround(const GridView& grid, const Cell& from, const Cell& target, double view_distance) const;
  /** The flood's state of every cell from view() (open, occupied, closed); the border occupied;
   * with @p wave, the cells it reached marked reached. */
  void initialiseState(const Wavefront* wave);
  /** Breadth-first flood of the open cells from @p seeds (the state already initialised). */
  void floodOpen(const std::vector<Cell>& seeds);
  /** True when ray @p j's continuation beyond @p target meets an unknown cell before a wall. */
  bool usefulRay(const GridView& grid, const Cell& target, std::size_t j, int steps) const;

  int occupied_threshold_;
  int height_ = 0;
  int width_ = 0;
  double radius_ = -1.0;
  std::vector<int8_t> cells_;
  static constexpr uint8_t kStateOccupied = 0;  ///< blocks the flood and diagonal corners
  static constexpr uint8_t kStateClosed = 1;    ///< not enterable (unknown), does not block corners
  static constexpr uint8_t kStateOpen = 2;      ///< enterable, not reached yet
  static constexpr uint8_t kStateReached = 3;
  std::size_t padded(int row, int col) const
  {
    return static_cast<std::size_t>(row + 1) * padded_width_ + static_cast<std::size_t>(col + 1);
  }
  std::size_t padded_width_ = 0;
  std::vector<uint8_t> state_;  ///< padded (one-cell occupied border) flood state
  const BlockGraph* graph_ = nullptr;  ///< floodFrom()'s graph, else null
  bool flooded_ = false;               ///< flood() or floodFrom() ran since build()
  std::vector<uint32_t> queue_;
  std::unique_ptr<InflationLayer> layer_;
  struct Offset
  {
    int dr, dc;
  };
  std::vector<Offset> escape_;  ///< offsets within radius + kEscapeMargin, nearest first
  double ray_distance_ = -1.0;
  std::vector<double> ray_dr_, ray_dc_;
  std::vector<uint8_t> ray_alive_;
};

}  // namespace coexplore

#endif  // COEXPLORE_CONFIGURATION_SPACE_H
