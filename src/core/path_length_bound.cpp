#include "coexplore/path_length_bound.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace coexplore
{
namespace
{

constexpr double kInf = std::numeric_limits<double>::infinity();
// Where a curve enters a cell: one of its sides, or (stepping diagonally) one of its corners.
// kKindBox[k] = {x0, x1, y0, y1} relative to the cell's lower-left corner.
constexpr int kLeft = 0, kRight = 1, kBottom = 2, kTop = 3;
constexpr int kKinds = 8;
constexpr double kKindBox[kKinds][4] = {
  { 0, 0, 0, 1 }, { 1, 1, 0, 1 }, { 0, 1, 0, 0 }, { 0, 1, 1, 1 },  // left, right, bottom, top
  { 0, 0, 0, 0 }, { 1, 1, 0, 0 }, { 0, 0, 1, 1 }, { 1, 1, 1, 1 },  // corners: ll, lr, ul, ur
};

/** Entry kind of a step (dr, dc) into a cell: the side facing where it came from, or the corner. */
inline int entryKind(int dr, int dc)
{
  if (dr != 0 && dc != 0)
    return 4 + (dc < 0 ? 1 : 0) + (dr < 0 ? 2 : 0);
  return dc == 1 ? kLeft : dc == -1 ? kRight : dr == 1 ? kBottom : kTop;
}

/** Euclidean distance between two axis-parallel boxes (degenerate ones are segments/points). */
inline double boxDistance(double ax0, double ax1, double ay0, double ay1, double bx0, double bx1, double by0,
                          double by1)
{
  const double gx = std::max(0.0, std::max(bx0 - ax1, ax0 - bx1));
  const double gy = std::max(0.0, std::max(by0 - ay1, ay0 - by1));
  return std::sqrt(gx * gx + gy * gy);
}

}  // namespace

PathLengthBound::PathLengthBound(int block_size) : block_size_(block_size)
{
  if (block_size < 1)
    throw std::invalid_argument("block_size must be >= 1, got " + std::to_string(block_size));
  // hausdorff_[a][b]: the farthest a point of entry box b lies from entry box a (attained at a
  // vertex of b, since the distance to a box is convex).
  for (int a = 0; a < kKinds; ++a)
    for (int b = 0; b < kKinds; ++b)
    {
      const double* A = kKindBox[a];
      const double* B = kKindBox[b];
      double worst = 0.0;
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j)
          worst = std::max(worst, boxDistance(A[0], A[1], A[2], A[3], B[i], B[i], B[2 + j], B[2 + j]));
      hausdorff_[a][b] = worst;
    }
}

void PathLengthBound::buildBlockComponents(const uint8_t* mask, BlockComponents& out)
{
  const int h = height_, w = width_, s = block_size_;
  out.of_cell.assign(static_cast<std::size_t>(h) * static_cast<std::size_t>(w), -1);
  out.cell_start.assign(1, 0);
  out.cells.clear();
  for (int br = 0; br < h; br += s)
    for (int bc = 0; bc < w; bc += s)
    {
      const int r1 = std::min(h, br + s), c1 = std::min(w, bc + s);
      for (int r = br; r < r1; ++r)
        for (int c = bc; c < c1; ++c)
        {
          const std::size_t seed = static_cast<std::size_t>(r) * w + c;
          if (!mask[seed] || out.of_cell[seed] >= 0)
            continue;
          const int32_t id = static_cast<int32_t>(out.cell_start.size() - 1);
          const std::size_t first = out.cells.size();
          out.of_cell[seed] = id;
          out.cells.push_back(static_cast<uint32_t>(seed));
          for (std::size_t head = first; head < out.cells.size(); ++head)
          {
            const std::size_t i = out.cells[head];
            const int xr = static_cast<int>(i / w), xc = static_cast<int>(i % w);
            for (int dr = -1; dr <= 1; ++dr)
              for (int dc = -1; dc <= 1; ++dc)
              {
                const int yr = xr + dr, yc = xc + dc;
                if (yr < br || yc < bc || yr >= r1 || yc >= c1)
                  continue;
                const std::size_t j = static_cast<std::size_t>(yr) * w + yc;
                if (mask[j] && out.of_cell[j] < 0)
                {
                  out.of_cell[j] = id;
                  out.cells.push_back(static_cast<uint32_t>(j));
                }
              }
          }
          out.cell_start.push_back(static_cast<uint32_t>(out.cells.size()));
        }
    }
}

