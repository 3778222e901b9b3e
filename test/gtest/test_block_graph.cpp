// BlockGraph (distance_downsample > 1) against the fine Wavefront and ConfigurationSpace flood:
// exactly the same reachable cells, distances never shorter and within the documented bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "coexplore/block_graph.h"
#include "coexplore/configuration_space.h"
#include "coexplore/frontier_cycle.h"
#include "coexplore/wavefront.h"

using namespace coexplore;

namespace
{
/** Free space with walls of random blobs, unknown patches and speckle of all three classes, so
 * that passages of every width (down to one cell and single diagonal steps) occur. */
std::vector<int8_t> randomMap(std::mt19937& rng, int h, int w)
{
  std::vector<int8_t> g(static_cast<std::size_t>(h * w), 0);
  auto blob = [&](int8_t value, int count, int size) {
    for (int b = 0; b < count; ++b)
    {
      const int r0 = static_cast<int>(rng() % h), c0 = static_cast<int>(rng() % w);
      const int rh = 1 + static_cast<int>(rng() % size), rw = 1 + static_cast<int>(rng() % size);
      for (int r = r0; r < std::min(h, r0 + rh); ++r)
        for (int c = c0; c < std::min(w, c0 + rw); ++c)
          g[static_cast<std::size_t>(r * w + c)] = value;
    }
  };
  blob(-1, 3 + static_cast<int>(rng() % 4), 12);
  blob(100, 10 + static_cast<int>(rng() % 30), 7);
  const int speckle = static_cast<int>(rng() % 4);  // 0..3 % of the cells
  for (std::size_t i = 0; i < g.size(); ++i)
    if (static_cast<int>(rng() % 100) < speckle)
    {
      const int kind = static_cast<int>(rng() % 4);
      g[i] = kind == 0 ? int8_t(-1) : (kind == 1 ? int8_t(100) : (kind == 2 ? int8_t(30) : int8_t(0)));
    }
  return g;
}

/** Rooms-and-doors map: walls every 20 cells with 8-cell doors. */
std::vector<int8_t> officeGrid(int n, std::mt19937& rng)
{
  std::vector<int8_t> g(static_cast<std::size_t>(n * n), 0);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      if (r < 2 || c < 2 || r >= n - 2 || c >= n - 2 || (r % 20 < 2) || (c % 20 < 2))
        g[static_cast<std::size_t>(r * n + c)] = 100;
  for (int r = 0; r + 20 < n; r += 20)
    for (int c = 0; c + 20 < n; c += 20)
    {
      const int dr = 5 + static_cast<int>(rng() % 7), dc = 5 + static_cast<int>(rng() % 7);
      for (int k = 0; k < 8; ++k)
      {
        if (c + 20 < n - 2)
          for (int t = 0; t < 2; ++t)
            g[static_cast<std::size_t>((r + dr + k) * n + c + 20 + t)] = 0;  // door east
        if (r + 20 < n - 2)
          for (int t = 0; t < 2; ++t)
            g[static_cast<std::size_t>((r + 20 + t) * n + c + dc + k)] = 0;  // door south
      }
    }
  return g;
}

std::vector<Cell> allCells(int h, int w)
{
  std::vector<Cell> out;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      out.push_back(Cell{ r, c });
  return out;
}

/** Worst excess of coarse over fine distances, as relative and absolute (cells) parts. */
struct ErrorStats
{
  double max_relative = 0.0;   ///< (coarse - fine) / fine, over pairs with fine >= 4 k
  double max_absolute = 0.0;   ///< coarse - fine, cells, over all pairs
  double sum_relative = 0.0;
  std::size_t pairs = 0;
  std::size_t finite = 0;
  /** Largest (coarse - fine - relative * fine) / k: the absolute part left at a relative part. */
  double excess_over(double relative) const { return worst_left_[relative == kRelA ? 0 : 1]; }
  static constexpr double kRelA = 0.06, kRelB = 0.025;
  double worst_left_[2] = { 0.0, 0.0 };
};

/** Compares coarse with fine distances pair by pair: identical finite pattern, never shorter. */
void compare(const std::vector<double>& fine, const std::vector<double>& coarse, int k, ErrorStats& stats,
             const char* what)
{
  ASSERT_EQ(fine.size(), coarse.size());
  for (std::size_t i = 0; i < fine.size(); ++i)
  {
    ASSERT_EQ(std::isfinite(fine[i]), std::isfinite(coarse[i]))
        << what << ": pair " << i << " fine " << fine[i] << " coarse " << coarse[i] << " (k = " << k << ")";
    ++stats.pairs;
    if (!std::isfinite(fine[i]))
      continue;
    ++stats.finite;
    ASSERT_GE(coarse[i], fine[i] - 1e-9) << what << ": coarse shorter than the fine wave (k = " << k << ")";
    const double excess = coarse[i] - fine[i];
    stats.max_absolute = std::max(stats.max_absolute, excess);
    if (fine[i] >= 4.0 * k)
    {
      stats.max_relative = std::max(stats.max_relative, excess / fine[i]);
      stats.sum_relative += excess / fine[i];
    }
    stats.worst_left_[0] = std::max(stats.worst_left_[0], (excess - ErrorStats::kRelA * fine[i]) / k);
    stats.worst_left_[1] = std::max(stats.worst_left_[1], (excess - ErrorStats::kRelB * fine[i]) / k);
  }
}
}  // namespace

