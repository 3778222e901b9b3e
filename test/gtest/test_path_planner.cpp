// Inflation layer and A* against brute-force references.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <random>
#include <vector>

#include "coexplore/path_planner.h"

using coexplore::Cell;
using coexplore::GridView;
using coexplore::InflationLayer;
using coexplore::PathPlanner;
using coexplore::PlannerOptions;

namespace
{
constexpr int kDr[8] = { -1, 1, 0, 0, -1, -1, 1, 1 };
constexpr int kDc[8] = { 0, 0, -1, 1, -1, 1, -1, 1 };

std::vector<int8_t> randomMap(std::mt19937& rng, int h, int w, int occupied_per_mille, int unknown_per_mille)
{
  std::vector<int8_t> g(static_cast<std::size_t>(h * w), 0);
  for (auto& v : g)
  {
    const int u = static_cast<int>(rng() % 1000);
    v = u < occupied_per_mille ? 100 : (u < occupied_per_mille + unknown_per_mille ? -1 : 0);
  }
  return g;
}

/** Brute force: inflation level of every cell from its distance to every occupied square. */
std::vector<uint8_t> referenceLevels(const std::vector<int8_t>& g, int h, int w, double inscribed, double inflation)
{
  std::vector<uint8_t> out(g.size(), coexplore::kLevelNone);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
    {
      double best = std::numeric_limits<double>::infinity();
      for (int rr = 0; rr < h; ++rr)
        for (int cc = 0; cc < w; ++cc)
        {
          if (g[static_cast<std::size_t>(rr * w + cc)] < 65)
            continue;
          const double ex = std::max(std::abs(cc - c) - 0.5, 0.0), ey = std::max(std::abs(rr - r) - 0.5, 0.0);
          best = std::min(best, std::sqrt(ex * ex + ey * ey));
        }
      out[static_cast<std::size_t>(r * w + c)] =
          best < inscribed ? coexplore::kLevelInscribed : (best < inflation ? coexplore::kLevelInflated : coexplore::kLevelNone);
    }
  return out;
}

/** Reference Dijkstra with the planner's costs; returns the cheapest cost to any goal cell. */
double referenceCost(const std::vector<int8_t>& g, const InflationLayer& layer, int h, int w, Cell start,
                     double goal_row, double goal_col, double tol, int inflated_factor, int unknown_factor)
{
  auto passable = [&](int r, int c) {
    const int8_t v = g[static_cast<std::size_t>(r * w + c)];
    return v < 65 && (v >= 0 || unknown_factor > 0) &&
           layer.level(static_cast<std::size_t>(r * w + c)) != coexplore::kLevelInscribed;
  };
  auto inside = [&](int r, int c) { return r >= 0 && c >= 0 && r < h && c < w; };
  std::vector<double> dist(g.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  if (!passable(start.row, start.col))
    return -1.0;  // escape case not covered by this reference
  dist[static_cast<std::size_t>(start.row * w + start.col)] = 0;
  q.push({ 0.0, start.row * w + start.col });
  while (!q.empty())
  {
    auto [d, i] = q.top();
    q.pop();
    if (d > dist[static_cast<std::size_t>(i)])
      continue;
    const int r = i / w, c = i % w;
    if (std::hypot(r + 0.5 - goal_row, c + 0.5 - goal_col) <= tol)
      return d;
    for (int k = 0; k < 8; ++k)
    {
      const int rr = r + kDr[k], cc = c + kDc[k];
      if (!inside(rr, cc) || !passable(rr, cc))
        continue;
      if (k >= 4 && !(inside(r + kDr[k], c) && passable(r + kDr[k], c) && inside(r, c + kDc[k]) && passable(r, c + kDc[k])))
        continue;
      double step = k < 4 ? 70.0 : 99.0;
      if (layer.level(static_cast<std::size_t>(rr * w + cc)) == coexplore::kLevelInflated)
        step *= inflated_factor;
      if (g[static_cast<std::size_t>(rr * w + cc)] < 0)
        step *= unknown_factor;
      if (d + step < dist[static_cast<std::size_t>(rr * w + cc)])
      {
        dist[static_cast<std::size_t>(rr * w + cc)] = d + step;
        q.push({ d + step, rr * w + cc });
      }
    }
  }
  return std::numeric_limits<double>::infinity();
}

/** Cost of a returned path; checks adjacency, passability and corners on the way. */
double pathCost(const std::vector<Cell>& path, const std::vector<int8_t>& g, const InflationLayer& layer, int w,
                const PathPlanner& planner, int inflated_factor, int unknown_factor)
{
  const GridView view(g.data(), static_cast<int>(g.size() / w), w);
  double cost = 0;
  for (std::size_t k = 1; k < path.size(); ++k)
  {
    const Cell a = path[k - 1], b = path[k];
    const int dr = b.row - a.row, dc = b.col - a.col;
    EXPECT_TRUE(std::abs(dr) <= 1 && std::abs(dc) <= 1 && (dr || dc)) << "path cells not adjacent";
    EXPECT_TRUE(planner.passable(view, layer, view.index(b.row, b.col))) << "path through impassable cell";
    if (dr && dc)
    {
      EXPECT_TRUE(planner.passable(view, layer, view.index(a.row + dr, a.col)) &&
                  planner.passable(view, layer, view.index(a.row, a.col + dc)))
          << "diagonal step cuts a corner";
    }
    double step = (dr && dc) ? 99.0 : 70.0;
    if (layer.level(view.index(b.row, b.col)) == coexplore::kLevelInflated)
      step *= inflated_factor;
    if (g[view.index(b.row, b.col)] < 0)
      step *= unknown_factor;
    cost += step;
  }
  return cost;
}
}  // namespace

TEST(InflationLayer, LevelsMatchBruteForce)
{
  std::mt19937 rng(1);
  for (int trial = 0; trial < 4; ++trial)
  {
    const int h = 25 + trial, w = 30 - trial;
    const auto g = randomMap(rng, h, w, 20 + 10 * trial, 100);
    InflationLayer layer(h, w, 3.6, 5.6);
    layer.rebuild(GridView(g.data(), h, w));
    const auto expected = referenceLevels(g, h, w, 3.6, 5.6);
    for (std::size_t i = 0; i < g.size(); ++i)
      ASSERT_EQ(layer.level(i), expected[i]) << "trial " << trial << " cell " << i;
    // Stamping the occupied cells one by one gives the same layer.
    InflationLayer incremental(h, w, 3.6, 5.6);
    for (std::size_t i = 0; i < g.size(); ++i)
      if (g[i] >= 65)
        incremental.stamp(i);
    for (std::size_t i = 0; i < g.size(); ++i)
      ASSERT_EQ(incremental.level(i), expected[i]);
  }
}

TEST(PathPlanner, OptimalOnRandomMaps)
{
  std::mt19937 rng(2);
  int found = 0, unreachable = 0;
  for (int trial = 0; trial < 60; ++trial)
  {
    const int h = 30, w = 40;
    const int unknown_factor = trial % 3 == 0 ? 2 : 0;
    const auto g = randomMap(rng, h, w, 30, 150);
    InflationLayer layer(h, w, 1.2, 2.2);
    layer.rebuild(GridView(g.data(), h, w));
    PathPlanner planner(PlannerOptions{ 3, 2.0, 65, unknown_factor });
    const GridView view(g.data(), h, w);
    Cell start{ static_cast<int>(rng() % h), static_cast<int>(rng() % w) };
    if (!planner.passable(view, layer, view.index(start.row, start.col)))
      continue;
    const double gr = (rng() % (h * 100)) / 100.0, gc = (rng() % (w * 100)) / 100.0;
    std::vector<Cell> path;
    const bool ok = planner.plan(view, layer, start, gr, gc, 1.5, path);
    const double ref = referenceCost(g, layer, h, w, start, gr, gc, 1.5, 3, unknown_factor);
    if (std::isinf(ref))
    {
      EXPECT_FALSE(ok);
      EXPECT_TRUE(path.empty());
      ++unreachable;
      continue;
    }
    ASSERT_TRUE(ok) << "trial " << trial;
    ASSERT_FALSE(path.empty());
    EXPECT_EQ(path.front(), start);
    EXPECT_LE(std::hypot(path.back().row + 0.5 - gr, path.back().col + 0.5 - gc), 1.5);
    EXPECT_NEAR(pathCost(path, g, layer, w, planner, 3, unknown_factor), ref, 1e-9) << "trial " << trial;
    ++found;
  }
  EXPECT_GT(found, 20);
  EXPECT_GT(unreachable, 0);
}

TEST(PathPlanner, WallWithoutGapIsUnreachable)
{
  const int h = 20, w = 30;
  std::vector<int8_t> g(static_cast<std::size_t>(h * w), 0);
  for (int r = 0; r < h; ++r)
    g[static_cast<std::size_t>(r * w + 15)] = 100;
  InflationLayer layer(h, w, 3.6, 5.6);
  layer.rebuild(GridView(g.data(), h, w));
  PathPlanner planner;
  std::vector<Cell> path;
  EXPECT_FALSE(planner.plan(GridView(g.data(), h, w), layer, Cell{ 10, 3 }, 10.5, 25.5, 2.0, path));
  // Open a gap of 10 cells: now there is a path through it.
  for (int r = 5; r < 15; ++r)
    g[static_cast<std::size_t>(r * w + 15)] = 0;
  layer.rebuild(GridView(g.data(), h, w));
  EXPECT_TRUE(planner.plan(GridView(g.data(), h, w), layer, Cell{ 10, 3 }, 10.5, 25.5, 2.0, path));
  // A gap narrower than the robot stays closed.
  for (int r = 5; r < 15; ++r)
    g[static_cast<std::size_t>(r * w + 15)] = (r >= 8 && r < 12) ? 0 : 100;
  layer.rebuild(GridView(g.data(), h, w));
  EXPECT_FALSE(planner.plan(GridView(g.data(), h, w), layer, Cell{ 10, 3 }, 10.5, 25.5, 2.0, path));
}

TEST(PathPlanner, EscapesFromAnInscribedStart)
{
  const int h = 20, w = 20;
  std::vector<int8_t> g(static_cast<std::size_t>(h * w), 0);
  for (int c = 0; c < w; ++c)
    g[static_cast<std::size_t>(0 * w + c)] = 100;  // wall along row 0
  InflationLayer layer(h, w, 3.6, 5.6);
  layer.rebuild(GridView(g.data(), h, w));
  PathPlanner planner(PlannerOptions{ 3, 6.0, 65, 0 });
  const GridView view(g.data(), h, w);
  ASSERT_FALSE(planner.passable(view, layer, view.index(2, 10)));
  std::vector<Cell> path;
  ASSERT_TRUE(planner.plan(view, layer, Cell{ 2, 10 }, 15.5, 10.5, 1.0, path));
  EXPECT_EQ(path.front(), (Cell{ 2, 10 }));
  // The path leaves the wall straight away: inscribed cells only next to the start, then
  // passable ones, never a lethal one.
  bool left = false;
  for (std::size_t k = 1; k < path.size(); ++k)
  {
    const bool ok = planner.passable(view, layer, view.index(path[k].row, path[k].col));
    EXPECT_TRUE(ok || !left) << "back into the inscribed band at " << k;
    left = left || ok;
    EXPECT_NE(g[view.index(path[k].row, path[k].col)], 100);
  }
  EXPECT_TRUE(left);
  EXPECT_EQ(path[1].col, 10);  // straight away from the wall
  // Far from the start, inscribed cells stay closed: a robot-narrow gap is not a way through.
  std::vector<int8_t> g2(static_cast<std::size_t>(h * w), 0);
  for (int r = 0; r < h; ++r)
    g2[static_cast<std::size_t>(r * w + 10)] = (r >= 9 && r < 12) ? 0 : 100;
  InflationLayer layer2(h, w, 3.6, 5.6);
  layer2.rebuild(GridView(g2.data(), h, w));
  EXPECT_FALSE(planner.plan(GridView(g2.data(), h, w), layer2, Cell{ 10, 1 }, 10.5, 18.5, 1.0, path));
}

TEST(PathPlanner, UnknownCellsOnlyWhenAllowed)
{
  const int h = 10, w = 30;
  std::vector<int8_t> g(static_cast<std::size_t>(h * w), 0);
  for (int r = 0; r < h; ++r)
    for (int c = 10; c < 20; ++c)
      g[static_cast<std::size_t>(r * w + c)] = -1;
  InflationLayer layer(h, w, 1.0, 2.0);
  layer.rebuild(GridView(g.data(), h, w));
  std::vector<Cell> path;
  PathPlanner strict(PlannerOptions{ 3, 2.0, 65, 0 });
  EXPECT_FALSE(strict.plan(GridView(g.data(), h, w), layer, Cell{ 5, 2 }, 5.5, 27.5, 1.0, path));
  PathPlanner lenient(PlannerOptions{ 3, 2.0, 65, 2 });
  EXPECT_TRUE(lenient.plan(GridView(g.data(), h, w), layer, Cell{ 5, 2 }, 5.5, 27.5, 1.0, path));
  EXPECT_GT(lenient.lastExpanded(), 0u);
}

TEST(PathPlanner, DiscObstaclesBlockLikeMapCellsAndAreCleared)
{
  // Reference: a plan around discs equals a plan on a copy of the map whose disc cells are
  // occupied, with the inflation layer of the original map (discs are not inflated), whenever the
  // start is outside every disc (no escape). The next plan without discs sees the map again.
  std::mt19937 rng(5);
  int compared = 0, blocked_by_discs = 0;
  for (int trial = 0; trial < 80; ++trial)
  {
    const int h = 30, w = 40;
    const auto g = randomMap(rng, h, w, 15, 60);
    InflationLayer layer(h, w, 1.2, 2.2);
    layer.rebuild(GridView(g.data(), h, w));
    PathPlanner planner(PlannerOptions{ 3, 2.0, 65, trial % 2 ? 2 : 0 });
    const GridView view(g.data(), h, w);
    std::vector<coexplore::DiscObstacle> discs;
    const int k = 1 + static_cast<int>(rng() % 4);
    for (int d = 0; d < k; ++d)
      discs.push_back({ (rng() % (h * 10)) / 10.0, (rng() % (w * 10)) / 10.0, 1.0 + (rng() % 50) / 10.0 });
    std::vector<int8_t> marked = g;
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c)
        for (const auto& d : discs)
          if (std::hypot(r + 0.5 - d.row, c + 0.5 - d.col) < d.radius)
            marked[static_cast<std::size_t>(r * w + c)] = 100;
    const Cell start{ static_cast<int>(rng() % h), static_cast<int>(rng() % w) };
    const GridView marked_view(marked.data(), h, w);
    if (!planner.passable(marked_view, layer, marked_view.index(start.row, start.col)))
      continue;
    const double gr = (rng() % (h * 100)) / 100.0, gc = (rng() % (w * 100)) / 100.0;
    std::vector<Cell> around, reference, plain;
    const bool ok = planner.plan(view, layer, start, gr, gc, 1.5, around, discs,
                                 std::numeric_limits<double>::infinity());
    const double cost = planner.lastCost();
    const bool ref_ok = planner.plan(marked_view, layer, start, gr, gc, 1.5, reference);
    ASSERT_EQ(ok, ref_ok) << "trial " << trial;
    if (ok)
    {
      EXPECT_EQ(around, reference) << "trial " << trial;
      EXPECT_NEAR(cost * 70.0, pathCost(around, marked, layer, w, planner, 3, trial % 2 ? 2 : 0), 1e-6);
    }
    const bool plain_ok = planner.plan(view, layer, start, gr, gc, 1.5, plain);
    std::vector<Cell> plain_again;
    PathPlanner fresh(PlannerOptions{ 3, 2.0, 65, trial % 2 ? 2 : 0 });
    EXPECT_EQ(plain_ok, fresh.plan(view, layer, start, gr, gc, 1.5, plain_again));
    EXPECT_EQ(plain, plain_again) << "discs left behind, trial " << trial;
    blocked_by_discs += plain_ok && !ok;
    ++compared;
  }
  EXPECT_GT(compared, 30);
  EXPECT_GT(blocked_by_discs, 0);
}

