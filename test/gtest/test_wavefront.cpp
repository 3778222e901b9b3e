#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "coexplore/frontier_cycle.h"
#include "coexplore/wavefront.h"
#include "reference.h"

using coexplore::Cell;
using coexplore::GridView;
using coexplore::Wavefront;

namespace
{
const double kInf = std::numeric_limits<double>::infinity();
const double kTol = coexplore::kWavefrontRelativeError + 1e-9;

void expectClose(double fast, double ref, const char* what)
{
  if (std::isinf(ref))
  {
    EXPECT_TRUE(std::isinf(fast)) << what << ": expected inf, got " << fast;
    return;
  }
  ASSERT_FALSE(std::isinf(fast)) << what << ": expected " << ref << ", got inf";
  EXPECT_GE(fast, ref - 1e-9) << what;
  EXPECT_LE(fast, ref * (1.0 + kTol) + 1e-9) << what;
}
}  // namespace

TEST(Wavefront, OpenFieldStraightAndDiagonal)
{
  std::vector<int8_t> g(10 * 10, 0);
  GridView grid(g.data(), 10, 10);
  Wavefront wave;
  std::vector<double> out;
  wave.distances(grid, { Cell{ 0, 0 } }, { Cell{ 0, 9 }, Cell{ 9, 9 }, Cell{ 3, 5 }, Cell{ 0, 0 } }, out);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_DOUBLE_EQ(out[0], 9.0);
  EXPECT_NEAR(out[1], 9.0 * std::sqrt(2.0), 9.0 * std::sqrt(2.0) * kTol);
  EXPECT_NEAR(out[2], 2.0 + 3.0 * std::sqrt(2.0), 0.01);
  EXPECT_DOUBLE_EQ(out[3], 0.0);
}

TEST(Wavefront, NoCornerCutting)
{
  // . #
  // # .   the two free cells touch only at an occupied corner: unreachable.
  std::vector<int8_t> g = { 0, 100, 100, 0 };
  Wavefront wave;
  std::vector<double> out;
  wave.distances(GridView(g.data(), 2, 2), { Cell{ 0, 0 } }, { Cell{ 1, 1 } }, out);
  EXPECT_TRUE(std::isinf(out[0]));
  // One occupied side is still a cut corner: must go around (2 straight steps).
  std::vector<int8_t> g2 = { 0, 0, 100, 0 };
  wave.distances(GridView(g2.data(), 2, 2), { Cell{ 0, 0 } }, { Cell{ 1, 1 } }, out);
  EXPECT_DOUBLE_EQ(out[0], 2.0);
  // Unknown sides do not block: a staircase traced by one lidar beam stays connected.
  std::vector<int8_t> g3 = { 0, -1, -1,  //
                             -1, 0, -1,  //
                             -1, -1, 0 };
  wave.distances(GridView(g3.data(), 3, 3), { Cell{ 0, 0 } }, { Cell{ 2, 2 } }, out);
  EXPECT_NEAR(out[0], 2.0 * std::sqrt(2.0), 1e-3);
  // ... but one occupied side among unknown ones does.
  std::vector<int8_t> g4 = { 0, 100, -1, 0 };
  wave.distances(GridView(g4.data(), 2, 2), { Cell{ 0, 0 } }, { Cell{ 1, 1 } }, out);
  EXPECT_TRUE(std::isinf(out[0]));
}

TEST(Wavefront, UnreachableAndSourceOnObstacle)
{
  std::vector<int8_t> g = { 0, 0, 100, 0, 0,  //
                            0, 0, 100, 0, 0 };
  Wavefront wave;
  std::vector<double> out;
  wave.distances(GridView(g.data(), 2, 5), { Cell{ 0, 0 }, Cell{ 0, 2 } }, { Cell{ 1, 1 }, Cell{ 0, 4 } }, out);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_NEAR(out[0], std::sqrt(2.0), 1e-3);
  EXPECT_TRUE(std::isinf(out[1]));  // behind the wall
  EXPECT_TRUE(std::isinf(out[2]));  // source inside the wall reaches nothing
  EXPECT_TRUE(std::isinf(out[3]));
}

