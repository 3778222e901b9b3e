#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "coexplore/frontier_search.h"
#include "reference.h"

using coexplore::Cell;
using coexplore::FrontierSearch;
using coexplore::GridFrontier;
using coexplore::GridView;

namespace
{
std::vector<int8_t> parse(const std::vector<std::string>& rows)
{
  // '?' unknown, '.' free, '#' occupied
  std::vector<int8_t> g;
  for (const auto& r : rows)
    for (char ch : r)
      g.push_back(ch == '?' ? int8_t(-1) : (ch == '#' ? int8_t(100) : int8_t(0)));
  return g;
}
}  // namespace

TEST(FrontierSearch, HandMadeTwoFrontiers)
{
  const std::vector<std::string> rows = {
    "??????????",  //
    "?....#????",  //
    "?....#????",  //
    "######....",  //
    "......#..?",  //
  };
  const auto g = parse(rows);
  GridView grid(g.data(), 5, 10);
  FrontierSearch search;
  const auto fs = search.find(grid, 1);
  ASSERT_EQ(fs.size(), 2u);
  // Top room: row 1 touches the unknown row 0, (2,1) touches the unknown (2,0).
  ASSERT_EQ(fs[0].size(), 5u);
  EXPECT_EQ(fs[0].cells.front(), (Cell{ 1, 1 }));
  EXPECT_EQ(fs[0].cells.back(), (Cell{ 2, 1 }));
  // Right corridor (3,6)..(3,9) under the unknown, joined diagonally by (4,8) next to (4,9).
  ASSERT_EQ(fs[1].size(), 5u);
  EXPECT_EQ(fs[1].cells.front(), (Cell{ 3, 6 }));
  EXPECT_EQ(fs[1].cells.back(), (Cell{ 4, 8 }));
  EXPECT_DOUBLE_EQ(fs[1].centroid_row, 3.2);
  EXPECT_DOUBLE_EQ(fs[1].centroid_col, 7.6);
  EXPECT_EQ(fs[1].goal, (Cell{ 3, 8 }));
  // The bottom-left corridor sees no unknown cell: no frontier there.
  for (const auto& f : fs)
    for (const auto& c : f.cells)
      EXPECT_FALSE(c.row == 4 && c.col < 6);
}

TEST(FrontierSearch, GoalTieGoesToFirstCellInRowMajorOrder)
{
  const auto g = parse({ "????", "....", "####" });
  FrontierSearch search;
  const auto fs = search.find(GridView(g.data(), 3, 4), 1);
  ASSERT_EQ(fs.size(), 1u);
  EXPECT_DOUBLE_EQ(fs[0].centroid_col, 1.5);
  EXPECT_EQ(fs[0].goal, (Cell{ 1, 1 }));  // cols 1 and 2 are equally near
}

TEST(FrontierSearch, DiagonalNeighboursJoinAndMinSizeFilters)
{
  // Two free cells touching only diagonally, both next to unknown: one frontier of 2 cells.
  const auto g = parse({ "?#?", "#.#", "?#." });
  GridView grid(g.data(), 3, 3);
  FrontierSearch search;
  // (1,1) touches no unknown through 4-neighbours; (2,2) neither; so nothing.
  EXPECT_TRUE(search.find(grid, 1).empty());
  const auto g2 = parse({ "?.#", "#.?", "??." });
  GridView grid2(g2.data(), 3, 3);
  const auto fs = search.find(grid2, 1);
  ASSERT_EQ(fs.size(), 1u);
  EXPECT_EQ(fs[0].size(), 3u);
  EXPECT_TRUE(search.find(grid2, 4).empty());
  EXPECT_EQ(search.find(grid2, 3).size(), 1u);
}

