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
 *
 * The end of an exploration (end_open_unknown): when no frontier of min_size cells is left after
 * those filters, the cycle runs again on the frontiers of any size and keeps those with at
 * least end_open_unknown cells of *open unknown* behind them: unknown cells farther than
 * open_unknown_clearance cells (Chebyshev) from every occupied cell, 4-connected to an unknown
 * 4-neighbour of the frontier. A doorway seen only at a grazing angle leaves a frontier of a
 * few cells (below min_size) with the unseen rooms behind it; the few-cell fragments every
 * finished map has (a wall cell no beam hit, a speckle between beams) have a wall or known
 * cells behind them. With no other frontier left the team would stop with those rooms unseen;
 * such a frontier, when a robot reaches a viewpoint of it, is explored first.
 *
 * The end pass's viewpoints (end_view_distance): a frontier of the end pass whose sampled cells
 * (the one nearest the centroid and extra_view_targets more) have no viewpoint within
 * view_distance is tried on every one of its cells, within view_distance and then within
 * end_view_distance (used as view_distance is: half the lidar's range, so that what the
 * viewpoint reveals lies within the range) before it is dropped. A doorway narrower than the
 * robot, or seen only at a grazing angle, leaves a long strip of free cells behind it whose
 * frontier (hundreds of cells) has viewpoints only at the few cells by the doorway, or only from
 * far away in front of it, through the gap: none of the 17 sampled cells has one within 2 m,
 * the frontier was dropped and, being the last one, the team stopped with the rooms behind the
 * doorway unseen (issue 25's second kind of false done) although the lidar sees them from there,
 * as the achievable coverage counts.
 */
#ifndef COEXPLORE_FRONTIER_CYCLE_H
#define COEXPLORE_FRONTIER_CYCLE_H

#include <limits>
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
  /** With no frontier of min_size left (after the reachability and viewpoint filters), the
   * frontiers of any size with at least this many cells of open unknown behind them are kept
   * (see the file comment); the maximum: off (v1: the cycle then reports no frontier). */
  std::size_t end_open_unknown = std::numeric_limits<std::size_t>::max();
  /** Cells: unknown cells within this (Chebyshev) distance of an occupied cell are not open
   * unknown (a wall's unseen cells, and the cells next to them). */
  int open_unknown_clearance = 2;
  int occupied_threshold = kDefaultOccupiedThreshold;  ///< values >= this are occupied
  int distance_downsample = 1;                         ///< 1 = full resolution, k > 1: block_graph.h
  double footprint_radius = 0.0;  ///< cells; 0 = v1 (no configuration space, goal = frontier cell)
  double view_distance = 40.0;    ///< cells: farthest a viewpoint may be from what it sees
  /** Cells: the end pass retries a frontier without a viewpoint on all its cells, within
   * view_distance and then within this (see the file comment); 0: no retry (the cycle before). */
  double end_view_distance = 0.0;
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
   * clears a stretch of it narrower than its own disc, which stays closed to it. The same
   * radius frees the cells around a run's trail cells (run()'s @p trail): where robots were.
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
   * @param trail optional cells where robots' bodies were before (their paths): freed as the
   *        robots' own cells are (robot_clear_radius), since a teammate's lidar maps a robot
   *        where it stood and nothing sees that place again (a SLAM map's stale body: it can
   *        close a corridor for good, issue 21). Starts no wave. In a static world a cell a
   *        body passed through holds no wall; a door shut behind a robot is opened again.
   */
  void run(const GridView& grid, const std::vector<Cell>& robot_cells, FrontierCycleResult& result,
           const InflationLayer* layer = nullptr, const std::vector<Cell>* trail = nullptr);

  /** @brief True when a robot at @p cell can start a wave on @p grid (v1 rule: not occupied). */
  bool usableRobotCell(const GridView& grid, const Cell& cell) const;

  /** @brief The configuration space of the last run (footprint_radius > 0). */
  const ConfigurationSpace& configurationSpace() const { return cspace_; }

  const FrontierCycleOptions& options() const { return options_; }

  /** @brief CPU time spent per phase over all runs so far. */
  const FrontierCycleTimings& timings() const { return timings_; }

  /**
   * @brief @p grid with the occupied cells within robot_clear_radius of @p robot_cells (and of
   * the cells of @p trail, if given) freed (a view of a reused buffer), or @p grid itself when
   * that clears nothing. What run() plans on.
   */
  GridView clearRobots(const GridView& grid, const std::vector<Cell>& robot_cells,
                       const std::vector<Cell>* trail = nullptr);

private:
  /** Moves @p f's goal to a viewpoint (see the file comment); false when there is none.
   * @p end: the end pass (its retries on every cell, end_view_distance). */
  bool placeViewpoint(const GridView& grid, GridFrontier& f, bool end);
  /** The first cell of @p f, in its order and not in @p tried (if given), with a viewpoint within
   * @p view_distance: @p f's target and goal become it and its viewpoint; false when none has one. */
  bool viewpointOfAnyCell(const GridView& grid, GridFrontier& f, double view_distance,
                          const std::vector<Cell>* tried = nullptr);
  /** run() with frontiers of at least @p min_size cells, extracted on @p map and planned on
   * @p grid (@p map with the robots' bodies cleared: clearRobots()); @p end: only those with
   * end_open_unknown cells of open unknown behind them. */
  void runPass(const GridView& map, const GridView& grid, const std::vector<Cell>& robot_cells,
               FrontierCycleResult& result, const InflationLayer* layer, std::size_t min_size, bool end);
  /** Frees the occupied cells within robot_clear_radius of @p centre in cleared_ (copied from
   * @p grid first, once: @p copied). */
  void clearAround(const GridView& grid, const Cell& centre, bool& copied);
  /** Marks the cells within open_unknown_clearance of an occupied cell of @p map (near_). */
  void markNearOccupied(const GridView& map);
  /** True when at least end_open_unknown open unknown cells are 4-connected to an unknown
   * 4-neighbour of @p f (a search that stops there; markNearOccupied() first). */
  bool hasOpenUnknownBehind(const GridView& map, const GridFrontier& f);

  FrontierCycleOptions options_;
  FrontierSearch search_;
  Wavefront wavefront_;
  BlockGraph graph_;  ///< distance_downsample > 1: reachability and distances
  ConfigurationSpace cspace_;
  std::vector<Cell> targets_;
  std::vector<Cell> tried_;  ///< placeViewpoint(): the sampled cells without a viewpoint (reused buffer)
  std::vector<double> row_;
  std::vector<int8_t> cleared_;  ///< clearRobots()' copy of the grid
  std::vector<Cell> clear_offsets_;  ///< cell offsets within robot_clear_radius
  bool complete_wave_ = false;  ///< this run's wavefront_ holds the first robot's complete wave
  std::vector<uint8_t> near_;        ///< the end pass: 1 within the clearance of an occupied cell
  std::vector<uint32_t> seen_;       ///< the end pass: search marks (== seen_mark_: visited)
  uint32_t seen_mark_ = 0;
  std::vector<std::size_t> queue_;   ///< the end pass: search queue
  FrontierCycleTimings timings_;
};

}  // namespace coexplore

#endif  // COEXPLORE_FRONTIER_CYCLE_H
