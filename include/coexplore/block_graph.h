/**
 * @file block_graph.h
 * @brief Wavefront distances on a k-times coarser layer for very large maps, with exact
 * reachability: a graph of the connected pieces of each k x k block (distance_downsample).
 *
 * Nodes are the connected components of the wave's enterable cells inside each k x k block,
 * under exactly the Wavefront's rules (8-connected, no diagonal step past an occupied corner;
 * wavefront.h). Each has a representative cell (the one nearest its centroid). A node's edges
 * lead to every node of its own and the 8 neighbouring blocks whose representative the fine
 * wave reaches from its representative inside those 3 x 3 blocks; the weight is that fine
 * distance. A source starts the graph search at every representative its own fine wave reaches
 * in its 3 x 3 blocks, a target ends it from every representative in its 3 x 3 blocks, and a
 * target inside the source's 3 x 3 blocks also gets the local fine distance:
 * distance = min(local, min over C, D of  source -> rep C  +  graph C -> D  +  rep D -> target).
 *
 * Exactness: every fine step between components of neighbouring blocks lies inside both their
 * 3 x 3 windows, so the graph connects exactly the components the fine wave connects, and a
 * target gets a finite distance exactly when Wavefront::distances() does (same rule for
 * sources on unknown or occupied cells); flood() reaches exactly the cells of the fine flood
 * (ConfigurationSpace::flood). Every term is the length of a real fine path, so a coarse
 * distance is never shorter than the fine wave's. Only the length is approximate. Measured
 * excess over the fine wave (test/gtest/test_block_graph.cpp asserts these bounds):
 *  - random maps (blobs, unknown patches, speckle; k = 2..8): coarse - fine <= 6 % of fine +
 *    1.0 k cells (mean excess 1.3 %);
 *  - office floors (20-cell rooms, 8-cell doors, furniture): <= 2.5 % + 1.4 k cells; mean
 *    excess 0.4 %, 1.2 %, 2.8 % at k = 2, 4, 8;
 *  - the 90 x 70 m building at 0.05 m (bench/sim_bench.py), 3 robots x 14 frontiers on the
 *    explored map: mean 0.19 %, worst 0.44 % (4.7 cells) at k = 4; mean 0.5 %, worst 1.2 % at k = 8.
 * Use it when the full-resolution waves dominate a planning tick (maps of millions of cells):
 * on that building a graph search costs 1/6-1/8 of a fine wave at k = 4, 1/12-1/18 at k = 8.
 *
 * update() rebuilds only the blocks whose cells changed class (enterable / unknown / occupied)
 * since the last update, and the edges of their 3 x 3 neighbourhood: a planning tick pays for
 * the area its scans changed, not for the map.
 */
#ifndef COEXPLORE_BLOCK_GRAPH_H
#define COEXPLORE_BLOCK_GRAPH_H

#include <cstdint>
#include <limits>
#include <vector>

#include "coexplore/grid.h"
#include "coexplore/wavefront.h"

namespace coexplore
{

/** @brief The block-component graph of a grid (see the file comment), with reusable buffers. */
class BlockGraph
{
public:
  explicit BlockGraph(TraversalOptions options = TraversalOptions());

  /**
   * @brief Brings the graph up to date with @p grid at block size @p factor (>= 1): only blocks
   * whose cell classes changed since the last call are rebuilt (all on a new shape or factor).
   * @throws std::invalid_argument when @p factor < 1
   */
  void update(const GridView& grid, int factor);

  /**
   * @brief Distances from each source to each target on the last update()'s grid, in fine cells,
   * row-major (source, target); +infinity exactly where Wavefront::distances() gives it.
   * @throws std::out_of_range when a source or target lies outside the grid
   */
  void distances(const std::vector<Cell>& sources, const std::vector<Cell>& targets, std::vector<double>& out);

  /** @brief Marks every cell reachable from the enterable @p seeds (the others are ignored, as in
   * ConfigurationSpace::flood): by component, the same cells as a fine flood. */
  void flood(const std::vector<Cell>& seeds);

