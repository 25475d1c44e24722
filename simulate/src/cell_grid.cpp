#include "cell_grid.hpp"

#include <algorithm>
#include <numbers>
#include <utility>

namespace granfd {

namespace {
// Interleaves the bits of (x, y): the cell's key along the Z-order (Morton) curve.
std::uint64_t morton(std::uint32_t x, std::uint32_t y) {
  std::uint64_t key = 0;
  for (unsigned b = 0; b < 32; ++b)
    key |= ((static_cast<std::uint64_t>(x) >> b & 1U) << (2 * b)) |
           ((static_cast<std::uint64_t>(y) >> b & 1U) << (2 * b + 1));
  return key;
}
}  // namespace

CellGrid::CellGrid(double box, std::size_t cells_per_axis, double smallest_diameter)
    : m_per_axis(cells_per_axis), m_side(box / static_cast<double>(cells_per_axis)) {
  const double s = smallest_diameter;
  m_capacity_bound = static_cast<std::size_t>((m_side + s) * (m_side + s) / (std::numbers::pi * s * s / 4));
  m_stride = std::min<std::size_t>(8, (m_capacity_bound + 1 + 7) / 8 * 8);
  m_words.assign(size() * m_stride + line_words, 0);
  m_offset = line_offset(m_words.data());
  // Ranks along the Z-order curve (dense, as n_c need not be a power of two).
  const std::size_t n = m_per_axis;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(n * n);
  for (std::size_t cy = 0; cy < n; ++cy)
    for (std::size_t cx = 0; cx < n; ++cx)
      keys[cy * n + cx] = {morton(static_cast<std::uint32_t>(cx), static_cast<std::uint32_t>(cy)),
                           static_cast<std::uint32_t>(cy * n + cx)};
  std::sort(keys.begin(), keys.end());
  m_z_rank.resize(n * n);
  for (std::size_t r = 0; r < keys.size(); ++r) m_z_rank[keys[r].second] = static_cast<std::uint32_t>(r);
}

std::uint16_t CellGrid::cell_of(double x) const {
  return static_cast<std::uint16_t>(std::min(m_per_axis - 1, static_cast<std::size_t>(x / m_side)));
}

void CellGrid::clear() { std::fill(m_words.begin(), m_words.end(), 0); }

void CellGrid::grow() {
  const std::size_t stride = 2 * m_stride;
  const std::vector<std::uint32_t> old = std::move(m_words);
  const std::uint32_t* from = old.data() + line_offset(old.data());
  m_words.assign(size() * stride + line_words, 0);
  m_offset = line_offset(m_words.data());
  std::uint32_t* to = m_words.data() + m_offset;
  for (std::size_t c = 0; c < size(); ++c) std::copy_n(from + c * m_stride, m_stride, to + c * stride);
  m_stride = stride;
}

}  // namespace granfd
