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

void Wavefront::buildFlags(const GridView& grid)
{
  padded_width_ = static_cast<std::size_t>(grid.width) + 2;
  flags_.assign(padded_width_ * (static_cast<std::size_t>(grid.height) + 2), 0);
  for (int r = 0; r < grid.height; ++r)
  {
    const int8_t* row = grid.data + grid.index(r, 0);
    uint8_t* out = flags_.data() + padded(Cell{ r, 0 });
    for (int c = 0; c < grid.width; ++c)
      out[c] = traversable(row[c]) ? kPass : 0;
  }
}

void Wavefront::seed(const GridView& grid, const Cell& source)
{
  if (isOccupied(grid.at(source.row, source.col), options_.occupied_threshold))
    return;  // a source inside an obstacle reaches nothing
  const std::size_t i = padded(source);
  if (dist_[i] != 0)
  {
    dist_[i] = 0;
    buckets_[0].push_back(static_cast<uint32_t>(i));
  }
}

void Wavefront::propagate(bool stop_at_targets)
{
  // The border of the padded layout is never passable, so neighbours need no bounds checks.
  // Buckets are drained whole: every step costs more than 0 and less than kBucketCount, so
  // neighbours always land in two other buckets, whose references are hoisted out of the loop.
  const uint32_t w = static_cast<uint32_t>(padded_width_);
  const uint8_t* flags = flags_.data();
  uint8_t* target_flags = flags_.data();
  uint32_t* dist = dist_.data();
  std::size_t pending = 0;
  for (const auto& b : buckets_)
    pending += b.size();
  settled_ = 0;
  bool done = false;
  for (uint32_t current = 0; pending > 0 && !done; ++current)
  {
    std::vector<uint32_t>& bucket = buckets_[current % kBucketCount];
    if (bucket.empty())
      continue;
    std::vector<uint32_t>& straight = buckets_[(current + kStraightCost) % kBucketCount];
    std::vector<uint32_t>& diagonal = buckets_[(current + kDiagonalCost) % kBucketCount];
    const uint32_t ds = current + kStraightCost;
    const uint32_t dd = current + kDiagonalCost;
    pending -= bucket.size();
    for (std::size_t k = 0; k < bucket.size(); ++k)
    {
      const uint32_t i = bucket[k];
      if (dist[i] != current)
        continue;  // stale entry: the cell was settled earlier at a smaller distance
      ++settled_;
      if (stop_at_targets && (target_flags[i] & kTarget))
      {
        target_flags[i] &= static_cast<uint8_t>(~kTarget);
        if (--targets_left_ == 0)
        {
          done = true;
          break;
        }
      }
      const bool pu = flags[i - w] & kPass, pd = flags[i + w] & kPass;
      const bool pl = flags[i - 1] & kPass, pr = flags[i + 1] & kPass;
      std::size_t pushed = 0;
      auto relax = [&](std::vector<uint32_t>& into, uint32_t j, uint32_t nd) {
        if (nd < dist[j])
        {
          dist[j] = nd;
          into.push_back(j);
          ++pushed;
        }
      };
      if (pu)
        relax(straight, i - w, ds);
      if (pd)
        relax(straight, i + w, ds);
      if (pl)
        relax(straight, i - 1, ds);
      if (pr)
        relax(straight, i + 1, ds);
      // A diagonal step needs both side cells open: it may not cut a blocked corner.
      if (pu && pl && (flags[i - w - 1] & kPass))
        relax(diagonal, i - w - 1, dd);
      if (pu && pr && (flags[i - w + 1] & kPass))
        relax(diagonal, i - w + 1, dd);
      if (pd && pl && (flags[i + w - 1] & kPass))
        relax(diagonal, i + w - 1, dd);
      if (pd && pr && (flags[i + w + 1] & kPass))
        relax(diagonal, i + w + 1, dd);
      pending += pushed;
    }
    bucket.clear();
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
  buildFlags(grid);
  searchFrom(grid, source, targets, out);
}

void Wavefront::searchFrom(const GridView& grid, const Cell& source, const std::vector<Cell>& targets,
                           std::vector<double>& out)
{
  out.assign(targets.size(), std::numeric_limits<double>::infinity());
  if (targets.empty())
    return;
  dist_.assign(flags_.size(), kInfinity);
  targets_left_ = 0;
  for (const Cell& t : targets)
  {
    uint8_t& f = flags_[padded(t)];
    if (!(f & kTarget))
    {
      f |= kTarget;
      ++targets_left_;
    }
  }
  seed(grid, source);
  propagate(true);
  const double scale = 1.0 / kStraightCost;
  for (std::size_t k = 0; k < targets.size(); ++k)
  {
    const std::size_t i = padded(targets[k]);
    if (dist_[i] != kInfinity)
      out[k] = dist_[i] * scale;
  }
  for (const Cell& t : targets)  // unsettled (unreachable) targets keep their flag otherwise
    flags_[padded(t)] &= static_cast<uint8_t>(~kTarget);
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
  buildFlags(grid);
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
  buildFlags(grid);
  dist_.assign(flags_.size(), kInfinity);
  for (const Cell& s : sources)
    seed(grid, s);
  propagate(false);
  out.resize(grid.size());
  const float scale = 1.0f / kStraightCost;
  for (int r = 0; r < grid.height; ++r)
  {
    const uint32_t* d = dist_.data() + padded(Cell{ r, 0 });
    float* o = out.data() + grid.index(r, 0);
    for (int c = 0; c < grid.width; ++c)
      o[c] = d[c] == kInfinity ? std::numeric_limits<float>::infinity() : d[c] * scale;
  }
}

}  // namespace coexplore
