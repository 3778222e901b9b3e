// TrailSet: the robots' paths, one point per spacing-sized square (frontier_node's
// ~trail_spacing), against simple references on random points.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include "coexplore/trail_set.h"

using namespace coexplore;

namespace
{
using Square = std::pair<long long, long long>;

/** The square of (x, y) among squares of side @p side (the reference: a pair of floors). */
Square squareOf(double x, double y, double side)
{
  return { static_cast<long long>(std::floor(x / side)), static_cast<long long>(std::floor(y / side)) };
}

/** A rotated, shifted map's point-to-cell conversion (as pointToCell does with the origin). */
struct ToCell
{
  double ox, oy, yaw, res;
  Cell operator()(double x, double y) const
  {
    const double dx = x - ox, dy = y - oy;
    const double lx = std::cos(yaw) * dx + std::sin(yaw) * dy;
    const double ly = -std::sin(yaw) * dx + std::cos(yaw) * dy;
    return Cell{ static_cast<int>(std::floor(ly / res)), static_cast<int>(std::floor(lx / res)) };
  }
};
}  // namespace

TEST(TrailSet, RejectsASpacingThatIsNoLength)
{
  for (double bad : { 0.0, -0.05, std::nan(""), std::numeric_limits<double>::infinity() })
    EXPECT_THROW(TrailSet{ bad }, std::invalid_argument) << bad;
  EXPECT_NO_THROW(TrailSet{ 0.05 });
}

TEST(TrailSet, KeepsOnePointPerSquareOnRandomPoints)
{
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial)
  {
    const double s = std::uniform_real_distribution<double>(0.02, 0.5)(rng);
    const double side = s;
    std::uniform_real_distribution<double> coord(-3.0, 3.0);
    std::uniform_int_distribution<int> lattice(-40, 40);
    TrailSet trails(s);
    std::set<Square> seen;
    std::vector<std::pair<double, double>> added;
    for (int k = 0; k < 2000; ++k)
    {
      // a third on the squares' edges, where floor decides
      double x = coord(rng), y = coord(rng);
      if (k % 3 == 0)
        x = lattice(rng) * side;
      const bool fresh = seen.insert(squareOf(x, y, side)).second;
      EXPECT_EQ(trails.add(x, y), fresh) << "trial " << trial << " point " << k;
      added.emplace_back(x, y);
    }
    ASSERT_EQ(trails.size(), seen.size());
    std::set<Square> kept;
    for (const auto& p : trails.points())
      kept.insert(squareOf(p[0], p[1], side));
    EXPECT_EQ(kept, seen) << "kept points in distinct squares, one for every square added";
    // every added point has a kept point within its square's diagonal
    for (const auto& [x, y] : added)
    {
      double nearest = std::numeric_limits<double>::infinity();
      for (const auto& p : trails.points())
        nearest = std::min(nearest, std::hypot(p[0] - x, p[1] - y));
      EXPECT_LE(nearest, s * std::sqrt(2.0) + 1e-12);
    }
  }
}

TEST(TrailSet, IgnoresPointsThatAreNotFinite)
{
  TrailSet trails(0.05);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(trails.add(std::nan(""), 1.0));
  EXPECT_FALSE(trails.add(1.0, inf));
  EXPECT_FALSE(trails.add(-inf, -inf));
  EXPECT_EQ(trails.size(), 0u);
  EXPECT_TRUE(trails.add(1e12, -1e12));  // far out: kept (clamped square), outside any map
  EXPECT_FALSE(trails.add(1e12 + 1.0, -1e12 - 1.0));
  EXPECT_EQ(trails.size(), 1u);
}

