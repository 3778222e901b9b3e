#include "coexplore/block_graph.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

namespace coexplore
{

namespace
{
constexpr std::size_t kWindowBuckets = kDiagonalCost + 1;
// Directions as in the Wavefront: 4 straight, then 4 diagonal.
constexpr int kDr[8] = { -1, 1, 0, 0, -1, -1, 1, 1 };
constexpr int kDc[8] = { 0, 0, -1, 1, -1, 1, -1, 1 };
// The 8 neighbouring blocks.
constexpr int kBlockDr[8] = { -1, -1, -1, 0, 0, 1, 1, 1 };
constexpr int kBlockDc[8] = { -1, 0, 1, -1, 1, -1, 0, 1 };

void requireInside(int height, int width, const Cell& c, const char* what)
{
  if (c.row < 0 || c.col < 0 || c.row >= height || c.col >= width)
    throw std::out_of_range(std::string(what) + " (" + std::to_string(c.row) + ", " + std::to_string(c.col) +
                            ") lies outside the grid of " + std::to_string(height) + "x" + std::to_string(width) +
                            " cells");
}
}  // namespace

BlockGraph::BlockGraph(TraversalOptions options) : options_(options), win_buckets_(kWindowBuckets) {}

std::size_t BlockGraph::nodeCount() const
{
  std::size_t n = 0;
  for (uint32_t c : count_)
    n += c;
  return n;
}

void BlockGraph::classifyRow(const GridView& grid, int r, uint8_t* out) const
{
  // Wavefront::buildTemplate's classes, branch-free on bytes (the threshold clamped to int8).
  const int threshold = options_.occupied_threshold;
  const int8_t occ = static_cast<int8_t>(std::max(-128, std::min(threshold, 127)));
  const bool above = threshold > 127;
  const bool unknown_ok = options_.unknown_is_traversable;
  const int8_t* __restrict row = grid.data + grid.index(r, 0);
  uint8_t* __restrict o = out;
  for (int c = 0; c < grid.width; ++c)
  {
    const int8_t v = row[c];
    const bool occupied = !above && v >= occ;
    const bool traversable = (v >= 0 && (above || v < occ)) || (unknown_ok && v < 0);
    o[c] = traversable ? kClassEnterable : (occupied ? kClassOccupied : kClassClosed);
  }
}

void BlockGraph::update(const GridView& grid, int factor)
{
  if (factor < 1)
    throw std::invalid_argument("distance_downsample must be >= 1, got " + std::to_string(factor));
  kept_ = false;  // the graph changes: floodSearching()'s costs no longer hold
  const bool fresh = factor != factor_ || grid.height != height_ || grid.width != width_;
  if (fresh)
  {
    factor_ = factor;
    height_ = grid.height;
    width_ = grid.width;
    padded_width_ = static_cast<std::size_t>(width_) + 2;
    const std::size_t padded_size = padded_width_ * (static_cast<std::size_t>(height_) + 2);
    class_.assign(padded_size, kClassOccupied);
    label_.assign(padded_size, kNone);
    block_rows_ = (height_ + factor - 1) / factor;
    block_cols_ = (width_ + factor - 1) / factor;
    const std::size_t blocks = static_cast<std::size_t>(block_rows_) * static_cast<std::size_t>(block_cols_);
    count_.assign(blocks, 0);
    extra_.assign(blocks, std::vector<uint32_t>());
    owner_.clear();
    owner_local_.clear();
    free_.clear();
    rep_.assign(blocks, 0);
    edges_.assign(blocks, std::vector<Edge>());
    near_.assign(blocks * 8, 0);
    more_.assign(blocks, 0);
    for (int d = 0; d < 8; ++d)
      near_offset_[d] = static_cast<std::ptrdiff_t>(kBlockDr[d]) * block_cols_ + kBlockDc[d];
    block_mark_.assign(blocks, 0);
    mark_stamp_ = 0;
    dist_.assign(blocks, kInfinity);
    want_.assign(blocks, 0);
    reached_.assign(blocks, 0);
    search_stamp_ = 0;
    flood_stamp_ = 1;
    row_buffer_.resize(static_cast<std::size_t>(width_));
    raw_.assign(grid.size(), 0);
  }
  if (mark_stamp_ >= std::numeric_limits<uint32_t>::max() - 2)
  {
    std::fill(block_mark_.begin(), block_mark_.end(), 0);
    mark_stamp_ = 0;
  }
  ++mark_stamp_;
  dirty_.clear();
  const int k = factor_;
  for (int r = 0; r < height_; ++r)
  {
    // Rows whose values did not change keep their classes (one memcmp instead of a pass).
    int8_t* raw = raw_.data() + grid.index(r, 0);
    const int8_t* values = grid.data + grid.index(r, 0);
    if (!fresh && std::memcmp(raw, values, static_cast<std::size_t>(width_)) == 0)
      continue;
    std::memcpy(raw, values, static_cast<std::size_t>(width_));
    uint8_t* row = row_buffer_.data();
    classifyRow(grid, r, row);
    uint8_t* old = class_.data() + padded(r, 0);
    if (!fresh && std::memcmp(old, row, static_cast<std::size_t>(width_)) == 0)
      continue;
    const std::size_t block_row = static_cast<std::size_t>(r / k) * static_cast<std::size_t>(block_cols_);
    for (int bc = 0; bc < block_cols_; ++bc)
    {
      const int c0 = bc * k;
      const std::size_t len = static_cast<std::size_t>(std::min(k, width_ - c0));
      const std::size_t b = block_row + static_cast<std::size_t>(bc);
      if (block_mark_[b] != mark_stamp_ && (fresh || std::memcmp(old + c0, row + c0, len) != 0))
      {
        block_mark_[b] = mark_stamp_;
        dirty_.push_back(b);
      }
    }
    std::memcpy(old, row, static_cast<std::size_t>(width_));
  }
  for (std::size_t b : dirty_)
    rebuildComponents(b);
  // A block's edges depend on the cells and components of its 3 x 3 blocks.
  ++mark_stamp_;
  around_.clear();
  for (std::size_t b : dirty_)
  {
    const int br = static_cast<int>(b / static_cast<std::size_t>(block_cols_));
    const int bc = static_cast<int>(b % static_cast<std::size_t>(block_cols_));
    for (int nr = std::max(0, br - 1); nr <= std::min(block_rows_ - 1, br + 1); ++nr)
      for (int nc = std::max(0, bc - 1); nc <= std::min(block_cols_ - 1, bc + 1); ++nc)
      {
        const std::size_t n = static_cast<std::size_t>(nr) * static_cast<std::size_t>(block_cols_) +
                              static_cast<std::size_t>(nc);
        if (block_mark_[n] != mark_stamp_)
        {
          block_mark_[n] = mark_stamp_;
          around_.push_back(n);
        }
      }
  }
  for (std::size_t b : around_)
    rebuildEdges(b);
  last_rebuilt_ = dirty_.size();
  ++flood_stamp_;  // labels may have changed: nothing counts as reached until the next flood()
}

uint32_t BlockGraph::allocateSlot(std::size_t block, uint32_t local)
{
  const std::size_t blocks = count_.size();
  uint32_t slot;
  if (!free_.empty())
  {
    slot = free_.back();
    free_.pop_back();
  }
  else
  {
    slot = static_cast<uint32_t>(rep_.size());
    rep_.push_back(0);
    dist_.push_back(kInfinity);
    want_.push_back(0);
    reached_.push_back(0);
    owner_.push_back(0);
    owner_local_.push_back(0);
  }
  owner_[slot - blocks] = static_cast<uint32_t>(block);
  owner_local_[slot - blocks] = local;
  return slot;
}

void BlockGraph::rebuildComponents(std::size_t b)
{
  for (uint32_t s : extra_[b])
    free_.push_back(s);
  extra_[b].clear();
  const int k = factor_;
  const int br = static_cast<int>(b / static_cast<std::size_t>(block_cols_));
  const int bc = static_cast<int>(b % static_cast<std::size_t>(block_cols_));
  const int r0 = br * k, r1 = std::min(height_, r0 + k);
  const int c0 = bc * k, c1 = std::min(width_, c0 + k);
  for (int r = r0; r < r1; ++r)
    std::fill(label_.begin() + static_cast<std::ptrdiff_t>(padded(r, c0)),
              label_.begin() + static_cast<std::ptrdiff_t>(padded(r, c1)), kNone);
  const std::ptrdiff_t pw = static_cast<std::ptrdiff_t>(padded_width_);
  uint32_t count = 0;
  for (int r = r0; r < r1; ++r)
    for (int c = c0; c < c1; ++c)
    {
      const std::size_t p0 = padded(r, c);
      if (class_[p0] != kClassEnterable || label_[p0] != kNone)
        continue;
      const uint32_t slot = count == 0 ? static_cast<uint32_t>(b) : allocateSlot(b, count);
      if (count > 0)
        extra_[b].push_back(slot);
      ++count;
      // Flood of the component inside the block, by the Wavefront's step rules.
      stack_.clear();
      stack_.push_back(static_cast<uint32_t>(p0));
      label_[p0] = slot;
      for (std::size_t head = 0; head < stack_.size(); ++head)
      {
        const std::ptrdiff_t p = stack_[head];
        const int pr = static_cast<int>(p / pw) - 1, pc = static_cast<int>(p % pw) - 1;
        for (int d = 0; d < 8; ++d)
        {
          const int qr = pr + kDr[d], qc = pc + kDc[d];
          if (qr < r0 || qr >= r1 || qc < c0 || qc >= c1)
            continue;
          const std::ptrdiff_t q = p + kDr[d] * pw + kDc[d];
          if (class_[q] != kClassEnterable || label_[q] != kNone)
            continue;
          if (d >= 4 && (class_[p + kDr[d] * pw] == kClassOccupied || class_[p + kDc[d]] == kClassOccupied))
            continue;
          label_[q] = slot;
          stack_.push_back(static_cast<uint32_t>(q));
        }
      }
      // Representative: the cell nearest the centroid (exact integer comparison, in block
      // coordinates), the first in padded order on ties.
      const long long n = static_cast<long long>(stack_.size());
      long long sr = 0, sc = 0;
      for (uint32_t p : stack_)
      {
        sr += static_cast<long long>(p / padded_width_) - 1 - r0;
        sc += static_cast<long long>(p % padded_width_) - 1 - c0;
      }
      __int128 best = -1;
      uint32_t rep = stack_[0];
      for (uint32_t p : stack_)
      {
        const long long er = n * (static_cast<long long>(p / padded_width_) - 1 - r0) - sr;
        const long long ec = n * (static_cast<long long>(p % padded_width_) - 1 - c0) - sc;
        const __int128 d2 = static_cast<__int128>(er) * er + static_cast<__int128>(ec) * ec;
        if (best < 0 || d2 < best || (d2 == best && p < rep))
        {
          best = d2;
          rep = p;
        }
      }
      rep_[slot] = rep;
    }
  count_[b] = count;
}

void BlockGraph::searchWindow(std::size_t start, int br, int bc, bool reps_only)
{
  const int k = factor_;
  win_r0_ = std::max(0, (br - 1) * k);
  win_r1_ = std::min(height_, (br + 2) * k);
  win_c0_ = std::max(0, (bc - 1) * k);
  win_c1_ = std::min(width_, (bc + 2) * k);
  win_pw_ = static_cast<std::size_t>(win_c1_ - win_c0_) + 2;
  const std::size_t rows = static_cast<std::size_t>(win_r1_ - win_r0_) + 2;
  win_dist_.assign(win_pw_ * rows, kWinOccupied);
  // The window's cells as the Wavefront's template; outside it everything is a wall. A diagonal
  // step between two window cells passes between two window cells, so the border changes no
  // step inside the window.
  for (int r = win_r0_; r < win_r1_; ++r)
  {
    const uint8_t* cls = class_.data() + padded(r, win_c0_);
    uint32_t* out = win_dist_.data() + static_cast<std::size_t>(r - win_r0_ + 1) * win_pw_ + 1;
    for (int c = 0; c < win_c1_ - win_c0_; ++c)
      out[c] = cls[c] == kClassEnterable ? kInfinity : (cls[c] == kClassOccupied ? kWinOccupied : kWinClosed);
  }
  const int sr = static_cast<int>(start / padded_width_) - 1, sc = static_cast<int>(start % padded_width_) - 1;
  if (class_[start] == kClassOccupied)
    return;  // a source inside an obstacle reaches nothing
  const uint32_t w = static_cast<uint32_t>(win_pw_);
  uint32_t* dist = win_dist_.data();
  const uint32_t s = static_cast<uint32_t>(static_cast<std::size_t>(sr - win_r0_ + 1) * win_pw_ +
                                           static_cast<std::size_t>(sc - win_c0_ + 1));
  dist[s] = kWinOrigin;
  win_buckets_[kWinOrigin % kWindowBuckets].push_back(s);
  std::size_t pending = 1;
  std::size_t goals = 0;
  if (reps_only)
  {
    win_goal_.assign(win_dist_.size(), 0);
    for (int nr = std::max(0, br - 1); nr <= std::min(block_rows_ - 1, br + 1); ++nr)
      for (int nc = std::max(0, bc - 1); nc <= std::min(block_cols_ - 1, bc + 1); ++nc)
      {
        const std::size_t n =
            static_cast<std::size_t>(nr) * static_cast<std::size_t>(block_cols_) + static_cast<std::size_t>(nc);
        for (uint32_t a = 0; a < count_[n]; ++a)
        {
          const std::size_t p = rep_[slotOf(n, a)];
          const std::size_t local = (p / padded_width_ - static_cast<std::size_t>(win_r0_)) * win_pw_ +
                                    (p % padded_width_ - static_cast<std::size_t>(win_c0_));
          goals += !win_goal_[local];
          win_goal_[local] = 1;
        }
      }
  }
  const uint8_t* goal = reps_only ? win_goal_.data() : nullptr;
  // Wavefront::propagate without targets: the same steps and costs. (A copy on purpose: the
  // exact path's hot loop stays as it was; test_block_graph proves the two walk the same graph.)
  bool done = false;
  for (uint32_t current = kWinOrigin; pending > 0 && !done; ++current)
  {
    std::vector<uint32_t>& bucket = win_buckets_[current % kWindowBuckets];
    if (bucket.empty())
      continue;
    std::vector<uint32_t>& straight = win_buckets_[(current + kStraightCost) % kWindowBuckets];
    std::vector<uint32_t>& diagonal = win_buckets_[(current + kDiagonalCost) % kWindowBuckets];
    const uint32_t ds = current + kStraightCost;
    const uint32_t dd = current + kDiagonalCost;
    pending -= bucket.size();
    for (std::size_t q = 0; q < bucket.size(); ++q)
    {
      const uint32_t i = bucket[q];
      if (dist[i] != current)
        continue;
      if (goal && goal[i] && --goals == 0)
      {
        done = true;  // every representative is settled: only theirs are read
        break;
      }
      const bool pu = dist[i - w] != kWinOccupied, pd = dist[i + w] != kWinOccupied;
      const bool pl = dist[i - 1] != kWinOccupied, pr = dist[i + 1] != kWinOccupied;
      auto relax = [&](std::vector<uint32_t>& into, uint32_t j, uint32_t nd) {
        if (nd < dist[j])
        {
          dist[j] = nd;
          into.push_back(j);
          ++pending;
        }
      };
      relax(straight, i - w, ds);
      relax(straight, i + w, ds);
      relax(straight, i - 1, ds);
      relax(straight, i + 1, ds);
      if (pu && pl)
        relax(diagonal, i - w - 1, dd);
      if (pu && pr)
        relax(diagonal, i - w + 1, dd);
      if (pd && pl)
        relax(diagonal, i + w - 1, dd);
      if (pd && pr)
        relax(diagonal, i + w + 1, dd);
    }
    bucket.clear();
  }
  if (done)
    for (auto& bucket : win_buckets_)
      bucket.clear();
}

void BlockGraph::windowNodes(int br, int bc, std::vector<Seed>& out) const
{
  out.clear();
  for (int nr = std::max(0, br - 1); nr <= std::min(block_rows_ - 1, br + 1); ++nr)
    for (int nc = std::max(0, bc - 1); nc <= std::min(block_cols_ - 1, bc + 1); ++nc)
    {
      const std::size_t n =
          static_cast<std::size_t>(nr) * static_cast<std::size_t>(block_cols_) + static_cast<std::size_t>(nc);
      for (uint32_t a = 0; a < count_[n]; ++a)
      {
        const uint32_t slot = slotOf(n, a);
        const std::size_t p = rep_[slot];
        const uint32_t cost = windowCost(static_cast<int>(p / padded_width_) - 1, static_cast<int>(p % padded_width_) - 1);
        if (cost != kInfinity)
          out.push_back(Seed{ slot, cost });
      }
    }
}

void BlockGraph::growBuckets(uint32_t weight)
{
  // The ring spans the largest edge weight up to kMaxRing; heavier edges (huge blocks of a maze)
  // wait in far_ like the seeds.
  std::size_t size = std::max<std::size_t>(buckets_.size(), 256);
  while (size <= weight && size < kMaxRing)
    size *= 2;
  if (size != buckets_.size())
  {
    buckets_.resize(size);
    bucket_mask_ = static_cast<uint32_t>(size - 1);
  }
}

void BlockGraph::rebuildEdges(std::size_t b)
{
  const int br = static_cast<int>(b / static_cast<std::size_t>(block_cols_));
  const int bc = static_cast<int>(b % static_cast<std::size_t>(block_cols_));
  std::vector<Edge>& edges = edges_[b];
  edges.clear();
  uint16_t* near = near_.data() + b * 8;
  std::fill(near, near + 8, uint16_t(0));
  for (uint32_t a = 0; a < count_[b]; ++a)
  {
    const uint32_t slot = slotOf(b, a);
    searchWindow(rep_[slot], br, bc, true);
    windowNodes(br, bc, seeds_);
    for (const Seed& s : seeds_)
      if (s.slot != slot)
      {
        int direction = -1;
        if (a == 0 && s.slot < count_.size() && s.slot != b && s.cost <= kNearLimit)
          for (int d = 0; d < 8; ++d)
            if (static_cast<std::ptrdiff_t>(b) + near_offset_[d] == static_cast<std::ptrdiff_t>(s.slot))
              direction = d;
        if (direction >= 0)
          near[direction] = static_cast<uint16_t>(s.cost);
        else
          edges.push_back(Edge{ a, s.slot, s.cost });
        growBuckets(s.cost);
      }
  }
  more_[b] = 0;
  for (const Edge& e : edges)
    more_[b] |= e.from == 0;
}

void BlockGraph::searchGraph(std::vector<Seed>& seeds, std::size_t wanted)
{
  settled_ = 0;
  if (seeds.empty() || wanted == 0)
    return;
  growBuckets(0);
  // One 4-byte cost per node, reset per search (a few hundred kB: cheaper than a stamp test
  // on every relaxation).
  std::fill(dist_.begin(), dist_.end(), kInfinity);
  uint32_t* dist = dist_.data();
  uint32_t* want = want_.data();
  const uint32_t id = search_stamp_;
  const uint32_t ring = bucket_mask_ + 1;
  auto later = [](const Seed& x, const Seed& y) { return x.cost > y.cost; };
  far_.clear();
  for (const Seed& seed : seeds)
    far_.push_back(seed);
  std::make_heap(far_.begin(), far_.end(), later);
  std::size_t pending = 0, remaining = wanted;
  const std::size_t blocks = count_.size();
  auto relax = [&](uint32_t j, uint32_t nd, uint32_t step) {
    if (nd < dist[j])
    {
      dist[j] = nd;
      if (step < ring)
      {
        buckets_[nd & bucket_mask_].push_back(j);
        ++pending;
      }
      else
      {
        far_.push_back(Seed{ j, nd });
        std::push_heap(far_.begin(), far_.end(), later);
      }
    }
  };
  for (uint32_t current = far_.front().cost; pending > 0 || !far_.empty(); ++current)
  {
    if (pending == 0)
      current = std::max(current, far_.front().cost);  // nothing in the ring: jump ahead
    // Seeds and heavy edges enter when the search reaches their cost.
    while (!far_.empty() && far_.front().cost == current)
    {
      const Seed s = far_.front();
      std::pop_heap(far_.begin(), far_.end(), later);
      far_.pop_back();
      if (current <= dist[s.slot])  // equal: a heavy edge's own entry
      {
        dist[s.slot] = current;
        buckets_[current & bucket_mask_].push_back(s.slot);
        ++pending;
      }
    }
    std::vector<uint32_t>& bucket = buckets_[current & bucket_mask_];
    if (bucket.empty())
      continue;
    pending -= bucket.size();
    for (std::size_t q = 0; q < bucket.size() && remaining > 0; ++q)
    {
      const uint32_t i = bucket[q];
      if (dist[i] != current)
        continue;  // stale: settled earlier at a smaller cost
      ++settled_;
      if (want[i] == id)
      {
        want[i] = 0;
        --remaining;
      }
      if (i < blocks)
      {
        const uint16_t* near = near_.data() + static_cast<std::size_t>(i) * 8;
        for (int d = 0; d < 8; ++d)
          if (near[d])
            relax(static_cast<uint32_t>(static_cast<std::ptrdiff_t>(i) + near_offset_[d]), current + near[d], near[d]);
        if (more_[i])
          for (const Edge& e : edges_[i])
            if (e.from == 0)
              relax(e.to, current + e.weight, e.weight);
      }
      else
      {
        const uint32_t a = owner_local_[i - blocks];
        for (const Edge& e : edges_[owner_[i - blocks]])
          if (e.from == a)
            relax(e.to, current + e.weight, e.weight);
      }
    }
    bucket.clear();
    if (remaining == 0)
      break;
  }
  for (auto& bucket : buckets_)
    bucket.clear();
}

void BlockGraph::distances(const std::vector<Cell>& sources, const std::vector<Cell>& targets,
                           std::vector<double>& out)
{
  for (const Cell& s : sources)
    requireInside(height_, width_, s, "source");
  for (const Cell& t : targets)
    requireInside(height_, width_, t, "target");
  const double inf = std::numeric_limits<double>::infinity();
  out.assign(sources.size() * targets.size(), inf);
  if (sources.empty() || targets.empty())
    return;
  const int k = factor_;
  // Each target's way in: the representatives its fine wave reaches in its 3 x 3 blocks.
  target_begin_.assign(targets.size() + 1, 0);
  target_nodes_.clear();
  for (std::size_t j = 0; j < targets.size(); ++j)
  {
    target_begin_[j] = static_cast<uint32_t>(target_nodes_.size());
    const Cell& t = targets[j];
    const std::size_t p = padded(t.row, t.col);
    if (class_[p] != kClassEnterable)
      continue;  // only the source itself may stand on a cell the wave cannot enter
    searchWindow(p, t.row / k, t.col / k, true);
    windowNodes(t.row / k, t.col / k, seeds_);
    target_nodes_.insert(target_nodes_.end(), seeds_.begin(), seeds_.end());
  }
  target_begin_[targets.size()] = static_cast<uint32_t>(target_nodes_.size());
  std::size_t settled = 0;
  std::vector<uint32_t> local(targets.size());
  const double scale = 1.0 / kStraightCost;
  for (std::size_t i = 0; i < sources.size(); ++i)
  {
    const Cell& s = sources[i];
    const std::size_t p = padded(s.row, s.col);
    if (class_[p] == kClassOccupied)
      continue;
    const int br = s.row / k, bc = s.col / k;
    searchWindow(p, br, bc, false);
    windowNodes(br, bc, seeds_);
    for (std::size_t j = 0; j < targets.size(); ++j)
      local[j] = windowCost(targets[j].row, targets[j].col);
    // floodSearching()'s complete search from this source: its costs are final for every node
    // and no node is wanted at its stamp, so the reading below takes them as they are.
    const bool kept = i == 0 && kept_ && s == kept_source_;
    if (!kept)
    {
      nextSearchStamp();
      std::size_t wanted = 0;
      for (const Seed& n : target_nodes_)
        if (want_[n.slot] != search_stamp_)
        {
          want_[n.slot] = search_stamp_;
          ++wanted;
        }
      kept_ = false;
      searchGraph(seeds_, wanted);
      settled += settled_;
    }
    for (std::size_t j = 0; j < targets.size(); ++j)
    {
      uint32_t best = local[j];
      for (uint32_t q = target_begin_[j]; q < target_begin_[j + 1]; ++q)
      {
        const Seed& n = target_nodes_[q];
        if (dist_[n.slot] != kInfinity && want_[n.slot] != search_stamp_)  // settled
          best = std::min(best, dist_[n.slot] + n.cost);
      }
      if (best != kInfinity)
        out[i * targets.size() + j] = best * scale;
    }
  }
  settled_ = settled;
}

void BlockGraph::nextSearchStamp()
{
  if (search_stamp_ >= std::numeric_limits<uint32_t>::max() - 1)
  {
    std::fill(want_.begin(), want_.end(), 0);
    search_stamp_ = 0;
  }
  ++search_stamp_;
}

uint32_t BlockGraph::nextFloodStamp()
{
  if (flood_stamp_ >= std::numeric_limits<uint32_t>::max() - 2)
  {
    std::fill(reached_.begin(), reached_.end(), 0);
    flood_stamp_ = 1;
  }
  return ++flood_stamp_;
}

void BlockGraph::flood(const std::vector<Cell>& seeds)
{
  for (const Cell& s : seeds)
    requireInside(height_, width_, s, "flood seed");
  floodFrom(seeds, nextFloodStamp());
}

void BlockGraph::floodSearching(const std::vector<Cell>& seeds)
{
  for (const Cell& s : seeds)
    requireInside(height_, width_, s, "flood seed");
  kept_ = false;
  if (seeds.empty() || class_[padded(seeds[0].row, seeds[0].col)] != kClassEnterable)
  {
    floodFrom(seeds, nextFloodStamp());
    return;
  }
  const Cell& s = seeds[0];
  searchWindow(padded(s.row, s.col), s.row / factor_, s.col / factor_, false);
  windowNodes(s.row / factor_, s.col / factor_, seeds_);
  nextSearchStamp();  // no node is wanted at this stamp: the search runs to the end
  searchGraph(seeds_, std::numeric_limits<std::size_t>::max());
  // Settled = reached: the search's component is seeds[0]'s (its window's representatives all
  // lie in it, its own component's among them).
  const uint32_t id = nextFloodStamp();
  for (std::size_t slot = 0; slot < dist_.size(); ++slot)
    if (dist_[slot] != kInfinity)
      reached_[slot] = id;
  floodFrom(seeds, id);
  kept_ = true;
  kept_source_ = s;
}

void BlockGraph::floodFrom(const std::vector<Cell>& seeds, uint32_t id)
{
  stack_.clear();
  for (const Cell& s : seeds)
  {
    const uint32_t slot = label_[padded(s.row, s.col)];
    if (slot != kNone && reached_[slot] != id)
    {
      reached_[slot] = id;
      stack_.push_back(slot);
    }
  }
  while (!stack_.empty())
  {
    const uint32_t i = stack_.back();
    stack_.pop_back();
    const std::size_t blocks = count_.size();
    auto visit = [&](uint32_t j) {
      if (reached_[j] != id)
      {
        reached_[j] = id;
        stack_.push_back(j);
      }
    };
    const std::size_t blk = i < blocks ? i : owner_[i - blocks];
    const uint32_t a = i < blocks ? 0 : owner_local_[i - blocks];
    if (a == 0)
    {
      const uint16_t* near = near_.data() + blk * 8;
      for (int d = 0; d < 8; ++d)
        if (near[d])
          visit(static_cast<uint32_t>(static_cast<std::ptrdiff_t>(blk) + near_offset_[d]));
      if (!more_[blk])
        continue;
    }
    for (const Edge& e : edges_[blk])
      if (e.from == a)
        visit(e.to);
  }
}

}  // namespace coexplore
