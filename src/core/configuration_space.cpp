#include "coexplore/configuration_space.h"
#include "coexplore/ray_casting.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace coexplore
{

namespace
{
constexpr double kTwoPi = 6.283185307179586;
// Directions as in the Wavefront: 4 straight, then 4 diagonal.
constexpr int kDr[8] = { -1, 1, 0, 0, -1, -1, 1, 1 };
constexpr int kDc[8] = { 0, 0, -1, 1, -1, 1, -1, 1 };
constexpr std::size_t kMaxRays = 4096;

}  // namespace

ConfigurationSpace::ConfigurationSpace(int occupied_threshold) : occupied_threshold_(occupied_threshold)
{
}

void ConfigurationSpace::build(const GridView& grid, double radius)
{
  if (!(radius >= 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("footprint radius must be a finite number of cells >= 0, got " +
                                std::to_string(radius));
  if (!layer_ || layer_->height() != grid.height || layer_->width() != grid.width ||
      layer_->inscribedRadius() != radius)
    layer_.reset(new InflationLayer(grid.height, grid.width, radius, radius));
  layer_->rebuild(grid, occupied_threshold_);
  applyLevels(grid, layer_->data(), radius);
}

void ConfigurationSpace::build(const GridView& grid, const InflationLayer& layer)
{
  if (layer.height() != grid.height || layer.width() != grid.width)
    throw std::invalid_argument("inflation layer of shape " + std::to_string(layer.height()) + "x" +
                                std::to_string(layer.width()) + " does not match the grid's " +
                                std::to_string(grid.height) + "x" + std::to_string(grid.width));
  applyLevels(grid, layer.data(), layer.inscribedRadius());
}

void ConfigurationSpace::applyLevels(const GridView& grid, const uint8_t* levels, double radius)
{
  graph_ = nullptr;
  flooded_ = false;
  height_ = grid.height;
  width_ = grid.width;
  const std::size_t n = grid.size();
  cells_.resize(n);
  // Branch-free over raw pointers, so that it vectorises (2.5 M cells per planning tick on a
  // big building).
  const uint8_t* __restrict in_levels = levels;
  const int8_t* __restrict in = grid.data;
  int8_t* __restrict out = cells_.data();
  for (std::size_t i = 0; i < n; ++i)
    out[i] = in_levels[i] == kLevelInscribed ? kConfigurationBlocked : in[i];
  if (radius != radius_ || escape_.empty())
  {
    radius_ = radius;
    escape_.clear();
    const double reach = radius + kEscapeMargin;
    const int r = static_cast<int>(std::ceil(reach));
    for (int dr = -r; dr <= r; ++dr)
      for (int dc = -r; dc <= r; ++dc)
        if (dr * dr + dc * dc <= reach * reach)
          escape_.push_back(Offset{ dr, dc });
    std::stable_sort(escape_.begin(), escape_.end(), [](const Offset& a, const Offset& b) {
      return a.dr * a.dr + a.dc * a.dc < b.dr * b.dr + b.dc * b.dc;
    });
  }
}

bool ConfigurationSpace::seed(const Cell& robot, Cell& out) const
{
  const GridView g = view();
  if (!g.contains(robot))
    return false;
  for (const Offset& o : escape_)
  {
    const Cell c{ robot.row + o.dr, robot.col + o.dc };
    if (g.contains(c) && enterable(g.index(c.row, c.col)))
    {
      out = c;
      return true;
    }
  }
  return false;
}

void ConfigurationSpace::flood(const std::vector<Cell>& seeds)
{
  graph_ = nullptr;
  initialiseState(nullptr);
  floodOpen(seeds);
  flooded_ = true;
}

void ConfigurationSpace::floodFrom(const BlockGraph& graph)
{
  if (graph.height() != height_ || graph.width() != width_)
    throw std::invalid_argument("the block graph's grid (" + std::to_string(graph.height()) + "x" +
                                std::to_string(graph.width()) + ") is not this configuration space's (" +
                                std::to_string(height_) + "x" + std::to_string(width_) + ")");
  graph_ = &graph;
  flooded_ = true;
}

void ConfigurationSpace::flood(const std::vector<Cell>& seeds, const Wavefront& wave)
{
  const GridView g = view();
  // The wave must come from an enterable seeds[0] (its component is then the flood's) on this
  // grid's shape; otherwise flood as usual.
  if (seeds.empty() || !g.contains(seeds[0]) || !enterable(g.index(seeds[0].row, seeds[0].col)) ||
      wave.paddedIndex(1, 0) != 2 * (static_cast<std::size_t>(width_) + 2) + 1 ||
      !wave.reached(wave.paddedIndex(seeds[0].row, seeds[0].col)))
  {
    flood(seeds);
    return;
  }
  graph_ = nullptr;
  initialiseState(&wave);
  floodOpen(seeds);
  flooded_ = true;
}

void ConfigurationSpace::initialiseState(const Wavefront* wave)
{
  const GridView g = view();
  // One padded byte array: no bounds checks in the loop (the border is occupied).
  padded_width_ = static_cast<std::size_t>(width_) + 2;
  const std::size_t padded_size = padded_width_ * (static_cast<std::size_t>(height_) + 2);
  if (state_.size() != padded_size)
    state_.assign(padded_size, kStateOccupied);
  // The border stays occupied; every inner cell is rewritten (branch-free: it vectorises).
  std::fill(state_.begin(), state_.begin() + static_cast<std::ptrdiff_t>(padded_width_), kStateOccupied);
  std::fill(state_.end() - static_cast<std::ptrdiff_t>(padded_width_), state_.end(), kStateOccupied);
  // isFree / isOccupied with the threshold clamped to int8's range (same results, and the
  // comparisons stay on bytes).
  const int8_t occ = static_cast<int8_t>(std::max(-128, std::min(occupied_threshold_, 127)));
  const bool above = occupied_threshold_ > 127;  // nothing is occupied
  for (int r = 0; r < height_; ++r)
  {
    const int8_t* __restrict row = g.data + g.index(r, 0);
    uint8_t* __restrict out = state_.data() + padded(r, 0);
    out[-1] = kStateOccupied;
    out[width_] = kStateOccupied;
    for (int c = 0; c < width_; ++c)
    {
      const int8_t v = row[c];
      const bool occupied = !above && v >= occ;
      const bool free = v >= 0 && (above || v < occ);
      out[c] = free ? kStateOpen : (occupied ? kStateOccupied : kStateClosed);
    }
    if (wave)
    {
      // The wave's padded layout is the state's: same index.
      const std::size_t p0 = padded(r, 0);
      for (int c = 0; c < width_; ++c)
        if (out[c] == kStateOpen && wave->reached(p0 + static_cast<std::size_t>(c)))
          out[c] = kStateReached;
    }
  }
}

void ConfigurationSpace::floodOpen(const std::vector<Cell>& seeds)
{
  const GridView g = view();
  queue_.clear();
  for (const Cell& s : seeds)
  {
    if (!g.contains(s))
      throw std::out_of_range("flood seed outside the grid");
    const std::size_t p = padded(s.row, s.col);
    if (state_[p] == kStateOpen)
    {
      state_[p] = kStateReached;
      queue_.push_back(static_cast<uint32_t>(p));
    }
  }
  const std::ptrdiff_t pw = static_cast<std::ptrdiff_t>(padded_width_);
  const std::ptrdiff_t straight[4] = { -pw, pw, -1, 1 };
  uint8_t* st = state_.data();
  for (std::size_t head = 0; head < queue_.size(); ++head)
  {
    const std::ptrdiff_t p = queue_[head];
    for (std::ptrdiff_t d : straight)
      if (st[p + d] == kStateOpen)
      {
        st[p + d] = kStateReached;
        queue_.push_back(static_cast<uint32_t>(p + d));
      }
    // Diagonals: not past an occupied (or inscribed) corner, as in the Wavefront.
    for (std::ptrdiff_t dr : { -pw, pw })
      for (std::ptrdiff_t dc : { std::ptrdiff_t(-1), std::ptrdiff_t(1) })
      {
        const std::ptrdiff_t q = p + dr + dc;
        if (st[q] == kStateOpen && st[p + dr] != kStateOccupied && st[p + dc] != kStateOccupied)
        {
          st[q] = kStateReached;
          queue_.push_back(static_cast<uint32_t>(q));
        }
      }
  }
}

void ConfigurationSpace::prepareRays(double view_distance)
{
  if (view_distance == ray_distance_)
    return;
  ray_distance_ = view_distance;
  const std::size_t n =
      std::min(kMaxRays, std::max<std::size_t>(16, static_cast<std::size_t>(std::ceil(kTwoPi * view_distance))));
  ray_dr_.resize(n);
  ray_dc_.resize(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    const double a = kTwoPi * static_cast<double>(k) / static_cast<double>(n);
    ray_dr_[k] = std::sin(a);
    ray_dc_[k] = std::cos(a);
  }
}

bool ConfigurationSpace::usefulRay(const GridView& grid, const Cell& target, std::size_t j, int steps) const
{
  const double r0 = target.row + 0.5, c0 = target.col + 0.5;
  for (int s = 1; s <= steps; ++s)
  {
    const double d = -s * kViewRayStep;
    const int rr = static_cast<int>(std::floor(r0 + d * ray_dr_[j]));
    const int cc = static_cast<int>(std::floor(c0 + d * ray_dc_[j]));
    if (rr == target.row && cc == target.col)
      continue;
    if (!grid.contains(rr, cc))
      return false;
    const int8_t v = grid.at(rr, cc);
    if (!isFree(v, occupied_threshold_))
      return isUnknown(v);
  }
  return false;
}

bool ConfigurationSpace::seesPast(const GridView& grid, const Cell& from, const Cell& target,
                                  double view_distance) const
{
  const double r0 = from.row + 0.5, c0 = from.col + 0.5;
  const double dr = target.row - from.row, dc = target.col - from.col;
  const double to_target = std::hypot(dr, dc);
  if (to_target == 0.0)
    return true;
  bool passed = false;
  // The lidar's own traversal (GridRay, ray_casting.h): the cells a beam from there crosses.
  GridRay ray(c0, r0, dc / to_target, dr / to_target);
  const double length = to_target + view_distance;
  for (; ray.entry() <= length; ray.advance())
  {
    const int r = ray.row(), c = ray.col();
    if (r == from.row && c == from.col)
      continue;
    if (r == target.row && c == target.col)
    {
      passed = true;
      continue;
    }
    if (!grid.contains(r, c))
      return false;
    const int8_t v = grid.at(r, c);
    if (!isFree(v, occupied_threshold_))
      return passed && isUnknown(v);  // before the target: blocked; after it: unknown is the point
  }
  return false;
}

bool ConfigurationSpace::seesPastAround(const GridView& grid, const Cell& from, const Cell& target,
                                        double view_distance) const
{
  if (!seesPast(grid, from, target, view_distance))
    return false;
  for (int k = 0; k < 8; ++k)
  {
    const Cell next{ from.row + kDr[k], from.col + kDc[k] };
    if (grid.contains(next) && reachableCell(next.row, next.col) && !(next == target) &&
        !seesPast(grid, next, target, view_distance))
      return false;
  }
  return true;
}

bool ConfigurationSpace::viewpoint(const GridView& grid, const Cell& target, double view_distance, Cell& out)
{
  if (!flooded_ || grid.height != height_ || grid.width != width_)
    throw std::logic_error("ConfigurationSpace::viewpoint needs build() and flood() on this grid first");
  if (!grid.contains(target))
    return false;
  // A robot that can stand on the frontier cell sees its unknown neighbour from there.
  if (reachableCell(target.row, target.col))
  {
    out = target;
    return true;
  }
  prepareRays(view_distance);
  const std::size_t n = ray_dr_.size();
  const int steps = static_cast<int>(std::floor(view_distance / kViewRayStep + 1e-9));
  const double r0 = target.row + 0.5, c0 = target.col + 0.5;
  ray_alive_.assign(n, 1);
  std::size_t alive = n;
  // The reachable cell nearest to the target along a ray across known free cells of the grid,
  // whose continuation beyond the target is useful (usefulRay; checked only when needed).
  for (int s = 1; s <= steps && alive > 0; ++s)
  {
    const double d = s * kViewRayStep;
    for (std::size_t j = 0; j < n; ++j)
    {
      if (!ray_alive_[j])
        continue;
      const int rr = static_cast<int>(std::floor(r0 + d * ray_dr_[j]));
      const int cc = static_cast<int>(std::floor(c0 + d * ray_dc_[j]));
      if (rr == target.row && cc == target.col)
        continue;
      if (!grid.contains(rr, cc) || !isFree(grid.at(rr, cc), occupied_threshold_))
      {
        ray_alive_[j] = 0;
        --alive;
        continue;
      }
      if (reachableCell(rr, cc))
      {
        if (!usefulRay(grid, target, j, steps))
        {
          ray_alive_[j] = 0;
          --alive;
        }
        else if (seesPastAround(grid, Cell{ rr, cc }, target, view_distance))
        {
          out = Cell{ rr, cc };
          return true;
        }
        // else the ray only grazes the cell: a robot at its centre would not see the target;
        // the ray goes on to the next reachable cell.
      }
    }
  }
  return false;
}

}  // namespace coexplore
