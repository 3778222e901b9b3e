// Lidar ray casting against analytic distances and against a brute-force sampling reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "coexplore/ray_casting.h"

using coexplore::GridGeometry;
using coexplore::GridView;
using coexplore::LidarConfig;
using coexplore::RayCaster;

namespace
{
constexpr double kRes = 0.05;

/** Grid of h x w free cells with solid cells where @p solid says so. */
std::vector<int8_t> makeGrid(int h, int w, const std::function<bool(int, int)>& solid)
{
  std::vector<int8_t> g(static_cast<std::size_t>(h * w), 0);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      if (solid(r, c))
        g[static_cast<std::size_t>(r * w + c)] = 100;
  return g;
}

/** Distance along (cos a, sin a) from (x, y) to the first face of the axis-aligned box, or inf. */
double rayBox(double x, double y, double a, double x0, double x1, double y0, double y1)
{
  const double dx = std::cos(a), dy = std::sin(a);
  double t_lo = -std::numeric_limits<double>::infinity(), t_hi = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 2; ++axis)
  {
    const double o = axis == 0 ? x : y, d = axis == 0 ? dx : dy;
    const double lo = axis == 0 ? x0 : y0, hi = axis == 0 ? x1 : y1;
    if (std::abs(d) < 1e-15)
    {
      if (o < lo || o > hi)
        return std::numeric_limits<double>::infinity();
      continue;
    }
    double t0 = (lo - o) / d, t1 = (hi - o) / d;
    if (t0 > t1)
      std::swap(t0, t1);
    t_lo = std::max(t_lo, t0);
    t_hi = std::min(t_hi, t1);
  }
  if (t_lo > t_hi || t_hi < 0)
    return std::numeric_limits<double>::infinity();
  return std::max(t_lo, 0.0);
}
}  // namespace

TEST(RayCasting, RectangularRoomMatchesAnalyticDistances)
{
  // 4 x 3 m room with 2-cell walls; the origin is shifted so metric and cell frames differ.
  const int h = 60, w = 80;
  auto g = makeGrid(h, w, [&](int r, int c) { return r < 2 || c < 2 || r >= h - 2 || c >= w - 2; });
  const GridGeometry geo{ kRes, -1.5, 2.0 };
  RayCaster caster(GridView(g.data(), h, w), geo);
  const double x_min = geo.origin_x + 2 * kRes, x_max = geo.origin_x + (w - 2) * kRes;
  const double y_min = geo.origin_y + 2 * kRes, y_max = geo.origin_y + (h - 2) * kRes;
  LidarConfig lidar;
  std::vector<float> ranges;
  const double poses[][3] = { { -0.266, 3.111, 0.3 }, { 2.0, 4.0, -2.5 }, { -1.2, 2.2, 1.5707963 } };
  for (const auto& pose : poses)
  {
    caster.scan(pose[0], pose[1], pose[2], lidar, ranges);
    ASSERT_EQ(ranges.size(), 683u);
    for (int k = 0; k < lidar.beam_count; ++k)
    {
      const double a = pose[2] + lidar.angleMin() + k * lidar.angleIncrement();
      // Inside the room the nearest hit is the room's inner boundary (a box seen from inside).
      const double dx = std::cos(a), dy = std::sin(a);
      double d = std::numeric_limits<double>::infinity();
      if (dx > 1e-12)
        d = std::min(d, (x_max - pose[0]) / dx);
      if (dx < -1e-12)
        d = std::min(d, (x_min - pose[0]) / dx);
      if (dy > 1e-12)
        d = std::min(d, (y_max - pose[1]) / dy);
      if (dy < -1e-12)
        d = std::min(d, (y_min - pose[1]) / dy);
      const double expected = std::min(d, lidar.range_max);
      EXPECT_NEAR(ranges[static_cast<std::size_t>(k)], expected, 1e-5) << "beam " << k;
    }
  }
}

TEST(RayCasting, SinglePostMatchesAnalyticDistances)
{
  // 10 x 10 m open grid (no outer wall: beams that miss the post leave the grid: no return).
  const int n = 200;
  auto g = makeGrid(n, n, [](int r, int c) { return r >= 90 && r < 100 && c >= 120 && c < 130; });
  const GridGeometry geo{ kRes, 0.0, 0.0 };
  RayCaster caster(GridView(g.data(), n, n), geo);
  const double x0 = 120 * kRes, x1 = 130 * kRes, y0 = 90 * kRes, y1 = 100 * kRes;
  LidarConfig lidar;
  std::vector<float> ranges;
  int hits = 0;
  const double poses[][3] = { { 3.0, 4.7, 0.2 }, { 8.9, 1.3, 2.2 }, { 6.25, 9.5, -1.5707963 } };
  for (const auto& pose : poses)
  {
    caster.scan(pose[0], pose[1], pose[2], lidar, ranges);
    for (int k = 0; k < lidar.beam_count; ++k)
    {
      const double a = pose[2] + lidar.angleMin() + k * lidar.angleIncrement();
      const double d = rayBox(pose[0], pose[1], a, x0, x1, y0, y1);
      const double expected = std::min(d, lidar.range_max);
      EXPECT_NEAR(ranges[static_cast<std::size_t>(k)], expected, 1e-5) << "beam " << k;
      hits += d < lidar.range_max;
    }
  }
  EXPECT_GT(hits, 50);  // the post is actually seen
}

