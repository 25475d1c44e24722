#pragma once
// Unwrapped (continuous-in-time) positions from a trajectory stream, for MSD and mobility.
//   images:         r_unwrapped = r + L · n   (per frame L, so a varying box is handled)
//   minimum_image:  u(t+1) = u(t) + minimum_image(r(t+1) − r(t)), with a warning when any
//                   displacement between frames exceeds L/4 (it is then ambiguous at L/2)
//   none:           positions are used as stored (already unwrapped, or an open box)
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "granfd/formats/fields.hpp"
#include "granfd/formats/frame_block.hpp"
#include "granfd/formats/trajectory.hpp"

namespace granfd {

/// A coordinate folded into [0, L) with its image count n: u = x + L n exactly up to rounding,
/// and x < L guaranteed (u − L·floor(u/L) can round up to L).
struct Folded {
  double x;
  std::int32_t image;
};
[[nodiscard]] Folded fold_into_box(double u, double L);

enum class UnwrapMode { automatic, images, minimum_image, none };

/// Parses "auto", "images", "minimum-image", "none"; InputError otherwise.
[[nodiscard]] UnwrapMode parse_unwrap_mode(const std::string& text);

/// The mode `automatic` stands for in this file: none for already-unwrapped or open data, images
/// when the file has them, else minimum image. An explicit mode the file cannot serve (images
/// asked for, none stored) is an InputError naming the file.
[[nodiscard]] UnwrapMode resolve_unwrap_mode(const TrajectoryInfo& info, UnwrapMode requested);

class Unwrapper {
 public:
  Unwrapper(const TrajectoryInfo& info, UnwrapMode requested);

  /// The fields the reader must deliver for this mode (position, plus image for `images`).
  [[nodiscard]] FieldSet required_fields() const;
  [[nodiscard]] UnwrapMode mode() const { return m_mode; }

  /// Unwrapped positions of the block, [frame][particle][axis]. With minimum-image unwrapping
  /// blocks must come in order from frame 0, and hold the same particles (it carries state from
  /// the previous block); with images any block, of any particle range, may come.
  /// The view stays valid until the next call.
  [[nodiscard]] std::span<const double> unwrap(const FrameBlock& block);

  /// Warnings collected so far (large minimum-image displacements), one line each.
  [[nodiscard]] std::vector<std::string> warnings() const;

 private:
  UnwrapMode m_mode;
  std::string m_path;
  std::size_t m_stride = 0;
  int m_dimension = 0;
  std::vector<bool> m_periodic;
  std::vector<double> m_out;
  std::vector<double> m_previous_wrapped;
  std::vector<double> m_previous_unwrapped;
  bool m_have_previous = false;
  std::size_t m_next_frame = 0;
  std::size_t m_large_steps = 0;
  double m_largest_fraction = 0.0;
  std::size_t m_largest_frame = 0;
};

}  // namespace granfd
