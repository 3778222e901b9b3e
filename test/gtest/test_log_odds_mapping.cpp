// Probabilistic mapping (fidelity stage): log-odds integration against a reference built on the
// monotone integrator, the incremental team-map merge against the recomputed cell-wise max, and
// the clearable inflation layer against a rebuilt one, on random scan sequences with clearing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "coexplore/map_merge.h"
#include "coexplore/path_planner.h"
#include "coexplore/scan_integration.h"

using coexplore::CellChange;
using coexplore::GridGeometry;
using coexplore::GridView;
using coexplore::InflationLayer;
using coexplore::LidarConfig;
using coexplore::LogOddsGridView;
using coexplore::LogOddsModel;
using coexplore::MapMerge;
using coexplore::MutableGridView;
using coexplore::ScanIntegrator;

namespace
{
constexpr double kRes = 0.05;
constexpr int kH = 30, kW = 40;

LidarConfig lidar()
{
  LidarConfig c;
  c.beam_count = 90;
  c.fov = 2.0 * M_PI;
  c.range_min = 0.03;
  c.range_max = 1.5;  // 30 cells: beams leave the 30 x 40 grid or stop short of its edge
  return c;
}

/** One robot's state: log-odds and map. */
struct RobotMap
{
  std::vector<int16_t> log_odds = std::vector<int16_t>(static_cast<std::size_t>(kH * kW), 0);
  std::vector<int8_t> map = std::vector<int8_t>(static_cast<std::size_t>(kH * kW), -1);
  LogOddsGridView lo() { return LogOddsGridView{ log_odds.data(), kH, kW }; }
  MutableGridView view() { return MutableGridView{ map.data(), kH, kW }; }
};

/** Random readings: hits at random distances, some without return, some invalid. */
std::vector<double> randomRanges(std::mt19937& rng, const LidarConfig& c)
{
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> r(static_cast<std::size_t>(c.beam_count));
  for (double& v : r)
  {
    const double p = u(rng);
    if (p < 0.1)
      v = std::numeric_limits<double>::quiet_NaN();
    else if (p < 0.15)
      v = 0.01;  // below range_min: ignored
    else if (p < 0.3)
      v = c.range_max;
    else
      v = c.range_min + u(rng) * (c.range_max - c.range_min) * 0.999;
  }
  return r;
}

/**
 * Reference log-odds update: the monotone integrator on an all-unknown scratch grid marks every
 * cell a beam crossed free and every cell a beam ended in occupied (a hit winning whatever the
 * order), i.e. exactly the per-scan hit / miss sets; then plain integer arithmetic.
 */
void referenceUpdate(ScanIntegrator& monotone, const LogOddsModel& m, std::vector<int>& log_odds, double x, double y,
                     double yaw, const std::vector<double>& ranges)
{
  std::vector<int8_t> scratch(static_cast<std::size_t>(kH * kW), -1);
  monotone.integrate(MutableGridView{ scratch.data(), kH, kW }, x, y, yaw, ranges.data(), ranges.size());
  for (std::size_t i = 0; i < scratch.size(); ++i)
  {
    if (scratch[i] < 0)
      continue;
    const int delta = scratch[i] == 100 ? m.hit : m.miss;
    log_odds[i] = std::min(m.max, std::max(m.min, log_odds[i] + delta));
  }
}

int8_t referenceClass(const LogOddsModel& m, int l)
{
  if (l >= m.occupied_threshold)
    return 100;
  if (l <= m.free_threshold)
    return 0;
  return -1;
}

/**
 * Checks that replaying @p changes (in order; a cell may change more than once) turns @p before
 * into @p after, each change starting from the value the cell then held and changing it.
 */
void expectChanges(const std::vector<int8_t>& before, const std::vector<int8_t>& after,
                   const std::vector<CellChange>& changes)
{
  std::vector<int8_t> current = before;
  for (const CellChange& c : changes)
  {
    ASSERT_LT(c.index, before.size());
    EXPECT_EQ(c.before, current[c.index]) << "cell " << c.index;
    EXPECT_NE(c.before, c.after) << "cell " << c.index;
    current[c.index] = c.after;
  }
  EXPECT_EQ(current, after);
}

std::vector<int8_t> cellwiseMax(const std::vector<RobotMap>& robots)
{
  std::vector<int8_t> out(static_cast<std::size_t>(kH * kW), -1);
  for (const RobotMap& r : robots)
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i] = std::max(out[i], r.map[i]);
  return out;
}
}  // namespace

