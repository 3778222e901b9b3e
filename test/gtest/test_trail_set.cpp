// TrailSet: the robots' paths, one point per spacing-sized square (frontier_node's
// ~trail_spacing), against simple references on random points.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "coexplore/trail_set.h"

using namespace coexplore;

namespace
{
using Square = std::pair<long long, long long>;

Square squareOf(double x, double y, double s)
{
  return { static_cast<long long>(std::floor(x / s)), static_cast<long long>(std::floor(y / s)) };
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
        x = lattice(rng) * s;
      const bool fresh = seen.insert(squareOf(x, y, s)).second;
      EXPECT_EQ(trails.add(x, y), fresh) << "trial " << trial << " point " << k;
      added.emplace_back(x, y);
    }
    ASSERT_EQ(trails.size(), seen.size());
    std::set<Square> kept;
    for (const auto& p : trails.points())
      kept.insert(squareOf(p[0], p[1], s));
    EXPECT_EQ(kept, seen) << "kept points in distinct squares, one for every square added";
    // every added point has a kept point within the diagonal of its square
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

TEST(TrailSet, ARobotDrivingTheSameLoopAgainAddsNothing)
{
  // a random closed walk driven ten times, sampled every 0.045 m (the node's 0.1 s at 0.45 m/s)
  std::mt19937 rng(11);
  std::normal_distribution<double> turn(0.0, 0.3);
  std::vector<std::pair<double, double>> lap;
  double x = 0.0, y = 0.0, heading = 0.0;
  for (int k = 0; k < 1500; ++k)
  {
    heading += turn(rng);
    x += 0.045 * std::cos(heading);
    y += 0.045 * std::sin(heading);
    lap.emplace_back(x, y);
  }
  for (int k = static_cast<int>(lap.size()) - 1; k >= 0; --k)  // and back along it: closed
    lap.push_back(lap[static_cast<std::size_t>(k)]);
  TrailSet trails(0.05);
  std::vector<std::size_t> sizes;
  for (int n = 0; n < 10; ++n)
  {
    for (const auto& [px, py] : lap)
      trails.add(px, py);
    sizes.push_back(trails.size());
  }
  EXPECT_GT(sizes.front(), 100u);
  EXPECT_LT(sizes.front(), lap.size());
  for (std::size_t n = 1; n < sizes.size(); ++n)
    EXPECT_EQ(sizes[n], sizes.front()) << "lap " << n + 1 << " added points";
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
  TrailSet trails(0.1);
  EXPECT_TRUE(trails.add(0.51, 0.52));
  EXPECT_FALSE(trails.add(0.55, 0.58));
  trails.clear();
  EXPECT_EQ(trails.size(), 0u);
  EXPECT_TRUE(trails.add(0.55, 0.58));
  ASSERT_EQ(trails.points().size(), 1u);
  EXPECT_DOUBLE_EQ(trails.points()[0][0], 0.55);
}
