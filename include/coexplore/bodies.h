/**
 * @file bodies.h
 * @brief The simulated robots as solid discs: a spatial hash of disc bodies for robot-robot
 * collision tests, proximity counts and the lidar's view of the other robots.
 *
 * Positions are map-frame metres (the geometry of the world grid). Two discs overlap when the
 * distance between their centres is strictly less than the sum of their radii (touching is
 * allowed, as for walls in FootprintChecker). A body that is not alive (a killed robot) stays
 * where it is as an obstacle; only proximity counts skip it.
 */
#ifndef COEXPLORE_BODIES_H
#define COEXPLORE_BODIES_H

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "coexplore/ray_casting.h"

namespace coexplore
{

/**
 * @brief Distance along a ray from (ox, oy) with unit direction (dx, dy) to where it enters the
 * disc at (cx, cy) of @p radius; +infinity when it misses (or the disc lies behind), 0 when the
 * origin lies inside the disc. Any consistent length unit (the caster uses cells).
 */
inline double rayDiscEntry(double ox, double oy, double dx, double dy, double cx, double cy, double radius)
{
  const double fx = ox - cx, fy = oy - cy;
  const double c = fx * fx + fy * fy - radius * radius;
  if (c <= 0.0)
    return 0.0;
  const double b = fx * dx + fy * dy;  // t of the closest approach is -b
  if (b >= 0.0)
    return std::numeric_limits<double>::infinity();
  const double disc = b * b - c;
  if (disc < 0.0)
    return std::numeric_limits<double>::infinity();
  // c / (-b + sqrt(disc)) equals -b - sqrt(disc) without its cancellation near grazing origins.
  return c / (-b + std::sqrt(disc));
}

/**
 * @brief Disc bodies in a uniform spatial hash (buckets of @p bucket_size metres over the grid's
 * extent; positions beyond it fall into the edge buckets, which keeps every query exact).
 *
 * Queries visit only the buckets within reach, so a collision test or a proximity count costs
 * O(bodies nearby), not O(bodies).
 */
class DiscBodies
{
public:
  /**
   * @param geometry resolution and origin of the world grid
   * @param height rows of the world grid
   * @param width columns of the world grid
   * @param bucket_size side of a hash bucket (metres, > 0); about the robots' diameter or the
   *        proximity distance, whichever is larger
   */
  DiscBodies(const GridGeometry& geometry, int height, int width, double bucket_size = 1.0);

  /** @brief Adds a live disc; returns its index (0, 1, ... in order of addition). */
  int add(double x, double y, double radius);
  /** @brief Moves body @p index to (x, y). */
  void setPosition(int index, double x, double y);
  /** @brief Marks body @p index alive or dead (a dead body still blocks). */
  void setAlive(int index, bool alive);

  std::size_t size() const { return bodies_.size(); }
  double x(int index) const { return body(index).x; }
  double y(int index) const { return body(index).y; }
  double radius(int index) const { return body(index).radius; }
  bool alive(int index) const { return body(index).alive; }
  double maxRadius() const { return max_radius_; }

  /** @brief Index of a body (other than @p index) that body @p index would overlap at (x, y), or -1. */
  int firstOverlap(int index, double x, double y) const;
  /** @brief True when body @p index at (x, y) would overlap another body, live or dead. */
  bool overlaps(int index, double x, double y) const { return firstOverlap(index, x, y) >= 0; }
  /** @brief Number of live bodies with another live body whose centre is within @p distance (<=). */
  std::size_t countNear(double distance) const;

  /**
   * @brief Calls @p visit(j) for every body j whose bucket lies within @p reach metres of (x, y)
   * in each axis (a superset of the bodies with centres within @p reach; callers test exactly).
   */
  template <typename Visit>
  void forEachCandidate(double x, double y, double reach, Visit visit) const
  {
    const int c0 = bucketCol(x - reach), c1 = bucketCol(x + reach);
    const int r0 = bucketRow(y - reach), r1 = bucketRow(y + reach);
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c)
        for (const int j : buckets_[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_) +
                                    static_cast<std::size_t>(c)])
          visit(j);
  }

private:
  struct Body
  {
    double x = 0.0, y = 0.0, radius = 0.0;
    bool alive = true;
    std::size_t bucket = 0;
  };

  const Body& body(int index) const;
  int bucketCol(double x) const;
  int bucketRow(double y) const;
  std::size_t bucketOf(double x, double y) const
  {
    return static_cast<std::size_t>(bucketRow(y)) * static_cast<std::size_t>(cols_) +
           static_cast<std::size_t>(bucketCol(x));
  }

  double origin_x_ = 0.0, origin_y_ = 0.0, bucket_size_ = 1.0;
  int rows_ = 1, cols_ = 1;
  double max_radius_ = 0.0;
  std::vector<Body> bodies_;
  std::vector<std::vector<int>> buckets_;  ///< body indices per bucket, row-major
};

}  // namespace coexplore

#endif  // COEXPLORE_BODIES_H