TEST(Wavefront, UnknownBlocksUnlessAllowedAndSourceMayBeUnknown)
{
  std::vector<int8_t> g = { 0, -1, 0 };
  std::vector<double> out;
  Wavefront strict;
  strict.distances(GridView(g.data(), 1, 3), { Cell{ 0, 0 } }, { Cell{ 0, 2 } }, out);
  EXPECT_TRUE(std::isinf(out[0]));
  Wavefront lenient(coexplore::TraversalOptions{ 65, true });
  lenient.distances(GridView(g.data(), 1, 3), { Cell{ 0, 0 } }, { Cell{ 0, 2 } }, out);
  EXPECT_DOUBLE_EQ(out[0], 2.0);
  // A robot standing on a still-unknown cell starts its wave there.
  strict.distances(GridView(g.data(), 1, 3), { Cell{ 0, 1 } }, { Cell{ 0, 0 }, Cell{ 0, 2 } }, out);
  EXPECT_DOUBLE_EQ(out[0], 1.0);
  EXPECT_DOUBLE_EQ(out[1], 1.0);
}

TEST(Wavefront, OutOfRangeThrows)
{
  std::vector<int8_t> g(4, 0);
  Wavefront wave;
  std::vector<double> out;
  EXPECT_THROW(wave.distances(GridView(g.data(), 2, 2), { Cell{ 2, 0 } }, { Cell{ 0, 0 } }, out), std::out_of_range);
  EXPECT_THROW(wave.distances(GridView(g.data(), 2, 2), { Cell{ 0, 0 } }, { Cell{ 0, -1 } }, out), std::out_of_range);
}

TEST(Wavefront, MatchesDijkstraOnRandomGrids)
{
  std::mt19937 rng(7);
  Wavefront wave;
  std::vector<double> out;
  std::vector<float> field;
  for (int trial = 0; trial < 300; ++trial)
  {
    const int h = 1 + static_cast<int>(rng() % 35), w = 1 + static_cast<int>(rng() % 35);
    auto g = coexplore::reference::randomGrid(rng, h, w);
    const GridView grid(g.data(), h, w);
    std::vector<Cell> sources, targets;
    const int ns = 1 + static_cast<int>(rng() % 3), nt = static_cast<int>(rng() % 12);
    for (int k = 0; k < ns; ++k)
      sources.push_back(Cell{ static_cast<int>(rng() % h), static_cast<int>(rng() % w) });
    for (int k = 0; k < nt; ++k)
      targets.push_back(Cell{ static_cast<int>(rng() % h), static_cast<int>(rng() % w) });
    wave.distances(grid, sources, targets, out);
    ASSERT_EQ(out.size(), sources.size() * targets.size());
    for (std::size_t s = 0; s < sources.size(); ++s)
    {
      const auto ref = coexplore::reference::dijkstra(g, h, w, sources[s]);
      for (std::size_t t = 0; t < targets.size(); ++t)
      {
        const Cell c = targets[t];
        double expected = ref[static_cast<std::size_t>(c.row * w + c.col)];
        // The reference only enters free cells; a target on the source itself is at 0.
        if (c == sources[s] && g[static_cast<std::size_t>(c.row * w + c.col)] < 65)
          expected = 0.0;
        expectClose(out[s * targets.size() + t], expected, "distances");
      }
    }
    // The multi-source field is the minimum over the sources.
    wave.field(grid, sources, field);
    for (int i = 0; i < h * w; ++i)
    {
      if (g[static_cast<std::size_t>(i)] < 0 || g[static_cast<std::size_t>(i)] >= 65)
      {
        bool is_source = false;
        for (const Cell& s : sources)
          is_source |= (s.row * w + s.col == i) && g[static_cast<std::size_t>(i)] < 65;
        if (!is_source)
        {
          EXPECT_TRUE(std::isinf(field[static_cast<std::size_t>(i)]));
          continue;
        }
      }
      double best = kInf;
      for (const Cell& s : sources)
      {
        const auto ref = coexplore::reference::dijkstra(g, h, w, s);
        best = std::min(best, s.row * w + s.col == i && g[static_cast<std::size_t>(i)] < 65 ? 0.0 : ref[static_cast<std::size_t>(i)]);
      }
      if (std::isinf(best))
        EXPECT_TRUE(std::isinf(field[static_cast<std::size_t>(i)]));
      else
        EXPECT_NEAR(field[static_cast<std::size_t>(i)], best, best * kTol + 1e-4);
    }
  }
}

