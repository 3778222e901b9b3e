// FrontierCycle's robot_clear_radius: robots' bodies that a SLAM map holds as obstacles are free
// for planning (issue 21), against a naive reference that clears them in a copy of the map.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "coexplore/frontier_cycle.h"

using namespace coexplore;

namespace
{
constexpr int8_t kOccupied = 100;

/** The occupied cells within @p radius of each robot cell set free, cell by cell (reference). */
std::vector<int8_t> naivelyCleared(std::vector<int8_t> g, int h, int w, const std::vector<Cell>& robots,
                                   double radius)
{
  for (const Cell& robot : robots)
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c)
      {
        const double dr = r - robot.row, dc = c - robot.col;
        if (robot.row >= 0 && robot.row < h && robot.col >= 0 && robot.col < w && dr * dr + dc * dc <= radius * radius &&
            g[static_cast<std::size_t>(r * w + c)] >= kDefaultOccupiedThreshold)
          g[static_cast<std::size_t>(r * w + c)] = 0;
      }
  return g;
}

/** A ring of occupied cells around @p centre, as a lidar maps a robot's surface. */
void mapRobotBody(std::vector<int8_t>& g, int h, int w, const Cell& centre, double radius)
{
  for (int k = 0; k < 64; ++k)
  {
    const double a = 2.0 * M_PI * k / 64.0;
    const int r = static_cast<int>(std::lround(centre.row + radius * std::sin(a)));
    const int c = static_cast<int>(std::lround(centre.col + radius * std::cos(a)));
    if (r >= 0 && c >= 0 && r < h && c < w)
      g[static_cast<std::size_t>(r * w + c)] = kOccupied;
  }
}

/** A walled room of @p h x @p w with unknown on the right (a frontier along it). */
std::vector<int8_t> room(int h, int w)
{
  std::vector<int8_t> g(static_cast<std::size_t>(h * w), 0);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      if (c >= w - 6)
        g[static_cast<std::size_t>(r * w + c)] = -1;
      else if (r == 0 || r == h - 1 || c == 0)
        g[static_cast<std::size_t>(r * w + c)] = kOccupied;
  return g;
}

void expectSameResult(const FrontierCycleResult& a, const FrontierCycleResult& b, int trial)
{
  ASSERT_EQ(a.frontiers.size(), b.frontiers.size()) << "trial " << trial;
  for (std::size_t j = 0; j < a.frontiers.size(); ++j)
  {
    EXPECT_TRUE(a.frontiers[j].goal == b.frontiers[j].goal) << "trial " << trial;
    EXPECT_EQ(a.frontiers[j].cells.size(), b.frontiers[j].cells.size()) << "trial " << trial;
  }
  ASSERT_EQ(a.distances.size(), b.distances.size());
  for (std::size_t i = 0; i < a.distances.size(); ++i)
  {
    if (std::isfinite(a.distances[i]) || std::isfinite(b.distances[i]))
    {
      EXPECT_DOUBLE_EQ(a.distances[i], b.distances[i]) << "trial " << trial << " entry " << i;
    }
  }
}
/// @brief The options of one random clearing comparison: with and without a footprint, with and
/// without distance downsampling, as the trial number cycles.
FrontierCycleOptions randomComparisonOptions(std::mt19937& rng, int trial)
{
  FrontierCycleOptions o;
  o.min_size = 2;
  o.footprint_radius = trial % 4 == 0 ? 0.0 : 1.0 + (rng() % 20) / 10.0;
  o.view_distance = 15.0;
  o.distance_downsample = trial % 3 == 0 ? 3 : 1;
  return o;
}

}  // namespace

// Two robots side by side, each mapped by the other as a ring of obstacles around it (a SLAM
// map): robot 1 stands in its ring, so its disc fits nowhere and it reaches nothing; with the
// bodies cleared both reach the frontier as on the map without them.
TEST(FrontierCycleRobots, ARobotMappedAsAnObstacleStillStartsAndPlans)
{
  const int h = 40, w = 60;
  const std::vector<int8_t> clean = room(h, w);
  std::vector<int8_t> mapped = clean;
  const std::vector<Cell> robots = { Cell{ 20, 10 }, Cell{ 20, 25 } };
  mapRobotBody(mapped, h, w, robots[1], 3.6);  // a 0.18 m robot on a 0.05 m map
  for (double footprint : { 0.0, 3.0 })
  {
    FrontierCycleOptions o;
    o.min_size = 3;
    o.footprint_radius = footprint;
    o.view_distance = 20.0;
    FrontierCycle plain(o), reference(o);
    o.robot_clear_radius = 4.4;
    FrontierCycle clearing(o);
    FrontierCycleResult before, after, expected;
    plain.run(GridView(mapped.data(), h, w), robots, before);
    clearing.run(GridView(mapped.data(), h, w), robots, after);
    reference.run(GridView(clean.data(), h, w), robots, expected);
    ASSERT_FALSE(expected.frontiers.empty());
    if (footprint > 0.0)  // v1 (free cells only) has robot 1's own cell free inside the ring
    {
      ASSERT_EQ(before.frontiers.size(), expected.frontiers.size());
      for (std::size_t j = 0; j < before.frontiers.size(); ++j)
        EXPECT_FALSE(std::isfinite(before.distances[before.frontiers.size() + j])) << "robot 1 reached a frontier";
    }
    expectSameResult(after, expected, static_cast<int>(footprint));
  }
}

