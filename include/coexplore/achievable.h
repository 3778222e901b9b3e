/**
 * @file achievable.h
 * @brief Achievable coverage: which cells of a world a robot of a given footprint can see from
 * the poses it can reach (the denominator that tells "99.8 % of what this robot could see").
 *
 * Reachable poses are the configuration-space cells of the ground truth (configuration_space.h:
 * cells where the disc fits, 8-connected without cutting an impassable corner) connected to the
 * start cells. A target cell is visible when a straight line from its centre to a reachable
 * cell crosses only non-solid cells and is at most @p range cells long (the lidar's range;
 * the robot turns, so direction does not matter). Computed by casting rays from the boundary
 * cells of the reachable set (a line from a reachable cell leaves that set for the last time at
 * one). Two approximations, both documented in docs/evaluation.md: lines are sampled every
 * kViewRayStep cells (a line grazing the corner of a solid cell may pass), and each boundary
 * cell casts a fixed fan of at most 720 rays, so a far gap seen at a grazing angle can be
 * missed.
 */
#ifndef COEXPLORE_ACHIEVABLE_H
#define COEXPLORE_ACHIEVABLE_H

#include <cstdint>
#include <vector>

#include "coexplore/grid.h"

namespace coexplore
{

/**
 * @brief Marks the cells of @p candidates (row-major, non-zero = consider) visible from the
 * reachable poses.
 * @param truth ground truth: occupied (>= @p occupied_threshold) and unknown cells are solid
 * @param starts start cells (each one's escape cell is used when its own is inscribed)
 * @param radius footprint radius in cells
 * @param range lidar range in cells
 * @param out resized to truth.size(): 1 where visible (reachable candidates included)
 * @return the number of visible candidate cells
 */
std::size_t visibleFromReachable(const GridView& truth, const std::vector<Cell>& starts, double radius,
                                 double range, const std::vector<uint8_t>& candidates, std::vector<uint8_t>& out,
                                 int occupied_threshold = kDefaultOccupiedThreshold);

}  // namespace coexplore

#endif  // COEXPLORE_ACHIEVABLE_H
