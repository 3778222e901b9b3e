#include "coexplore/frontier_search.h"

#include <algorithm>
#include <cstring>
#include <limits>

namespace coexplore
{

FrontierSearch::FrontierSearch(int occupied_threshold) : occupied_threshold_(occupied_threshold) {}

bool FrontierSearch::isFrontierCell(const GridView& grid, int row, int col) const
{
  if (!grid.contains(row, col) || !isFree(grid.at(row, col), occupied_threshold_))
    return false;
  return (row > 0 && isUnknown(grid.at(row - 1, col))) || (row + 1 < grid.height && isUnknown(grid.at(row + 1, col))) ||
         (col > 0 && isUnknown(grid.at(row, col - 1))) || (col + 1 < grid.width && isUnknown(grid.at(row, col + 1)));
}

void FrontierSearch::markFrontierCells(const GridView& grid)
{
  const int h = grid.height;
  const int w = grid.width;
  mask_.resize(grid.size());
  if (w == 0)
    return;
  // A known row standing in for the missing neighbours of the first and last rows.
  border_.assign(static_cast<std::size_t>(w), 0);
  const uint8_t occ = static_cast<uint8_t>(occupied_threshold_);
  for (int r = 0; r < h; ++r)
  {
    const int8_t* __restrict row = grid.data + grid.index(r, 0);
    const int8_t* __restrict up = r > 0 ? row - w : border_.data();
    const int8_t* __restrict down = r + 1 < h ? row + w : border_.data();
    uint8_t* __restrict out = mask_.data() + grid.index(r, 0);
    // Free: 0 <= v < occ, i.e. v < occ as an unsigned byte (unknown values are negative). Unknown
    // neighbours: the sign bit of the OR of the four. Branch-free, so the loop vectorises.
    auto cell = [&](int c, int8_t left, int8_t right) -> uint8_t {
      const uint8_t free = static_cast<uint8_t>(row[c]) < occ;
      const uint8_t unknown = static_cast<int8_t>(up[c] | down[c] | left | right) < 0;
      return static_cast<uint8_t>(free & unknown);
    };
    if (w == 1)
    {
      out[0] = cell(0, 0, 0);
      continue;
    }
    out[0] = cell(0, 0, row[1]);
    for (int c = 1; c + 1 < w; ++c)
      out[c] = cell(c, row[c - 1], row[c + 1]);
    out[w - 1] = cell(w - 1, row[w - 2], 0);
  }
}

void computeCentroidAndGoal(GridFrontier& f)
{
  // Exact integer arithmetic for the nearest-to-centroid test, so that ties are real ties and are
  // broken by row-major order: compare |n*cell - sum|^2 instead of |cell - sum/n|^2.
  long long sr = 0, sc = 0;
  for (const Cell& c : f.cells)
  {
    sr += c.row;
    sc += c.col;
  }
  const long long n = static_cast<long long>(f.cells.size());
  f.centroid_row = static_cast<double>(sr) / static_cast<double>(n);
  f.centroid_col = static_cast<double>(sc) / static_cast<double>(n);
  bool first = true;
  __int128 best = 0;
  for (const Cell& c : f.cells)
  {
    const __int128 dr = static_cast<__int128>(n) * c.row - sr;
    const __int128 dc = static_cast<__int128>(n) * c.col - sc;
    const __int128 d2 = dr * dr + dc * dc;
    if (first || d2 < best)
    {
      first = false;
      best = d2;
      f.goal = c;
      f.target = c;
    }
  }
}

std::vector<GridFrontier> FrontierSearch::find(const GridView& grid, std::size_t min_size)
{
  std::vector<GridFrontier> result;
  if (grid.size() == 0)
    return result;
  markFrontierCells(grid);
  const int h = grid.height;
  const int w = grid.width;
  const std::size_t n = grid.size();
  for (std::size_t start = 0; start < n; ++start)
  {
    // Frontier cells are rare: jump to the next ungrouped one (memchr scans words at a time).
    const void* next = std::memchr(mask_.data() + start, 1, n - start);
    if (!next)
      break;
    start = static_cast<std::size_t>(static_cast<const uint8_t*>(next) - mask_.data());
    GridFrontier f;
    mask_[start] = 2;
    stack_.clear();
    stack_.push_back(start);
    while (!stack_.empty())
    {
      const std::size_t i = stack_.back();
      stack_.pop_back();
      const int r = static_cast<int>(i / static_cast<std::size_t>(w));
      const int c = static_cast<int>(i % static_cast<std::size_t>(w));
      f.cells.push_back(Cell{ r, c });
      for (int dr = -1; dr <= 1; ++dr)
      {
        const int nr = r + dr;
        if (nr < 0 || nr >= h)
          continue;
        for (int dc = -1; dc <= 1; ++dc)
        {
          const int nc = c + dc;
          if ((dr == 0 && dc == 0) || nc < 0 || nc >= w)
            continue;
          const std::size_t j = grid.index(nr, nc);
          // Diagonal neighbours join unless they touch only across an occupied corner (the
          // wavefront's rule), so a frontier never spans both sides of a wall's corner.
          if (mask_[j] == 1 && (dr == 0 || dc == 0 ||
                                (!isOccupied(grid.at(nr, c), occupied_threshold_) &&
                                 !isOccupied(grid.at(r, nc), occupied_threshold_))))
          {
            mask_[j] = 2;
            stack_.push_back(j);
          }
        }
      }
    }
    if (f.cells.size() < min_size)
      continue;
    std::sort(f.cells.begin(), f.cells.end(),
              [](const Cell& a, const Cell& b) { return a.row != b.row ? a.row < b.row : a.col < b.col; });
    computeCentroidAndGoal(f);
    result.push_back(std::move(f));
  }
  return result;
}

}  // namespace coexplore
