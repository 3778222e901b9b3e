/**
 * @file ray_casting.h
 * @brief 2D lidar simulation: exact grid traversal (Amanatides & Woo) of beams against a
 * ground-truth occupancy grid.
 *
 * Geometry: cell (row, col) covers x in [origin_x + col * res, origin_x + (col + 1) * res) and
 * y in [origin_y + row * res, ...), as in nav_msgs/OccupancyGrid with a zero origin yaw. A beam
 * stops at the boundary of the first *solid* cell it enters; solid means occupied
 * (>= occupied_threshold) or unknown, because unknown cells of a world image count as walls
 * (coexplore.sim.world). Cells outside the grid are empty space by default (a beam that leaves the grid
 * without a hit has no return, range_max); with edge_is_wall the map edge is a wall for rays as it
 * is for motion (Stage's `boundary 1`). A scan may also see disc bodies (the other robots, see
 * bodies.h), intersected exactly.
 */
#ifndef COEXPLORE_RAY_CASTING_H
#define COEXPLORE_RAY_CASTING_H

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "coexplore/grid.h"

namespace coexplore
{

class DiscBodies;

/** @brief Metric placement of a grid: metres per cell and the map-frame corner of cell (0, 0). */
struct GridGeometry
{
  double resolution = 0.05;  ///< metres per cell (> 0)
  double origin_x = 0.0;     ///< x of the lower-left corner of cell (0, 0), metres
  double origin_y = 0.0;     ///< y of the lower-left corner of cell (0, 0), metres

  /** @brief Map-frame x (metres) -> continuous column coordinate (cell units). */
  double toCellX(double x) const { return (x - origin_x) / resolution; }
  /** @brief Map-frame y (metres) -> continuous row coordinate (cell units). */
  double toCellY(double y) const { return (y - origin_y) / resolution; }
  /** @brief Throws std::invalid_argument unless the resolution is a positive finite number. */
  void validate() const
  {
    if (!(resolution > 0.0) || !std::isfinite(resolution))
      throw std::invalid_argument("resolution must be a positive number of metres per cell, got " +
                                  std::to_string(resolution));
  }
};

/**
 * @brief Planar lidar model (the simulator's defaults, coexplore.sim.params: 240 degrees, 683 beams, 0.03-10.6 m).
 *
 * Beam k points at angle_min + k * angleIncrement() relative to the sensor's heading, with
 * angle_min = -fov / 2 and the last beam at +fov / 2 (as sensor_msgs/LaserScan).
 */
struct LidarConfig
{
  int beam_count = 683;
  double fov = 240.0 * M_PI / 180.0;  ///< radians, centred on the heading
  double range_min = 0.03;            ///< metres; shorter readings are invalid
  double range_max = 10.6;            ///< metres; a beam without a hit reports exactly this

  double angleMin() const { return -0.5 * fov; }
  double angleIncrement() const { return beam_count > 1 ? fov / (beam_count - 1) : 0.0; }
  /** @brief Throws std::invalid_argument naming the bad field. */
  void validate() const;
};

/**
 * @brief Steps through the cells a ray crosses, in order (Amanatides & Woo 1987).
 *
 * Coordinates are in cell units (column = x, row = y). The ray casters and the scan integrator
 * share this class, so a beam is mapped through exactly the cells it was cast through.
 */
class GridRay
{
public:
  /** @brief Starts a ray at continuous cell coordinates (cx, cy) with unit direction (dx, dy). */
  GridRay(double cx, double cy, double dx, double dy)
  {
    col_ = static_cast<int>(std::floor(cx));
    row_ = static_cast<int>(std::floor(cy));
    constexpr double inf = std::numeric_limits<double>::infinity();
    if (dx > 0.0)
    {
      step_col_ = 1;
      t_delta_x_ = 1.0 / dx;
      t_max_x_ = (col_ + 1 - cx) * t_delta_x_;
    }
    else if (dx < 0.0)
    {
      step_col_ = -1;
      t_delta_x_ = -1.0 / dx;
      t_max_x_ = (cx - col_) * t_delta_x_;
    }
    else
    {
      step_col_ = 0;
      t_delta_x_ = inf;
      t_max_x_ = inf;
    }
    if (dy > 0.0)
    {
      step_row_ = 1;
      t_delta_y_ = 1.0 / dy;
      t_max_y_ = (row_ + 1 - cy) * t_delta_y_;
    }
    else if (dy < 0.0)
    {
      step_row_ = -1;
      t_delta_y_ = -1.0 / dy;
      t_max_y_ = (cy - row_) * t_delta_y_;
    }
    else
    {
      step_row_ = 0;
      t_delta_y_ = inf;
      t_max_y_ = inf;
    }
  }

