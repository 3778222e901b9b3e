#include "coexplore/path_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace coexplore
{

namespace
{
constexpr uint32_t kUnreached = std::numeric_limits<uint32_t>::max();
constexpr uint8_t kSeed = 8;
constexpr uint32_t kStraight = 70;
constexpr uint32_t kDiagonal = 99;
// Largest ratio of the octile to the Euclidean distance (at 22.5 degrees).
constexpr double kOctileOverEuclid = 1.0823922002923940;
// Directions: 0 up(-row) 1 down 2 left 3 right 4 up-left 5 up-right 6 down-left 7 down-right.
constexpr int kDr[8] = { -1, 1, 0, 0, -1, -1, 1, 1 };
constexpr int kDc[8] = { 0, 0, -1, 1, -1, 1, -1, 1 };
}  // namespace

InflationLayer::InflationLayer(int height, int width, double inscribed_radius, double inflation_radius, bool clearable)
  : height_(height)
  , width_(width)
  , inscribed_radius_(inscribed_radius)
  , inflation_radius_(inflation_radius)
  , clearable_(clearable)
{
  if (height < 0 || width < 0)
    throw std::invalid_argument("inflation layer shape must be non-negative");
  if (!(inscribed_radius >= 0.0) || !(inflation_radius >= inscribed_radius) || !std::isfinite(inflation_radius))
    throw std::invalid_argument("inflation radii must satisfy 0 <= inscribed_radius <= inflation_radius < inf, got " +
                                std::to_string(inscribed_radius) + ", " + std::to_string(inflation_radius));
  levels_.assign(static_cast<std::size_t>(height) * static_cast<std::size_t>(width), kLevelNone);
  const int reach = static_cast<int>(std::ceil(inflation_radius + 0.5));
  for (int dr = -reach; dr <= reach; ++dr)
    for (int dc = -reach; dc <= reach; ++dc)
    {
      // Distance from the centre of cell (dr, dc) to the square of the occupied cell (0, 0).
      const double ex = std::max(std::abs(dc) - 0.5, 0.0), ey = std::max(std::abs(dr) - 0.5, 0.0);
      const double d = std::sqrt(ex * ex + ey * ey);
      if (d < inscribed_radius)
        stencil_.push_back(Offset{ dr, dc, kLevelInscribed });
      else if (d < inflation_radius)
        stencil_.push_back(Offset{ dr, dc, kLevelInflated });
    }
  if (clearable)
  {
    // A cell is covered by at most one stamp per stencil offset: the counts cannot overflow.
    if (stencil_.size() > 65535)
      throw std::invalid_argument("a clearable inflation layer supports inflation radii up to ~144 cells, got " +
                                  std::to_string(inflation_radius));
    inscribed_count_.assign(levels_.size(), 0);
    inflated_count_.assign(levels_.size(), 0);
  }
}

void InflationLayer::stamp(std::size_t index)
{
  const int r = static_cast<int>(index / static_cast<std::size_t>(width_));
  const int c = static_cast<int>(index % static_cast<std::size_t>(width_));
  if (clearable_)
  {
    for (const Offset& o : stencil_)
    {
      const int rr = r + o.dr, cc = c + o.dc;
      if (rr < 0 || cc < 0 || rr >= height_ || cc >= width_)
        continue;
      const std::size_t i = static_cast<std::size_t>(rr) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(cc);
      if (o.level == kLevelInscribed)
        ++inscribed_count_[i];
      else
        ++inflated_count_[i];
      if (levels_[i] < o.level)
        levels_[i] = o.level;
    }
    return;
  }
  for (const Offset& o : stencil_)
  {
    const int rr = r + o.dr, cc = c + o.dc;
    if (rr < 0 || cc < 0 || rr >= height_ || cc >= width_)
      continue;
    uint8_t& level = levels_[static_cast<std::size_t>(rr) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(cc)];
    if (level < o.level)
      level = o.level;
  }
}

void InflationLayer::unstamp(std::size_t index)
{
  if (!clearable_)
    throw std::logic_error("InflationLayer::unstamp on a layer built without clearable");
  const int r = static_cast<int>(index / static_cast<std::size_t>(width_));
  const int c = static_cast<int>(index % static_cast<std::size_t>(width_));
  for (const Offset& o : stencil_)
  {
    const int rr = r + o.dr, cc = c + o.dc;
    if (rr < 0 || cc < 0 || rr >= height_ || cc >= width_)
      continue;
    const std::size_t i = static_cast<std::size_t>(rr) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(cc);
    uint16_t& count = o.level == kLevelInscribed ? inscribed_count_[i] : inflated_count_[i];
    if (count == 0)
      throw std::logic_error("InflationLayer::unstamp of a cell that was not stamped");
    --count;
    levels_[i] = inscribed_count_[i] > 0 ? kLevelInscribed : (inflated_count_[i] > 0 ? kLevelInflated : kLevelNone);
  }
}

void InflationLayer::apply(const std::vector<CellChange>& changes, int occupied_threshold)
{
  for (const CellChange& ch : changes)
  {
    const bool was = ch.before >= occupied_threshold, is = ch.after >= occupied_threshold;
    if (is && !was)
      stamp(ch.index);
    else if (was && !is && clearable_)
      unstamp(ch.index);
  }
}

void InflationLayer::rebuild(const GridView& map, int occupied_threshold)
{
  if (map.height != height_ || map.width != width_)
    throw std::invalid_argument("map shape differs from the inflation layer's");
  std::fill(levels_.begin(), levels_.end(), kLevelNone);
  if (clearable_)
  {
    // Counts must cover every occupied cell (any of them may be cleared later), not only the
    // boundary cells the levels alone need.
    std::fill(inscribed_count_.begin(), inscribed_count_.end(), 0);
    std::fill(inflated_count_.begin(), inflated_count_.end(), 0);
    for (std::size_t i = 0; i < levels_.size(); ++i)
      if (map.data[i] >= occupied_threshold)
        stamp(i);
    return;
  }
  for (int r = 0; r < height_; ++r)
    for (int c = 0; c < width_; ++c)
    {
      if (map.at(r, c) < occupied_threshold)
        continue;
      // The occupied cell nearest to any other cell has a non-occupied 8-neighbour: only those
      // boundary cells need stamping.
      bool boundary = false;
      for (int k = 0; k < 8 && !boundary; ++k)
      {
        const int rr = r + kDr[k], cc = c + kDc[k];
        boundary = map.contains(rr, cc) && map.at(rr, cc) < occupied_threshold;
      }
      if (boundary)
        stamp(map.index(r, c));
    }
}

void InflationLayer::costmap(const GridView& map, int occupied_threshold, uint8_t* out) const
{
  if (map.height != height_ || map.width != width_)
    throw std::invalid_argument("map shape differs from the inflation layer's");
  for (std::size_t i = 0; i < levels_.size(); ++i)
  {
    const int8_t v = map.data[i];
    if (v < 0)
      out[i] = kCostUnknown;
    else if (v >= occupied_threshold)
      out[i] = kCostLethal;
    else
      out[i] = levels_[i] == kLevelInscribed ? kCostInscribed : (levels_[i] == kLevelInflated ? kCostInflated : kCostFree);
  }
}

PathPlanner::PathPlanner(PlannerOptions options) : options_(options), buckets_(kBucketCount)
{
  if (options.inflated_cost_factor < 1)
    throw std::invalid_argument("inflated_cost_factor must be >= 1, got " +
                                std::to_string(options.inflated_cost_factor));
  if (!(options.escape_radius >= 0.0) || !std::isfinite(options.escape_radius))
    throw std::invalid_argument("escape_radius must be a finite number >= 0");
  if (options.unknown_cost_factor < 0)
    throw std::invalid_argument("unknown_cost_factor must be >= 0 (0: unknown is impassable)");
  const uint64_t max_step = static_cast<uint64_t>(kDiagonal) *
                            static_cast<uint64_t>(std::max(options.inflated_cost_factor, kEscapeCostFactor)) *
                            static_cast<uint64_t>(std::max(1, options.unknown_cost_factor));
  // Every queued f must stay within kBucketCount of the smallest: a step adds at most its cost
  // plus one diagonal's heuristic change.
  if (max_step + kDiagonal >= kBucketCount)
    throw std::invalid_argument("inflated_cost_factor * unknown_cost_factor too large for the planner");
}

void PathPlanner::resetTouched()
{
  for (uint32_t i : touched_)
  {
    g_[i] = kUnreached;
    state_[i] = 0;
  }
  touched_.clear();
  for (auto& b : buckets_)
    b.clear();
}

bool PathPlanner::plan(const GridView& map, const InflationLayer& layer, const Cell& start, double goal_row,
                       double goal_col, double tolerance, std::vector<Cell>& path)
{
  static const std::vector<DiscObstacle> kNone;
  return plan(map, layer, start, goal_row, goal_col, tolerance, path, kNone,
              std::numeric_limits<double>::infinity());
}

void PathPlanner::stampObstacles(const GridView& map, const InflationLayer& layer,
                                 const std::vector<DiscObstacle>& obstacles)
{
  const int height = map.height, width = map.width;
  for (uint32_t i : blocked_cells_)
    blocked_[i] = 0;
  blocked_cells_.clear();
  if (obstacles.empty())
    return;
  if (blocked_.size() != map.size())
  {
    blocked_.assign(map.size(), 0);
    level_.assign(map.size(), kLevelNone);
  }
  auto mark = [&](int r, int c, uint8_t bit) {
    const uint32_t i = static_cast<uint32_t>(r * width + c);
    if (!blocked_[i])
      blocked_cells_.push_back(i);
    blocked_[i] |= bit;
  };
  // Cells within reach (cells) of a disc's centre by their centre's distance (block) or by their
  // square's distance (mask).
  auto forCells = [&](const DiscObstacle& o, double reach, bool by_square, auto visit) {
    const double pad = by_square ? 1.0 : 0.5;
    const int r0 = std::max(0, static_cast<int>(std::floor(o.row - reach - pad)));
    const int r1 = std::min(height - 1, static_cast<int>(std::floor(o.row + reach + pad)));
    const int c0 = std::max(0, static_cast<int>(std::floor(o.col - reach - pad)));
    const int c1 = std::min(width - 1, static_cast<int>(std::floor(o.col + reach + pad)));
    const double reach2 = reach * reach;
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c)
      {
        double dr, dc;
        if (by_square)
        {
          dr = std::max({ r - o.row, o.row - (r + 1.0), 0.0 });
          dc = std::max({ c - o.col, o.col - (c + 1.0), 0.0 });
        }
        else
        {
          dr = r + 0.5 - o.row;
          dc = c + 0.5 - o.col;
        }
        if (dr * dr + dc * dc < reach2)
          visit(r, c);
      }
  };
  bool masking = false;
  for (const DiscObstacle& o : obstacles)
  {
    if (!std::isfinite(o.row) || !std::isfinite(o.col) || !std::isfinite(o.radius) || !std::isfinite(o.mask_radius))
      throw std::invalid_argument("obstacle discs must be finite");
    if (o.radius > 0.0)
      forCells(o, o.radius, false, [&](int r, int c) { mark(r, c, 1); });
    if (o.mask_radius > 0.0)  // only occupied cells need the mask (and then the levels near them)
      forCells(o, o.mask_radius, true, [&](int r, int c) {
        if (map.at(r, c) >= options_.occupied_threshold)
        {
          mark(r, c, 2);
          masking = true;
        }
      });
  }
  if (!masking)
    return;
  // Every mask is in: recompute the levels near each from the cells that stay occupied.
  const int occ = options_.occupied_threshold;
  auto kept = [&](std::size_t j) { return !(blocked_[j] & 2); };
  for (const DiscObstacle& o : obstacles)
  {
    if (o.mask_radius <= 0.0)
      continue;  // (a mask without occupied cells recomputes levels to what they are: harmless)
    forCells(o, o.mask_radius + layer.inflationRadius() + 1.0, false, [&](int r, int c) {
      const std::size_t j = static_cast<std::size_t>(r) * static_cast<std::size_t>(width) + static_cast<std::size_t>(c);
      if (blocked_[j] & 4)
        return;
      level_[j] = layer.levelFrom(map, r, c, occ, kept);
      mark(r, c, 4);
    });
  }
}

