// Disc bodies (spatial hash) and the lidar's view of them, against brute-force references.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "coexplore/bodies.h"
#include "coexplore/ray_casting.h"

using coexplore::DiscBodies;
using coexplore::GridGeometry;
using coexplore::GridView;
using coexplore::LidarConfig;
using coexplore::RayCaster;

namespace
{

struct Disc
{
  double x, y, r;
  bool alive;
};

/** Random discs in a w x h metre area (overlaps allowed: the hash must not care). */
std::vector<Disc> randomDiscs(std::mt19937& rng, int n, double w, double h, double max_r)
{
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Disc> discs;
  for (int i = 0; i < n; ++i)
    discs.push_back(Disc{ unit(rng) * w, unit(rng) * h, 0.05 + unit(rng) * max_r, unit(rng) < 0.8 });
  return discs;
}

DiscBodies bodiesOf(const std::vector<Disc>& discs, const GridGeometry& geo, int rows, int cols, double bucket)
{
  DiscBodies bodies(geo, rows, cols, bucket);
  for (const Disc& d : discs)
  {
    const int i = bodies.add(d.x, d.y, d.r);
    bodies.setAlive(i, d.alive);
  }
  return bodies;
}

}  // namespace

TEST(Bodies, OverlapAndProximityMatchBruteForce)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const GridGeometry geo{ 0.05, -1.0, 2.0 };
  for (const double bucket : { 0.3, 1.0, 7.0 })
  {
    auto discs = randomDiscs(rng, 60, 12.0, 9.0, 0.4);
    for (Disc& d : discs)  // some outside the grid's extent: they fall into the edge buckets
    {
      d.x += geo.origin_x - 1.0;
      d.y += geo.origin_y - 0.5;
    }
    DiscBodies bodies = bodiesOf(discs, geo, 160, 200, bucket);
    for (int round = 0; round < 3; ++round)
    {
      for (int q = 0; q < 500; ++q)
      {
        const int i = static_cast<int>(unit(rng) * discs.size());
        const double x = geo.origin_x - 2.0 + unit(rng) * 15.0, y = geo.origin_y - 2.0 + unit(rng) * 12.0;
        int expected = -1;
        for (std::size_t j = 0; j < discs.size() && expected < 0; ++j)
        {
          const double reach = discs[j].r + discs[static_cast<std::size_t>(i)].r;
          if (static_cast<int>(j) != i && std::hypot(discs[j].x - x, discs[j].y - y) < reach)
            expected = static_cast<int>(j);
        }
        ASSERT_EQ(bodies.firstOverlap(i, x, y), expected) << "bucket " << bucket << " query " << q;
      }
      for (const double distance : { 0.0, 0.5, 1.0, 2.5 })
      {
        std::size_t expected = 0;
        for (std::size_t i = 0; i < discs.size(); ++i)
        {
          bool near = false;
          for (std::size_t j = 0; j < discs.size(); ++j)
            near = near || (j != i && discs[j].alive &&
                            std::hypot(discs[j].x - discs[i].x, discs[j].y - discs[i].y) <= distance);
          expected += discs[i].alive && near ? 1 : 0;
        }
        EXPECT_EQ(bodies.countNear(distance), expected) << "bucket " << bucket << " distance " << distance;
      }
      // Move every body (most a little, some across the world) and kill or revive a few.
      for (std::size_t i = 0; i < discs.size(); ++i)
      {
        Disc& d = discs[i];
        if (unit(rng) < 0.1)
        {
          d.x = geo.origin_x + unit(rng) * 10.0;
          d.y = geo.origin_y + unit(rng) * 8.0;
        }
        else
        {
          d.x += unit(rng) * 0.6 - 0.3;
          d.y += unit(rng) * 0.6 - 0.3;
        }
        bodies.setPosition(static_cast<int>(i), d.x, d.y);
        if (unit(rng) < 0.1)
        {
          d.alive = !d.alive;
          bodies.setAlive(static_cast<int>(i), d.alive);
        }
      }
    }
  }
}

TEST(Bodies, TouchingIsAllowedAndBadInputThrows)
{
  DiscBodies bodies(GridGeometry{ 0.05, 0.0, 0.0 }, 100, 100, 1.0);
  bodies.add(1.0, 1.0, 0.25);
  const int b = bodies.add(3.0, 1.0, 0.25);
  EXPECT_FALSE(bodies.overlaps(b, 1.5, 1.0));  // centres exactly 2 r apart: touching
  EXPECT_TRUE(bodies.overlaps(b, 1.49, 1.0));
  EXPECT_THROW(bodies.setPosition(2, 0.0, 0.0), std::out_of_range);
  EXPECT_THROW(bodies.add(0.0, 0.0, -1.0), std::invalid_argument);
  EXPECT_THROW(DiscBodies(GridGeometry{ 0.05, 0.0, 0.0 }, 10, 10, 0.0), std::invalid_argument);
}