void PathLengthBound::buildNeighbourhoodComponents(const uint8_t* mask, NeighbourhoodComponents& out)
{
  const int h = height_, w = width_, s = block_size_;
  const std::size_t cells = static_cast<std::size_t>(h) * static_cast<std::size_t>(w);
  out.of_cell.assign(cells, -1);
  out.exit_start.assign(1, 0);
  out.exits.clear();
  out.entry_start.assign(1, 0);
  out.entries.clear();
  auto flush = [&](std::vector<uint64_t>& codes, std::vector<Target>& targets, std::vector<uint32_t>& starts) {
    // The same entry is found from several cells: keep one.
    std::sort(codes.begin(), codes.end());
    codes.erase(std::unique(codes.begin(), codes.end()), codes.end());
    for (const uint64_t code : codes)
    {
      const std::size_t cell = static_cast<std::size_t>(code / kKinds);
      const int kind = static_cast<int>(code % kKinds);
      const float r = static_cast<float>(cell / static_cast<std::size_t>(w));
      const float c = static_cast<float>(cell % static_cast<std::size_t>(w));
      const double* b = kKindBox[kind];
      targets.push_back(Target{ c + static_cast<float>(b[0]), c + static_cast<float>(b[1]), r + static_cast<float>(b[2]),
                                r + static_cast<float>(b[3]),
                                static_cast<uint32_t>(static_cast<std::size_t>(kind) * cells + cell) });
    }
    codes.clear();
    starts.push_back(static_cast<uint32_t>(targets.size()));
  };
  stamp_.assign(cells, -1);  // component id (of the neighbourhood being built) per cell
  int32_t next_id = 0;
  for (int br = 0; br < h; br += s)
    for (int bc = 0; bc < w; bc += s)
    {
      const int r1 = std::min(h, br + s), c1 = std::min(w, bc + s);
      const int nr0 = std::max(0, br - s), nc0 = std::max(0, bc - s);
      const int nr1 = std::min(h, br + 2 * s), nc1 = std::min(w, bc + 2 * s);
      const int32_t first_id = next_id;
      for (int r = br; r < r1; ++r)
        for (int c = bc; c < c1; ++c)
        {
          const std::size_t seed = static_cast<std::size_t>(r) * w + c;
          if (!mask[seed] || out.of_cell[seed] >= 0)
            continue;
          const int32_t id = next_id++;
          queue_.clear();
          stamp_[seed] = id;
          queue_.push_back(static_cast<uint32_t>(seed));
          for (std::size_t head = 0; head < queue_.size(); ++head)
          {
            const std::size_t i = queue_[head];
            const int xr = static_cast<int>(i / w), xc = static_cast<int>(i % w);
            if (xr >= br && xr < r1 && xc >= bc && xc < c1)
              out.of_cell[i] = id;
            const int xbr = xr / s, xbc = xc / s;
            for (int dr = -1; dr <= 1; ++dr)
              for (int dc = -1; dc <= 1; ++dc)
              {
                const int yr = xr + dr, yc = xc + dc;
                if ((dr == 0 && dc == 0) || yr < 0 || yc < 0 || yr >= h || yc >= w)
                  continue;
                const std::size_t j = static_cast<std::size_t>(yr) * w + yc;
                if (!mask[j])
                  continue;
                const uint64_t code = static_cast<uint64_t>(j) * kKinds + static_cast<uint64_t>(entryKind(dr, dc));
                if (yr < nr0 || yc < nc0 || yr >= nr1 || yc >= nc1)
                {
                  exit_codes_.push_back(code);
                  continue;
                }
                if (yr / s != xbr || yc / s != xbc)
                  entry_codes_.push_back(code);
                if (stamp_[j] != id)
                {
                  stamp_[j] = id;
                  queue_.push_back(static_cast<uint32_t>(j));
                }
              }
          }
          flush(exit_codes_, out.exits, out.exit_start);
          flush(entry_codes_, out.entries, out.entry_start);
        }
      // Stamps of this neighbourhood's components are distinct from the next ones' ids.
      (void)first_id;
    }
}

