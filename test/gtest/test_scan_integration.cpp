// Mapping with known poses: exact cells on small cases, against a sampling reference, and the
// monotone-update / merge properties.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "coexplore/ray_casting.h"
#include "coexplore/scan_integration.h"

using coexplore::GridGeometry;
using coexplore::GridView;
using coexplore::LidarConfig;
using coexplore::MutableGridView;
using coexplore::RayCaster;
using coexplore::ScanIntegrator;

namespace
{
constexpr double kRes = 0.05;

LidarConfig oneBeam(double range_max = 10.6)
{
  LidarConfig c;
  c.beam_count = 1;
  c.fov = 0.0;
  c.range_max = range_max;
  return c;
}

std::vector<int8_t> unknownMap(int h, int w) { return std::vector<int8_t>(static_cast<std::size_t>(h * w), -1); }
}  // namespace

TEST(ScanIntegration, HorizontalBeamMarksExactCells)
{
  // A wall in column 8; the sensor in cell (2, 1) looks along +x: cells (2, 1)..(2, 7) become
  // free, (2, 8) occupied, nothing else changes.
  const int h = 10, w = 10;
  std::vector<int8_t> world(static_cast<std::size_t>(h * w), 0);
  for (int r = 0; r < h; ++r)
    world[static_cast<std::size_t>(r * w + 8)] = 100;
  const GridGeometry geo{ kRes, 0.0, 0.0 };
  RayCaster caster(GridView(world.data(), h, w), geo);
  const LidarConfig lidar = oneBeam();
  std::vector<float> ranges;
  const double x = 1.5 * kRes, y = 2.5 * kRes;
  caster.scan(x, y, 0.0, lidar, ranges);
  ASSERT_NEAR(ranges[0], 8 * kRes - x, 1e-6);

  auto map = unknownMap(h, w);
  ScanIntegrator integrator(geo, lidar);
  std::vector<uint32_t> changed;
  const std::size_t n = integrator.integrate(MutableGridView{ map.data(), h, w }, x, y, 0.0, ranges.data(), 1, &changed);
  EXPECT_EQ(n, 8u);
  EXPECT_EQ(changed.size(), 8u);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
    {
      const int8_t v = map[static_cast<std::size_t>(r * w + c)];
      if (r == 2 && c >= 1 && c <= 7)
        EXPECT_EQ(v, 0) << r << "," << c;
      else if (r == 2 && c == 8)
        EXPECT_EQ(v, 100);
      else
        EXPECT_EQ(v, -1) << r << "," << c;
    }
}

/** Cells a segment from (cx, cy) of length t (cell units) along (dx, dy) passes, by dense sampling. */
std::set<std::pair<int, int>> sampledCells(double cx, double cy, double dx, double dy, double t)
{
  std::set<std::pair<int, int>> cells;
  for (double s = 0.0; s < t; s += 1e-4)
    cells.insert({ static_cast<int>(std::floor(cy + s * dy)), static_cast<int>(std::floor(cx + s * dx)) });
  return cells;
}

TEST(ScanIntegration, ObliqueBeamMarksTheCellsTheSegmentCrosses)
{
  // A 3-cell-thick wall block; an oblique beam from inside the free part. Reference: the cells
  // that dense samples of the segment visit are free, the cell just past the hit is occupied.
  const int h = 20, w = 20;
  std::vector<int8_t> world(static_cast<std::size_t>(h * w), 0);
  for (int r = 0; r < h; ++r)
    for (int c = 14; c < 17; ++c)
      world[static_cast<std::size_t>(r * w + c)] = 100;
  const GridGeometry geo{ kRes, 0.0, 0.0 };
  RayCaster caster(GridView(world.data(), h, w), geo);
  const LidarConfig lidar = oneBeam();
  ScanIntegrator integrator(geo, lidar);
  const double angles[] = { 0.37, -0.61, 1.05, 0.0123, -1.3 };
  for (double yaw : angles)
  {
    const double cx = 3.37, cy = 9.81;  // cell units
    std::vector<float> ranges;
    caster.scan(cx * kRes, cy * kRes, yaw, lidar, ranges);
    auto map = unknownMap(h, w);
    integrator.integrate(MutableGridView{ map.data(), h, w }, cx * kRes, cy * kRes, yaw, ranges.data(), 1);
    const double t = ranges[0] / kRes;
    const double dx = std::cos(yaw), dy = std::sin(yaw);
    std::set<std::pair<int, int>> free_cells = sampledCells(cx, cy, dx, dy, t - 1e-3);
    const int hr = static_cast<int>(std::floor(cy + (t + 1e-3) * dy));
    const int hc = static_cast<int>(std::floor(cx + (t + 1e-3) * dx));
    bool hit_in_grid = hr >= 0 && hc >= 0 && hr < h && hc < w;
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c)
      {
        const int8_t v = map[static_cast<std::size_t>(r * w + c)];
        if (hit_in_grid && r == hr && c == hc)
          EXPECT_EQ(v, 100) << "yaw " << yaw << " hit cell " << r << "," << c;
        else if (free_cells.count({ r, c }))
          EXPECT_EQ(v, 0) << "yaw " << yaw << " cell " << r << "," << c;
        else
          EXPECT_EQ(v, -1) << "yaw " << yaw << " cell " << r << "," << c;
      }
  }
}