TEST(FrontierSearch, EdgeShapes)
{
  FrontierSearch search;
  std::vector<int8_t> empty;
  EXPECT_TRUE(search.find(GridView(empty.data(), 0, 7), 0).empty());
  std::vector<int8_t> one = { 0 };
  EXPECT_TRUE(search.find(GridView(one.data(), 1, 1), 0).empty());  // no unknown neighbour
  std::vector<int8_t> pair = { 0, -1 };
  EXPECT_EQ(search.find(GridView(pair.data(), 1, 2), 0).size(), 1u);
  std::vector<int8_t> all_unknown(100, -1), all_free(100, 0), all_occ(100, 100);
  EXPECT_TRUE(search.find(GridView(all_unknown.data(), 10, 10), 0).empty());
  EXPECT_TRUE(search.find(GridView(all_free.data(), 10, 10), 0).empty());
  EXPECT_TRUE(search.find(GridView(all_occ.data(), 10, 10), 0).empty());
}

TEST(FrontierSearch, ThresholdDecidesFreeCells)
{
  std::vector<int8_t> g = { 50, -1 };
  EXPECT_EQ(FrontierSearch(65).find(GridView(g.data(), 1, 2), 1).size(), 1u);
  EXPECT_TRUE(FrontierSearch(50).find(GridView(g.data(), 1, 2), 1).empty());
}

TEST(FrontierSearch, MatchesBruteForceOnRandomGrids)
{
  std::mt19937 rng(12345);
  FrontierSearch search;  // reused across grids of different sizes on purpose
  for (int trial = 0; trial < 400; ++trial)
  {
    const int h = 1 + static_cast<int>(rng() % 40), w = 1 + static_cast<int>(rng() % 40);
    const auto g = coexplore::reference::randomGrid(rng, h, w);
    const std::size_t min_size = rng() % 4;
    const auto fs = search.find(GridView(g.data(), h, w), min_size);
    auto groups = coexplore::reference::frontierGroups(g, h, w);
    std::vector<std::vector<Cell>> expected;
    for (auto& grp : groups)
      if (grp.size() >= min_size)
        expected.push_back(grp);
    ASSERT_EQ(fs.size(), expected.size()) << "trial " << trial;
    for (std::size_t k = 0; k < fs.size(); ++k)
    {
      ASSERT_EQ(fs[k].cells.size(), expected[k].size()) << "trial " << trial;
      double sr = 0, sc = 0;
      for (std::size_t q = 0; q < expected[k].size(); ++q)
      {
        EXPECT_EQ(fs[k].cells[q], expected[k][q]);
        sr += expected[k][q].row;
        sc += expected[k][q].col;
      }
      sr /= expected[k].size();
      sc /= expected[k].size();
      EXPECT_NEAR(fs[k].centroid_row, sr, 1e-9);
      EXPECT_NEAR(fs[k].centroid_col, sc, 1e-9);
      // Goal: a frontier cell at minimal distance from the centroid, first in row-major order.
      // (exact: compare squared distances scaled by n^2 in integers)
      const long long n = static_cast<long long>(expected[k].size());
      long long isr = 0, isc = 0;
      for (const Cell& c : expected[k])
      {
        isr += c.row;
        isc += c.col;
      }
      long long best = -1;
      Cell goal{};
      for (const Cell& c : expected[k])
      {
        const long long dr = n * c.row - isr, dc = n * c.col - isc;
        const long long d = dr * dr + dc * dc;
        if (best < 0 || d < best)
        {
          best = d;
          goal = c;
        }
      }
      EXPECT_EQ(fs[k].goal, goal) << "trial " << trial;
    }
  }
}

TEST(FrontierSearch, DiagonalNeighboursAcrossAnOccupiedCornerStaySeparate)
{
  // (1,1) and (2,2) are frontier cells touching only diagonally; (1,2) is a wall's corner.
  const auto g = parse({ "?????", "?.#??", "??.??", "?????" });
  FrontierSearch search;
  EXPECT_EQ(search.find(GridView(g.data(), 4, 5), 1).size(), 2u);
  // With the corner unknown instead, they form one frontier.
  const auto g2 = parse({ "?????", "?.???", "??.??", "?????" });
  const auto fs = search.find(GridView(g2.data(), 4, 5), 1);
  ASSERT_EQ(fs.size(), 1u);
  EXPECT_EQ(fs[0].size(), 2u);
}
