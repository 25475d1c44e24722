#pragma once
// The per-frame fields a trajectory can carry, as a small bit set, so that a reader is asked for
// exactly the fields a measurement needs and reads nothing else.
#include <cstdint>
#include <string>

namespace granfd {

enum class Field : std::uint8_t {
  position = 1U << 0U,  ///< r_i(t), as stored (wrapped into the box, or already unwrapped)
  image = 1U << 1U,     ///< periodic image counts n_i(t): unwrapped r = r + L n
  velocity = 1U << 2U,  ///< v_i(t)
  /// Q_i(t): the Malliavin weights of the noise, Σ over the steps in (0, t] of ∂ ln P(step)/∂F_i,a,
  /// the derivative of a path's log-likelihood with respect to a constant force F on particle i
  /// along axis a (granfd files only: /particles/all/granfd_malliavin_weight, docs/file-format.md).
  malliavin_weight = 1U << 3U,
};

class FieldSet {
 public:
  constexpr FieldSet() = default;
  constexpr FieldSet(Field f) : m_bits(static_cast<std::uint8_t>(f)) {}  // NOLINT: implicit by design
  [[nodiscard]] constexpr bool contains(Field f) const { return (m_bits & static_cast<std::uint8_t>(f)) != 0; }
  [[nodiscard]] constexpr bool empty() const { return m_bits == 0; }
  constexpr FieldSet& operator|=(FieldSet o) {
    m_bits = static_cast<std::uint8_t>(m_bits | o.m_bits);
    return *this;
  }
  [[nodiscard]] constexpr FieldSet operator|(FieldSet o) const { return FieldSet(*this) |= o; }
  [[nodiscard]] constexpr FieldSet operator&(FieldSet o) const {
    FieldSet r;
    r.m_bits = static_cast<std::uint8_t>(m_bits & o.m_bits);
    return r;
  }
  [[nodiscard]] constexpr bool operator==(const FieldSet&) const = default;
  /// "position, image, velocity" (only those present), or "none".
  [[nodiscard]] std::string names() const;

 private:
  std::uint8_t m_bits = 0;
};

[[nodiscard]] constexpr FieldSet operator|(Field a, Field b) { return FieldSet(a) | FieldSet(b); }

}  // namespace granfd