void PathLengthBound::expand(const Box& a, std::size_t cell, int layer, double label)
{
  ++expanded_;
  const std::size_t cells = static_cast<std::size_t>(height_) * static_cast<std::size_t>(width_);
  const std::size_t w = static_cast<std::size_t>(width_);
  for (int target = layer; target <= 1; ++target)
  {
    const NeighbourhoodComponents& hood = hoods_[target];
    const int32_t id = hood.of_cell[cell];
    if (id < 0)
      continue;
    const std::size_t offset = static_cast<std::size_t>(target) * kKinds * cells;
    double* entry_labels = entry_labels_.data() + offset;
    for (uint32_t k = hood.entry_start[id]; k < hood.entry_start[id + 1]; ++k)
    {
      const Target& t = hood.entries[k];
      const double cand = label + boxDistance(a.x0, a.x1, a.y0, a.y1, t.x0, t.x1, t.y0, t.y1);
      if (cand < entry_labels[t.node])
        entry_labels[t.node] = cand;
    }
    double* labels = labels_.data() + offset;
    const double* dominated = dominated_.data() + offset;
    for (uint32_t k = hood.exit_start[id]; k < hood.exit_start[id + 1]; ++k)
    {
      const Target& t = hood.exits[k];
      const double cand = label + boxDistance(a.x0, a.x1, a.y0, a.y1, t.x0, t.x1, t.y0, t.y1);
      if (cand < labels[t.node] && cand < dominated[t.node])
      {
        labels[t.node] = cand;
        heap_.push_back(Entry{ cand, offset + t.node });
        std::push_heap(heap_.begin(), heap_.end(), std::greater<Entry>());
      }
    }
  }
}

void PathLengthBound::finish(int layer, const std::vector<SourcePoint>& sources)
{
  // Every entry (and source) reaches the cells of its block component in a straight line at best.
  const std::size_t cells = static_cast<std::size_t>(height_) * static_cast<std::size_t>(width_);
  const std::size_t w = static_cast<std::size_t>(width_);
  const BlockComponents& comp = blocks_[layer];
  std::vector<double>& out = *outs_[layer];
  const std::size_t n_comp = comp.cell_start.size() - 1;
  std::vector<std::vector<Box>> sources_in(n_comp);
  for (const SourcePoint& s : sources)
  {
    const std::size_t cell = static_cast<std::size_t>(std::floor(s.y)) * w + static_cast<std::size_t>(std::floor(s.x));
    if (comp.of_cell[cell] >= 0)
      sources_in[static_cast<std::size_t>(comp.of_cell[cell])].push_back(Box{ s.x, s.x, s.y, s.y });
  }
  std::vector<Box> boxes, sorted_boxes;
  std::vector<double> labels, sorted_labels;
  std::vector<std::size_t> order;
  for (std::size_t id = 0; id < n_comp; ++id)
  {
    boxes.clear();
    labels.clear();
    for (const Box& b : sources_in[id])
    {
      boxes.push_back(b);
      labels.push_back(0.0);
    }
    for (uint32_t k = comp.cell_start[id]; k < comp.cell_start[id + 1]; ++k)
    {
      const std::size_t y = comp.cells[k];
      const double yr = static_cast<double>(y / w), yc = static_cast<double>(y % w);
      for (int kind = 0; kind < kKinds; ++kind)
      {
        const double label = entry_labels_[(static_cast<std::size_t>(layer) * kKinds + kind) * cells + y];
        if (label < kInf)
        {
          const double* b = kKindBox[kind];
          boxes.push_back(Box{ yc + b[0], yc + b[1], yr + b[2], yr + b[3] });
          labels.push_back(label);
        }
      }
    }
    order.resize(boxes.size());
    for (std::size_t e = 0; e < order.size(); ++e)
      order[e] = e;
    std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return labels[i] < labels[j]; });
    sorted_boxes.clear();
    sorted_labels.clear();
    for (const std::size_t e : order)
    {
      sorted_boxes.push_back(boxes[e]);
      sorted_labels.push_back(labels[e]);
    }
    for (uint32_t k = comp.cell_start[id]; k < comp.cell_start[id + 1]; ++k)
    {
      const std::size_t x = comp.cells[k];
      const double xr = static_cast<double>(x / w), xc = static_cast<double>(x % w);
      double best = out[x];
      for (std::size_t e = 0; e < sorted_boxes.size(); ++e)
      {
        if (sorted_labels[e] >= best)
          break;  // labels ascend: no later entry can do better
        const Box& a = sorted_boxes[e];
        const double d = sorted_labels[e] + boxDistance(a.x0, a.x1, a.y0, a.y1, xc, xc + 1.0, xr, xr + 1.0);
        if (d < best)
          best = d;
      }
      out[x] = best;
    }
  }
}

