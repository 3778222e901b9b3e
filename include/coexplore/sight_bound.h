/**
 * @file sight_bound.h
 * @brief Conservative line of sight for the exploration-time lower bound
 * (coexplore.evaluation.bounds): the smallest value of a field over every cell from which a
 * target cell may be in line of sight.
 *
 * Cells are closed unit squares (cell units). A target cell c is *possibly in sight* of a
 * position p when some straight segment from a point of c's square to p, shorter than the range,
 * avoids the interior of the solid cells, except for at most a penetration depth at its far end
 * (range noise). The test: rays from c's centre at an angular spacing that keeps each ray within
 * one cell of every such segment over its whole length (the centre is within sqrt(1/2) of any
 * point of the square, the rest of the cell covers the angular error at full range). A ray
 * within one cell of a clear segment cannot enter a *core* solid cell (one whose 8 neighbours
 * are solid too), so rays are marched through the grid in steps of one cell and stop only
 * inside a core cell, plus the penetration depth; a step may skip a core cell's corner, which only
 * lengthens the ray. Every cell within 1.5 cells of a marched point (the 5 x 5 block around it)
 * counts as a possible position. Missing obstacles only enlarges the sight set, so the minimum is
 * a lower bound on the minimum over the true sight set.
 */
#ifndef COEXPLORE_SIGHT_BOUND_H
#define COEXPLORE_SIGHT_BOUND_H

#include <cstddef>
#include <cstdint>
#include <vector>

namespace coexplore
{

/**
 * @brief For each target cell: the minimum of @p value over the cells possibly in its sight.
 * @param solid row-major height x width mask, non-zero = solid (the map edge counts as solid)
 * @param value row-major field (e.g. a lower bound on when a robot can first stand in a cell; use
 *        +inf where no robot can stand); the minimum over each 5 x 5 block is taken inside
 * @param targets flat cell indices
 * @param range maximum segment length (cells)
 * @param penetration how far a segment may run on inside solid cells at its far end (cells)
 * @param out resized to targets.size()
 */
void minimumInSight(const uint8_t* solid, const double* value, int height, int width,
                    const std::vector<uint32_t>& targets, double range, double penetration,
                    std::vector<double>& out);

/** @brief The angular spacing (radians) minimumInSight uses for @p range (cells). */
double sightRaySpacing(double range);

}  // namespace coexplore

#endif  // COEXPLORE_SIGHT_BOUND_H
