/**
 * @file frontier_cycle.h
 * @brief One planning tick's frontier work: extraction, robot-to-frontier wavefront distances and
 * dropping frontiers no robot can reach. frontier_node and the in-process engine both call it.
 *
 * With a footprint radius > 0 every step works in the robot's configuration space
 * (configuration_space.h), the one the navigation plans in: robots start from the cells where
 * their disc fits, a frontier's goal is a *viewpoint* (ConfigurationSpace::viewpoint: a
 * reachable cell from which a beam through the frontier cell nearest the centroid reveals
 * unknown space, within view_distance), the
 * distances are wavefront lengths to the viewpoints through the configuration space, and a
 * frontier without a viewpoint is dropped. With radius 0 (v1) the goal is the frontier cell
 * nearest the centroid and the wave runs through every free cell. With distance_downsample
 * k > 1 the reachability flood and the distances come from a BlockGraph of the same grid
 * (block_graph.h), kept across runs and updated where the grid changed: the same reachable
 * cells, so the same frontiers and goals as k = 1; only the distances are approximate.
 */
#ifndef COEXPLORE_FRONTIER_CYCLE_H
#define COEXPLORE_FRONTIER_CYCLE_H

#include <vector>

#include "coexplore/block_graph.h"
#include "coexplore/configuration_space.h"
#include "coexplore/frontier_search.h"
#include "coexplore/wavefront.h"

namespace coexplore
{

/** @brief Parameters of a frontier cycle. */
struct FrontierCycleOptions
{
  std::size_t min_size = 10;                           ///< frontiers with fewer cells are dropped
  int occupied_threshold = kDefaultOccupiedThreshold;  ///< values >= this are occupied
  int distance_downsample = 1;                         ///< 1 = full resolution, k > 1: block_graph.h
  double footprint_radius = 0.0;  ///< cells; 0 = v1 (no configuration space, goal = frontier cell)
  double view_distance = 40.0;    ///< cells: farthest a viewpoint may be from what it sees
  /** Other frontier cells tried (evenly spread over the frontier) when the one nearest the
   * centroid has no viewpoint. */
  std::size_t extra_view_targets = 16;
  /**
   * Cells; 0 = off. A robot's body as a map may hold it: occupied cells whose centre lies within
   * this of a robot's cell centre are free for the robots' starts, the configuration space, the
   * distances and the viewpoints (frontier extraction still sees the map as it is). A SLAM map
   * holds the teammates its lidar saw as obstacles, which the simulator's robot filter keeps
   * out (filter_teammates): a robot standing in its own or a teammate's mapped disc had no cell
   * where its disc fits. Keep it below sqrt(2) x footprint_radius: a robot touching a wall then
   * clears a stretch of it narrower than its own disc, which stays closed to it.
   */
  double robot_clear_radius = 0.0;
};

/** @brief Result of a frontier cycle. */
struct FrontierCycleResult
{
  /** Frontiers kept; each one's goal is where robots are sent, its target the frontier cell
   * the goal looks at (the same cell with radius 0). */
  std::vector<GridFrontier> frontiers;
  /** Row-major robots x frontiers, in fine cells, +infinity when unreachable. */
  std::vector<double> distances;
};

/** @brief Cumulative CPU seconds (of the calling thread) per phase of FrontierCycle::run, for
 * benchmarks. */
struct FrontierCycleTimings
{
  double frontiers = 0.0;   ///< frontier extraction
  double cspace = 0.0;      ///< configuration-space grid and reachability flood
  double coarse = 0.0;      ///< block graph update (distance_downsample > 1)
  double viewpoints = 0.0;  ///< goal placement
  double distances = 0.0;   ///< wavefronts
  double rest = 0.0;        ///< dropping unreachable frontiers, copying results
  std::size_t runs = 0;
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

  /**
   * @brief Computes frontiers and distances for robots at @p robot_cells.
   * @param layer optional inflation layer of @p grid whose inscribed cells define the
   *        configuration space (its inscribed radius must be footprint_radius); without it one
   *        is built from the grid. Ignored when footprint_radius is 0, and when
   *        robot_clear_radius frees cells (the layer is of the grid before that).
   */
  void run(const GridView& grid, const std::vector<Cell>& robot_cells, FrontierCycleResult& result,
           const InflationLayer* layer = nullptr);

  /** @brief True when a robot at @p cell can start a wave on @p grid (v1 rule: not occupied). */
  bool usableRobotCell(const GridView& grid, const Cell& cell) const;

  /** @brief The configuration space of the last run (footprint_radius > 0). */
  const ConfigurationSpace& configurationSpace() const { return cspace_; }

  const FrontierCycleOptions& options() const { return options_; }

  /** @brief CPU time spent per phase over all runs so far. */
  const FrontierCycleTimings& timings() const { return timings_; }

  /**
   * @brief @p grid with the occupied cells within robot_clear_radius of @p robot_cells freed (a
   * view of a reused buffer), or @p grid itself when that clears nothing. What run() plans on.
   */
  GridView clearRobots(const GridView& grid, const std::vector<Cell>& robot_cells);

private:
  /** Moves @p f's goal to a viewpoint (see the file comment); false when there is none. */
  bool placeViewpoint(const GridView& grid, GridFrontier& f);

  FrontierCycleOptions options_;
  FrontierSearch search_;
  Wavefront wavefront_;
  BlockGraph graph_;  ///< distance_downsample > 1: reachability and distances
  ConfigurationSpace cspace_;
  std::vector<Cell> targets_;
  std::vector<double> row_;
  std::vector<int8_t> cleared_;  ///< clearRobots()' copy of the grid
  std::vector<Cell> clear_offsets_;  ///< cell offsets within robot_clear_radius
  bool complete_wave_ = false;  ///< this run's wavefront_ holds the first robot's complete wave
  FrontierCycleTimings timings_;
};

}  // namespace coexplore

#endif  // COEXPLORE_FRONTIER_CYCLE_H