TEST(RayCasting, RangeMaxWithoutHitAndBeyondRange)
{
  const int n = 400;  // 20 m, wall along the last column
  auto g = makeGrid(n, n, [&](int, int c) { return c == n - 1; });
  RayCaster caster(GridView(g.data(), n, n), GridGeometry{ kRes, 0.0, 0.0 });
  // 19.925 m to the wall: beyond the 10.6 m range -> exactly range_max
  EXPECT_DOUBLE_EQ(caster.castBeam(0.025, 10.0, 0.0, 10.6), 10.6);
  // from 9.975 m away the wall is hit
  EXPECT_NEAR(caster.castBeam(9.975, 10.0, 0.0, 10.6), 19.95 - 9.975, 1e-9);
  // a sensor inside a solid cell sees nothing: 0
  EXPECT_DOUBLE_EQ(caster.castBeam(19.97, 3.0, 1.0, 10.6), 0.0);
}

TEST(RayCasting, BeamsNeverPassThroughSolidCellsOnRandomWorlds)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int world = 0; world < 12; ++world)
  {
    const int h = 40 + world * 7, w = 50 + world * 5;
    const double density = 0.02 + 0.03 * (world % 4);
    std::vector<int8_t> g(static_cast<std::size_t>(h * w));
    for (auto& v : g)
    {
      const double u = unit(rng);
      v = u < density ? 100 : (u < density * 1.5 ? -1 : 0);  // unknown world cells are solid too
    }
    RayCaster caster(GridView(g.data(), h, w), GridGeometry{ kRes, 0.0, 0.0 });
    auto solidAt = [&](double cx, double cy) {
      const int r = static_cast<int>(std::floor(cy)), c = static_cast<int>(std::floor(cx));
      if (r < 0 || c < 0 || r >= h || c >= w)
        return false;
      return g[static_cast<std::size_t>(r * w + c)] != 0;
    };
    for (int beam = 0; beam < 150; ++beam)
    {
      double cx, cy;
      do
      {
        cx = unit(rng) * w;
        cy = unit(rng) * h;
      } while (solidAt(cx, cy));
      const double angle = unit(rng) * 2 * M_PI;
      const double max_range = 10.6;
      const double range = caster.castBeam(cx * kRes, cy * kRes, angle, max_range);
      const double t_end = range / kRes;
      const double dx = std::cos(angle), dy = std::sin(angle);
      // Reference: dense samples along the beam up to the reported range are never solid...
      for (double t = 0.0; t < t_end - 1e-7; t += 0.01)
        ASSERT_FALSE(solidAt(cx + t * dx, cy + t * dy))
            << "world " << world << " beam " << beam << " passes a solid cell at t=" << t << " < " << t_end;
      // ...and a hit ends in a solid cell.
      if (range < max_range)
      {
        EXPECT_TRUE(solidAt(cx + (t_end + 1e-7) * dx, cy + (t_end + 1e-7) * dy))
            << "world " << world << " beam " << beam << " stopped in free space";
      }
    }
  }
}

TEST(RayCasting, ScanAgreesWithSingleBeams)
{
  const int n = 120;
  std::mt19937 rng(3);
  std::vector<int8_t> g(static_cast<std::size_t>(n * n), 0);
  for (auto& v : g)
    v = (rng() % 30 == 0) ? 100 : 0;
  g[static_cast<std::size_t>(60 * n + 60)] = 0;
  RayCaster caster(GridView(g.data(), n, n), GridGeometry{ kRes, 0.0, 0.0 });
  LidarConfig lidar;
  std::vector<float> ranges;
  caster.scan(3.02, 3.03, 0.7, lidar, ranges);
  for (int k = 0; k < lidar.beam_count; k += 7)
  {
    const double a = 0.7 + lidar.angleMin() + k * lidar.angleIncrement();
    EXPECT_NEAR(ranges[static_cast<std::size_t>(k)], caster.castBeam(3.02, 3.03, a, lidar.range_max), 1e-5);
  }
}

TEST(RayCasting, LidarConfigValidation)
{
  LidarConfig bad;
  bad.beam_count = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = LidarConfig();
  bad.range_max = bad.range_min;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  LidarConfig ok;
  EXPECT_NO_THROW(ok.validate());
  EXPECT_NEAR(ok.angleMin(), -2.0943951, 1e-6);
  EXPECT_NEAR(ok.angleMin() + 682 * ok.angleIncrement(), 2.0943951, 1e-6);
}
