/**
 * @file coarse_grid.h
 * @brief A coarser copy of an occupancy grid for distance computation on very large maps.
 *
 * With factor k every k x k block becomes one cell: occupied when any of its cells is occupied
 * (so walls never leak), else free when any is free, else unknown. Passages narrower than about
 * 2k cells can close; distances come back in fine cells. The accuracy against full resolution is
 * measured in test/gtest/test_wavefront.cpp and bench/frontier_bench.py.
 */
#ifndef COEXPLORE_COARSE_GRID_H
#define COEXPLORE_COARSE_GRID_H

#include <cstdint>
#include <vector>

#include "coexplore/grid.h"

namespace coexplore
{

/** @brief Owns a downsampled grid and maps fine cells onto it. */
class CoarseGrid
{
public:
  /** @brief Rebuilds from @p fine with block size @p factor (>= 1). */
  void build(const GridView& fine, int factor, int occupied_threshold = kDefaultOccupiedThreshold);

  /** @brief View of the coarse grid (valid until the next build). */
  GridView view() const { return GridView(cells_.data(), height_, width_); }

  /**
   * @brief The coarse cell standing for a fine cell: its own block when the wave can enter it,
   * else the nearest enterable block among the 8 around it, else its own block.
   */
  Cell toCoarse(const Cell& fine, int occupied_threshold = kDefaultOccupiedThreshold) const;

  int factor() const { return factor_; }

private:
  std::vector<int8_t> cells_;
  int height_ = 0;
  int width_ = 0;
  int factor_ = 1;
};

}  // namespace coexplore

#endif  // COEXPLORE_COARSE_GRID_H
