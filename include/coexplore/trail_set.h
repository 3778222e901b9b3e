/**
 * @file trail_set.h
 * @brief Where the robots' bodies have been: points of their paths in the map frame, kept one
 * per spacing x spacing square, so the set grows with the area driven, not with the time.
 *
 * frontier_node frees the occupied cells around these points as it does around the robots'
 * current poses (FrontierCycle::run's trail): on SLAM maps a teammate's lidar maps a robot where
 * it stood, and where nothing sees that place again the stale body stays in the map. Every
 * map converts the whole set into cells, and every cell costs a disc of checks, so a set that
 * grew with each pass through a corridor made a long run's cycles ever slower (50 robots driving
 * for an hour: millions of points). Here a point is kept only when no kept point lies in its
 * spacing-wide square: a robot that comes back adds only the squares it had not covered, and a
 * kept point stands for the path points of its square (within spacing * sqrt(2) of them).
 * frontier_node offers it each robot's samples a spacing apart (its earlier rule), so a run
 * keeps no more points than before, and one that goes on keeps no more than the area allows.
 */
#ifndef COEXPLORE_TRAIL_SET_H
#define COEXPLORE_TRAIL_SET_H

#include <array>
#include <cstddef>
#include <cstdint>
#include <unordered_set>
#include <vector>

#include "coexplore/grid.h"

namespace coexplore
{

/**
 * @brief A set of path points (metres, one frame), at most one per spacing-wide square of that
 * frame's axis-aligned lattice.
 */
class TrailSet
{
public:
  /**
   * @brief An empty set whose squares are @p spacing metres wide.
   * @throws std::invalid_argument unless @p spacing is a finite length > 0
   */
  explicit TrailSet(double spacing);

  /**
   * @brief Adds (@p x, @p y) unless a kept point lies in its square (or it is not finite).
   * @return whether the point was kept
   */
  bool add(double x, double y);

  /** @brief Forgets every point (a new frame: the old points would be somewhere else). */
  void clear();

  /** @brief The number of points kept. */
  std::size_t size() const { return points_.size(); }

  /** @brief The width of a square (m). */
  double spacing() const { return spacing_; }

  /** @brief The kept points in the order they came. */
  const std::vector<std::array<double, 2>>& points() const { return points_; }

  /**
   * @brief The distinct cells of a @p height x @p width grid that hold a kept point, in the
   * order of their first point, into @p out (cleared first; a reused buffer marks the cells).
   * @param to_cell the map's point-to-cell conversion, called as to_cell(x, y) -> Cell
   */
  template <typename ToCell>
  void cells(const ToCell& to_cell, int height, int width, std::vector<Cell>& out)
  {
    out.clear();
    if (height <= 0 || width <= 0)
      return;
    const auto mark = [&](const Cell& c) -> uint8_t& {
      return marks_[static_cast<std::size_t>(c.row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(c.col)];
    };
    marks_.resize(static_cast<std::size_t>(height) * static_cast<std::size_t>(width), 0);
    for (const std::array<double, 2>& p : points_)
    {
      const Cell c = to_cell(p[0], p[1]);
      if (c.row < 0 || c.col < 0 || c.row >= height || c.col >= width || mark(c))
        continue;
      mark(c) = 1;
      out.push_back(c);
    }
    for (const Cell& c : out)  // the marks stay all zero between calls, for any grid shape
      mark(c) = 0;
  }

private:
  /** @brief The square of (@p x, @p y) as one 64-bit key (lattice indices clamped to 32 bits). */
  uint64_t squareOf(double x, double y) const;

  double spacing_;
  std::vector<std::array<double, 2>> points_;
  std::unordered_set<uint64_t> squares_;
  std::vector<uint8_t> marks_;  ///< all zero between calls of cells()
};

}  // namespace coexplore

#endif  // COEXPLORE_TRAIL_SET_H
