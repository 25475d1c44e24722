#include "granfd/formats/unwrap.hpp"

#include <cmath>

#include "granfd/core/error.hpp"

namespace granfd {

Folded fold_into_box(double u, double L) {
  double n = std::floor(u / L);
  double x = u - L * n;
  if (x >= L) {
    x -= L;
    n += 1.0;
  } else if (x < 0.0) {
    x += L;
    n -= 1.0;
  }
  if (x >= L) x = std::nextafter(L, 0.0);
  return {x, static_cast<std::int32_t>(n)};
}

UnwrapMode parse_unwrap_mode(const std::string& text) {
  if (text == "auto") return UnwrapMode::automatic;
  if (text == "images") return UnwrapMode::images;
  if (text == "minimum-image") return UnwrapMode::minimum_image;
  if (text == "none") return UnwrapMode::none;
  throw InputError(option_name("unwrap") + " '" + text + "' is not one of auto, images, minimum-image, none");
}

UnwrapMode resolve_unwrap_mode(const TrajectoryInfo& info, UnwrapMode requested) {
  if (requested == UnwrapMode::images && !info.fields.contains(Field::image))
    throw InputError(info.path.string() + ": " + option_name("unwrap") + " images, but the file has no images");
  if (requested == UnwrapMode::minimum_image && !info.box.any_periodic())
    throw InputError(info.path.string() + ": " + option_name("unwrap") + " minimum-image, but the box is not periodic");
  if (requested != UnwrapMode::automatic) return requested;
  if (info.positions != PositionConvention::wrapped) return UnwrapMode::none;
  return info.fields.contains(Field::image) ? UnwrapMode::images : UnwrapMode::minimum_image;
}

Unwrapper::Unwrapper(const TrajectoryInfo& info, UnwrapMode requested)
    : m_mode(resolve_unwrap_mode(info, requested)),
      m_path(info.path.string()),
      m_stride(info.n_particles * static_cast<std::size_t>(info.dimension)),
      m_dimension(info.dimension),
      m_periodic(info.box.periodic) {
  m_periodic.resize(static_cast<std::size_t>(info.dimension), false);
}

FieldSet Unwrapper::required_fields() const {
  return m_mode == UnwrapMode::images ? (Field::position | Field::image) : FieldSet(Field::position);
}

std::span<const double> Unwrapper::unwrap(const FrameBlock& block) {
  // Only minimum-image unwrapping carries state from frame to frame.
  if (m_mode == UnwrapMode::minimum_image && m_have_previous && block.first_frame != m_next_frame)
    throw StateError(m_path + ": frames must be unwrapped in order (got frame " + std::to_string(block.first_frame) +
                     ", expected " + std::to_string(m_next_frame) + ")");
  if (m_mode == UnwrapMode::minimum_image && !m_have_previous && block.first_frame != 0)
    throw StateError(m_path + ": minimum-image unwrapping must start at frame 0");
  m_next_frame = block.first_frame + block.n_frames;
  m_stride = block.frame_stride();
  const std::size_t n = block.n_frames * m_stride;
  if (m_mode == UnwrapMode::none) return {block.position.data(), n};
  m_out.resize(n);
  const auto d = static_cast<std::size_t>(m_dimension);
  if (m_mode == UnwrapMode::images) {
    for (std::size_t t = 0; t < block.n_frames; ++t) {
      const double* L = block.box_edges.data() + t * d;
      const double* x = block.position.data() + t * m_stride;
      const std::int32_t* img = block.image.data() + t * m_stride;
      double* u = m_out.data() + t * m_stride;
      for (std::size_t a = 0; a < d; ++a) {
        const double La = m_periodic[a] ? L[a] : 0.0;
        for (std::size_t k = a; k < m_stride; k += d) u[k] = x[k] + La * img[k];
      }
    }
    return m_out;
  }
  // Minimum image between consecutive frames.
  if (!m_have_previous) {
    m_previous_wrapped.assign(block.position.begin(), block.position.begin() + static_cast<std::ptrdiff_t>(m_stride));
    m_previous_unwrapped = m_previous_wrapped;
    m_have_previous = true;
  }
  for (std::size_t t = 0; t < block.n_frames; ++t) {
    const double* L = block.box_edges.data() + t * d;
    const double* x = block.position.data() + t * m_stride;
    double* u = m_out.data() + t * m_stride;
    for (std::size_t k = 0; k < m_stride; ++k) {
      const std::size_t a = k % d;
      double dx = x[k] - m_previous_wrapped[k];
      if (m_periodic[a]) {
        dx -= L[a] * std::nearbyint(dx / L[a]);
        const double fraction = std::abs(dx) / L[a];
        if (fraction > 0.25) {
          ++m_large_steps;
          if (fraction > m_largest_fraction) {
            m_largest_fraction = fraction;
            m_largest_frame = block.first_frame + t;
          }
        }
      }
      u[k] = m_previous_unwrapped[k] + dx;
      m_previous_wrapped[k] = x[k];
      m_previous_unwrapped[k] = u[k];
    }
  }
  return m_out;
}

std::vector<std::string> Unwrapper::warnings() const {
  if (m_large_steps == 0) return {};
  return {m_path + ": minimum-image unwrapping: " + std::to_string(m_large_steps) +
          " displacements between frames exceed L/4 (largest " + number_text(m_largest_fraction) + " L at frame " +
          std::to_string(m_largest_frame) + "); frames may be too far apart to unwrap without images"};
}

}  // namespace granfd