void PathLengthBound::compute(const uint8_t* robot_mask, const uint8_t* sight_mask, int height, int width,
                              const std::vector<SourcePoint>& sources, std::vector<double>& robot_out,
                              std::vector<double>& sight_out)
{
  if (height < 0 || width < 0)
    throw std::invalid_argument("grid shape must be non-negative");
  height_ = height;
  width_ = width;
  const std::size_t cells = static_cast<std::size_t>(height) * static_cast<std::size_t>(width);
  for (std::size_t k = 0; k < sources.size(); ++k)
  {
    const SourcePoint& s = sources[k];
    if (!std::isfinite(s.x) || !std::isfinite(s.y) || s.x < 0 || s.y < 0 || s.x >= width || s.y >= height)
      throw std::invalid_argument("source " + std::to_string(k) + " lies outside the grid");
    const std::size_t cell = static_cast<std::size_t>(std::floor(s.y)) * width + static_cast<std::size_t>(std::floor(s.x));
    if (!robot_mask[cell])
      throw std::invalid_argument("source " + std::to_string(k) + " lies outside the robot region");
  }
  sight_union_.resize(cells);
  for (std::size_t i = 0; i < cells; ++i)
    sight_union_[i] = (robot_mask[i] || sight_mask[i]) ? 1 : 0;
  buildBlockComponents(robot_mask, blocks_[0]);
  buildBlockComponents(sight_union_.data(), blocks_[1]);
  buildNeighbourhoodComponents(robot_mask, hoods_[0]);
  buildNeighbourhoodComponents(sight_union_.data(), hoods_[1]);
  robot_out.assign(cells, kInf);
  sight_out.assign(cells, kInf);
  outs_[0] = &robot_out;
  outs_[1] = &sight_out;
  labels_.assign(cells * 2 * kKinds, kInf);
  dominated_.assign(cells * 2 * kKinds, kInf);
  entry_labels_.assign(cells * 2 * kKinds, kInf);
  heap_.clear();
  expanded_ = 0;
  for (const SourcePoint& s : sources)
  {
    const std::size_t cell = static_cast<std::size_t>(std::floor(s.y)) * width + static_cast<std::size_t>(std::floor(s.x));
    expand(Box{ s.x, s.x, s.y, s.y }, cell, 0, 0.0);
  }
  while (!heap_.empty())
  {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<Entry>());
    const Entry e = heap_.back();
    heap_.pop_back();
    // Stale, or no better than an entry already expanded in the same cell (see the header).
    if (e.label > labels_[e.node] || e.label >= dominated_[e.node])
      continue;
    const std::size_t cell = e.node % cells;
    const int kind = static_cast<int>((e.node / cells) % kKinds);
    const int layer = static_cast<int>(e.node / cells / kKinds);
    for (int l = layer; l <= 1; ++l)
      for (int k = 0; k < kKinds; ++k)
      {
        double& d = dominated_[(static_cast<std::size_t>(l) * kKinds + static_cast<std::size_t>(k)) * cells + cell];
        d = std::min(d, e.label + hausdorff_[kind][k]);
      }
    const double row = static_cast<double>(cell / static_cast<std::size_t>(width));
    const double col = static_cast<double>(cell % static_cast<std::size_t>(width));
    const double* k = kKindBox[kind];
    double& own = entry_labels_[e.node];  // an anchor is an entry into its own block too
    own = std::min(own, e.label);
    expand(Box{ col + k[0], col + k[1], row + k[2], row + k[3] }, cell, layer, e.label);
  }
  // A last entry in the robot layer may be followed by a switch to the sight layer.
  for (std::size_t i = 0; i < cells * kKinds; ++i)
    entry_labels_[cells * kKinds + i] = std::min(entry_labels_[cells * kKinds + i], entry_labels_[i]);
  finish(0, sources);
  finish(1, sources);
}

}  // namespace coexplore
