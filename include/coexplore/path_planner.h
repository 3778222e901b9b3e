/**
 * @file path_planner.h
 * @brief Global planning for the simulated navigation (the move_base stand-in): an inflation
 * layer with robot-radius inflation kept up to date incrementally, and A* to a goal region.
 *
 * A cell's planning class follows costmap_2d: *lethal* (occupied), *unknown*, *inscribed* (a
 * robot centred there would overlap an occupied cell), *inflated* (near an occupied cell:
 * passable but penalised, so paths keep clear of walls) and *free*. Only free and inflated cells
 * are passable. Step costs match the wavefront's integer costs (70 straight, 99 diagonal;
 * diagonals may not cut impassable corners), multiplied inside inflated cells.
 *
 * The inflation layer is updated incrementally, never rebuilt per scan: with monotone maps
 * (fidelity `ideal`, see scan_integration.h) by stamping the cells that became occupied; with
 * maps that clear (log-odds, fidelity `stage`) a *clearable* layer also counts, per cell, the
 * occupied cells whose stamp covers it, so a cell that stops being occupied is unstamped.
 *
 * Teammates: a plan may take a list of DiscObstacle (the robots a robot perceives), a dynamic
 * layer over the static one that blocks the cells within each disc and masks robots' marks out of
 * the map for that plan only (stamped into a reusable overlay and cleared afterwards, so its cost
 * is the discs' area, never the grid's), as move_base's local obstacle layer over the static map
 * would.
 */
#ifndef COEXPLORE_PATH_PLANNER_H
#define COEXPLORE_PATH_PLANNER_H

#include <cstddef>
#include <cstdint>
#include <vector>

#include "coexplore/grid.h"

namespace coexplore
{

/** @brief Costmap classes (costmap_2d-like values) as returned by InflationLayer::costmap(). */
constexpr uint8_t kCostFree = 0;
constexpr uint8_t kCostInflated = 1;
constexpr uint8_t kCostInscribed = 253;
constexpr uint8_t kCostLethal = 254;
constexpr uint8_t kCostUnknown = 255;

/** @brief Inflation levels stored per cell. */
constexpr uint8_t kLevelNone = 0;
constexpr uint8_t kLevelInflated = 1;
constexpr uint8_t kLevelInscribed = 2;

/**
 * @brief Per-cell inflation level around the occupied cells of a map.
 *
 * The level of a cell is the highest level stamped onto it: inscribed when its centre lies
 * closer than inscribed_radius to an occupied cell's square, inflated when closer than
 * inflation_radius (both in cells). Levels are independent of the cell's own state, so a cell
 * that turns from unknown to free later gets the right class at once.
 */
class InflationLayer
{
public:
  /**
   * @param clearable keep per-cell stamp counts so that unstamp() and apply() can take stamps
   *        back (4 more bytes per cell); every occupied cell must then be stamped exactly once
   * @throws std::invalid_argument unless 0 <= inscribed_radius <= inflation_radius < inf
   */
  InflationLayer(int height, int width, double inscribed_radius, double inflation_radius, bool clearable = false);

  /** @brief Stamps the inflation disc of the occupied cell with flat index @p index. */
  void stamp(std::size_t index);
  /**
   * @brief Takes back the stamp of a cell that is no longer occupied (clearable layers only):
   * levels fall to what the remaining stamps give.
   * @throws std::logic_error on a layer that is not clearable
   */
  void unstamp(std::size_t index);
  /**
   * @brief Applies a map's cell changes: stamps the cells that became occupied (value >=
   * @p occupied_threshold) and, on a clearable layer, unstamps those that stopped being occupied.
   */
  void apply(const std::vector<CellChange>& changes, int occupied_threshold = kDefaultOccupiedThreshold);
  /** @brief Clears the layer and stamps every occupied cell of @p map (same shape). */
  void rebuild(const GridView& map, int occupied_threshold = kDefaultOccupiedThreshold);
  bool clearable() const { return clearable_; }