TEST(PathPlanner, CostBoundGivesUpAndBoundsTheSearch)
{
  // A wall with a gap at the far end: the way round is long.
  const int h = 40, w = 40;
  std::vector<int8_t> g(static_cast<std::size_t>(h * w), 0);
  for (int c = 0; c < 34; ++c)
    g[static_cast<std::size_t>(20 * w + c)] = 100;
  InflationLayer layer(h, w, 1.2, 2.2);
  layer.rebuild(GridView(g.data(), h, w));
  const GridView view(g.data(), h, w);
  PathPlanner planner;
  std::vector<Cell> path, bounded;
  ASSERT_TRUE(planner.plan(view, layer, Cell{ 15, 5 }, 25.5, 5.5, 1.0, path));
  const double cost = planner.lastCost();
  const std::size_t expanded = planner.lastExpanded();
  EXPECT_GT(cost, 50.0);
  const std::vector<coexplore::DiscObstacle> none;
  EXPECT_TRUE(planner.plan(view, layer, Cell{ 15, 5 }, 25.5, 5.5, 1.0, bounded, none, cost + 1e-9));
  EXPECT_EQ(bounded, path);
  EXPECT_FALSE(planner.plan(view, layer, Cell{ 15, 5 }, 25.5, 5.5, 1.0, bounded, none, cost - 1.0));
  EXPECT_TRUE(bounded.empty());
  EXPECT_TRUE(std::isinf(planner.lastCost()));
  EXPECT_FALSE(planner.plan(view, layer, Cell{ 15, 5 }, 25.5, 5.5, 1.0, bounded, none, 12.0));
  EXPECT_LT(planner.lastExpanded(), expanded / 2);
}