// The property the coarse layer exists for: on random maps with passages of every width, every
// target is reachable on the coarse layer exactly when the fine wave reaches it (any source:
// enterable, unknown or occupied; unknown cells closed or traversable), and the coarse distance is
// never shorter than the fine one and exceeds it by at most 6 % + 1 k cells.
TEST(BlockGraph, SameReachabilityAsTheFineWaveAndBoundedExcessOnRandomMaps)
{
  std::mt19937 rng(11);
  ErrorStats stats;
  for (int trial = 0; trial < 80; ++trial)
  {
    const int h = 20 + static_cast<int>(rng() % 41), w = 20 + static_cast<int>(rng() % 41);
    const std::vector<int8_t> g = randomMap(rng, h, w);
    const GridView grid(g.data(), h, w);
    const int factors[] = { 2, 3, 4, 5, 8 };
    const int k = factors[trial % 5];
    const TraversalOptions options{ 65, trial % 7 == 3 };
    std::vector<Cell> sources;
    for (int s = 0; s < 4; ++s)
      sources.push_back(Cell{ static_cast<int>(rng() % h), static_cast<int>(rng() % w) });
    const std::vector<Cell> targets = allCells(h, w);
    Wavefront wave(options);
    BlockGraph graph(options);
    std::vector<double> fine, coarse;
    wave.distances(grid, sources, targets, fine);
    graph.update(grid, k);
    graph.distances(sources, targets, coarse);
    compare(fine, coarse, k, stats, "random map");
  }
  ASSERT_GT(stats.finite, 100000u);
  std::printf("random maps: %zu finite pairs of %zu; excess: max relative %.4f (fine >= 4k), mean %.5f, "
              "max absolute %.1f cells; worst absolute part at 6 %%: %.2f k\n",
              stats.finite, stats.pairs, stats.max_relative, stats.sum_relative / stats.finite, stats.max_absolute,
              stats.excess_over(ErrorStats::kRelA));
  // Measured 0.97 k (k = 2..8; mean excess 1.3 %).
  EXPECT_LE(stats.excess_over(ErrorStats::kRelA), 1.0);
}

// The flood the frontier cycle uses with distance_downsample > 1 (ConfigurationSpace::floodFrom):
// the same cells as the fine flood through the configuration space.
TEST(BlockGraph, FloodMatchesTheConfigurationSpaceFlood)
{
  std::mt19937 rng(5);
  for (int trial = 0; trial < 60; ++trial)
  {
    const int h = 30 + static_cast<int>(rng() % 40), w = 30 + static_cast<int>(rng() % 40);
    const std::vector<int8_t> g = randomMap(rng, h, w);
    const GridView grid(g.data(), h, w);
    ConfigurationSpace fine_space, coarse_space;
    const double radius = (rng() % 25) / 10.0;
    fine_space.build(grid, radius);
    coarse_space.build(grid, radius);
    std::vector<Cell> seeds;
    for (int s = 0; s < 3; ++s)
    {
      Cell start;
      if (fine_space.seed(Cell{ static_cast<int>(rng() % h), static_cast<int>(rng() % w) }, start))
        seeds.push_back(start);
    }
    seeds.push_back(Cell{ static_cast<int>(rng() % h), static_cast<int>(rng() % w) });  // any cell: ignored unless open
    fine_space.flood(seeds);
    BlockGraph graph;
    graph.update(coarse_space.view(), 2 + trial % 6);
    graph.flood(seeds);
    coarse_space.floodFrom(graph);
    std::size_t reached = 0;
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c)
      {
        ASSERT_EQ(fine_space.reachableCell(r, c), coarse_space.reachableCell(r, c))
            << "trial " << trial << " cell (" << r << ", " << c << ")";
        reached += fine_space.reachableCell(r, c);
      }
    if (trial == 0)
    {
      EXPECT_GT(reached, 0u);
    }
  }
}

