/**
 * @file map_merge.h
 * @brief The team map as the cell-wise maximum of robot maps (known over unknown, occupied over
 * free, as multirobot_map_merge), kept up to date incrementally also when robot maps clear.
 *
 * With monotone maps (fidelity `ideal`) raising a team cell to the new robot value is enough
 * (mergeCells in scan_integration.h). With log-odds maps a robot cell may go back from occupied
 * to free, or to unknown; the team cell then depends on every other robot's value there.
 * MapMerge keeps, per cell, how many robot maps hold it occupied and how many hold it known, so
 * each robot cell change updates the team cell in O(1): the team value is occupied when any
 * robot's is, else free when any robot's is known, else unknown.
 */
#ifndef COEXPLORE_MAP_MERGE_H
#define COEXPLORE_MAP_MERGE_H

#include <cstddef>
#include <cstdint>
#include <vector>

#include "coexplore/grid.h"
#include "coexplore/scan_integration.h"

namespace coexplore
{

/**
 * @brief Per-cell counts of occupied and known robot maps, and the incremental merge built on them.
 *
 * Robot maps hold -1 / 0 / 100 (kMapUnknown / kMapFree / kMapOccupied; any value >= 100 counts
 * as occupied, any >= 0 as known). The merged grid is owned by the caller; it must equal the
 * merge of the maps applied so far (all unknown at the start, or set by rebuild()).
 */
class MapMerge
{
public:
  /** @throws std::invalid_argument for a negative shape */
  MapMerge(int height, int width);

  /**
   * @brief Applies one robot map's cell changes (before -> after, as ScanIntegrator reports
   * them) to the counts and to @p merged.
   * @param merged_changes when given, every cell of @p merged that changed is appended
   * @return the number of cells of @p merged that changed
   */
  std::size_t apply(const std::vector<CellChange>& changes, MutableGridView merged,
                    std::vector<CellChange>* merged_changes = nullptr);

  /** @brief Recomputes the counts and @p merged from scratch from all robot maps (same shape). */
  void rebuild(const std::vector<GridView>& maps, MutableGridView merged);

  /** @brief The merged value of a cell from its counts. */
  int8_t value(std::size_t index) const
  {
    return occupied_[index] > 0 ? kMapOccupied : (known_[index] > 0 ? kMapFree : kMapUnknown);
  }
  int height() const { return height_; }
  int width() const { return width_; }

private:
  int height_, width_;
  std::vector<uint16_t> occupied_;  ///< robot maps holding the cell occupied
  std::vector<uint16_t> known_;     ///< robot maps holding the cell known
};

/** @brief Sets @p ever_known (a 0/1 byte per cell) for every cell of @p changes now known. */
void markKnown(const std::vector<CellChange>& changes, uint8_t* ever_known);

}  // namespace coexplore

#endif  // COEXPLORE_MAP_MERGE_H