TEST(ScanIntegration, NoReturnMarksFreeOnlyUpToRangeMax)
{
  const int h = 5, w = 60;
  const GridGeometry geo{ kRes, 0.0, 0.0 };
  const LidarConfig lidar = oneBeam(1.0);  // 20 cells
  ScanIntegrator integrator(geo, lidar);
  auto map = unknownMap(h, w);
  const float ranges[1] = { 1.0f };  // == range_max: no return
  integrator.integrate(MutableGridView{ map.data(), h, w }, 0.5 * kRes, 2.5 * kRes, 0.0, ranges, 1);
  for (int c = 0; c < w; ++c)
    EXPECT_EQ(map[static_cast<std::size_t>(2 * w + c)], c <= 20 ? 0 : -1) << c;  // cells entered before 1.0 m
  for (int c = 0; c < w; ++c)
    EXPECT_EQ(map[static_cast<std::size_t>(1 * w + c)], -1);
  const float inf_range[1] = { std::numeric_limits<float>::infinity() };  // REP 117: no return
  auto map2 = unknownMap(h, w);
  integrator.integrate(MutableGridView{ map2.data(), h, w }, 0.5 * kRes, 2.5 * kRes, 0.0, inf_range, 1);
  EXPECT_EQ(map2, map);
}

TEST(ScanIntegration, InvalidReadingsAreIgnored)
{
  const int h = 5, w = 30;
  const GridGeometry geo{ kRes, 0.0, 0.0 };
  ScanIntegrator integrator(geo, oneBeam());
  auto map = unknownMap(h, w);
  const float nan_range[1] = { std::numeric_limits<float>::quiet_NaN() };
  const float short_range[1] = { 0.01f };  // below range_min 0.03
  EXPECT_EQ(integrator.integrate(MutableGridView{ map.data(), h, w }, 0.1, 0.1, 0.0, nan_range, 1), 0u);
  EXPECT_EQ(integrator.integrate(MutableGridView{ map.data(), h, w }, 0.1, 0.1, 0.0, short_range, 1), 0u);
  EXPECT_EQ(map, unknownMap(h, w));
  const float one[2] = { 1.0f, 1.0f };
  EXPECT_THROW(integrator.integrate(MutableGridView{ map.data(), h, w }, 0.1, 0.1, 0.0, one, 2),
               std::invalid_argument);
}

TEST(ScanIntegration, UpdatesAreMonotone)
{
  // Free marks never clear an occupied cell; a hit turns a free cell occupied.
  const int h = 3, w = 20;
  const GridGeometry geo{ kRes, 0.0, 0.0 };
  ScanIntegrator integrator(geo, oneBeam());
  auto map = unknownMap(h, w);
  map[static_cast<std::size_t>(1 * w + 4)] = 100;  // on the beam, before the hit
  map[static_cast<std::size_t>(1 * w + 10)] = 0;   // the hit cell, previously free
  const float ranges[1] = { static_cast<float>(10 * kRes - 0.5 * kRes) };  // hit at the face of column 10
  integrator.integrate(MutableGridView{ map.data(), h, w }, 0.5 * kRes, 1.5 * kRes, 0.0, ranges, 1);
  EXPECT_EQ(map[static_cast<std::size_t>(1 * w + 4)], 100);
  EXPECT_EQ(map[static_cast<std::size_t>(1 * w + 10)], 100);
  EXPECT_EQ(map[static_cast<std::size_t>(1 * w + 9)], 0);
  EXPECT_EQ(map[static_cast<std::size_t>(1 * w + 11)], -1);
}

