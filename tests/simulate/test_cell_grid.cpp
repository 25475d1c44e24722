// EDMD's cell grid: member lists that keep their members through growth and refuse more than
// fit without overlaps, lists within one cache line, periodic neighbourhoods, and Z-order ranks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "../../simulate/src/cell_grid.hpp"

namespace granfd {

TEST(CellGrid, ACellHoldsAtMostTheDisksThatFitWithoutOverlaps) {
  // Side 10/4 = 2.5, σ_min = 1: (2.5 + 1)² / (π/4) = 15.6 → 15.
  CellGrid grid(10.0, 4, 1.0);
  EXPECT_DOUBLE_EQ(grid.side(), 2.5);
  EXPECT_EQ(grid.capacity_bound(), static_cast<std::size_t>(3.5 * 3.5 / (std::numbers::pi / 4)));
  EXPECT_EQ(grid.capacity_bound(), 15U);
  const std::size_t cell = grid.index(1, 2);
  for (std::uint32_t k = 0; k < 15; ++k) EXPECT_TRUE(grid.insert(cell, k)) << k;
  EXPECT_FALSE(grid.insert(cell, 15));
  EXPECT_EQ(grid.members(cell).size(), 15U);
}

TEST(CellGrid, GrowingKeepsEveryCellsMembersInOrder) {
  CellGrid grid(10.0, 4, 1.0);
  EXPECT_EQ(grid.room(), 7U);  // half a cache line: the count and seven members
  for (std::size_t c = 0; c < grid.size(); ++c) ASSERT_TRUE(grid.insert(c, static_cast<std::uint32_t>(100 + c)));
  const std::size_t full = grid.index(3, 3);
  for (std::uint32_t k = 0; k < 7; ++k) ASSERT_TRUE(grid.insert(full, k));  // the eighth member grows the lists
  EXPECT_EQ(grid.room(), 15U);
  EXPECT_EQ(grid.stride(), 16U);
  for (std::size_t c = 0; c < grid.size(); ++c) {
    const auto m = grid.members(c);
    ASSERT_FALSE(m.empty());
    EXPECT_EQ(m[0], 100 + c) << "cell " << c;
    EXPECT_EQ(m.size(), c == full ? 8U : 1U) << "cell " << c;
  }
  const auto m = grid.members(full);
  EXPECT_EQ(std::vector<std::uint32_t>(m.begin() + 1, m.end()), (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5, 6}));
}

TEST(CellGrid, RemovingMovesTheLastMemberIntoThePlace) {
  CellGrid grid(10.0, 4, 1.0);
  for (std::uint32_t k : {5U, 6U, 7U, 8U}) grid.insert(0, k);
  grid.remove(0, 6);
  const auto m = grid.members(0);
  EXPECT_EQ(std::vector<std::uint32_t>(m.begin(), m.end()), (std::vector<std::uint32_t>{5, 8, 7}));
  grid.clear();
  EXPECT_TRUE(grid.members(0).empty());
}

TEST(CellGrid, EveryListLiesWithinOneCacheLine) {
  CellGrid grid(30.0, 12, 1.0);
  for (std::size_t c = 0; c < grid.size(); ++c) {
    const auto first = reinterpret_cast<std::uintptr_t>(grid.list(c));
    const auto last = first + grid.stride() * sizeof(std::uint32_t) - 1;
    EXPECT_EQ(first / 64, last / 64) << "cell " << c;
  }
}

TEST(CellGrid, NeighbourhoodsWrapAroundTheBox) {
  CellGrid grid(10.0, 5, 1.0);
  std::uint32_t rows[3], columns[3];
  grid.neighbourhood(0, 4, rows, columns);
  EXPECT_EQ(std::vector<std::uint32_t>(columns, columns + 3), (std::vector<std::uint32_t>{4, 0, 1}));
  EXPECT_EQ(std::vector<std::uint32_t>(rows, rows + 3), (std::vector<std::uint32_t>{3, 4, 0}));
  EXPECT_EQ(grid.shifted(4, 1), 0U);
  EXPECT_EQ(grid.shifted(0, -1), 4U);
  EXPECT_EQ(grid.shifted(2, 0), 2U);
  EXPECT_EQ(grid.cell_of(9.999999), 4U);
  EXPECT_EQ(grid.cell_of(10.0), 4U);  // a hair outside by round-off stays in the last cell
  EXPECT_EQ(grid.cell_of(2.0), 1U);
}

TEST(CellGrid, ZOrderRanksArePermutationsThatVisitQuadrantsInTurn) {
  CellGrid grid(10.0, 4, 1.0);
  std::vector<std::uint32_t> ranks;
  for (std::size_t c = 0; c < grid.size(); ++c) ranks.push_back(grid.z_rank(c));
  std::vector<std::uint32_t> sorted = ranks;
  std::sort(sorted.begin(), sorted.end());
  for (std::uint32_t r = 0; r < sorted.size(); ++r) EXPECT_EQ(sorted[r], r);
  // A 4 × 4 grid: the 2 × 2 quadrant at the origin first, cells (0,0), (1,0), (0,1), (1,1).
  EXPECT_EQ(grid.z_rank(grid.index(0, 0)), 0U);
  EXPECT_EQ(grid.z_rank(grid.index(1, 0)), 1U);
  EXPECT_EQ(grid.z_rank(grid.index(0, 1)), 2U);
  EXPECT_EQ(grid.z_rank(grid.index(1, 1)), 3U);
  EXPECT_EQ(grid.z_rank(grid.index(2, 0)), 4U);
  // A grid that is not a power of two still gets dense ranks.
  CellGrid odd(10.0, 5, 1.0);
  std::vector<bool> seen(odd.size(), false);
  for (std::size_t c = 0; c < odd.size(); ++c) seen.at(odd.z_rank(c)) = true;
  EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](bool b) { return b; }));
}

}  // namespace granfd