TEST(LogOddsModel, ValidatesItsFields)
{
  LogOddsModel m;
  EXPECT_NO_THROW(m.validate());
  auto bad = [](auto edit) {
    LogOddsModel b;
    edit(b);
    EXPECT_THROW(b.validate(), std::invalid_argument);
  };
  bad([](LogOddsModel& b) { b.hit = 0; });
  bad([](LogOddsModel& b) { b.miss = 1; });
  bad([](LogOddsModel& b) { b.free_threshold = 0; });
  bad([](LogOddsModel& b) { b.occupied_threshold = 0; });
  bad([](LogOddsModel& b) { b.min = b.free_threshold + 1; });
  bad([](LogOddsModel& b) { b.max = b.occupied_threshold - 1; });
  bad([](LogOddsModel& b) { b.max = 40000; });
  EXPECT_EQ(m.classify(0), -1);
  EXPECT_EQ(m.classify(m.hit), 100);
  EXPECT_EQ(m.classify(m.miss), 0);
  EXPECT_EQ(m.add(m.max - 1, m.hit), m.max);
  EXPECT_EQ(m.add(m.min + 1, m.miss), m.min);
}

TEST(LogOddsMapping, MatchesTheReferenceOnRandomScanSequences)
{
  const GridGeometry geo{ kRes, 0.0, 0.0 };
  for (int seed = 0; seed < 20; ++seed)
  {
    std::mt19937 rng(static_cast<unsigned>(seed));
    std::uniform_real_distribution<double> ux(0.0, kW * kRes), uy(0.0, kH * kRes), uyaw(-M_PI, M_PI);
    LogOddsModel m;
    if (seed % 2)  // a model with a wide unknown band and small clamps
      m = LogOddsModel{ 700, -300, -900, 1200, -500, 600 };
    m.validate();
    ScanIntegrator fast(geo, lidar()), monotone(geo, lidar());
    RobotMap robot;
    std::vector<int> ref(static_cast<std::size_t>(kH * kW), 0);
    bool cleared = false, back_to_unknown = false;
    for (int scan = 0; scan < 60; ++scan)
    {
      const double x = ux(rng), y = uy(rng), yaw = uyaw(rng);
      const std::vector<double> ranges = randomRanges(rng, lidar());
      const std::vector<int8_t> before = robot.map;
      std::vector<CellChange> changes;
      const std::size_t n =
          fast.integrateLogOdds(robot.lo(), robot.view(), m, x, y, yaw, ranges.data(), ranges.size(), &changes);
      referenceUpdate(monotone, m, ref, x, y, yaw, ranges);
      EXPECT_EQ(n, changes.size());
      expectChanges(before, robot.map, changes);
      for (std::size_t i = 0; i < ref.size(); ++i)
      {
        ASSERT_EQ(robot.log_odds[i], ref[i]) << "seed " << seed << " scan " << scan << " cell " << i;
        ASSERT_EQ(robot.map[i], referenceClass(m, ref[i]));
      }
      for (const CellChange& c : changes)
      {
        cleared = cleared || (c.before == 100 && c.after < 100);
        back_to_unknown = back_to_unknown || (c.before >= 0 && c.after < 0);
      }
    }
    EXPECT_TRUE(cleared) << "seed " << seed << ": the sequence never cleared an occupied cell";
    if (seed % 2)
    {
      EXPECT_TRUE(back_to_unknown) << "seed " << seed;
    }
  }
}

