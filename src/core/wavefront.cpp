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

void Wavefront::buildTemplate(const GridView& grid)
{
  padded_width_ = static_cast<std::size_t>(grid.width) + 2;
  const std::size_t padded_size = padded_width_ * (static_cast<std::size_t>(grid.height) + 2);
  if (template_.size() != padded_size)
    template_.assign(padded_size, kOccupied);
  std::fill(template_.begin(), template_.begin() + static_cast<std::ptrdiff_t>(padded_width_), kOccupied);
  std::fill(template_.end() - static_cast<std::ptrdiff_t>(padded_width_), template_.end(), kOccupied);
  // traversable() and isOccupied() with the threshold clamped to int8's range (same results):
  // branch-free byte comparisons, so the loop vectorises.
  const int threshold = options_.occupied_threshold;
  const int8_t occ = static_cast<int8_t>(std::max(-128, std::min(threshold, 127)));
  const bool above = threshold > 127;  // nothing is occupied
  const bool unknown_ok = options_.unknown_is_traversable;
  for (int r = 0; r < grid.height; ++r)
  {
    const int8_t* __restrict row = grid.data + grid.index(r, 0);
    uint32_t* __restrict out = template_.data() + padded(Cell{ r, 0 });
    out[-1] = kOccupied;
    out[grid.width] = kOccupied;
    for (int c = 0; c < grid.width; ++c)
    {
      const int8_t v = row[c];
      const bool occupied = !above && v >= occ;
      const bool traversable = (v >= 0 && (above || v < occ)) || (unknown_ok && v < 0);
      out[c] = traversable ? kInfinity : (occupied ? kOccupied : kClosed);
    }
  }
}

void Wavefront::seed(const GridView& grid, const Cell& source)
{
  if (isOccupied(grid.at(source.row, source.col), options_.occupied_threshold))
    return;  // a source inside an obstacle reaches nothing
  // A source may stand on a cell the wave may not enter (e.g. still unknown): it starts there all
  // the same. Only occupied cells block diagonal corners, so this changes no neighbour's steps.
  const uint32_t i = static_cast<uint32_t>(padded(source));
  if (dist_[i] != kOrigin)
  {
    dist_[i] = kOrigin;
    buckets_[kOrigin].push_back(i);
  }
}