TEST(Bodies, RayDiscEntryLiesOnTheCircle)
{
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int hits = 0;
  for (int k = 0; k < 5000; ++k)
  {
    const double ox = unit(rng) * 10, oy = unit(rng) * 10, a = unit(rng) * 2 * M_PI;
    const double cx = unit(rng) * 10, cy = unit(rng) * 10, r = 0.1 + unit(rng) * 2;
    const double dx = std::cos(a), dy = std::sin(a);
    const double t = coexplore::rayDiscEntry(ox, oy, dx, dy, cx, cy, r);
    const double inside = std::hypot(ox - cx, oy - cy) - r;
    // Closest approach of the ray (t >= 0) to the centre.
    const double t_close = std::max(0.0, (cx - ox) * dx + (cy - oy) * dy);
    const double closest = std::hypot(ox + t_close * dx - cx, oy + t_close * dy - cy);
    if (inside <= 0)
      EXPECT_EQ(t, 0.0);
    else if (closest >= r + 1e-9)
      EXPECT_TRUE(std::isinf(t)) << k;
    else if (closest <= r - 1e-9)
    {
      ASSERT_TRUE(std::isfinite(t)) << k;
      EXPECT_GE(t, 0.0);
      EXPECT_NEAR(std::hypot(ox + t * dx - cx, oy + t * dy - cy), r, 1e-9) << k;
      ++hits;
    }
  }
  EXPECT_GT(hits, 200);
}

/** Brute-force scan: per beam the grid's castBeam and every disc (no culling), nearest wins.
 * @p source, when given, gets per beam the nearest disc's index and its range (m; range_max
 * without a disc in range) and the grid's range, for the returned_by check. */
struct BeamSource
{
  int disc = -1;
  double disc_m = 0.0, grid_m = 0.0;
};
std::vector<double> referenceScan(const RayCaster& caster, const DiscBodies& bodies, int exclude, double x, double y,
                                  double yaw, const LidarConfig& config, std::vector<BeamSource>* source = nullptr)
{
  const GridGeometry& geo = caster.geometry();
  const double res = geo.resolution, max_cells = config.range_max / res;
  std::vector<double> cos_off, sin_off;
  coexplore::beamOffsets(config, cos_off, sin_off);
  const double cx = geo.toCellX(x), cy = geo.toCellY(y);
  std::vector<double> out(static_cast<std::size_t>(config.beam_count));
  if (source)
    source->assign(out.size(), BeamSource{});
  for (std::size_t k = 0; k < out.size(); ++k)
  {
    double dx, dy;
    coexplore::beamDirection(std::cos(yaw), std::sin(yaw), cos_off[k], sin_off[k], dx, dy);
    double t_disc = std::numeric_limits<double>::infinity();
    int nearest = -1;
    for (std::size_t j = 0; j < bodies.size(); ++j)
      if (static_cast<int>(j) != exclude && bodies.radius(static_cast<int>(j)) > 0)
      {
        const double t = coexplore::rayDiscEntry(cx, cy, dx, dy, geo.toCellX(bodies.x(static_cast<int>(j))),
                                                 geo.toCellY(bodies.y(static_cast<int>(j))),
                                                 bodies.radius(static_cast<int>(j)) / res);
        if (t < t_disc)
        {
          t_disc = t;
          nearest = static_cast<int>(j);
        }
      }
    const double grid_m = caster.castBeam(x, y, std::atan2(dy, dx), config.range_max);
    const double disc_m = t_disc < max_cells ? t_disc * res : config.range_max;
    out[k] = std::min(grid_m, disc_m);
    if (source)
      (*source)[k] = BeamSource{ t_disc < max_cells ? nearest : -1, disc_m, grid_m };
  }
  return out;
}