  int row() const { return row_; }
  int col() const { return col_; }
  int stepRow() const { return step_row_; }
  int stepCol() const { return step_col_; }
  double tMaxX() const { return t_max_x_; }
  double tMaxY() const { return t_max_y_; }
  double tDeltaX() const { return t_delta_x_; }
  double tDeltaY() const { return t_delta_y_; }
  /** @brief Distance along the ray (cell units) at which it enters the current cell. */
  double entry() const { return t_entry_; }
  /** @brief Distance along the ray (cell units) at which it leaves the current cell. */
  double exit() const { return t_max_x_ < t_max_y_ ? t_max_x_ : t_max_y_; }

  /** @brief Moves to the next cell along the ray (ties at exact corners step in x first). */
  void advance()
  {
    if (t_max_x_ <= t_max_y_)
    {
      t_entry_ = t_max_x_;
      t_max_x_ += t_delta_x_;
      col_ += step_col_;
    }
    else
    {
      t_entry_ = t_max_y_;
      t_max_y_ += t_delta_y_;
      row_ += step_row_;
    }
  }

private:
  int row_ = 0, col_ = 0;
  int step_row_ = 0, step_col_ = 0;
  double t_max_x_ = 0.0, t_max_y_ = 0.0;
  double t_delta_x_ = 0.0, t_delta_y_ = 0.0;
  double t_entry_ = 0.0;
};

/**
 * @brief Casts lidar scans against a ground-truth grid.
 *
 * Keeps its own solid mask (1 byte per cell), so the source grid may go away after
 * construction. Beam direction tables are cached per LidarConfig; scans reuse the output buffer.
 */
class RayCaster
{
public:
  /**
   * @param world ground-truth grid (occupied >= occupied_threshold; unknown counts as solid)
   * @param geometry resolution and origin of @p world
   * @param edge_is_wall a beam reaching the map edge returns a hit there (else no return)
   */
  RayCaster(const GridView& world, const GridGeometry& geometry,
            int occupied_threshold = kDefaultOccupiedThreshold, bool edge_is_wall = false);

  /**
   * @brief Range (metres) from (x, y) along @p angle (map frame) to the first solid cell.
   * Returns @p max_range when nothing solid starts within @p max_range, 0 when (x, y) is
   * itself in a solid cell.
   */
  double castBeam(double x, double y, double angle, double max_range) const;

  /**
   * @brief One scan from a sensor at (x, y) with heading @p yaw (map frame).
   * @param ranges resized to config.beam_count; beams without a hit hold exactly range_max, hits
   *        lie strictly below it. Double ranges are exact to rounding, so integrating them marks
   *        exactly the cells cast through; float ranges (sensor_msgs/LaserScan) lose about 1e-5
   *        cells, which matters only for beams that clip a cell's corner (see ScanIntegrator).
   */
  void scan(double x, double y, double yaw, const LidarConfig& config, std::vector<double>& ranges);
  /** @brief Same with float ranges, as sensor_msgs/LaserScan holds them. */
  void scan(double x, double y, double yaw, const LidarConfig& config, std::vector<float>& ranges);