// Random rooms and robots: clearing equals planning on the naively cleared map (no unknown cell
// near a robot, so the extraction, which sees the map as it is, finds the same frontiers).
TEST(FrontierCycleRobots, EqualsTheNaivelyClearedMap)
{
  std::mt19937 rng(21);
  for (int trial = 0; trial < 40; ++trial)
  {
    const int h = 30 + static_cast<int>(rng() % 30), w = 40 + static_cast<int>(rng() % 30);
    std::vector<int8_t> g = room(h, w);
    for (int b = 0; b < 12; ++b)  // wall stubs
    {
      const int r0 = 1 + static_cast<int>(rng() % (h - 2)), c0 = 1 + static_cast<int>(rng() % (w - 8));
      const bool across = rng() % 2 == 0;
      for (int k = 0; k < 3 + static_cast<int>(rng() % 10); ++k)
      {
        const int r = across ? r0 : std::min(h - 2, r0 + k), c = across ? std::min(w - 7, c0 + k) : c0;
        g[static_cast<std::size_t>(r * w + c)] = kOccupied;
      }
    }
    std::vector<Cell> robots;
    const double radius = 1.0 + (rng() % 40) / 10.0;
    for (int k = 0; k < 1 + static_cast<int>(rng() % 3); ++k)
    {
      robots.push_back(Cell{ 1 + static_cast<int>(rng() % (h - 2)), 1 + static_cast<int>(rng() % (w - 14)) });
      if (rng() % 2 == 0)
        mapRobotBody(g, h, w, robots.back(), std::max(1.0, radius - 1.0));
    }
    if (trial % 7 == 0)
      robots.push_back(Cell{ -5, 3 });  // outside the map: ignored
    FrontierCycleOptions o = randomComparisonOptions(rng, trial);
    FrontierCycle reference(o);
    o.robot_clear_radius = radius;
    FrontierCycle clearing(o);
    const std::vector<int8_t> cleared = naivelyCleared(g, h, w, robots, radius);
    FrontierCycleResult a, b;
    clearing.run(GridView(g.data(), h, w), robots, a);
    reference.run(GridView(cleared.data(), h, w), robots, b);
    expectSameResult(a, b, trial);
    // the buffer is reused: a second run on another robot set still matches
    robots.front() = Cell{ h / 2, 3 };
    const std::vector<int8_t> cleared2 = naivelyCleared(g, h, w, robots, radius);
    clearing.run(GridView(g.data(), h, w), robots, a);
    reference.run(GridView(cleared2.data(), h, w), robots, b);
    expectSameResult(a, b, trial);
  }
}

// A robot's body mapped by a teammate where the robot stood on its way (a SLAM map's stale body,
// issue 21: maze / 3 robots / seed 1 of the real stack) closes the only corridor back from a
// dead end: the robot beyond it reaches nothing. With its path given as the trail, the body is
// freed and the robot plans as on the map without it; the trail starts no wave of its own.
TEST(FrontierCycleRobots, AStaleBodyOnARobotsTrailIsFreed)
{
  const int h = 40, w = 60;
  std::vector<int8_t> clean = room(h, w);
  for (int c = 1; c < 40; ++c)  // a corridor of rows 16..24 from the robot's dead end to the frontier
    for (int r : { 15, 25 })
      clean[static_cast<std::size_t>(r * w + c)] = kOccupied;
  for (int r = 1; r < h - 1; ++r)
    if (r < 15 || r > 25)
      for (int c = 1; c < 40; ++c)
        clean[static_cast<std::size_t>(r * w + c)] = kOccupied;
  std::vector<int8_t> mapped = clean;
  mapRobotBody(mapped, h, w, Cell{ 20, 20 }, 3.6);  // where the robot was at an earlier scan
  const std::vector<Cell> robot = { Cell{ 20, 6 } };
  std::vector<Cell> trail;
  for (int c = 30; c >= 7; --c)  // it came from the frontier's side through the corridor
    trail.push_back(Cell{ 20 + (c % 3) - 1, c });
  FrontierCycleOptions o;
  o.min_size = 3;
  o.footprint_radius = 3.6;
  o.view_distance = 20.0;
  o.robot_clear_radius = 5.0;  // frontier.yaml: 0.25 m on a 0.05 m map
  FrontierCycle cycle(o), reference(o);
  FrontierCycleResult without_trail, with_trail, expected;
  reference.run(GridView(clean.data(), h, w), robot, expected);
  ASSERT_FALSE(expected.frontiers.empty());
  ASSERT_TRUE(std::isfinite(expected.distances[0]));
  cycle.run(GridView(mapped.data(), h, w), robot, without_trail);
  // the only robot reaches nothing: every frontier is dropped (FrontierCycle's rule)
  EXPECT_TRUE(without_trail.frontiers.empty()) << "the stale body does not close the corridor";
  cycle.run(GridView(mapped.data(), h, w), robot, with_trail, nullptr, &trail);
  expectSameResult(with_trail, expected, 0);
  EXPECT_EQ(with_trail.distances.size(), expected.frontiers.size()) << "a trail cell got a row";
}

