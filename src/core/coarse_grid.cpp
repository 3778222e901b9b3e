#include "coexplore/coarse_grid.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace coexplore
{

void CoarseGrid::build(const GridView& fine, int factor, int occupied_threshold)
{
  if (factor < 1)
    throw std::invalid_argument("distance_downsample must be >= 1, got " + std::to_string(factor));
  factor_ = factor;
  height_ = (fine.height + factor - 1) / factor;
  width_ = (fine.width + factor - 1) / factor;
  // 0 = nothing seen yet (unknown), 1 = some free, 2 = some occupied
  std::vector<uint8_t> state(static_cast<std::size_t>(height_) * static_cast<std::size_t>(width_), 0);
  for (int r = 0; r < fine.height; ++r)
  {
    const int8_t* row = fine.data + fine.index(r, 0);
    uint8_t* out = state.data() + static_cast<std::size_t>(r / factor) * static_cast<std::size_t>(width_);
    for (int c = 0; c < fine.width; ++c)
    {
      const int8_t v = row[c];
      const uint8_t s = v >= occupied_threshold ? 2 : (v >= 0 ? 1 : 0);
      uint8_t& o = out[c / factor];
      o = std::max(o, s);
    }
  }
  cells_.resize(state.size());
  for (std::size_t i = 0; i < state.size(); ++i)
    cells_[i] = state[i] == 2 ? int8_t(100) : (state[i] == 1 ? int8_t(0) : int8_t(-1));
}

Cell CoarseGrid::toCoarse(const Cell& fine, int occupied_threshold) const
{
  const Cell own{ fine.row / factor_, fine.col / factor_ };
  const GridView g = view();
  if (isFree(g.at(own.row, own.col), occupied_threshold))
    return own;
  // Centre of the fine cell in coarse units, to pick the nearest neighbouring block.
  const double fr = (fine.row + 0.5) / factor_;
  const double fc = (fine.col + 0.5) / factor_;
  double best = std::numeric_limits<double>::infinity();
  Cell chosen = own;
  for (int dr = -1; dr <= 1; ++dr)
    for (int dc = -1; dc <= 1; ++dc)
    {
      const Cell n{ own.row + dr, own.col + dc };
      if ((dr == 0 && dc == 0) || !g.contains(n) || !isFree(g.at(n.row, n.col), occupied_threshold))
        continue;
      const double er = n.row + 0.5 - fr, ec = n.col + 0.5 - fc;
      const double d2 = er * er + ec * ec;
      if (d2 < best)
      {
        best = d2;
        chosen = n;
      }
    }
  return chosen;
}

}  // namespace coexplore