TEST(Bodies, ScanSeesDiscsLikeBruteForce)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int h = 120, w = 160;
  const GridGeometry geo{ 0.05, 0.5, -0.25 };
  int disc_hits = 0, sourced = 0;
  for (int trial = 0; trial < 12; ++trial)
  {
    std::vector<int8_t> g(static_cast<std::size_t>(h * w), 0);
    for (auto& v : g)
      v = unit(rng) < 0.01 ? 100 : 0;
    const bool edge = trial % 2 == 1;
    RayCaster caster(GridView(g.data(), h, w), geo, coexplore::kDefaultOccupiedThreshold, edge);
    auto discs = randomDiscs(rng, 40, w * geo.resolution, h * geo.resolution, 0.3);
    for (Disc& d : discs)
    {
      d.x += geo.origin_x;
      d.y += geo.origin_y;
    }
    const DiscBodies bodies = bodiesOf(discs, geo, h, w, 1.0);
    // fov 240 degrees (683 beams), a full circle, a narrow fan and a single beam
    const LidarConfig configs[] = { { 683, 240.0 * M_PI / 180.0, 0.03, 10.6 },
                                    { 360, 2 * M_PI, 0.0, 4.0 },
                                    { 50, 0.3, 0.0, 6.0 },
                                    { 1, 0.0, 0.0, 6.0 } };
    for (const LidarConfig& config : configs)
      for (int s = 0; s < 4; ++s)
      {
        const int exclude = s == 0 ? -1 : static_cast<int>(unit(rng) * discs.size());
        double x = geo.origin_x + unit(rng) * w * geo.resolution, y = geo.origin_y + unit(rng) * h * geo.resolution;
        if (exclude >= 0)  // from inside the excluded disc, as a robot's own lidar
        {
          x = bodies.x(exclude);
          y = bodies.y(exclude);
        }
        const double yaw = unit(rng) * 4 * M_PI - 2 * M_PI;
        std::vector<double> ranges, plain, again;
        std::vector<int32_t> returned_by;
        caster.scan(x, y, yaw, config, ranges, &bodies, exclude);
        caster.scan(x, y, yaw, config, again, &bodies, exclude, &returned_by);
        caster.scan(x, y, yaw, config, plain);
        std::vector<BeamSource> source;
        const std::vector<double> expected = referenceScan(caster, bodies, exclude, x, y, yaw, config, &source);
        ASSERT_EQ(ranges.size(), expected.size());
        ASSERT_EQ(again, ranges);  // asking for the sources changes no range
        ASSERT_EQ(returned_by.size(), ranges.size());
        for (std::size_t k = 0; k < ranges.size(); ++k)
        {
          const BeamSource& b = source[k];
          // Away from ties (a disc entry within rounding of the grid's hit), the nearer one returned it.
          if (b.disc >= 0 && b.disc_m < b.grid_m - 1e-9)
          {
            ASSERT_GE(returned_by[k], 0) << "trial " << trial << " beam " << k;
            ASSERT_NE(returned_by[k], exclude);
            // that disc, or another one entered at the same distance
            const int j = returned_by[k];
            double dx, dy;
            std::vector<double> co, si;
            coexplore::beamOffsets(config, co, si);
            coexplore::beamDirection(std::cos(yaw), std::sin(yaw), co[k], si[k], dx, dy);
            const double t = coexplore::rayDiscEntry(geo.toCellX(x), geo.toCellY(y), dx, dy, geo.toCellX(bodies.x(j)),
                                                     geo.toCellY(bodies.y(j)), bodies.radius(j) / geo.resolution);
            ASSERT_NEAR(t * geo.resolution, b.disc_m, 1e-9) << "trial " << trial << " beam " << k;
            ++sourced;
          }
          else if (b.disc < 0 || b.grid_m < b.disc_m - 1e-9)
          {
            ASSERT_EQ(returned_by[k], -1) << "trial " << trial << " beam " << k;
          }
        }
        for (std::size_t k = 0; k < ranges.size(); ++k)
        {
          // castBeam recomputes the beam's direction from its angle: equal to rounding.
          ASSERT_NEAR(ranges[k], expected[k], 1e-9) << "trial " << trial << " beams " << config.beam_count
                                                     << " beam " << k;
          ASSERT_LE(ranges[k], plain[k] + 1e-12);
          disc_hits += ranges[k] < plain[k] - 1e-6 ? 1 : 0;
        }
      }
  }
  EXPECT_GT(disc_hits, 1000);  // the discs were seen, not only the grid
  EXPECT_GT(sourced, 1000);    // and named as the beams' sources
}

TEST(Bodies, EdgeIsAWallForRaysWhenAsked)
{
  std::vector<int8_t> g(10 * 20, 0);  // an open 1 x 0.5 m grid, no walls at all
  const GridGeometry geo{ 0.05, 0.0, 0.0 };
  RayCaster open(GridView(g.data(), 10, 20), geo);
  RayCaster walled(GridView(g.data(), 10, 20), geo, coexplore::kDefaultOccupiedThreshold, true);
  EXPECT_EQ(open.castBeam(0.25, 0.25, 0.0, 5.0), 5.0);  // leaves the grid: no return
  EXPECT_NEAR(walled.castBeam(0.25, 0.25, 0.0, 5.0), 0.75, 1e-12);
  EXPECT_NEAR(walled.castBeam(0.25, 0.25, M_PI / 2, 5.0), 0.25, 1e-12);
  EXPECT_EQ(walled.castBeam(0.25, 0.25, 0.0, 0.5), 0.5);  // beyond max_range: still none
}
