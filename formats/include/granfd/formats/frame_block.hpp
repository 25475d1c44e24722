#pragma once
// A block of consecutive frames, the unit in which every reader streams a trajectory: memory is
// bounded by the block, never by the file.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "granfd/formats/fields.hpp"

namespace granfd {

struct FrameBlock {
  std::size_t first_frame = 0;  ///< index of the block's first frame in the trajectory
  std::size_t n_frames = 0;
  std::size_t n_particles = 0;  ///< N
  int dimension = 0;            ///< d
  FieldSet fields;              ///< the fields filled below

  std::vector<std::int64_t> step;   ///< [frame]
  std::vector<double> time;         ///< [frame]; empty when the file has no time and no dt was given
  std::vector<double> box_edges;    ///< [frame][axis]; empty when the box is not periodic
  std::vector<double> position;     ///< [frame][particle][axis]
  std::vector<std::int32_t> image;  ///< [frame][particle][axis]
  std::vector<double> velocity;     ///< [frame][particle][axis]
  std::vector<double> malliavin_weight;  ///< [frame][particle][axis], Q_i,a(t) (fields.hpp)

  [[nodiscard]] std::size_t frame_stride() const { return n_particles * static_cast<std::size_t>(dimension); }
  [[nodiscard]] std::span<const double> position_of(std::size_t frame) const {
    return {position.data() + frame * frame_stride(), frame_stride()};
  }
  [[nodiscard]] std::span<const std::int32_t> image_of(std::size_t frame) const {
    return {image.data() + frame * frame_stride(), frame_stride()};
  }
  [[nodiscard]] std::span<const double> velocity_of(std::size_t frame) const {
    return {velocity.data() + frame * frame_stride(), frame_stride()};
  }
  [[nodiscard]] std::span<const double> malliavin_weight_of(std::size_t frame) const {
    return {malliavin_weight.data() + frame * frame_stride(), frame_stride()};
  }
  [[nodiscard]] std::span<const double> box_edges_of(std::size_t frame) const {
    return {box_edges.data() + frame * static_cast<std::size_t>(dimension), static_cast<std::size_t>(dimension)};
  }
};

}  // namespace granfd
