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
          EXPECT_LE(len, d[0] + 1e-9) << "trial " << trial;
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