TEST(LogOddsMapping, UnmappedBeamsMapFreeSpaceButNoHit)
{
  // The robot filter: a flagged beam's cells before its range get the miss, its end cell nothing.
  // Reference: the monotone traversal of the unflagged beams (hits and crossed cells) and of each
  // flagged beam alone (its crossed cells only), combined per scan with a hit winning.
  const GridGeometry geo{ kRes, 0.0, 0.0 };
  int dropped_hits = 0;
  for (int seed = 0; seed < 10; ++seed)
  {
    std::mt19937 rng(static_cast<unsigned>(100 + seed));
    std::uniform_real_distribution<double> ux(0.0, kW * kRes), uy(0.0, kH * kRes), uyaw(-M_PI, M_PI), u(0.0, 1.0);
    const LogOddsModel m;
    ScanIntegrator fast(geo, lidar()), monotone(geo, lidar());
    RobotMap robot;
    std::vector<int> ref(static_cast<std::size_t>(kH * kW), 0);
    for (int scan = 0; scan < 40; ++scan)
    {
      const double x = ux(rng), y = uy(rng), yaw = uyaw(rng);
      const std::vector<double> ranges = randomRanges(rng, lidar());
      std::vector<uint8_t> flags(ranges.size());
      std::vector<double> kept = ranges, filtered = ranges;
      for (std::size_t k = 0; k < ranges.size(); ++k)
      {
        flags[k] = u(rng) < 0.3 ? 1 : 0;
        (flags[k] ? kept : filtered)[k] = std::numeric_limits<double>::quiet_NaN();
        dropped_hits += flags[k] && ranges[k] >= 0.03 && ranges[k] < 1.5 ? 1 : 0;
      }
      const std::vector<int8_t> before = robot.map;
      std::vector<CellChange> changes;
      fast.integrateLogOdds(robot.lo(), robot.view(), m, x, y, yaw, ranges.data(), ranges.size(), &changes,
                            flags.data());
      std::vector<int8_t> hits(static_cast<std::size_t>(kH * kW), -1);
      std::vector<bool> crossed(hits.size(), false);
      monotone.integrate(MutableGridView{ hits.data(), kH, kW }, x, y, yaw, kept.data(), kept.size());
      // each flagged beam alone (another one's hit would hide the cells it crosses)
      for (std::size_t k = 0; k < ranges.size(); ++k)
      {
        if (!flags[k])
          continue;
        std::vector<double> one(ranges.size(), std::numeric_limits<double>::quiet_NaN());
        one[k] = filtered[k];
        std::vector<int8_t> beam(hits.size(), -1);
        monotone.integrate(MutableGridView{ beam.data(), kH, kW }, x, y, yaw, one.data(), one.size());
        for (std::size_t i = 0; i < beam.size(); ++i)
          crossed[i] = crossed[i] || beam[i] == 0;
      }
      for (std::size_t i = 0; i < ref.size(); ++i)
      {
        int delta = 0;
        if (hits[i] == 100)
          delta = m.hit;
        else if (hits[i] == 0 || crossed[i])
          delta = m.miss;
        if (delta != 0)
          ref[i] = std::min(m.max, std::max(m.min, ref[i] + delta));
      }
      expectChanges(before, robot.map, changes);
      for (std::size_t i = 0; i < ref.size(); ++i)
      {
        ASSERT_EQ(robot.log_odds[i], ref[i]) << "seed " << seed << " scan " << scan << " cell " << i;
        ASSERT_EQ(robot.map[i], referenceClass(m, ref[i]));
      }
    }
  }
  EXPECT_GT(dropped_hits, 1000);
}

TEST(LogOddsMapping, FloatRangesMatchTheMonotoneTraversal)
{
  const GridGeometry geo{ kRes, 0.0, 0.0 };
  std::mt19937 rng(7);
  ScanIntegrator fast(geo, lidar()), monotone(geo, lidar());
  const LogOddsModel m;
  RobotMap robot;
  std::vector<int> ref(static_cast<std::size_t>(kH * kW), 0);
  for (int scan = 0; scan < 30; ++scan)
  {
    const double x = 1.0, y = 0.7, yaw = 0.1 * scan;
    const std::vector<double> d = randomRanges(rng, lidar());
    const std::vector<float> f(d.begin(), d.end());
    fast.integrateLogOdds(robot.lo(), robot.view(), m, x, y, yaw, f.data(), f.size());
    std::vector<int8_t> scratch(static_cast<std::size_t>(kH * kW), -1);
    monotone.integrate(MutableGridView{ scratch.data(), kH, kW }, x, y, yaw, f.data(), f.size());
    for (std::size_t i = 0; i < scratch.size(); ++i)
      if (scratch[i] >= 0)
        ref[i] = std::min(m.max, std::max(m.min, ref[i] + (scratch[i] == 100 ? m.hit : m.miss)));
    for (std::size_t i = 0; i < ref.size(); ++i)
      ASSERT_EQ(robot.log_odds[i], ref[i]);
  }
}