// floodSearching() (the first seed's complete search as the flood, its costs kept for the next
// distances()) reaches exactly flood()'s cells, and the distances read off it equal a fresh
// search's bit for bit; a graph update in between drops the kept search.
TEST(BlockGraph, FloodBySearchEqualsFloodAndKeepsTheFirstRow)
{
  std::mt19937 rng(17);
  for (int trial = 0; trial < 60; ++trial)
  {
    const int h = 30 + static_cast<int>(rng() % 50), w = 30 + static_cast<int>(rng() % 50);
    std::vector<int8_t> g = randomMap(rng, h, w);
    const GridView grid(g.data(), h, w);
    ConfigurationSpace space;
    space.build(grid, (rng() % 20) / 10.0);
    std::vector<Cell> seeds, targets;
    for (int s = 0; s < 4; ++s)
    {
      Cell start;
      if (space.seed(Cell{ static_cast<int>(rng() % h), static_cast<int>(rng() % w) }, start))
        seeds.push_back(start);
    }
    if (seeds.empty())
      continue;
    for (int t = 0; t < 25; ++t)
      targets.push_back(Cell{ static_cast<int>(rng() % h), static_cast<int>(rng() % w) });
    const int factor = 2 + trial % 6;
    BlockGraph plain, searching;
    plain.update(space.view(), factor);
    searching.update(space.view(), factor);
    plain.flood(seeds);
    searching.floodSearching(seeds);
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c)
        ASSERT_EQ(plain.reached(r, c), searching.reached(r, c)) << "trial " << trial << " (" << r << ", " << c << ")";
    std::vector<double> expected, got;
    plain.distances(seeds, targets, expected);
    searching.distances(seeds, targets, got);
    ASSERT_EQ(expected.size(), got.size());
    for (std::size_t q = 0; q < got.size(); ++q)
      ASSERT_EQ(expected[q], got[q]) << "trial " << trial << " pair " << q;
    // Another first source, or an update, must not read the kept costs.
    std::vector<Cell> others(seeds.rbegin(), seeds.rend());
    searching.floodSearching(seeds);
    plain.distances(others, targets, expected);
    searching.distances(others, targets, got);
    for (std::size_t q = 0; q < got.size(); ++q)
      ASSERT_EQ(expected[q], got[q]) << "trial " << trial << " reversed pair " << q;
    searching.floodSearching(seeds);
    for (int e = 0; e < 30; ++e)
      g[rng() % g.size()] = static_cast<int8_t>(rng() % 3 == 0 ? 100 : 0);
    space.build(grid, 0.0);
    plain.update(space.view(), factor);
    searching.update(space.view(), factor);
    plain.distances(seeds, targets, expected);
    searching.distances(seeds, targets, got);
    for (std::size_t q = 0; q < got.size(); ++q)
      ASSERT_EQ(expected[q], got[q]) << "trial " << trial << " after the update, pair " << q;
  }
}

// update() rebuilds only the blocks that changed (and their neighbours' edges): after any
// sequence of edits the graph gives exactly what a graph built from scratch gives.
TEST(BlockGraph, IncrementalUpdatesEqualAFreshBuild)
{
  std::mt19937 rng(23);
  for (int trial = 0; trial < 6; ++trial)
  {
    const int h = 50 + static_cast<int>(rng() % 30), w = 50 + static_cast<int>(rng() % 30);
    std::vector<int8_t> g = randomMap(rng, h, w);
    const int k = 2 + trial % 4;
    BlockGraph kept;
    kept.update(GridView(g.data(), h, w), k);
    for (int edit = 0; edit < 12; ++edit)
    {
      // A patch of one value (as a scan clears or a wall appears), or a single cell.
      const int r0 = static_cast<int>(rng() % h), c0 = static_cast<int>(rng() % w);
      const int rh = 1 + static_cast<int>(rng() % 9), rw = 1 + static_cast<int>(rng() % 9);
      const int8_t values[] = { 0, 100, -1, 40 };
      const int8_t v = values[rng() % 4];
      for (int r = r0; r < std::min(h, r0 + rh); ++r)
        for (int c = c0; c < std::min(w, c0 + rw); ++c)
          g[static_cast<std::size_t>(r * w + c)] = v;
      const GridView grid(g.data(), h, w);
      kept.update(grid, k);
      EXPECT_LE(kept.lastRebuiltBlocks(), static_cast<std::size_t>((rh / k + 2) * (rw / k + 2)));
      BlockGraph fresh;
      fresh.update(grid, k);
      EXPECT_EQ(kept.nodeCount(), fresh.nodeCount());
      std::vector<Cell> sources;
      for (int s = 0; s < 3; ++s)
        sources.push_back(Cell{ static_cast<int>(rng() % h), static_cast<int>(rng() % w) });
      const std::vector<Cell> targets = allCells(h, w);
      std::vector<double> a, b, fine;
      kept.distances(sources, targets, a);
      fresh.distances(sources, targets, b);
      ASSERT_EQ(a, b) << "trial " << trial << " edit " << edit;
      Wavefront wave;
      wave.distances(grid, sources, targets, fine);
      for (std::size_t i = 0; i < fine.size(); ++i)
        ASSERT_EQ(std::isfinite(fine[i]), std::isfinite(a[i]));
      kept.flood(sources);
      fresh.flood(sources);
      for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c)
          ASSERT_EQ(kept.reached(r, c), fresh.reached(r, c));
    }
  }
  // Unchanged grid: nothing rebuilt.
  std::vector<int8_t> g(40 * 40, 0);
  BlockGraph graph;
  graph.update(GridView(g.data(), 40, 40), 4);
  EXPECT_EQ(graph.lastRebuiltBlocks(), 100u);
  g[5] = 30;  // still free: no class changed
  graph.update(GridView(g.data(), 40, 40), 4);
  EXPECT_EQ(graph.lastRebuiltBlocks(), 0u);
  EXPECT_EQ(graph.nodeCount(), 100u);
}