  /**
   * @brief flood() by a complete graph search from @p seeds[0] (the other seeds' components are
   * flooded as by flood()). The search's costs are kept: a distances() call whose first source
   * is @p seeds[0], before the next update() or search, reads that source's row from them instead
   * of searching again (the same values: an early-stopped search settles the same costs). When
   * seeds[0] is not enterable this is flood().
   */
  void floodSearching(const std::vector<Cell>& seeds);

  /** @brief True when the last flood() reached cell (row, col) (inside the grid). */
  bool reached(int row, int col) const
  {
    const uint32_t s = label_[padded(row, col)];
    return s != kNone && reached_[s] == flood_stamp_;
  }

  int factor() const { return factor_; }
  int height() const { return height_; }
  int width() const { return width_; }
  const TraversalOptions& options() const { return options_; }
  /** @brief Number of components (graph nodes). */
  std::size_t nodeCount() const;
  /** @brief Blocks whose components the last update() rebuilt (for benchmarks). */
  std::size_t lastRebuiltBlocks() const { return last_rebuilt_; }
  /** @brief Nodes settled by the graph searches of the last distances() call (for benchmarks). */
  std::size_t lastSettledCount() const { return settled_; }

private:
  static constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
  static constexpr uint32_t kInfinity = std::numeric_limits<uint32_t>::max();
  /** Cell classes: blocks corners / not enterable but not blocking / enterable. */
  static constexpr uint8_t kClassOccupied = 0;
  static constexpr uint8_t kClassClosed = 1;
  static constexpr uint8_t kClassEnterable = 2;

  struct Edge
  {
    uint32_t from;    ///< local component index in the owning block
    uint32_t to;      ///< slot of the other node
    uint32_t weight;  ///< fine wave cost (kStraightCost units)
  };
  struct Seed
  {
    uint32_t slot;
    uint32_t cost;
  };

  std::size_t padded(int row, int col) const
  {
    return static_cast<std::size_t>(row + 1) * padded_width_ + static_cast<std::size_t>(col + 1);
  }
  /** Classes of @p grid's row @p r into @p out (vectorisable). */
  void classifyRow(const GridView& grid, int r, uint8_t* out) const;
  /** Labels the components of block @p b and picks their representatives. */
  void rebuildComponents(std::size_t b);
  /** Recomputes the edges of block @p b (its components' window searches). */
  void rebuildEdges(std::size_t b);
  /** Fine wave from padded cell @p start inside the 3 x 3 blocks around block (br, bc); the
   * costs (kInfinity when unreached) are read with windowCost(). With @p reps_only it stops
   * once every representative in the window is settled (only theirs may be read then). */
  void searchWindow(std::size_t start, int br, int bc, bool reps_only);
  uint32_t windowCost(int row, int col) const
  {
    if (row < win_r0_ || row >= win_r1_ || col < win_c0_ || col >= win_c1_)
      return kInfinity;
    const uint32_t d = win_dist_[static_cast<std::size_t>(row - win_r0_ + 1) * win_pw_ +
                                 static_cast<std::size_t>(col - win_c0_ + 1)];
    return d >= kWinOrigin && d != kInfinity ? d - kWinOrigin : kInfinity;
  }
  /** The nodes of the last window search's blocks with a reached representative, with costs. */
  void windowNodes(int br, int bc, std::vector<Seed>& out) const;
  /** Graph Dijkstra (bucket queue) from @p seeds until every wanted node is settled. */
  void searchGraph(std::vector<Seed>& seeds, std::size_t wanted);
  void growBuckets(uint32_t weight);

