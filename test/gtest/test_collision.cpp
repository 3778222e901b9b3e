// Disc footprint collision against a brute-force reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "coexplore/collision.h"

using coexplore::FootprintChecker;
using coexplore::GridGeometry;
using coexplore::GridView;

TEST(Collision, MatchesBruteForceOnRandomGrids)
{
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double res = 0.05;
  for (int trial = 0; trial < 5; ++trial)
  {
    const int h = 30, w = 35;
    std::vector<int8_t> g(static_cast<std::size_t>(h * w), 0);
    for (auto& v : g)
    {
      const double u = unit(rng);
      v = u < 0.03 ? 100 : (u < 0.04 ? -1 : 0);
    }
    const GridGeometry geo{ res, 0.7, -0.3 };
    FootprintChecker checker(GridView(g.data(), h, w), geo);
    for (int k = 0; k < 400; ++k)
    {
      const double cx = unit(rng) * (w + 4) - 2, cy = unit(rng) * (h + 4) - 2;  // some off the grid
      const double radius_cells = 0.5 + unit(rng) * 4;
      // Reference: distance from the centre to every solid square, off-grid cells included.
      bool expected = false;
      for (int r = -6; r < h + 6 && !expected; ++r)
        for (int c = -6; c < w + 6 && !expected; ++c)
        {
          const bool solid = r < 0 || c < 0 || r >= h || c >= w || g[static_cast<std::size_t>(r * w + c)] != 0;
          if (!solid)
            continue;
          const double nx = std::clamp(cx, static_cast<double>(c), c + 1.0);
          const double ny = std::clamp(cy, static_cast<double>(r), r + 1.0);
          expected = std::hypot(nx - cx, ny - cy) < radius_cells;
        }
      EXPECT_EQ(checker.collides(geo.origin_x + cx * res, geo.origin_y + cy * res, radius_cells * res), expected)
          << "trial " << trial << " at (" << cx << ", " << cy << ") r " << radius_cells;
    }
  }
}

TEST(Collision, TouchingIsAllowed)
{
  std::vector<int8_t> g(10 * 10, 0);
  g[5 * 10 + 7] = 100;  // cell (5, 7): x in [7, 8)
  FootprintChecker checker(GridView(g.data(), 10, 10), GridGeometry{ 1.0, 0.0, 0.0 });
  EXPECT_FALSE(checker.collides(5.0, 5.5, 2.0));   // exactly touching the face x = 7
  EXPECT_TRUE(checker.collides(5.01, 5.5, 2.0));
  EXPECT_TRUE(checker.collides(7.5, 5.5, 0.0));    // a point inside the cell
  EXPECT_FALSE(checker.collides(6.5, 5.5, 0.0));
}