  uint8_t level(std::size_t index) const { return levels_[index]; }
  const uint8_t* data() const { return levels_.data(); }
  int height() const { return height_; }
  int width() const { return width_; }
  std::size_t size() const { return levels_.size(); }
  double inscribedRadius() const { return inscribed_radius_; }
  double inflationRadius() const { return inflation_radius_; }

  /** @brief The combined costmap of @p map with this layer (kCost* classes), into @p out. */
  void costmap(const GridView& map, int occupied_threshold, uint8_t* out) const;

  /**
   * @brief The level cell (@p row, @p col) would have if only the occupied cells j of @p map with
   * keep(j) were stamped: a local recomputation over the stencil (for the planner's masks).
   */
  template <typename Keep>
  uint8_t levelFrom(const GridView& map, int row, int col, int occupied_threshold, Keep keep) const
  {
    uint8_t best = kLevelNone;
    for (const Offset& o : stencil_)
    {
      const int rr = row - o.dr, cc = col - o.dc;  // stamping (rr, cc) reaches (row, col)
      if (o.level <= best || rr < 0 || cc < 0 || rr >= height_ || cc >= width_)
        continue;
      const std::size_t j = static_cast<std::size_t>(rr) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(cc);
      if (map.data[j] >= occupied_threshold && keep(j))
        best = o.level;
    }
    return best;
  }

private:
  struct Offset
  {
    int dr, dc;
    uint8_t level;
  };
  int height_, width_;
  double inscribed_radius_, inflation_radius_;
  bool clearable_;
  std::vector<Offset> stencil_;
  std::vector<uint8_t> levels_;
  std::vector<uint16_t> inscribed_count_, inflated_count_;  ///< clearable: stamps covering each cell, per level
};

/**
 * @brief A robot's disc for one plan (a teammate, or the planning robot itself). Continuous cell
 * coordinates: cell (r, c) spans [r, r + 1) x [c, c + 1).
 *
 * - *Block*: every cell whose centre lies closer than @p radius to (row, col) is impassable, as an
 *   inscribed cell (so a start inside a disc may escape through it, see
 *   PlannerOptions::escape_radius). 0: no block.
 * - *Mask*: occupied map cells whose square comes closer than @p mask_radius to (row, col) count
 *   as free, and the inflation levels they caused are recomputed without them. A robot's body
 *   cannot overlap a wall, so occupied cells under a robot's disc are that robot as another robot's
 *   lidar mapped it: the mask takes it out of the map for this plan, the block puts it back as the
 *   dynamic obstacle it is (or, for the planning robot itself, not at all). 0: no mask.
 */
struct DiscObstacle
{
  double row = 0.0;
  double col = 0.0;
  double radius = 0.0;       ///< block radius, cells
  double mask_radius = 0.0;  ///< mask radius, cells
};

/** @brief Step cost multiplier through inscribed cells near an impassable start. */
constexpr int kEscapeCostFactor = 10;

/** @brief Planner tuning. */
struct PlannerOptions
{
  /** Step cost multiplier inside inflated cells (>= 1). */
  int inflated_cost_factor = 3;
  /**
   * When the start cell is impassable (the robot stands next to an obstacle seen late), the
   * search may also cross inscribed cells within this many cells of the start, at
   * kEscapeCostFactor times the step cost, so the path first leads the robot away from the
   * obstacle (as move_base's recovery would first free it). Lethal cells are never entered.
   */
  double escape_radius = 6.0;
  int occupied_threshold = kDefaultOccupiedThreshold;
  /**
   * Step cost multiplier for unknown cells; 0 makes them impassable. move_base plans through
   * unknown space by default (allow_unknown), so the simulated navigation can too, at a price
   * that makes known free space preferred.
   */
  int unknown_cost_factor = 0;
};

/**
 * @brief A* from a start cell to the passable cells within a tolerance of a goal point.
 *
 * The heuristic is the octile distance to the goal point minus the tolerance (admissible and
 * consistent); among cells of equal f the most recently queued goes first. Results are
 * deterministic.
 * Buffers are kept between calls and reset only where the last search touched them.
 */
class PathPlanner
{
public:
  explicit PathPlanner(PlannerOptions options = PlannerOptions());