void Wavefront::propagate()
{
  // Occupied and closed cells and the padding border hold values below kOrigin, so
  // "nd < dist[j]" never enters them and the neighbours need no bounds checks. Buckets are drained whole: every step costs more than 0
  // and less than kBucketCount, so neighbours always land in two other buckets.
  const uint32_t w = static_cast<uint32_t>(padded_width_);
  uint32_t* dist = dist_.data();
  std::size_t pending = 0;
  for (const auto& b : buckets_)
    pending += b.size();
  settled_ = 0;
  const bool stop_at_targets = !pending_targets_.empty();
  // Live distances always lie in [current, current + kDiagonalCost]: exactly kBucketCount buckets.
  for (uint32_t current = kOrigin; pending > 0; ++current)
  {
    if (stop_at_targets && current % kTargetCheckInterval == 0)
    {
      // Every bucket below `current` is drained: targets with smaller distances are settled.
      for (std::size_t k = 0; k < pending_targets_.size();)
      {
        if (dist[pending_targets_[k]] < current)
        {
          pending_targets_[k] = pending_targets_.back();
          pending_targets_.pop_back();
        }
        else
          ++k;
      }
      if (pending_targets_.empty())
        break;
    }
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
      const bool pu = dist[i - w] != kOccupied, pd = dist[i + w] != kOccupied;
      const bool pl = dist[i - 1] != kOccupied, pr = dist[i + 1] != kOccupied;
      std::size_t pushed = 0;
      auto relax = [&](std::vector<uint32_t>& into, uint32_t j, uint32_t nd) {
        if (nd < dist[j])
        {
          dist[j] = nd;
          into.push_back(j);
          ++pushed;
        }
      };
      relax(straight, i - w, ds);
      relax(straight, i + w, ds);
      relax(straight, i - 1, ds);
      relax(straight, i + 1, ds);
      // A diagonal step may not cut an occupied corner (unknown side cells are fine).
      if (pu && pl)
        relax(diagonal, i - w - 1, dd);
      if (pu && pr)
        relax(diagonal, i - w + 1, dd);
      if (pd && pl)
        relax(diagonal, i + w - 1, dd);
      if (pd && pr)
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
  buildTemplate(grid);
  searchFrom(grid, source, targets, out);
}

void Wavefront::searchFrom(const GridView& grid, const Cell& source, const std::vector<Cell>& targets,
                           std::vector<double>& out)
{
  out.assign(targets.size(), std::numeric_limits<double>::infinity());
  if (targets.empty())
    return;
  dist_ = template_;
  pending_targets_.clear();
  for (const Cell& t : targets)
    if (template_[padded(t)] == kInfinity && !(t == source))
      pending_targets_.push_back(static_cast<uint32_t>(padded(t)));
  if (pending_targets_.empty())
    pending_targets_.push_back(static_cast<uint32_t>(padded(source)));  // nothing to wait for: settles at once
  seed(grid, source);
  propagate();
  const double scale = 1.0 / kStraightCost;
  for (std::size_t k = 0; k < targets.size(); ++k)
  {
    const uint32_t d = dist_[padded(targets[k])];
    if (d != kInfinity && d >= kOrigin)
      out[k] = (d - kOrigin) * scale;
  }
}

void Wavefront::distances(const GridView& grid, const std::vector<Cell>& sources, const std::vector<Cell>& targets,
                          std::vector<double>& out)
{
  searchAll(grid, sources, targets, out, true);
}

void Wavefront::searchAll(const GridView& grid, const std::vector<Cell>& sources, const std::vector<Cell>& targets,
                          std::vector<double>& out, bool build)
{
  for (const Cell& s : sources)
    requireInside(grid, s, "source");
  for (const Cell& t : targets)
    requireInside(grid, t, "target");
  out.assign(sources.size() * targets.size(), std::numeric_limits<double>::infinity());
  if (sources.empty() || targets.empty())
    return;
  if (build)
    buildTemplate(grid);
  std::vector<double> row;
  for (std::size_t s = 0; s < sources.size(); ++s)
  {
    searchFrom(grid, sources[s], targets, row);
    std::copy(row.begin(), row.end(), out.begin() + static_cast<std::ptrdiff_t>(s * targets.size()));
  }
}

void Wavefront::completeFrom(const GridView& grid, const Cell& source)
{
  requireInside(grid, source, "source");
  buildTemplate(grid);
  dist_ = template_;
  pending_targets_.clear();  // no targets: the wave runs until the queue is empty
  seed(grid, source);
  propagate();
}

void Wavefront::distancesKept(const GridView& grid, const std::vector<Cell>& sources,
                              const std::vector<Cell>& targets, std::vector<double>& out)
{
  if (template_.size() != (static_cast<std::size_t>(grid.width) + 2) * (static_cast<std::size_t>(grid.height) + 2) ||
      padded_width_ != static_cast<std::size_t>(grid.width) + 2)
    throw std::logic_error("Wavefront::distancesKept needs completeFrom() on a grid of this shape first");
  searchAll(grid, sources, targets, out, false);
}

void Wavefront::field(const GridView& grid, const std::vector<Cell>& sources, std::vector<float>& out)
{
  for (const Cell& s : sources)
    requireInside(grid, s, "source");
  buildTemplate(grid);
  dist_ = template_;
  pending_targets_.clear();
  for (const Cell& s : sources)
    seed(grid, s);
  propagate();
  out.resize(grid.size());
  const float scale = 1.0f / kStraightCost;
  const float inf = std::numeric_limits<float>::infinity();
  for (int r = 0; r < grid.height; ++r)
  {
    const uint32_t* d = dist_.data() + padded(Cell{ r, 0 });
    float* o = out.data() + grid.index(r, 0);
    for (int c = 0; c < grid.width; ++c)
      o[c] = (d[c] == kInfinity || d[c] < kOrigin) ? inf : (d[c] - kOrigin) * scale;
  }
}

}  // namespace coexplore