  TraversalOptions options_;
  int factor_ = 0;
  int height_ = -1;
  int width_ = -1;
  int block_rows_ = 0;
  int block_cols_ = 0;
  std::size_t padded_width_ = 0;
  std::vector<uint8_t> class_;   ///< padded, occupied border
  std::vector<uint32_t> label_;  ///< padded: slot of the cell's component, kNone if not enterable
  // Node slots: a block's first component has the block's own index as its slot (so the graph
  // search touches a dense array), further ones (rare) take slots from a pool above them.
  std::vector<uint32_t> count_;  ///< per block: number of components
  std::vector<std::vector<uint32_t>> extra_;  ///< per block: slots of components 1, 2, ...
  std::vector<uint32_t> owner_;  ///< per pool slot (slot - blocks): its block
  std::vector<uint32_t> owner_local_;  ///< per pool slot: its component index in the block
  std::vector<uint32_t> free_;   ///< pool slots not in use
  std::vector<uint32_t> rep_;    ///< per slot: padded index of the representative
  /** The edges between first components of neighbouring blocks (nearly all edges) are kept
   * as 8 weights per block, the neighbour implied by the direction: 16 bytes per block, in
   * block order, so the search's memory traffic stays small. 0 = no such edge. */
  static constexpr uint32_t kNearLimit = 0xFFFF;
  std::vector<uint16_t> near_;  ///< per block, 8 directions (kBlockDr / kBlockDc order)
  std::vector<uint8_t> more_;   ///< per block: 1 when edges_ holds edges of component 0
  std::ptrdiff_t near_offset_[8] = {};  ///< block index offset per direction
  std::vector<std::vector<Edge>> edges_;  ///< per block: the other edges (other components, heavy)
  std::vector<uint8_t> row_buffer_;
  std::vector<int8_t> raw_;  ///< the last update's grid values (rows that did not change are skipped)
  std::vector<uint32_t> block_mark_;  ///< per block: stamp of the last update that listed it
  uint32_t mark_stamp_ = 0;
  std::vector<std::size_t> dirty_, around_;
  std::size_t last_rebuilt_ = 0;
  std::vector<uint32_t> stack_;

  // Window search (a Wavefront on a 3k x 3k window, local padded layout).
  static constexpr uint32_t kWinOccupied = 0;
  static constexpr uint32_t kWinClosed = 1;
  static constexpr uint32_t kWinOrigin = 2;
  int win_r0_ = 0, win_r1_ = 0, win_c0_ = 0, win_c1_ = 0;
  std::size_t win_pw_ = 0;
  std::vector<uint32_t> win_dist_;
  std::vector<uint8_t> win_goal_;  ///< reps_only: 1 on representatives not settled yet
  std::vector<std::vector<uint32_t>> win_buckets_;

  uint32_t slotOf(std::size_t block, uint32_t local) const
  {
    return local == 0 ? static_cast<uint32_t>(block) : extra_[block][local - 1];
  }
  /** A pool slot (the node arrays grow with the pool). */
  uint32_t allocateSlot(std::size_t block, uint32_t local);

  // Graph search.
  std::vector<uint32_t> dist_;  ///< per slot: the search's cost (filled with kInfinity per search)
  std::vector<uint32_t> want_, reached_;
  uint32_t search_stamp_ = 0;
  uint32_t flood_stamp_ = 0;
  static constexpr std::size_t kMaxRing = std::size_t(1) << 16;
  std::vector<std::vector<uint32_t>> buckets_;  ///< ring, a power of two above the edge weights
  uint32_t bucket_mask_ = 0;
  std::vector<Seed> far_;  ///< min-heap: seeds and edges heavier than the ring, by cost
  std::size_t settled_ = 0;
  std::vector<Seed> seeds_;
  /** floodSearching()'s complete search is in dist_ (for this source, at search_stamp_). */
  bool kept_ = false;
  Cell kept_source_{ -1, -1 };
  /** Marks the components of @p seeds not reached yet under stamp @p id (flood()'s walk). */
  void floodFrom(const std::vector<Cell>& seeds, uint32_t id);
  /** A new flood stamp (reached_ reset when the stamps run out). */
  uint32_t nextFloodStamp();
  /** A new search stamp, under which no node is wanted yet (want_ reset when they run out). */
  void nextSearchStamp();
  std::vector<uint32_t> target_begin_;
  std::vector<Seed> target_nodes_;
};

}  // namespace coexplore

#endif  // COEXPLORE_BLOCK_GRAPH_H