TEST(PathPlanner, EscapesFromInsideADisc)
{
  // A robot touching a teammate stands inside the teammate's disc: the path first leads away.
  const int h = 20, w = 40;
  std::vector<int8_t> g(static_cast<std::size_t>(h * w), 0);
  InflationLayer layer(h, w, 1.2, 2.2);
  layer.rebuild(GridView(g.data(), h, w));
  const GridView view(g.data(), h, w);
  PathPlanner planner(PlannerOptions{ 3, 6.0, 65, 0 });
  const std::vector<coexplore::DiscObstacle> discs{ { 10.5, 20.5, 8.0 } };
  std::vector<Cell> path;
  ASSERT_TRUE(planner.plan(view, layer, Cell{ 10, 14 }, 10.5, 2.5, 1.0, path, discs,
                           std::numeric_limits<double>::infinity()));
  for (std::size_t k = 1; k < path.size(); ++k)
    EXPECT_LT(path[k].col, path[k - 1].col + 1) << "towards the disc at " << k;
  // A goal behind the disc is reached around it, never through its far side.
  ASSERT_TRUE(planner.plan(view, layer, Cell{ 10, 14 }, 10.5, 37.5, 1.0, path, discs,
                           std::numeric_limits<double>::infinity()));
  for (const Cell& c : path)
    if (std::hypot(c.row + 0.5 - 10.5, c.col + 0.5 - 20.5) < 8.0)
    {
      EXPECT_LE(std::hypot(c.row - 10, c.col - 14), 6.0) << "inside the disc away from the start";
    }
}