bool PathPlanner::plan(const GridView& map, const InflationLayer& layer, const Cell& start, double goal_row,
                       double goal_col, double tolerance, std::vector<Cell>& path,
                       const std::vector<DiscObstacle>& obstacles, double max_cost)
{
  path.clear();
  expanded_ = 0;
  last_cost_ = std::numeric_limits<double>::infinity();
  const int h = map.height, w = map.width;
  const std::size_t n = map.size();
  if (layer.height() != h || layer.width() != w)
    throw std::invalid_argument("map shape differs from the inflation layer's");
  if (!map.contains(start) || !(max_cost >= 0.0))
    return false;
  stampObstacles(map, layer, obstacles);
  const bool dynamic = !blocked_cells_.empty();
  // f values above this exceed the bound (max_cost in straight steps of kStraight units).
  const double bound = max_cost * kStraight;
  if (g_.size() != n)
  {
    g_.assign(n, kUnreached);
    f_.assign(n, 0);
    state_.assign(n, 0);
    parent_.assign(n, kSeed);
    touched_.clear();
  }
  resetTouched();
  const double tol2 = tolerance * tolerance;
  const double h_slack = tolerance * kOctileOverEuclid;
  auto goalCell = [&](int r, int c) {
    const double dr = r + 0.5 - goal_row, dc = c + 0.5 - goal_col;
    return dr * dr + dc * dc <= tol2;
  };
  auto heuristic = [&](int r, int c) -> uint32_t {
    const double dr = std::abs(r + 0.5 - goal_row), dc = std::abs(c + 0.5 - goal_col);
    const double lo = std::min(dr, dc), hi = std::max(dr, dc);
    const double octile = kStraight * (hi - lo) + kDiagonal * lo;
    const double d = octile - kStraight * h_slack;
    return d > 0.0 ? static_cast<uint32_t>(d) : 0u;
  };
  std::size_t pending = 0;
  uint32_t current = kUnreached;  // smallest f queued so far (the bucket scan starts there)
  auto open = [&](int r, int c, uint32_t g, uint8_t dir) {
    const uint32_t i = static_cast<uint32_t>(r * w + c);
    if (g >= g_[i] || state_[i] == 2)
      return;
    if (g_[i] == kUnreached)
      touched_.push_back(i);
    g_[i] = g;
    state_[i] = 1;
    parent_[i] = dir;
    const uint32_t f = g + heuristic(r, c);
    f_[i] = f;
    buckets_[f % kBucketCount].push_back(i);
    ++pending;
    if (f < current)
      current = f;
  };

  open(start.row, start.col, 0, kSeed);
  // With discs: a cell inside a block is treated as an inscribed one; a masked occupied cell as a
  // free one, and levels near masks are the recomputed ones.
  const int occ = options_.occupied_threshold;
  const bool unknown_ok = options_.unknown_cost_factor > 0;
  auto blocked = [&](std::size_t j) { return dynamic && (blocked_[j] & 1); };
  auto value = [&](std::size_t j) -> int8_t {
    const int8_t v = map.data[j];
    return (dynamic && (blocked_[j] & 2) && v >= occ) ? int8_t(0) : v;
  };
  auto level = [&](std::size_t j) -> uint8_t { return (dynamic && (blocked_[j] & 4)) ? level_[j] : layer.level(j); };
  auto unblocked = [&](std::size_t j) {
    if (!dynamic)
      return passable(map, layer, j);
    const int8_t v = value(j);
    return v < occ && (v >= 0 || unknown_ok) && level(j) != kLevelInscribed && !blocked(j);
  };
  // From an impassable start, inscribed (not lethal) cells near the start may be crossed too.
  const bool escaping = !unblocked(map.index(start.row, start.col));
  const double escape2 = options_.escape_radius * options_.escape_radius;
  auto enterable = [&](int rr, int cc, std::size_t j) {
    if (unblocked(j))
      return true;
    if (!escaping || (level(j) != kLevelInscribed && !blocked(j)))
      return false;
    const int8_t v = value(j);
    if (v >= occ || (v < 0 && !unknown_ok))
      return false;
    const double dr = rr - start.row, dc = cc - start.col;
    return dr * dr + dc * dc <= escape2;
  };

  const uint32_t factor = static_cast<uint32_t>(options_.inflated_cost_factor);
  const uint32_t unknown_factor = static_cast<uint32_t>(options_.unknown_cost_factor);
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
    if (state_[i] == 2 || f_[i] != current)
      continue;  // settled already, or re-queued with a smaller f
    if (current > bound)
      return false;  // f never decreases: every remaining path costs more than max_cost
    state_[i] = 2;
    ++expanded_;
    const int r = static_cast<int>(i / static_cast<uint32_t>(w)), c = static_cast<int>(i % static_cast<uint32_t>(w));
    if (goalCell(r, c))
    {
      uint32_t cur = i;  // walk the parents back to a seed
      while (true)
      {
        const int cr = static_cast<int>(cur / static_cast<uint32_t>(w));
        const int cc = static_cast<int>(cur % static_cast<uint32_t>(w));
        path.push_back(Cell{ cr, cc });
        const uint8_t dir = parent_[cur];
        if (dir == kSeed)
          break;
        cur = static_cast<uint32_t>((cr - kDr[dir]) * w + (cc - kDc[dir]));
      }
      if (!(path.back() == start))
        path.push_back(start);
      std::reverse(path.begin(), path.end());
      last_cost_ = static_cast<double>(g_[i]) / kStraight;
      return true;
    }
    const uint32_t g = g_[i];
    bool pass[8];
    for (int k = 0; k < 8; ++k)
    {
      const int rr = r + kDr[k], cc = c + kDc[k];
      pass[k] = rr >= 0 && cc >= 0 && rr < h && cc < w && enterable(rr, cc, static_cast<std::size_t>(rr * w + cc));
    }
    for (int k = 0; k < 8; ++k)
    {
      if (!pass[k])
        continue;
      // A diagonal step needs both side cells passable (no cutting of corners).
      if (k >= 4 && !(pass[kDr[k] < 0 ? 0 : 1] && pass[kDc[k] < 0 ? 2 : 3]))
        continue;
      const int rr = r + kDr[k], cc = c + kDc[k];
      const std::size_t j = static_cast<std::size_t>(rr * w + cc);
      uint32_t step = k < 4 ? kStraight : kDiagonal;
      const uint8_t lv = level(j);
      if (lv == kLevelInscribed || blocked(j))
        step *= kEscapeCostFactor;
      else if (lv == kLevelInflated)
        step *= factor;
      if (map.data[j] < 0)
        step *= unknown_factor;
      open(rr, cc, g + step, static_cast<uint8_t>(k));
    }
  }
  return false;
}

}  // namespace coexplore