TEST(LogOddsMapping, ASeenObstacleIsErasedByLaterBeamsThroughIt)
{
  // One beam along row 5: first it hits at column 10 (an obstacle standing there), then the
  // obstacle is gone and the beam runs to its maximum range through that cell.
  LidarConfig c = lidar();
  c.beam_count = 1;
  c.fov = 0.0;
  ScanIntegrator integ(GridGeometry{ kRes, 0.0, 0.0 }, c);
  const LogOddsModel m;
  RobotMap robot;
  const double x = 0.5 * kRes, y = 5.5 * kRes;
  const std::size_t cell = 5 * kW + 10;
  const double hit = 10 * kRes - x + 1e-6;
  for (int k = 0; k < 10; ++k)
    integ.integrateLogOdds(robot.lo(), robot.view(), m, x, y, 0.0, &hit, 1);
  EXPECT_EQ(robot.log_odds[cell], m.max);
  EXPECT_EQ(robot.map[cell], 100);
  const double none = c.range_max;
  int scans = 0;
  while (robot.map[cell] != 0 && scans < 100)
  {
    integ.integrateLogOdds(robot.lo(), robot.view(), m, x, y, 0.0, &none, 1);
    ++scans;
  }
  EXPECT_EQ(robot.map[cell], 0);
  // from the clamp 3500 down to <= -100 in steps of -400: 9 scans
  EXPECT_EQ(scans, 9);
}

TEST(LogOddsMapping, ClearDiscSetsTheFootprintFree)
{
  const GridGeometry geo{ kRes, 0.0, 0.0 };
  ScanIntegrator integ(geo, lidar());
  const LogOddsModel m;
  std::mt19937 rng(3);
  RobotMap robot;
  for (int k = 0; k < 20; ++k)
    integ.integrateLogOdds(robot.lo(), robot.view(), m, 1.0, 0.75, 0.3 * k, randomRanges(rng, lidar()).data(),
                           static_cast<std::size_t>(lidar().beam_count));
  std::vector<int8_t> disc(static_cast<std::size_t>(kH * kW), -1);
  integ.markDiscFree(MutableGridView{ disc.data(), kH, kW }, 1.02, 0.77, 0.18);  // the disc's cells, as reference
  const std::vector<int8_t> before = robot.map;
  std::vector<CellChange> changes;
  integ.clearDiscLogOdds(robot.lo(), robot.view(), m, 1.02, 0.77, 0.18, &changes);
  expectChanges(before, robot.map, changes);
  for (std::size_t i = 0; i < disc.size(); ++i)
    if (disc[i] == 0)
    {
      EXPECT_EQ(robot.log_odds[i], m.min);
      EXPECT_EQ(robot.map[i], 0);
    }
    else
      EXPECT_EQ(robot.map[i], before[i]);
}

