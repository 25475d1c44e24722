#pragma once
// EDMD's cells: a periodic n_c × n_c grid of square cells over the box [0, L)², each a member
// list of disk indices, and the cells' ranks along a Z-order (Morton) curve (the order the
// engine sorts its disks in, so that a disk's neighbours are near it in memory).
//
// A member list is its count, then its members, in `stride` words per cell; the lists start at
// the first 64-byte boundary of their storage, so that a list of half a cache line (the first
// stride, 8 words: 7 members, far above the mean occupancy of about one) lies in one line, never
// across two. When a cell fills, every list doubles (grow), up to the most disks a cell can hold
// without overlaps: non-overlapping disks of diameter ≥ σ_min centred in a cell of side a lie in a
// square of side a + σ_min, so at most (a + σ_min)² / (π σ_min² / 4) of them. Half lines rather
// than whole ones: the cells are about as many as the disks, and whole lines were 64 of the
// engine's 225 bytes per disk (docs/performance.md, "EDMD choices").
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace granfd {

class CellGrid {
 public:
  CellGrid() = default;
  /// cells_per_axis ≥ 3 cells per axis over a box of side `box`, for disks of diameter ≥ smallest_diameter.
  CellGrid(double box, std::size_t cells_per_axis, double smallest_diameter);
  // Moves keep the storage, and with it the lists' alignment; a copy would not.
  CellGrid(CellGrid&&) = default;
  CellGrid& operator=(CellGrid&&) = default;
  CellGrid(const CellGrid&) = delete;
  CellGrid& operator=(const CellGrid&) = delete;

  [[nodiscard]] std::size_t per_axis() const { return m_per_axis; }
  [[nodiscard]] std::size_t size() const { return m_per_axis * m_per_axis; }
  [[nodiscard]] double side() const { return m_side; }
  /// The most members a cell may hold (the bound above).
  [[nodiscard]] std::size_t capacity_bound() const { return m_capacity_bound; }
  /// How many members a list has room for now.
  [[nodiscard]] std::size_t room() const { return m_stride - 1; }
  [[nodiscard]] std::size_t index(std::uint32_t cx, std::uint32_t cy) const { return std::size_t{cy} * m_per_axis + cx; }
  /// The cell holding the point (x, y) of [0, L)², along one axis (a hair beyond L by round-off: the last).
  [[nodiscard]] std::uint16_t cell_of(double x) const;

  /// Appends `member` to `cell` (doubling every list when it is full); false, and nothing done,
  /// when the cell holds capacity_bound() members already.
  bool insert(std::size_t cell, std::uint32_t member) {  // in the header: every crossing calls it
    if (words(cell)[0] >= m_capacity_bound) return false;
    if (words(cell)[0] + 1 == m_stride) grow();
    std::uint32_t* list = words(cell);
    list[1 + list[0]++] = member;
    return true;
  }
  /// Removes `member` (which must be there) from `cell`; the last member takes its place.
  void remove(std::size_t cell, std::uint32_t member) {
    std::uint32_t* list = words(cell);
    std::uint32_t k = 1;
    while (list[k] != member) ++k;
    list[k] = list[list[0]--];
  }
  /// Empties every cell (the room stays).
  void clear();

  [[nodiscard]] std::span<const std::uint32_t> members(std::size_t cell) const {
    const std::uint32_t* list = words(cell);
    return {list + 1, list[0]};
  }
  /// The list of `cell` as stored: its count, then its members (room() words after the count).
  [[nodiscard]] const std::uint32_t* list(std::size_t cell) const { return words(cell); }
  /// Words from one cell's list to the next (room() + 1).
  [[nodiscard]] std::size_t stride() const { return m_stride; }

  /// The rank of a cell along the Z-order curve: a permutation of [0, size()).
  [[nodiscard]] std::uint32_t z_rank(std::size_t cell) const { return m_z_rank[cell]; }
  /// The cell `by` ∈ {−1, 0, 1} from c along an axis, periodic.
  [[nodiscard]] std::uint32_t shifted(std::uint32_t c, int by) const {
    const auto n = static_cast<std::uint32_t>(m_per_axis);
    return by > 0 ? (c + 1U == n ? 0 : c + 1U) : by < 0 ? (c == 0 ? n - 1 : c - 1U) : c;
  }
  /// The rows and columns of the 3 × 3 cells around (cx, cy), periodic.
  void neighbourhood(std::uint32_t cx, std::uint32_t cy, std::uint32_t rows[3], std::uint32_t columns[3]) const {
    columns[0] = shifted(cx, -1), columns[1] = cx, columns[2] = shifted(cx, 1);
    rows[0] = shifted(cy, -1), rows[1] = cy, rows[2] = shifted(cy, 1);
  }

 private:
  static constexpr std::size_t line_words = 64 / sizeof(std::uint32_t);
  // Words from `data` to the first 64-byte boundary (a vector's storage is aligned to 16 bytes).
  static std::size_t line_offset(const std::uint32_t* data) {
    return (line_words - reinterpret_cast<std::uintptr_t>(data) / sizeof(std::uint32_t) % line_words) % line_words;
  }
  std::uint32_t* words(std::size_t cell) { return m_words.data() + m_offset + cell * m_stride; }
  [[nodiscard]] const std::uint32_t* words(std::size_t cell) const { return m_words.data() + m_offset + cell * m_stride; }
  void grow();

  std::size_t m_per_axis = 0;
  double m_side = 0.0;
  std::size_t m_capacity_bound = 0;
  std::size_t m_stride = 8;
  std::vector<std::uint32_t> m_words;   // [cell][m_stride] from m_offset, + line_words of slack
  std::size_t m_offset = 0;             // line_offset(m_words.data())
  std::vector<std::uint32_t> m_z_rank;  // per cell
};

}  // namespace granfd