// Office floors (2-cell walls every 20 cells, 8-cell doors; with and without clutter): the
// distances the allocator sees stay within 2.5 % + 1.4 k cells of the fine wave.
TEST(BlockGraph, DistanceExcessOnOfficeFloors)
{
  std::mt19937 rng(3);
  for (int factor : { 2, 4, 8 })
  {
    ErrorStats stats;
    for (int map = 0; map < 3; ++map)
    {
      const int n = 162;
      std::vector<int8_t> g = officeGrid(n, rng);
      if (map > 0)  // furniture: small blobs inside the rooms
        for (int b = 0; b < 60 * map; ++b)
        {
          const int r0 = static_cast<int>(rng() % n), c0 = static_cast<int>(rng() % n);
          for (int r = r0; r < std::min(n, r0 + 3); ++r)
            for (int c = c0; c < std::min(n, c0 + 2); ++c)
              g[static_cast<std::size_t>(r * n + c)] = 100;
        }
      const GridView grid(g.data(), n, n);
      std::vector<Cell> sources, targets;
      while (sources.size() < 4)
      {
        const Cell c{ static_cast<int>(rng() % n), static_cast<int>(rng() % n) };
        if (g[static_cast<std::size_t>(c.row * n + c.col)] == 0)
          sources.push_back(c);
      }
      for (int t = 0; t < 400; ++t)
        targets.push_back(Cell{ static_cast<int>(rng() % n), static_cast<int>(rng() % n) });
      Wavefront wave;
      BlockGraph graph;
      std::vector<double> fine, coarse;
      wave.distances(grid, sources, targets, fine);
      graph.update(grid, factor);
      graph.distances(sources, targets, coarse);
      compare(fine, coarse, factor, stats, "office");
    }
    std::printf("office floors, k = %d: %zu finite pairs; excess: max relative %.4f (fine >= 4k), mean %.5f, "
                "max absolute %.1f cells; worst absolute part at 2.5 %%: %.2f k\n",
                factor, stats.finite, stats.max_relative, stats.sum_relative / stats.finite, stats.max_absolute,
                stats.excess_over(ErrorStats::kRelB));
    ASSERT_GT(stats.finite, 3000u);
    // Measured 0.69 k, 0.62 k, 1.31 k at k = 2, 4, 8 (mean excess 0.4 %, 1.2 %, 2.8 %).
    EXPECT_LE(stats.excess_over(ErrorStats::kRelB), 1.4) << "k = " << factor;
    EXPECT_LE(stats.sum_relative / stats.finite, 0.005 * factor) << "k = " << factor;
  }
}