  /**
   * @brief One scan that also sees the discs of @p bodies (all but body @p exclude, the sensor's
   * own robot; -1 for none): each beam returns the nearer of its grid hit and its exact entry
   * into a disc. Discs farther than range_max are culled once per scan and each remaining disc
   * is tested only against the beams of its angular sector, so the cost is O(bodies + beams hit),
   * not O(bodies) per beam. With @p bodies null this is scan() above exactly.
   * @param returned_by when given, resized to config.beam_count and set per beam to the index of
   *        the body whose disc returned it, -1 where the grid did (or nothing): what a robot filter
   *        needs to keep teammates out of a map (ScanIntegrator::integrateLogOdds' unmapped).
   */
  void scan(double x, double y, double yaw, const LidarConfig& config, std::vector<double>& ranges,
            const DiscBodies* bodies, int exclude, std::vector<int32_t>* returned_by = nullptr);
  /** @brief Same with float ranges. */
  void scan(double x, double y, double yaw, const LidarConfig& config, std::vector<float>& ranges,
            const DiscBodies* bodies, int exclude, std::vector<int32_t>* returned_by = nullptr);

  /** @brief True when cell (row, col) is solid; cells outside the grid are not. */
  bool solid(int row, int col) const
  {
    return row >= 0 && col >= 0 && row < height_ && col < width_ && mask_[paddedIndex(row, col)] == kSolid;
  }

  int height() const { return height_; }
  int width() const { return width_; }
  bool edgeIsWall() const { return edge_is_wall_; }
  const GridGeometry& geometry() const { return geometry_; }

private:
  /** Cast in cell units with a unit direction; returns the hit distance in cells or max_cells. */
  double castCells(double cx, double cy, double dx, double dy, double max_cells) const;
  template <typename T>
  void scanImpl(double x, double y, double yaw, const LidarConfig& config, std::vector<T>& ranges,
                const DiscBodies* bodies, int exclude, std::vector<int32_t>* returned_by);
  /** Fills limits_ with each beam's nearest disc entry (cells; max_cells without one). */
  void castBodies(double cx, double cy, double yaw, const LidarConfig& config, double max_cells,
                  const DiscBodies& bodies, int exclude);
  void cacheDirections(const LidarConfig& config);

  static constexpr uint8_t kOpen = 0, kSolid = 1, kOutside = 2;
  /** Index into mask_, which has a one-cell kOutside border around the grid. */
  std::size_t paddedIndex(int row, int col) const
  {
    return static_cast<std::size_t>(row + 1) * static_cast<std::size_t>(width_ + 2) + static_cast<std::size_t>(col + 1);
  }

  int height_ = 0;
  int width_ = 0;
  GridGeometry geometry_;
  bool edge_is_wall_ = false;
  std::vector<uint8_t> mask_;  ///< kOpen / kSolid per cell, kOutside on the border
  // Beam angle table of the last config used by scan().
  LidarConfig cached_config_;
  bool have_cache_ = false;
  std::vector<double> cos_offsets_, sin_offsets_;
  std::vector<double> limits_;  ///< per-beam disc entry (cells) of the current scan
  std::vector<int32_t> limit_bodies_;  ///< per beam: the body of that entry, -1 without one
};

/** @brief Cosines and sines of a lidar's beam offsets (shared by casting and integration). */
void beamOffsets(const LidarConfig& config, std::vector<double>& cos_offsets, std::vector<double>& sin_offsets);

/**
 * @brief Unit direction of a beam with offset (cos_offset, sin_offset) from a heading with
 * (cos_yaw, sin_yaw). Casting and integration both use this, so they trace identical rays.
 */
inline void beamDirection(double cos_yaw, double sin_yaw, double cos_offset, double sin_offset, double& dx,
                          double& dy)
{
  dx = cos_yaw * cos_offset - sin_yaw * sin_offset;
  dy = sin_yaw * cos_offset + cos_yaw * sin_offset;
}

/**
 * @brief Converts a hit distance in cells to the range a scan reports (metres, as T): strictly
 * below range_max, because a reading of exactly range_max means "no return".
 */
template <typename T>
inline T hitRange(double t_cells, double resolution, double range_max)
{
  const T r = static_cast<T>(t_cells * resolution);
  const T r_max = static_cast<T>(range_max);
  return r < r_max ? r : std::nextafter(r_max, static_cast<T>(0));
}

}  // namespace coexplore

#endif  // COEXPLORE_RAY_CASTING_H