TEST(TrailSet, ARobotDrivingTheSameLoopAgainAddsLittle)
{
  // a random closed walk driven ten times, sampled every 0.045 m (the node's 0.1 s at 0.45 m/s),
  // each lap off the first by up to 2 cm sideways (no robot drives a line twice)
  std::mt19937 rng(11);
  std::normal_distribution<double> turn(0.0, 0.3);
  std::uniform_real_distribution<double> wobble(-0.02, 0.02);
  std::vector<std::pair<double, double>> lap;
  double x = 0.0, y = 0.0, heading = 0.0;
  for (int k = 0; k < 1500; ++k)
  {
    heading += turn(rng);
    x += 0.045 * std::cos(heading);
    y += 0.045 * std::sin(heading);
    lap.emplace_back(x, y);
  }
  TrailSet trails(0.05);
  std::vector<std::size_t> sizes;
  std::size_t driven = 0;  // the points a trail of every sample would hold
  for (int n = 0; n < 10; ++n)
  {
    for (const auto& [px, py] : lap)
      trails.add(px + wobble(rng), py + wobble(rng));
    driven += lap.size();
    sizes.push_back(trails.size());
  }
  EXPECT_GT(sizes.front(), 500u);
  // the band around the loop fills up: the tenth lap adds a small share of the first's points,
  // and ten laps hold a fraction of what was driven (a set of exact points would keep them all)
  EXPECT_LT(sizes[9] - sizes[8], sizes.front() / 10) << "lap 10 added " << sizes[9] - sizes[8];
  EXPECT_LT(sizes.back(), driven / 3) << sizes.back() << " of " << driven;
  for (std::size_t n = 1; n < sizes.size(); ++n)
    EXPECT_LE(sizes[n] - sizes[n - 1], sizes[1] - sizes[0] + 50) << "lap " << n + 1;
}

TEST(TrailSet, CellsAreTheDistinctInGridCellsOfItsPointsInTheirFirstOrder)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(-2.0, 6.0);
  TrailSet trails(0.03);
  for (int k = 0; k < 3000; ++k)
    trails.add(coord(rng), coord(rng));
  std::vector<Cell> out;
  // several grids in a row through the same buffer: a mark left behind would drop cells
  const ToCell maps[] = { { 0.0, 0.0, 0.0, 0.05 }, { -1.0, 0.5, 0.3, 0.1 }, { 1.0, -1.0, -0.7, 0.05 },
                          { 0.0, 0.0, 0.0, 0.05 } };
  const int shapes[][2] = { { 80, 60 }, { 30, 90 }, { 120, 120 }, { 80, 60 } };
  for (int m = 0; m < 4; ++m)
  {
    const int h = shapes[m][0], w = shapes[m][1];
    std::vector<Cell> expected;
    std::set<std::pair<int, int>> listed;
    for (const auto& p : trails.points())
    {
      const Cell c = maps[m](p[0], p[1]);
      if (c.row >= 0 && c.col >= 0 && c.row < h && c.col < w && listed.insert({ c.row, c.col }).second)
        expected.push_back(c);
    }
    out.push_back(Cell{ -5, -5 });  // out is cleared first
    trails.cells(maps[m], h, w, out);
    ASSERT_EQ(out.size(), expected.size()) << "map " << m;
    EXPECT_GT(out.size(), 10u) << "map " << m;
    for (std::size_t i = 0; i < out.size(); ++i)
      EXPECT_TRUE(out[i] == expected[i]) << "map " << m << " cell " << i;
  }
  trails.cells(maps[0], 0, 10, out);
  EXPECT_TRUE(out.empty());
}

TEST(TrailSet, ClearForgetsEveryPointAndSquare)
{
  TrailSet trails(0.1);  // (0.51, 0.52) and (0.55, 0.56) share the square [0.5, 0.6)
  EXPECT_TRUE(trails.add(0.51, 0.52));
  EXPECT_FALSE(trails.add(0.55, 0.56));
  trails.clear();
  EXPECT_EQ(trails.size(), 0u);
  EXPECT_TRUE(trails.add(0.55, 0.56));
  ASSERT_EQ(trails.points().size(), 1u);
  EXPECT_DOUBLE_EQ(trails.points()[0][0], 0.55);
}