// A door one cell wide in the configuration space, a diagonal squeeze and a one-cell wall:
// what a max-pooled coarse grid closes or leaks, the block graph keeps exact.
TEST(BlockGraph, NarrowPassagesStayOpenAndWallsNeverLeak)
{
  const int n = 32;
  std::vector<int8_t> g(n * n, 0);
  for (int r = 0; r < n; ++r)
    g[static_cast<std::size_t>(r * n + 13)] = 100;  // a wall at col 13 ...
  g[static_cast<std::size_t>(21 * n + 13)] = 0;     // ... with a one-cell door
  const GridView grid(g.data(), n, n);
  for (int k : { 2, 4, 8, 16 })
  {
    BlockGraph graph;
    graph.update(grid, k);
    std::vector<double> out, fine;
    graph.distances({ Cell{ 2, 2 } }, { Cell{ 2, 30 }, Cell{ 21, 13 } }, out);
    Wavefront().distances(grid, { Cell{ 2, 2 } }, { Cell{ 2, 30 }, Cell{ 21, 13 } }, fine);
    ASSERT_TRUE(std::isfinite(out[0])) << "k = " << k << " closed the door";
    EXPECT_GE(out[0], fine[0] - 1e-9);
    EXPECT_LE(out[0], fine[0] * 1.06 + 2 * k);
    EXPECT_TRUE(std::isfinite(out[1]));
  }
  g[static_cast<std::size_t>(21 * n + 13)] = 100;  // closed: nothing leaks at any factor
  // A diagonal squeeze: free cells (9, 13) and (10, 14)... only with a free corner is it a step.
  g[static_cast<std::size_t>(9 * n + 13)] = 0;
  g[static_cast<std::size_t>(10 * n + 13)] = -1;  // unknown corner: the diagonal step is allowed
  for (int k : { 2, 4, 8 })
  {
    BlockGraph graph;
    graph.update(grid, k);
    std::vector<double> out, fine;
    graph.distances({ Cell{ 2, 2 } }, { Cell{ 2, 30 } }, out);
    Wavefront().distances(grid, { Cell{ 2, 2 } }, { Cell{ 2, 30 } }, fine);
    EXPECT_EQ(std::isfinite(out[0]), std::isfinite(fine[0])) << "k = " << k;
  }
  g[static_cast<std::size_t>(9 * n + 13)] = 100;
  for (int k : { 2, 4, 8 })
  {
    BlockGraph graph;
    graph.update(grid, k);
    std::vector<double> out;
    graph.distances({ Cell{ 2, 2 } }, { Cell{ 2, 30 } }, out);
    EXPECT_TRUE(std::isinf(out[0])) << "k = " << k << " leaked through a one-cell wall";
  }
  BlockGraph graph;
  EXPECT_THROW(graph.update(grid, 0), std::invalid_argument);
  graph.update(grid, 4);
  std::vector<double> out;
  EXPECT_THROW(graph.distances({ Cell{ n, 0 } }, { Cell{ 0, 0 } }, out), std::out_of_range);
  EXPECT_THROW(graph.distances({ Cell{ 0, 0 } }, { Cell{ 0, -1 } }, out), std::out_of_range);
}

// The frontier cycle with distance_downsample > 1 keeps exactly the frontiers and goals of full
// resolution (one reachability for everyone); only the distances differ, never shorter.
TEST(BlockGraph, FrontierCycleKeepsTheSameFrontiersAndGoals)
{
  std::mt19937 rng(17);
  for (int trial = 0; trial < 30; ++trial)
  {
    const int h = 40 + static_cast<int>(rng() % 40), w = 40 + static_cast<int>(rng() % 40);
    std::vector<int8_t> g = randomMap(rng, h, w);
    const GridView grid(g.data(), h, w);
    std::vector<Cell> robots;
    for (int s = 0; s < 3; ++s)
      robots.push_back(Cell{ static_cast<int>(rng() % h), static_cast<int>(rng() % w) });
    FrontierCycleOptions options;
    options.min_size = 3;
    options.footprint_radius = trial % 3 == 0 ? 0.0 : 1.0 + (rng() % 20) / 10.0;
    options.view_distance = 12.0;
    FrontierCycle exact(options);
    options.distance_downsample = 2 + trial % 5;
    FrontierCycle coarse(options);
    FrontierCycleResult a, b;
    exact.run(grid, robots, a);
    coarse.run(grid, robots, b);
    ASSERT_EQ(a.frontiers.size(), b.frontiers.size()) << "trial " << trial;
    for (std::size_t j = 0; j < a.frontiers.size(); ++j)
    {
      EXPECT_TRUE(a.frontiers[j].goal == b.frontiers[j].goal);
      EXPECT_TRUE(a.frontiers[j].target == b.frontiers[j].target);
      EXPECT_EQ(a.frontiers[j].cells.size(), b.frontiers[j].cells.size());
    }
    ASSERT_EQ(a.distances.size(), b.distances.size());
    for (std::size_t i = 0; i < a.distances.size(); ++i)
    {
      ASSERT_EQ(std::isfinite(a.distances[i]), std::isfinite(b.distances[i])) << "trial " << trial;
      if (std::isfinite(a.distances[i]))
      {
        EXPECT_GE(b.distances[i], a.distances[i] - 1e-9);
      }
    }
  }
}
