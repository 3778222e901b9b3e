#include "coexplore/wavefront.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace coexplore
{

namespace
{
constexpr std::size_t kBucketCount = kDiagonalCost + 1;

void requireInside(const GridView& grid, const Cell& c, const char* what)
{
  if (!grid.contains(c))
    throw std::out_of_range(std::string(what) + " (" + std::to_string(c.row) + ", " + std::to_string(c.col) +
                            ") lies outside the grid of " + std::to_string(grid.height) + "x" +
                            std::to_string(grid.width) + " cells");
}
}  // namespace

Wavefront::Wavefront(TraversalOptions options) : options_(options), buckets_(kBucketCount) {}

void Wavefront::buildTraversable(const GridView& grid)
{
  pass_.resize(grid.size());
  const std::size_t n = grid.size();
  for (std::size_t i = 0; i < n; ++i)
    pass_[i] = traversable(grid.data[i]) ? 1 : 0;
}

void Wavefront::seed(const GridView& grid, const Cell& source)
{
  const std::size_t i = grid.index(source.row, source.col);
  if (isOccupied(grid.data[i], options_.occupied_threshold))
    return;  // a source inside an obstacle reaches nothing
  if (dist_[i] != 0)
  {
    dist_[i] = 0;
    buckets_[0].push_back(static_cast<uint32_t>(i));
  }
}

void Wavefront::propagate(const GridView& grid, bool stop_at_targets)
{
  const int w = grid.width;
  const int h = grid.height;
  const uint8_t* pass = pass_.data();
  uint32_t* dist = dist_.data();
  std::size_t pending = 0;
  for (const auto& b : buckets_)
    pending += b.size();
  settled_ = 0;
  uint32_t current = 0;
  while (pending > 0)
  {
    std::vector<uint32_t>& bucket = buckets_[current % kBucketCount];
    if (bucket.empty())
    {
      ++current;
      continue;
    }
    const uint32_t i = bucket.back();
    bucket.pop_back();
    --pending;
    if (dist[i] != current)
      continue;  // stale entry: the cell was settled earlier at a smaller distance
    ++settled_;
    if (stop_at_targets && target_mark_[i])
    {
      target_mark_[i] = 0;
      if (--targets_left_ == 0)
        break;
    }
    const int r = static_cast<int>(i / static_cast<uint32_t>(w));
    const int c = static_cast<int>(i % static_cast<uint32_t>(w));
    const bool up = r > 0, down = r + 1 < h, left = c > 0, right = c + 1 < w;
    const bool pu = up && pass[i - w], pd = down && pass[i + w], pl = left && pass[i - 1], pr = right && pass[i + 1];
    const uint32_t ds = current + kStraightCost;
    const uint32_t dd = current + kDiagonalCost;
    auto relax = [&](uint32_t j, uint32_t nd) {
      if (nd < dist[j])
      {
        dist[j] = nd;
        buckets_[nd % kBucketCount].push_back(j);
        ++pending;
      }
    };
    if (pu)
      relax(i - w, ds);
    if (pd)
      relax(i + w, ds);
    if (pl)
      relax(i - 1, ds);
    if (pr)
      relax(i + 1, ds);
    // A diagonal step needs both side cells open: it may not cut a blocked corner.
    if (pu && pl && pass[i - w - 1])
      relax(i - w - 1, dd);
    if (pu && pr && pass[i - w + 1])
      relax(i - w + 1, dd);
    if (pd && pl && pass[i + w - 1])
      relax(i + w - 1, dd);
    if (pd && pr && pass[i + w + 1])
      relax(i + w + 1, dd);
  }
  for (auto& b : buckets_)
    b.clear();
}

void Wavefront::distancesFrom(const GridView& grid, const Cell& source, const std::vector<Cell>& targets,
                              std::vector<double>& out)
{
  requireInside(grid, source, "source");
  for (const Cell& t : targets)
    requireInside(grid, t, "target");
  buildTraversable(grid);
  searchFrom(grid, source, targets, out);
}

void Wavefront::searchFrom(const GridView& grid, const Cell& source, const std::vector<Cell>& targets,
                           std::vector<double>& out)
{
  out.assign(targets.size(), std::numeric_limits<double>::infinity());
  if (targets.empty())
    return;
  dist_.assign(grid.size(), kInfinity);
  target_mark_.assign(grid.size(), 0);
  targets_left_ = 0;
  for (const Cell& t : targets)
  {
    const std::size_t i = grid.index(t.row, t.col);
    if (!target_mark_[i])
    {
      target_mark_[i] = 1;
      ++targets_left_;
    }
  }
  seed(grid, source);
  propagate(grid, true);
  const double scale = 1.0 / kStraightCost;
  for (std::size_t k = 0; k < targets.size(); ++k)
  {
    const uint32_t d = dist_[grid.index(targets[k].row, targets[k].col)];
    if (d != kInfinity && target_mark_[grid.index(targets[k].row, targets[k].col)] == 0)
      out[k] = d * scale;
  }
}

void Wavefront::distances(const GridView& grid, const std::vector<Cell>& sources, const std::vector<Cell>& targets,
                          std::vector<double>& out)
{
  for (const Cell& s : sources)
    requireInside(grid, s, "source");
  for (const Cell& t : targets)
    requireInside(grid, t, "target");
  out.assign(sources.size() * targets.size(), std::numeric_limits<double>::infinity());
  if (sources.empty() || targets.empty())
    return;
  buildTraversable(grid);
  std::vector<double> row;
  for (std::size_t s = 0; s < sources.size(); ++s)
  {
    searchFrom(grid, sources[s], targets, row);
    std::copy(row.begin(), row.end(), out.begin() + static_cast<std::ptrdiff_t>(s * targets.size()));
  }
}

void Wavefront::field(const GridView& grid, const std::vector<Cell>& sources, std::vector<float>& out)
{
  for (const Cell& s : sources)
    requireInside(grid, s, "source");
  buildTraversable(grid);
  dist_.assign(grid.size(), kInfinity);
  for (const Cell& s : sources)
    seed(grid, s);
  propagate(grid, false);
  out.resize(grid.size());
  const float scale = 1.0f / kStraightCost;
  for (std::size_t i = 0; i < grid.size(); ++i)
    out[i] = dist_[i] == kInfinity ? std::numeric_limits<float>::infinity() : dist_[i] * scale;
}

}  // namespace coexplore