// Random rooms, robots and trails: clearing robots and trails equals planning on the map with
// both naively cleared, from the robots alone.
TEST(FrontierCycleRobots, TrailsEqualTheNaivelyClearedMap)
{
  std::mt19937 rng(2121);
  for (int trial = 0; trial < 30; ++trial)
  {
    const int h = 30 + static_cast<int>(rng() % 30), w = 40 + static_cast<int>(rng() % 30);
    std::vector<int8_t> g = room(h, w);
    for (int b = 0; b < 30; ++b)  // wall stubs and mapped bodies where robots were
    {
      const Cell at{ 1 + static_cast<int>(rng() % (h - 2)), 1 + static_cast<int>(rng() % (w - 8)) };
      if (b % 2 == 0)
        mapRobotBody(g, h, w, at, 1.0 + (rng() % 30) / 10.0);
      else
        g[static_cast<std::size_t>(at.row * w + at.col)] = kOccupied;
    }
    const std::vector<Cell> robots = { Cell{ 1 + static_cast<int>(rng() % (h - 2)), 1 + static_cast<int>(rng() % (w - 14)) } };
    std::vector<Cell> trail, both = robots;
    for (int k = 0; k < static_cast<int>(rng() % 60); ++k)
      // some outside the map; none where a freed cell would touch the unknown (the extraction
      // sees the map as it is, the reference the cleared one)
      trail.push_back(Cell{ static_cast<int>(rng() % (h + 4)) - 2, static_cast<int>(rng() % (w - 12)) - 2 });
    both.insert(both.end(), trail.begin(), trail.end());
    const double radius = 1.0 + (rng() % 40) / 10.0;
    FrontierCycleOptions o = randomComparisonOptions(rng, trial);
    FrontierCycle reference(o);
    o.robot_clear_radius = radius;
    FrontierCycle clearing(o);
    const std::vector<int8_t> cleared = naivelyCleared(g, h, w, both, radius);
    FrontierCycleResult a, b;
    clearing.run(GridView(g.data(), h, w), robots, a, nullptr, &trail);
    reference.run(GridView(cleared.data(), h, w), robots, b);
    expectSameResult(a, b, trial);
  }
}

// A robot pressed against a one-cell wall, clearing below sqrt(2) x footprint_radius: the gap it
// clears in the wall is narrower than its disc, so the room behind stays closed to it.
TEST(FrontierCycleRobots, ClearingAtAWallOpensNoPassage)
{
  const int h = 40, w = 60;
  std::vector<int8_t> g = room(h, w);
  for (int r = 0; r < h; ++r)
    g[static_cast<std::size_t>(r * w + 30)] = kOccupied;  // the wall between the robot and the frontier
  FrontierCycleOptions o;
  o.min_size = 3;
  o.footprint_radius = 3.6;
  o.view_distance = 20.0;
  o.robot_clear_radius = 3.6 * 1.4;
  FrontierCycle cycle(o);
  FrontierCycleResult res;
  // as near the wall as its disc allows: its centre 4 cells (more than 3.6 + 0.5) from the wall's cells
  const std::vector<Cell> robot = { Cell{ 20, 26 } };
  Cell start;
  cycle.run(GridView(g.data(), h, w), robot, res);
  ASSERT_TRUE(cycle.configurationSpace().seed(robot[0], start));
  EXPECT_EQ(cycle.clearRobots(GridView(g.data(), h, w), robot).at(20, 30), 0) << "the test clears part of the wall";
  EXPECT_TRUE(res.frontiers.empty()) << "the frontier behind the wall became reachable";
  // without the wall the same robot reaches the frontier (what the test would see if it leaked)
  for (int r = 1; r < h - 1; ++r)
    g[static_cast<std::size_t>(r * w + 30)] = 0;
  cycle.run(GridView(g.data(), h, w), robot, res);
  ASSERT_FALSE(res.frontiers.empty());
  EXPECT_TRUE(std::isfinite(res.distances[0]));
}

TEST(FrontierCycleRobots, RejectsABadRadius)
{
  FrontierCycleOptions o;
  o.robot_clear_radius = -1.0;
  EXPECT_THROW(FrontierCycle{ o }, std::invalid_argument);
  o.robot_clear_radius = std::nan("");
  EXPECT_THROW(FrontierCycle{ o }, std::invalid_argument);
}
