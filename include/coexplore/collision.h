/**
 * @file collision.h
 * @brief Exact disc-versus-grid collision test for the simulated robots' circular footprints.
 */
#ifndef COEXPLORE_COLLISION_H
#define COEXPLORE_COLLISION_H

#include <cstdint>
#include <vector>

#include "coexplore/grid.h"
#include "coexplore/ray_casting.h"

namespace coexplore
{

/**
 * @brief Tells whether a disc overlaps a solid cell of a ground-truth grid.
 *
 * Solid means occupied or unknown (as for ray casting); cells outside the grid are solid too,
 * so robots never leave the map. A disc overlaps a cell when the distance from its centre to the
 * cell's square is strictly less than its radius (touching is allowed).
 */
class FootprintChecker
{
public:
  FootprintChecker(const GridView& world, const GridGeometry& geometry,
                   int occupied_threshold = kDefaultOccupiedThreshold);

  /** @brief True when the disc at (x, y) (map frame, metres) of @p radius overlaps a solid cell. */
  bool collides(double x, double y, double radius) const;

  /** @brief True when cell (row, col) is solid (outside the grid included). */
  bool solid(int row, int col) const
  {
    return row < 0 || col < 0 || row >= height_ || col >= width_ ||
           solid_[static_cast<std::size_t>(row) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(col)];
  }

  const GridGeometry& geometry() const { return geometry_; }

private:
  int height_ = 0;
  int width_ = 0;
  GridGeometry geometry_;
  std::vector<uint8_t> solid_;
};

}  // namespace coexplore

#endif  // COEXPLORE_COLLISION_H