TEST(Wavefront, EarlyStopSettlesFewerCells)
{
  std::vector<int8_t> g(200 * 200, 0);
  GridView grid(g.data(), 200, 200);
  Wavefront wave;
  std::vector<double> out;
  wave.distances(grid, { Cell{ 100, 100 } }, { Cell{ 101, 101 } }, out);
  EXPECT_LT(wave.lastSettledCount(), 100u);
  wave.distances(grid, { Cell{ 100, 100 } }, { Cell{ 0, 0 } }, out);
  EXPECT_GT(wave.lastSettledCount(), 10000u);
}

TEST(FrontierCycle, DropsUnreachableFrontiersAndGivesBadRobotsInfiniteRows)
{
  // Left room (reachable) with a frontier; right room behind a wall with another frontier.
  //   cols: 0..4 free, 5 wall, 6..9 free; row 0 unknown above both rooms.
  const int h = 5, w = 10;
  std::vector<int8_t> g(static_cast<std::size_t>(h * w), 0);
  for (int c = 0; c < w; ++c)
    g[static_cast<std::size_t>(c)] = -1;
  for (int r = 0; r < h; ++r)
    g[static_cast<std::size_t>(r * w + 5)] = 100;
  GridView grid(g.data(), h, w);
  coexplore::FrontierCycle cycle(coexplore::FrontierCycleOptions{ 1, 65, 1 });
  coexplore::FrontierCycleResult result;
  cycle.run(grid, { Cell{ 3, 1 }, Cell{ -1, -1 }, Cell{ 2, 5 } }, result);
  ASSERT_EQ(result.frontiers.size(), 1u);  // the right room's frontier is unreachable: dropped
  EXPECT_EQ(result.frontiers[0].cells.front().col, 0);
  ASSERT_EQ(result.distances.size(), 3u);
  EXPECT_TRUE(std::isfinite(result.distances[0]));
  EXPECT_TRUE(std::isinf(result.distances[1]));  // outside the grid
  EXPECT_TRUE(std::isinf(result.distances[2]));  // inside the wall
  // No usable robot at all: frontiers are kept with infinite distances.
  cycle.run(grid, { Cell{ -1, -1 } }, result);
  EXPECT_EQ(result.frontiers.size(), 2u);
  for (double d : result.distances)
    EXPECT_TRUE(std::isinf(d));
}

// A complete wave gives every target the value of an early-stopping search, and searches on its
// kept template match fresh ones (FrontierCycle relies on both).
TEST(Wavefront, CompleteWaveAndKeptTemplateMatchEarlyStoppingSearches)
{
  std::mt19937 rng(23);
  Wavefront wave, fresh;
  std::vector<double> expected, kept;
  for (int trial = 0; trial < 200; ++trial)
  {
    const int h = 1 + static_cast<int>(rng() % 40), w = 1 + static_cast<int>(rng() % 40);
    auto g = coexplore::reference::randomGrid(rng, h, w);
    const GridView grid(g.data(), h, w);
    std::vector<Cell> sources, targets;
    for (int k = 0; k < 1 + static_cast<int>(rng() % 3); ++k)
      sources.push_back(Cell{ static_cast<int>(rng() % h), static_cast<int>(rng() % w) });
    for (int k = 0; k < static_cast<int>(rng() % 15); ++k)
      targets.push_back(Cell{ static_cast<int>(rng() % h), static_cast<int>(rng() % w) });
    fresh.distances(grid, sources, targets, expected);
    wave.completeFrom(grid, sources[0]);
    for (std::size_t t = 0; t < targets.size(); ++t)
      ASSERT_EQ(wave.distanceTo(targets[t]), expected[t]) << "trial " << trial;
    wave.distancesKept(grid, sources, targets, kept);
    ASSERT_EQ(kept, expected) << "trial " << trial;
  }
}
