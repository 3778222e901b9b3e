// Simple, obviously-correct reference implementations the fast core is checked against.
#ifndef COEXPLORE_TEST_REFERENCE_H
#define COEXPLORE_TEST_REFERENCE_H

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <random>
#include <set>
#include <vector>

#include "coexplore/grid.h"

namespace coexplore
{
namespace reference
{

inline bool frontierCell(const std::vector<int8_t>& g, int h, int w, int r, int c, int occ = 65)
{
  auto v = [&](int rr, int cc) { return g[static_cast<std::size_t>(rr * w + cc)]; };
  if (!(v(r, c) >= 0 && v(r, c) < occ))
    return false;
  const int dr[4] = { -1, 1, 0, 0 }, dc[4] = { 0, 0, -1, 1 };
  for (int k = 0; k < 4; ++k)
  {
    const int rr = r + dr[k], cc = c + dc[k];
    if (rr >= 0 && cc >= 0 && rr < h && cc < w && v(rr, cc) < 0)
      return true;
  }
  return false;
}

/** Groups of frontier cells by naive union-find over all pairs of 8-adjacent frontier cells
 *  (diagonal pairs only when they do not touch across an occupied corner). */
inline std::vector<std::vector<Cell>> frontierGroups(const std::vector<int8_t>& g, int h, int w, int occ = 65)
{
  std::vector<Cell> cells;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      if (frontierCell(g, h, w, r, c, occ))
        cells.push_back(Cell{ r, c });
  std::vector<int> parent(cells.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> find = [&](int x) { return parent[x] == x ? x : parent[x] = find(parent[x]); };
  auto occupied = [&](int r, int c) { return g[static_cast<std::size_t>(r * w + c)] >= occ; };
  for (std::size_t a = 0; a < cells.size(); ++a)
    for (std::size_t b = a + 1; b < cells.size(); ++b)
    {
      const int dr = cells[b].row - cells[a].row, dc = cells[b].col - cells[a].col;
      if (std::abs(dr) > 1 || std::abs(dc) > 1)
        continue;
      // diagonal neighbours join only when neither corner cell between them is occupied
      if (dr != 0 && dc != 0 && (occupied(cells[a].row + dr, cells[a].col) || occupied(cells[a].row, cells[a].col + dc)))
        continue;
      parent[find(static_cast<int>(a))] = find(static_cast<int>(b));
    }
  std::map<int, std::vector<Cell>> groups;
  for (std::size_t a = 0; a < cells.size(); ++a)
    groups[find(static_cast<int>(a))].push_back(cells[a]);  // cells stay in row-major order
  std::vector<std::vector<Cell>> out;
  for (auto& kv : groups)
    out.push_back(kv.second);
  std::sort(out.begin(), out.end(), [](const std::vector<Cell>& x, const std::vector<Cell>& y) {
    return x[0].row != y[0].row ? x[0].row < y[0].row : x[0].col < y[0].col;
  });
  return out;
}

/** Plain Dijkstra with exact sqrt(2) diagonals and a binary heap. */
inline std::vector<double> dijkstra(const std::vector<int8_t>& g, int h, int w, Cell source, int occ = 65)
{
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> d(static_cast<std::size_t>(h * w), inf);
  auto open = [&](int r, int c) {
    const int8_t v = g[static_cast<std::size_t>(r * w + c)];
    return v >= 0 && v < occ;
  };
  auto occupied = [&](int r, int c) { return g[static_cast<std::size_t>(r * w + c)] >= occ; };
  if (g[static_cast<std::size_t>(source.row * w + source.col)] >= occ)
    return d;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  d[static_cast<std::size_t>(source.row * w + source.col)] = 0.0;
  q.push({ 0.0, source.row * w + source.col });
  while (!q.empty())
  {
    auto [dist, i] = q.top();
    q.pop();
    if (dist > d[static_cast<std::size_t>(i)])
      continue;
    const int r = i / w, c = i % w;
    for (int dr = -1; dr <= 1; ++dr)
      for (int dc = -1; dc <= 1; ++dc)
      {
        if (dr == 0 && dc == 0)
          continue;
        const int rr = r + dr, cc = c + dc;
        if (rr < 0 || cc < 0 || rr >= h || cc >= w || !open(rr, cc))
          continue;
        if (dr != 0 && dc != 0 && (occupied(r + dr, c) || occupied(r, c + dc)))
          continue;  // no cutting of occupied corners
        const double nd = dist + ((dr != 0 && dc != 0) ? std::sqrt(2.0) : 1.0);
        if (nd < d[static_cast<std::size_t>(rr * w + cc)])
        {
          d[static_cast<std::size_t>(rr * w + cc)] = nd;
          q.push({ nd, rr * w + cc });
        }
      }
  }
  return d;
}

/** Random grid with a mix of unknown, free and occupied cells in blobs (to create structure). */
inline std::vector<int8_t> randomGrid(std::mt19937& rng, int h, int w)
{
  std::vector<int8_t> g(static_cast<std::size_t>(h * w));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double p_unknown = u(rng) * 0.5, p_occ = u(rng) * 0.35;
  for (auto& v : g)
  {
    const double x = u(rng);
    v = x < p_unknown ? int8_t(-1) : (x < p_unknown + p_occ ? int8_t(100) : int8_t(0));
  }
  // Occasionally use intermediate occupancy values to exercise the threshold.
  if (u(rng) < 0.3)
    for (auto& v : g)
      if (v == 0 && u(rng) < 0.2)
        v = static_cast<int8_t>(std::uniform_int_distribution<int>(1, 100)(rng));
  return g;
}

}  // namespace reference
}  // namespace coexplore

#endif  // COEXPLORE_TEST_REFERENCE_H
