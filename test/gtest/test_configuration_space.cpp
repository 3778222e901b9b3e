// Configuration space and FrontierCycle with a footprint against the A* planner and references.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "coexplore/achievable.h"
#include "coexplore/configuration_space.h"
#include "coexplore/frontier_cycle.h"
#include "coexplore/path_planner.h"
#include "coexplore/wavefront.h"

using namespace coexplore;

namespace
{
/** Rooms of random walls (thick blobs), so that passages of every width occur. */
std::vector<int8_t> randomMap(std::mt19937& rng, int h, int w, int blobs)
{
  std::vector<int8_t> g(static_cast<std::size_t>(h * w), 0);
  for (int b = 0; b < blobs; ++b)
  {
    const int r0 = static_cast<int>(rng() % h), c0 = static_cast<int>(rng() % w);
    const int rh = 1 + static_cast<int>(rng() % 6), rw = 1 + static_cast<int>(rng() % 6);
    for (int r = r0; r < std::min(h, r0 + rh); ++r)
      for (int c = c0; c < std::min(w, c0 + rw); ++c)
        g[static_cast<std::size_t>(r * w + c)] = 100;
  }
  return g;
}

/** Geometric length (cells) of a path of 8-connected cells. */
double pathLength(const std::vector<Cell>& path)
{
  double len = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k)
    len += (path[k].row != path[k - 1].row && path[k].col != path[k - 1].col) ? std::sqrt(2.0) : 1.0;
  return len;
}
}  // namespace

