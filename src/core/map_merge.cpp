#include "coexplore/map_merge.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace coexplore
{

MapMerge::MapMerge(int height, int width) : height_(height), width_(width)
{
  if (height < 0 || width < 0)
    throw std::invalid_argument("map merge shape must be non-negative");
  const std::size_t n = static_cast<std::size_t>(height) * static_cast<std::size_t>(width);
  occupied_.assign(n, 0);
  known_.assign(n, 0);
}

std::size_t MapMerge::apply(const std::vector<CellChange>& changes, MutableGridView merged,
                            std::vector<CellChange>* merged_changes)
{
  if (merged.height != height_ || merged.width != width_)
    throw std::invalid_argument("merged map shape differs from the map merge's");
  std::size_t changed = 0;
  for (const CellChange& c : changes)
  {
    const std::size_t i = c.index;
    if (c.before >= kMapOccupied)
      --occupied_[i];
    if (c.before >= 0)
      --known_[i];
    if (c.after >= kMapOccupied)
      ++occupied_[i];
    if (c.after >= 0)
      ++known_[i];
    const int8_t v = value(i);
    int8_t& m = merged.data[i];
    if (m != v)
    {
      if (merged_changes)
        merged_changes->push_back(CellChange{ c.index, m, v });
      m = v;
      ++changed;
    }
  }
  return changed;
}

void MapMerge::rebuild(const std::vector<GridView>& maps, MutableGridView merged)
{
  if (merged.height != height_ || merged.width != width_)
    throw std::invalid_argument("merged map shape differs from the map merge's");
  if (maps.size() > 65535)
    throw std::invalid_argument("map merge counts at most 65535 robot maps, got " + std::to_string(maps.size()));
  for (const GridView& m : maps)
    if (m.height != height_ || m.width != width_)
      throw std::invalid_argument("robot map shape differs from the map merge's");
  std::fill(occupied_.begin(), occupied_.end(), 0);
  std::fill(known_.begin(), known_.end(), 0);
  const std::size_t n = occupied_.size();
  for (const GridView& m : maps)
    for (std::size_t i = 0; i < n; ++i)
    {
      occupied_[i] += m.data[i] >= kMapOccupied;
      known_[i] += m.data[i] >= 0;
    }
  for (std::size_t i = 0; i < n; ++i)
    merged.data[i] = value(i);
}

void markKnown(const std::vector<CellChange>& changes, uint8_t* ever_known)
{
  for (const CellChange& c : changes)
    if (c.after >= 0)
      ever_known[c.index] = 1;
}

}  // namespace coexplore
