/**
 * @file path_length_bound.h
 * @brief Proven lower bounds on the length of continuous paths through a grid region (for the
 * exploration-time lower bound, coexplore.evaluation.bounds).
 *
 * A grid cell (row, col) is the closed square [col, col + 1] x [row, row + 1] (cell units). A
 * *region* is the union of the squares of the cells set in a mask. For every cell the bound is
 * at most the Euclidean length of any curve that starts at one of the source points, stays
 * inside the region and ends in the cell's square. Two nested regions (layers) are supported:
 * the curve first runs in the *robot* region and may then switch, once, to the *sight* region
 * (which includes the robot region): the robot drives, then its lidar beam travels on.
 *
 * Method (the block chain). The grid is cut into blocks of S x S cells; the neighbourhood of a
 * block is the 3 x 3 blocks around it. Follow such a curve. Whenever it enters a block it does so
 * through a point on the side of a cell of that block facing the cell it came from (or, stepping
 * diagonally, through that cell's corner point): an *entry*. Its *anchors* are the source point
 * and then, each time, the first entry into a block outside the neighbourhood of the last
 * anchor's block. Between two anchors the curve stays in that neighbourhood, inside one
 * connected component of the region's cells there (8-connected: a curve may pass through the
 * corner between two diagonal cells), and its length there is at least the distance between the
 * two entry sets, which are at least one block apart. After the last anchor the curve's last
 * entry lies in the end cell's block, in the same component of the region within that block, and
 * the rest is at least the distance from that entry to the end cell's square. Dijkstra over
 * anchors = (cell, entry side or corner, layer), with every entry an anchor's neighbourhood
 * component reaches relaxed on the way, gives the minimum of these sums over every possible
 * chain, hence a lower bound for every curve. Straight paths along the grid axes are measured
 * exactly; other paths lose less than a cell (the position of an entry point along its side) per
 * anchor, i.e. per at least S cells travelled, and paths that bend between anchors lose the
 * bend. An anchor is skipped when one in the same cell was expanded with a label smaller by at
 * least the farthest its entry set lies from the other's: every chain through it is then no
 * shorter (no loss).
 */
#ifndef COEXPLORE_PATH_LENGTH_BOUND_H
#define COEXPLORE_PATH_LENGTH_BOUND_H

#include <cstddef>
#include <cstdint>
#include <vector>

namespace coexplore
{

/** @brief A curve's start: a point in continuous cell units (x = column axis, y = row axis). */
struct SourcePoint
{
  double x = 0.0;
  double y = 0.0;
};

/**
 * @brief Lower bounds on curve lengths from source points through one or two nested regions.
 *
 * Buffers are kept between calls of one instance.
 */
class PathLengthBound
{
public:
  /** @throws std::invalid_argument unless block_size >= 1 */
  explicit PathLengthBound(int block_size = 16);

  /**
   * @brief Computes the bounds.
   * @param robot_mask, sight_mask row-major masks (non-zero = in the region) of height x width;
   *        the sight region is taken as the union of both
   * @param sources start points (cell units), each inside a robot-region cell
   * @param robot_out per cell: lower bound on the length of a curve in the robot region from a
   *        source to the cell's square (+inf when there is none)
   * @param sight_out per cell: the same for a curve that runs in the robot region, then in the
   *        sight region
   * @throws std::invalid_argument for a source outside the grid or outside the robot region
   */
  void compute(const uint8_t* robot_mask, const uint8_t* sight_mask, int height, int width,
               const std::vector<SourcePoint>& sources, std::vector<double>& robot_out,
               std::vector<double>& sight_out);

  int blockSize() const { return block_size_; }
  /** @brief Entries expanded by the last compute() (for benchmarks). */
  std::size_t lastExpanded() const { return expanded_; }

private:
  struct Box
  {
    double x0, x1, y0, y1;
  };
  /** Connected components of one mask inside each block, with their cells. */
  struct BlockComponents
  {
    std::vector<int32_t> of_cell;      ///< component id per cell, -1 outside the mask
    std::vector<uint32_t> cell_start;  ///< CSR offsets into cells, per component
    std::vector<uint32_t> cells;       ///< flat cell indices
  };
  /** An entry a component leads to: its box (cell units) and its node (kind * cells + cell). */
  struct Target
  {
    float x0, x1, y0, y1;
    uint32_t node;
  };
  /**
   * Connected components of one mask inside each block's neighbourhood that contain cells of the
   * block, with the entries they lead to: into a block outside the neighbourhood (the next
   * anchors) and into another block inside it (possible last entries).
   */
  struct NeighbourhoodComponents
  {
    std::vector<int32_t> of_cell;      ///< per cell: the component of its own block's neighbourhood
    std::vector<uint32_t> exit_start;  ///< CSR offsets into exits, per component
    std::vector<Target> exits;         ///< entries outside the neighbourhood (next anchors)
    std::vector<uint32_t> entry_start;
    std::vector<Target> entries;       ///< entries into another block inside the neighbourhood
  };
  void buildBlockComponents(const uint8_t* mask, BlockComponents& out);
  void buildNeighbourhoodComponents(const uint8_t* mask, NeighbourhoodComponents& out);
  void expand(const Box& anchor, std::size_t cell, int layer, double label);
  void finish(int layer, const std::vector<SourcePoint>& sources);

  int block_size_;
  int height_ = 0, width_ = 0;
  std::vector<uint8_t> sight_union_;
  BlockComponents blocks_[2];
  NeighbourhoodComponents hoods_[2];
  std::vector<double> entry_labels_;  ///< per entry (layer, entry kind, cell): best last-entry label
  std::vector<int32_t> stamp_;
  std::vector<double>* outs_[2] = { nullptr, nullptr };
  std::vector<double> labels_;     ///< per entry (layer, entry kind, cell)
  std::vector<double> dominated_;  ///< per entry: labels at or above this are redundant
  double hausdorff_[8][8] = {};
  struct Entry
  {
    double label;
    std::size_t node;
    bool operator>(const Entry& o) const { return label > o.label; }
  };
  std::vector<Entry> heap_;
  std::vector<uint32_t> queue_;
  std::vector<uint64_t> exit_codes_, entry_codes_;  ///< (cell * 8 + kind) while building
  std::size_t expanded_ = 0;
};

}  // namespace coexplore

#endif  // COEXPLORE_PATH_LENGTH_BOUND_H