  /**
   * @brief Plans a path on @p map with inflation @p layer (same shape).
   * @param start the robot's cell
   * @param goal_row, goal_col goal point in continuous cell coordinates (cell (r, c) spans
   *        [r, r + 1) x [c, c + 1))
   * @param tolerance cells whose centre lies within this distance (cells) of the goal point are
   *        goals
   * @param path on success: cells from @p start (included) to a goal cell; empty on failure
   * @return false when no goal cell is reachable (move_base would abort)
   */
  bool plan(const GridView& map, const InflationLayer& layer, const Cell& start, double goal_row, double goal_col,
            double tolerance, std::vector<Cell>& path);

  /**
   * @brief As plan() above, around dynamic @p obstacles and within a cost bound.
   * @param obstacles discs that block cells for this plan only (may be empty)
   * @param max_cost give up (return false) when every path to the goal costs more than this, in
   *        straight steps (a straight step costs 1, a diagonal 99/70, times the cell factors); the
   *        bound also bounds the search, so a failed bounded plan is cheap
   */
  bool plan(const GridView& map, const InflationLayer& layer, const Cell& start, double goal_row, double goal_col,
            double tolerance, std::vector<Cell>& path, const std::vector<DiscObstacle>& obstacles,
            double max_cost);

  /** @brief True when a robot's centre may be planned through cell @p index. */
  bool passable(const GridView& map, const InflationLayer& layer, std::size_t index) const
  {
    const int8_t v = map.data[index];
    return v < options_.occupied_threshold && (v >= 0 || options_.unknown_cost_factor > 0) &&
           layer.level(index) != kLevelInscribed;
  }

  /** @brief Cells expanded by the last plan (for benchmarks). */
  std::size_t lastExpanded() const { return expanded_; }

  /** @brief Cost of the last plan's path in straight steps (see plan()); inf after a failure. */
  double lastCost() const { return last_cost_; }

  const PlannerOptions& options() const { return options_; }

private:
  void resetTouched();
  /** Stamps @p obstacles into blocked_ and level_ (after clearing the previous stamps). */
  void stampObstacles(const GridView& map, const InflationLayer& layer, const std::vector<DiscObstacle>& obstacles);

  PlannerOptions options_;
  std::vector<uint32_t> g_;        ///< cost so far, kUnreached when untouched
  std::vector<uint8_t> state_;     ///< 0 untouched, 1 open, 2 closed
  std::vector<uint8_t> parent_;    ///< direction index of the step into the cell, kSeed for seeds
  std::vector<uint32_t> touched_;  ///< cells to reset before the next search
  /**
   * Monotone bucket queue over f = g + h: the heuristic is consistent, so f never decreases
   * along the search and one f value's cells wait in one bucket (LIFO: deeper cells first).
   * A step raises f by at most twice its cost, so kBucketCount circular buckets suffice.
   */
  static constexpr std::size_t kBucketCount = 8192;
  std::vector<std::vector<uint32_t>> buckets_;
  std::vector<uint32_t> f_;        ///< f value a cell was queued with (stale entries are skipped)
  std::size_t expanded_ = 0;
  double last_cost_ = 0.0;
  std::vector<uint8_t> blocked_;          ///< bit 0: blocked, bit 1: masked, bit 2: level overridden
  std::vector<uint8_t> level_;            ///< overriding inflation level where bit 2 is set
  std::vector<uint32_t> blocked_cells_;   ///< cells set in blocked_ (cleared before the next plan)
};

}  // namespace coexplore

#endif  // COEXPLORE_PATH_PLANNER_H