TEST(ScanIntegration, MergeCellsIsTheCellwiseMaximum)
{
  std::mt19937 rng(11);
  const int h = 30, w = 40;
  const int8_t values[3] = { -1, 0, 100 };
  std::vector<int8_t> source(static_cast<std::size_t>(h * w)), merged(source.size());
  for (std::size_t i = 0; i < source.size(); ++i)
  {
    source[i] = values[rng() % 3];
    merged[i] = values[rng() % 3];
  }
  std::vector<int8_t> expected(merged);
  std::vector<uint32_t> cells;
  for (uint32_t i = 0; i < source.size(); i += 3)
  {
    cells.push_back(i);
    expected[i] = std::max(expected[i], source[i]);
  }
  std::vector<uint32_t> newly_occupied;
  const std::vector<int8_t> before(merged);
  coexplore::mergeCells(source.data(), MutableGridView{ merged.data(), h, w }, cells, &newly_occupied);
  EXPECT_EQ(merged, expected);
  for (uint32_t i : newly_occupied)
    EXPECT_TRUE(before[i] != 100 && merged[i] == 100);
  std::size_t count = 0;
  for (uint32_t i : cells)
    count += before[i] != 100 && merged[i] == 100;
  EXPECT_EQ(newly_occupied.size(), count);
}

TEST(ScanIntegration, FootprintIsMarkedFree)
{
  const int h = 20, w = 20;
  const GridGeometry geo{ kRes, 0.0, 0.0 };
  ScanIntegrator integrator(geo, oneBeam());
  auto map = unknownMap(h, w);
  map[static_cast<std::size_t>(10 * w + 11)] = 100;  // an occupied cell stays occupied
  const double x = 10.3 * kRes, y = 10.6 * kRes, radius = 3.6 * kRes;
  integrator.markDiscFree(MutableGridView{ map.data(), h, w }, x, y, radius);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
    {
      const double d = std::hypot(c + 0.5 - 10.3, r + 0.5 - 10.6);
      const int8_t v = map[static_cast<std::size_t>(r * w + c)];
      if (r == 10 && c == 11)
        EXPECT_EQ(v, 100);
      else
        EXPECT_EQ(v, d <= 3.6 ? 0 : -1) << r << "," << c;
    }
}

TEST(ScanIntegration, FullScanOnRandomWorldMarksOnlyTrueCells)
{
  // Free marks land on free ground-truth cells only and hits on solid ones (no noise).
  std::mt19937 rng(5);
  const int h = 150, w = 170;
  std::vector<int8_t> world(static_cast<std::size_t>(h * w), 0);
  for (auto& v : world)
    v = rng() % 25 == 0 ? 100 : 0;
  const GridGeometry geo{ kRes, 0.0, 0.0 };
  RayCaster caster(GridView(world.data(), h, w), geo);
  LidarConfig lidar;
  ScanIntegrator integrator(geo, lidar);
  auto map = unknownMap(h, w);
  std::vector<double> ranges;  // exact ranges: every cell is right
  for (int k = 0; k < 30; ++k)
  {
    double x, y;
    do
    {
      x = (rng() % 10000) / 10000.0 * w * kRes;
      y = (rng() % 10000) / 10000.0 * h * kRes;
    } while (world[static_cast<std::size_t>(static_cast<int>(y / kRes) * w + static_cast<int>(x / kRes))] != 0);
    const double yaw = (rng() % 10000) / 10000.0 * 6.28;
    caster.scan(x, y, yaw, lidar, ranges);
    integrator.integrate(MutableGridView{ map.data(), h, w }, x, y, yaw, ranges.data(), ranges.size());
  }
  std::size_t known = 0;
  for (std::size_t i = 0; i < map.size(); ++i)
  {
    if (map[i] == 0)
    {
      EXPECT_EQ(world[i], 0) << "free mark on a solid cell " << i;
    }
    if (map[i] == 100)
    {
      EXPECT_EQ(world[i], 100) << "hit on a free cell " << i;
    }
    known += map[i] >= 0;
  }
  EXPECT_GT(known, map.size() / 4);
}