TEST(MapMergeAndInflation, IncrementalEqualsRecomputedOnRandomClearingSequences)
{
  const GridGeometry geo{ kRes, 0.0, 0.0 };
  for (int seed = 0; seed < 8; ++seed)
  {
    std::mt19937 rng(100u + static_cast<unsigned>(seed));
    std::uniform_real_distribution<double> ux(0.0, kW * kRes), uy(0.0, kH * kRes), uyaw(-M_PI, M_PI);
    const int n_robots = 1 + seed % 4;
    const LogOddsModel m = seed % 2 ? LogOddsModel{ 700, -300, -900, 1200, -500, 600 } : LogOddsModel{};
    ScanIntegrator integ(geo, lidar());
    std::vector<RobotMap> robots(static_cast<std::size_t>(n_robots));
    std::vector<int8_t> merged(static_cast<std::size_t>(kH * kW), -1);
    MutableGridView merged_view{ merged.data(), kH, kW };
    MapMerge merge(kH, kW);
    const double inscribed = 3.6, inflation = 5.6;
    InflationLayer layer(kH, kW, inscribed, inflation, true);
    std::size_t merged_cleared = 0, unstamped = 0;
    for (int scan = 0; scan < 80; ++scan)
    {
      RobotMap& robot = robots[static_cast<std::size_t>(scan % n_robots)];
      const std::vector<double> ranges = randomRanges(rng, lidar());
      std::vector<CellChange> changes, merged_changes;
      const std::vector<int8_t> merged_before = merged;
      const double x = ux(rng), y = uy(rng);
      integ.integrateLogOdds(robot.lo(), robot.view(), m, x, y, uyaw(rng), ranges.data(), ranges.size(), &changes);
      if (scan % 3 == 0)
        integ.clearDiscLogOdds(robot.lo(), robot.view(), m, x, y, 0.18, &changes);
      merge.apply(changes, merged_view, &merged_changes);
      layer.apply(merged_changes);
      for (const CellChange& c : merged_changes)
      {
        merged_cleared += c.before == 100 && c.after < 100;
        unstamped += c.before == 100 && c.after < 100;
      }
      // incremental merge == recomputed merge, and it reports exactly its changes
      ASSERT_EQ(merged, cellwiseMax(robots)) << "seed " << seed << " scan " << scan;
      expectChanges(merged_before, merged, merged_changes);
      // incremental inflation == rebuilt inflation (the plain layer of the same map)
      InflationLayer fresh(kH, kW, inscribed, inflation);
      fresh.rebuild(GridView(merged.data(), kH, kW));
      for (std::size_t i = 0; i < merged.size(); ++i)
        ASSERT_EQ(layer.level(i), fresh.level(i)) << "seed " << seed << " scan " << scan << " cell " << i;
    }
    // rebuild() from the robot maps gives the same merge, and a rebuilt clearable layer the same levels
    std::vector<int8_t> rebuilt(merged.size(), 42);
    MapMerge again(kH, kW);
    std::vector<GridView> views;
    for (RobotMap& r : robots)
      views.emplace_back(r.map.data(), kH, kW);
    again.rebuild(views, MutableGridView{ rebuilt.data(), kH, kW });
    EXPECT_EQ(rebuilt, merged);
    InflationLayer layer2(kH, kW, inscribed, inflation, true);
    layer2.rebuild(GridView(merged.data(), kH, kW));
    for (std::size_t i = 0; i < merged.size(); ++i)
      ASSERT_EQ(layer2.level(i), layer.level(i));
    EXPECT_GT(merged_cleared, 0u) << "seed " << seed << ": no team cell was ever cleared";
    EXPECT_GT(unstamped, 0u);
  }
}

TEST(MapMergeAndInflation, UnstampNeedsAClearableLayerAndAStamp)
{
  InflationLayer plain(10, 10, 1.0, 2.0);
  EXPECT_THROW(plain.unstamp(55), std::logic_error);
  InflationLayer layer(10, 10, 1.0, 2.0, true);
  EXPECT_THROW(layer.unstamp(55), std::logic_error);
  layer.stamp(55);
  layer.stamp(56);
  EXPECT_EQ(layer.level(55), coexplore::kLevelInscribed);
  layer.unstamp(55);
  EXPECT_EQ(layer.level(55), coexplore::kLevelInscribed);  // still within 1 cell of 56's square
  layer.unstamp(56);
  for (std::size_t i = 0; i < layer.size(); ++i)
    EXPECT_EQ(layer.level(i), coexplore::kLevelNone);
}

TEST(MapMergeAndInflation, MarkKnownSetsOnlyKnownCells)
{
  std::vector<uint8_t> known(4, 0);
  coexplore::markKnown({ CellChange{ 0, -1, 0 }, CellChange{ 1, 100, -1 }, CellChange{ 2, -1, 100 } }, known.data());
  EXPECT_EQ(known, (std::vector<uint8_t>{ 1, 0, 1, 0 }));
}