TEST(PathPlanner, MasksEqualAMapWithoutTheMaskedCells)
{
  // Reference: masking a disc equals planning on a copy of the map whose occupied cells under the
  // mask are free, with the inflation layer rebuilt from that copy; blocks still apply on top.
  std::mt19937 rng(9);
  int compared = 0, opened = 0;
  for (int trial = 0; trial < 120; ++trial)
  {
    const int h = 30, w = 40;
    auto g = randomMap(rng, h, w, 8, 40);
    // A "robot seen by a teammate": an arc of occupied cells on a disc's boundary.
    const double mr = 5 + (rng() % 200) / 10.0, mc = 5 + (rng() % 300) / 10.0, rad = 3.6;
    for (int k = 0; k < 12; ++k)
    {
      const double a = k * 0.3;
      const int r = static_cast<int>(std::floor(mr + rad * std::sin(a))), c = static_cast<int>(std::floor(mc + rad * std::cos(a)));
      if (r >= 0 && c >= 0 && r < h && c < w)
        g[static_cast<std::size_t>(r * w + c)] = 100;
    }
    InflationLayer layer(h, w, 3.6, 5.6);
    layer.rebuild(GridView(g.data(), h, w));
    const double mask = rad + 1e-6;
    std::vector<int8_t> cleared = g;
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c)
      {
        const double dr = std::max({ r - mr, mr - (r + 1.0), 0.0 }), dc = std::max({ c - mc, mc - (c + 1.0), 0.0 });
        if (std::hypot(dr, dc) < mask && cleared[static_cast<std::size_t>(r * w + c)] >= 65)
          cleared[static_cast<std::size_t>(r * w + c)] = 0;
      }
    InflationLayer cleared_layer(h, w, 3.6, 5.6);
    cleared_layer.rebuild(GridView(cleared.data(), h, w));
    const double block = (trial % 2) ? 0.0 : 7.6;
    std::vector<coexplore::DiscObstacle> discs{ { mr, mc, block, mask } };
    std::vector<int8_t> marked = cleared;  // the reference for the block: marked cells occupied
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c)
        if (std::hypot(r + 0.5 - mr, c + 0.5 - mc) < block)
          marked[static_cast<std::size_t>(r * w + c)] = 100;
    PathPlanner planner(PlannerOptions{ 3, 2.0, 65, trial % 3 ? 0 : 2 });
    const GridView view(g.data(), h, w), ref_view(marked.data(), h, w);
    const Cell start{ static_cast<int>(rng() % h), static_cast<int>(rng() % w) };
    if (!planner.passable(ref_view, cleared_layer, ref_view.index(start.row, start.col)))
      continue;
    const double gr = (rng() % (h * 100)) / 100.0, gc = (rng() % (w * 100)) / 100.0;
    std::vector<Cell> masked_path, reference, plain;
    const bool ok = planner.plan(view, layer, start, gr, gc, 1.5, masked_path, discs,
                                 std::numeric_limits<double>::infinity());
    const bool ref_ok = planner.plan(ref_view, cleared_layer, start, gr, gc, 1.5, reference);
    ASSERT_EQ(ok, ref_ok) << "trial " << trial;
    EXPECT_EQ(masked_path, reference) << "trial " << trial;
    opened += ok && !planner.plan(view, layer, start, gr, gc, 1.5, plain);
    ++compared;
  }
  EXPECT_GT(compared, 30);
  EXPECT_GT(opened, 0);  // some goals were reachable only once the robot's marks were masked
}