// The documented approximation (configuration_space.h): on known maps the wavefront through the
// configuration space reaches exactly the cells the planner reaches, and its distance is the
// planner's shortest path length to within kWavefrontRelativeError (exact sqrt(2) vs 99/70).
TEST(ConfigurationSpace, WavefrontMatchesPlannerOnRandomMaps)
{
  std::mt19937 rng(7);
  int compared = 0, unreachable = 0;
  for (int trial = 0; trial < 60; ++trial)
  {
    const int h = 30 + static_cast<int>(rng() % 20), w = 30 + static_cast<int>(rng() % 20);
    std::vector<int8_t> g = randomMap(rng, h, w, 10 + static_cast<int>(rng() % 30));
    const GridView grid(g.data(), h, w);
    const double radius = 1.0 + (rng() % 30) / 10.0;
    InflationLayer layer(h, w, radius, radius + 2.0);
    layer.rebuild(grid);
    ConfigurationSpace cs;
    cs.build(grid, layer);
    for (int factor : { 1, 3 })
    {
      PlannerOptions po;
      po.inflated_cost_factor = factor;
      po.escape_radius = 0.0;
      po.unknown_cost_factor = 0;
      PathPlanner planner(po);
      Wavefront wave;
      for (int pair = 0; pair < 30; ++pair)
      {
        const Cell s{ static_cast<int>(rng() % h), static_cast<int>(rng() % w) };
        const Cell t{ static_cast<int>(rng() % h), static_cast<int>(rng() % w) };
        if (!cs.enterable(grid.index(s.row, s.col)) || !cs.enterable(grid.index(t.row, t.col)))
          continue;
        std::vector<double> d;
        wave.distances(cs.view(), { s }, { t }, d);
        std::vector<Cell> path;
        const bool ok = planner.plan(grid, layer, s, t.row + 0.5, t.col + 0.5, 0.1, path);
        ASSERT_EQ(ok, std::isfinite(d[0])) << "trial " << trial << " factor " << factor;
        if (!ok)
        {
          ++unreachable;
          continue;
        }
        const double len = pathLength(path);
        // The wave is the shortest; the planner's path is as long when it pays nothing extra
        // near walls, and never shorter.
        EXPECT_GE(len * (1.0 + kWavefrontRelativeError) + 1e-9, d[0]) << "trial " << trial;
        if (factor == 1)
        {
          EXPECT_LE(len, d[0] + 1e-9) << "trial " << trial;
        }
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 200);
  EXPECT_GT(unreachable, 10);  // the maps do have passages the footprint cannot pass
}

TEST(ConfigurationSpace, InscribedCellsAreBlockedAndSeedsEscape)
{
  // A corridor 3 cells wide between two walls: a disc of radius 2 cells fits nowhere.
  const int h = 9, w = 20;
  std::vector<int8_t> g(static_cast<std::size_t>(h * w), 0);
  for (int c = 0; c < w; ++c)
  {
    g[static_cast<std::size_t>(2 * w + c)] = 100;
    g[static_cast<std::size_t>(6 * w + c)] = 100;
  }
  const GridView grid(g.data(), h, w);
  ConfigurationSpace cs;
  cs.build(grid, 2.0);
  for (int c = 0; c < w; ++c)
    for (int r = 3; r <= 5; ++r)
      EXPECT_FALSE(cs.enterable(grid.index(r, c)));
  Cell start;
  EXPECT_FALSE(cs.seed(Cell{ 4, 10 }, start));  // nowhere within 2 + 2 cells
  cs.build(grid, 1.0);                          // radius 1: the middle row fits
  ASSERT_TRUE(cs.seed(Cell{ 3, 10 }, start));
  EXPECT_EQ(start.row, 4);
  EXPECT_EQ(start.col, 10);
}

// A frontier at the back of a niche narrower than the footprint: its goal is a viewpoint at the
// niche's mouth, not the frontier cell; with radius 0 (v1) the goal is the frontier cell.
TEST(FrontierCycle, NicheFrontierGetsAViewpointOutside)
{
  const int h = 30, w = 30;
  std::vector<int8_t> g(static_cast<std::size_t>(h * w), 100);
  for (int r = 15; r < 28; ++r)  // a room, rows 15..27
    for (int c = 2; c < 28; ++c)
      g[static_cast<std::size_t>(r * w + c)] = 0;
  for (int r = 5; r < 15; ++r)  // a niche 2 cells wide going up from the room, unknown beyond
    for (int c = 14; c < 16; ++c)
      g[static_cast<std::size_t>(r * w + c)] = 0;
  for (int r = 2; r < 5; ++r)
    for (int c = 14; c < 16; ++c)
      g[static_cast<std::size_t>(r * w + c)] = -1;
  const GridView grid(g.data(), h, w);
  FrontierCycleOptions o;
  o.min_size = 1;
  o.footprint_radius = 2.5;
  o.view_distance = 20.0;
  FrontierCycle cycle(o);
  FrontierCycleResult res;
  cycle.run(grid, { Cell{ 22, 10 } }, res);
  ASSERT_EQ(res.frontiers.size(), 1u);
  const GridFrontier& f = res.frontiers[0];
  EXPECT_EQ(f.target.row, 5);
  EXPECT_GE(f.goal.row, 15);  // in the room, looking up the niche
  EXPECT_TRUE(cycle.configurationSpace().enterable(grid.index(f.goal.row, f.goal.col)));
  EXPECT_TRUE(std::isfinite(res.distances[0]));
  // Too short a view distance: nothing reachable sees the niche's end; the frontier is dropped.
  o.view_distance = 5.0;
  FrontierCycle short_view(o);
  short_view.run(grid, { Cell{ 22, 10 } }, res);
  EXPECT_TRUE(res.frontiers.empty());
  // v1: the goal is the frontier cell, reachable through free cells.
  o.footprint_radius = 0.0;
  FrontierCycle v1(o);
  v1.run(grid, { Cell{ 22, 10 } }, res);
  ASSERT_EQ(res.frontiers.size(), 1u);
  EXPECT_EQ(res.frontiers[0].goal.row, 5);
}

TEST(Achievable, RoomBehindANarrowGapIsSeenNotEntered)
{
  // Left room (start), a 2-cell gap in the dividing wall, right room; radius 2 cannot pass.
  const int h = 20, w = 41;
  std::vector<int8_t> g(static_cast<std::size_t>(h * w), 0);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      if (r == 0 || c == 0 || r == h - 1 || c == w - 1 || (c == 20 && (r < 9 || r > 10)))
        g[static_cast<std::size_t>(r * w + c)] = 100;
  const GridView grid(g.data(), h, w);
  std::vector<uint8_t> cand(grid.size());
  for (std::size_t i = 0; i < cand.size(); ++i)
    cand[i] = g[i] == 0;
  std::vector<uint8_t> out;
  const std::size_t seen = visibleFromReachable(grid, { Cell{ 10, 8 } }, 2.0, 100.0, cand, out);
  const std::size_t free = static_cast<std::size_t>(std::count(cand.begin(), cand.end(), 1));
  EXPECT_LT(seen, free);               // the right room's corners behind the wall stay hidden
  EXPECT_TRUE(out[grid.index(10, 35)]);  // straight through the gap
  EXPECT_FALSE(out[grid.index(1, 21)]);  // right behind the wall, next to it
  EXPECT_TRUE(out[grid.index(1, 1)]);  // the start room's corner (in the band the disc cannot enter)
  // A range too short to reach through the gap hides the right room entirely... except what
  // lies within the range.
  visibleFromReachable(grid, { Cell{ 10, 8 } }, 2.0, 8.0, cand, out);
  EXPECT_FALSE(out[grid.index(10, 35)]);
}

namespace
{
/** visibleFromReachable as first written (plain per-sample loop), the reference for the
 * table-driven one. */
std::vector<uint8_t> visibleReference(const GridView& truth, const std::vector<Cell>& starts, double radius,
                                      double range, const std::vector<uint8_t>& candidates)
{
  const std::size_t n = truth.size();
  const int h = truth.height, w = truth.width;
  std::vector<int8_t> solid(n);
  for (std::size_t i = 0; i < n; ++i)
    solid[i] = isFree(truth.data[i], kDefaultOccupiedThreshold) ? 0 : kConfigurationBlocked;
  const GridView sg(solid.data(), h, w);
  ConfigurationSpace cs;
  cs.build(sg, radius);
  std::vector<Cell> seeds;
  for (const Cell& s : starts)
  {
    Cell c;
    if (cs.seed(s, c))
      seeds.push_back(c);
  }
  cs.flood(seeds);
  std::vector<uint8_t> out(n, 0);
  const std::size_t n_rays =
      std::min<std::size_t>(720, std::max<std::size_t>(16, static_cast<std::size_t>(std::ceil(6.283185307179586 * range))));
  const int max_steps = static_cast<int>(std::floor(range / kViewRayStep + 1e-9));
  const int dr8[8] = { -1, 1, 0, 0, -1, -1, 1, 1 }, dc8[8] = { 0, 0, -1, 1, -1, 1, -1, 1 };
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
    {
      const std::size_t i = truth.index(r, c);
      if (!cs.reachable(i))
        continue;
      out[i] = 1;
      bool boundary = false;
      for (int k = 0; k < 8; ++k)
        boundary = boundary || (truth.contains(r + dr8[k], c + dc8[k]) && !cs.reachable(truth.index(r + dr8[k], c + dc8[k])) &&
                                !solid[truth.index(r + dr8[k], c + dc8[k])]);
      if (!boundary)
        continue;
      for (std::size_t j = 0; j < n_rays; ++j)
      {
        const double a = 6.283185307179586 * static_cast<double>(j) / static_cast<double>(n_rays);
        const double sr = std::sin(a), sc = std::cos(a);
        for (int s = 1; s <= max_steps; ++s)
        {
          const double d = s * kViewRayStep;
          const int rr = static_cast<int>(std::floor(r + 0.5 + d * sr));
          const int cc = static_cast<int>(std::floor(c + 0.5 + d * sc));
          if (rr == r && cc == c)
            continue;
          if (!truth.contains(rr, cc))
            break;
          const std::size_t k = truth.index(rr, cc);
          if (solid[k] || cs.reachable(k))
            break;
          out[k] = 1;
        }
      }
    }
  for (std::size_t i = 0; i < n; ++i)
    out[i] = out[i] && candidates[i];
  return out;
}
}  // namespace

// The table-driven casting (samples as cell offsets, exact near cell edges) marks exactly the
// cells the plain loop marks, on random maps, ranges (ray counts below and at the cap) and radii.
TEST(Achievable, MatchesThePlainLoopOnRandomMaps)
{
  std::mt19937 rng(11);
  for (int trial = 0; trial < 24; ++trial)
  {
    const int h = 30 + static_cast<int>(rng() % 50), w = 30 + static_cast<int>(rng() % 50);
    std::vector<int8_t> g = randomMap(rng, h, w, 10 + static_cast<int>(rng() % 40));
    const GridView grid(g.data(), h, w);
    std::vector<uint8_t> cand(grid.size());
    for (std::size_t i = 0; i < cand.size(); ++i)
      cand[i] = g[i] == 0 && rng() % 8 != 0;
    std::vector<Cell> starts;
    for (int k = 0; k < 1 + trial % 3; ++k)
      starts.push_back(Cell{ static_cast<int>(rng() % h), static_cast<int>(rng() % w) });
    const double radius = 0.5 + (trial % 4) * 1.1;
    const double range = trial % 2 ? 3.0 + trial : 130.0;  // 130 cells: the 720-ray cap
    std::vector<uint8_t> out;
    const std::size_t count = visibleFromReachable(grid, starts, radius, range, cand, out);
    const std::vector<uint8_t> expected = visibleReference(grid, starts, radius, range, cand);
    ASSERT_EQ(out, expected) << "trial " << trial;
    EXPECT_EQ(count, static_cast<std::size_t>(std::count(expected.begin(), expected.end(), 1)));
  }
}

// A cycle whose first robot's complete wave stands in for the reachability flood gives the
// reachable set of a plain flood and the distances of plain wavefronts on the configuration space.
TEST(FrontierCycle, CompleteWaveMatchesPlainFloodAndWavefronts)
{
  std::mt19937 rng(5);
  for (int trial = 0; trial < 30; ++trial)
  {
    const int h = 40 + static_cast<int>(rng() % 40), w = 40 + static_cast<int>(rng() % 40);
    std::vector<int8_t> g = randomMap(rng, h, w, 20 + static_cast<int>(rng() % 40));
    // An unknown half-plane in some trials, so that frontiers exist.
    const int cut = static_cast<int>(rng() % w);
    for (int r = 0; r < h; ++r)
      for (int c = cut; c < w; ++c)
        if (rng() % 3 != 0)
          g[static_cast<std::size_t>(r * w + c)] = -1;
    const GridView grid(g.data(), h, w);
    FrontierCycleOptions o;
    o.min_size = 1;
    o.footprint_radius = 0.5 + (trial % 3) * 0.9;
    o.view_distance = 12.0;
    FrontierCycle cycle(o);
    std::vector<Cell> robots;
    for (int k = 0; k < 1 + trial % 4; ++k)
      robots.push_back(Cell{ static_cast<int>(rng() % h), static_cast<int>(rng() % w) });
    FrontierCycleResult res;
    cycle.run(grid, robots, res);
    ConfigurationSpace cs;
    cs.build(grid, o.footprint_radius);
    std::vector<Cell> seeds;
    std::vector<std::size_t> rows;
    for (std::size_t i = 0; i < robots.size(); ++i)
    {
      Cell s;
      if (cs.seed(robots[i], s))
      {
        seeds.push_back(s);
        rows.push_back(i);
      }
    }
    cs.flood(seeds);
    for (std::size_t i = 0; i < grid.size(); ++i)
      ASSERT_EQ(cycle.configurationSpace().reachable(i), cs.reachable(i)) << "trial " << trial << " cell " << i;
    std::vector<Cell> goals;
    for (const GridFrontier& f : res.frontiers)
      goals.push_back(f.goal);
    Wavefront wave;
    std::vector<double> d;
    wave.distances(cs.view(), seeds, goals, d);
    const std::size_t m = goals.size();
    for (std::size_t k = 0; k < rows.size(); ++k)
      for (std::size_t j = 0; j < m; ++j)
        ASSERT_EQ(res.distances[rows[k] * m + j], d[k * m + j]) << "trial " << trial;
  }
}
