// Trajectories held in memory (formats/arrays.hpp): checked once when registered, then read as a
// file is, through the same TrajectoryInfo, options and checks.
#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

#include "granfd/core/error.hpp"
#include "granfd/formats/arrays.hpp"
#include "readers.hpp"

namespace granfd {

namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<const TrajectoryArrays>> arrays;
  std::size_t next = 1;
};

Registry& registry() {
  static Registry r;
  return r;
}

// "positions[2, 17, 1]": the index of element k of a T × N × d array, as numpy prints it.
std::string element(const char* name, std::size_t k, std::size_t N, std::size_t d) {
  return std::string(name) + "[" + std::to_string(k / (N * d)) + ", " + std::to_string(k / d % N) + ", " +
         std::to_string(k % d) + "]";
}

void check(const TrajectoryArrays& a) {
  const std::size_t T = a.n_frames, N = a.n_particles;
  const auto d = static_cast<std::size_t>(a.dimension);
  if (T == 0) throw InputError("positions: holds 0 frames (expected an array of T × N × d, T ≥ 1)");
  if (N == 0) throw InputError("positions: holds 0 particles (expected an array of T × N × d, N ≥ 1)");
  if (a.dimension < 1 || a.dimension > 3)
    throw InputError("positions: has d = " + std::to_string(a.dimension) + " coordinates per particle (1 to 3)");
  if (a.position.size() != T * N * d)
    throw InputError("positions: " + std::to_string(a.position.size()) + " values for T × N × d = " +
                     std::to_string(T) + " × " + std::to_string(N) + " × " + std::to_string(d));
  for (std::size_t k = 0; k < a.position.size(); ++k)
    if (!std::isfinite(a.position[k]))
      throw InputError(element("positions", k, N, d) + " is " + number_text(a.position[k]));
  if (!a.velocity.empty()) {
    if (a.velocity.size() != a.position.size())
      throw InputError("velocities: " + std::to_string(a.velocity.size()) + " values, positions hold " +
                       std::to_string(a.position.size()) + " (the same shape T × N × d is needed)");
    for (std::size_t k = 0; k < a.velocity.size(); ++k)
      if (!std::isfinite(a.velocity[k]))
        throw InputError(element("velocities", k, N, d) + " is " + number_text(a.velocity[k]));
  }
  if (!a.species.empty() && a.species.size() != N)
    throw InputError("species: " + std::to_string(a.species.size()) + " labels for N = " + std::to_string(N) +
                     " particles");
  for (std::size_t i = 0; i < a.species.size(); ++i)
    if (a.species[i].empty()) throw InputError("species[" + std::to_string(i) + "] is an empty label");
  if (!a.mass.empty()) {
    if (a.mass.size() != N)
      throw InputError("masses: " + std::to_string(a.mass.size()) + " values for N = " + std::to_string(N) +
                       " particles");
    for (std::size_t i = 0; i < N; ++i)
      if (!(a.mass[i] > 0.0) || !std::isfinite(a.mass[i]))
        throw InputError("masses[" + std::to_string(i) + "] is " + number_text(a.mass[i]) + " (masses are positive)");
  }
  if (!a.box.empty()) {
    if (a.box.size() != d)
      throw InputError("box: " + std::to_string(a.box.size()) + " edges for d = " + std::to_string(d));
    for (std::size_t k = 0; k < d; ++k)
      if (!(a.box[k] > 0.0) || !std::isfinite(a.box[k]))
        throw InputError("box[" + std::to_string(k) + "] is " + number_text(a.box[k]) + " (edges are positive)");
  }
  if (!a.time.empty()) {
    if (a.time.size() != T)
      throw InputError("time: " + std::to_string(a.time.size()) + " values for T = " + std::to_string(T) + " frames");
    for (std::size_t t = 0; t < T; ++t) {
      if (!std::isfinite(a.time[t])) throw InputError("time[" + std::to_string(t) + "] is " + number_text(a.time[t]));
      if (t > 0 && !(a.time[t] > a.time[t - 1]))
        throw InputError("time[" + std::to_string(t) + "] = " + number_text(a.time[t]) + " does not increase (time[" +
                         std::to_string(t - 1) + "] = " + number_text(a.time[t - 1]) + ")");
    }
  }
  if (!a.step.empty()) {
    if (a.step.size() != T)
      throw InputError("step: " + std::to_string(a.step.size()) + " values for T = " + std::to_string(T) + " frames");
    for (std::size_t t = 1; t < T; ++t)
      if (!(a.step[t] > a.step[t - 1]))
        throw InputError("step[" + std::to_string(t) + "] = " + std::to_string(a.step[t]) + " does not increase");
  }
}

// Wrapped positions span at most L on each periodic axis in every frame.
bool spans_more_than_the_box(const TrajectoryArrays& a) {
  const std::size_t N = a.n_particles;
  const auto d = static_cast<std::size_t>(a.dimension);
  for (std::size_t frame : {a.n_frames - 1, a.n_frames / 2, std::size_t{0}})
    for (std::size_t k = 0; k < d; ++k) {
      double lo = INFINITY, hi = -INFINITY;
      for (std::size_t i = 0; i < N; ++i) {
        const double x = a.position[(frame * N + i) * d + k];
        lo = std::min(lo, x), hi = std::max(hi, x);
      }
      if (hi - lo > a.box[k] * (1 + 1e-9) + 1e-12) return true;
    }
  return false;
}

class ArrayReader final : public TrajectoryReader {
 public:
  ArrayReader(const std::filesystem::path& name, std::shared_ptr<const TrajectoryArrays> arrays,
              const ReaderOptions& options)
      : m_arrays(std::move(arrays)) {
    const TrajectoryArrays& a = *m_arrays;
    m_info.path = name;
    m_info.format = "arrays";
    m_info.creator = a.origin;
    m_info.n_particles = a.n_particles;
    m_info.n_frames = a.n_frames;
    m_info.dimension = a.dimension;
    m_info.box.dimension = a.dimension;
    m_info.box.edges = a.box;
    m_info.box.periodic.assign(static_cast<std::size_t>(a.dimension), !a.box.empty());
    m_info.positions = a.box.empty()                                      ? PositionConvention::open
                       : a.unwrapped.value_or(spans_more_than_the_box(a)) ? PositionConvention::unwrapped
                                                                          : PositionConvention::wrapped;
    if (!a.box.empty() && !a.unwrapped && m_info.positions == PositionConvention::unwrapped)
      m_info.warnings.push_back(name.string() +
                                ": positions span more than the box: taken as unwrapped (give unwrapped=False "
                                "if they are wrapped)");
    m_info.time = a.time;
    m_info.step = a.step;
    if (m_info.step.empty())
      for (std::size_t t = 0; t < a.n_frames; ++t) m_info.step.push_back(static_cast<std::int64_t>(t));
    detail::assign_species(m_info, a.species.empty() ? std::vector<std::string>(a.n_particles, "0") : a.species);
    m_info.mass = a.mass;
    m_info.fields = Field::position;
    if (!a.velocity.empty()) m_info.fields |= Field::velocity;
    detail::apply_options(m_info, options);
  }
  using TrajectoryReader::read_frames;  // the particle-range read: the base's slicing default

 protected:
  void read_frames(std::size_t first, std::size_t count, FieldSet fields, FrameBlock& out) override {
    const std::size_t stride = m_info.n_particles * static_cast<std::size_t>(m_info.dimension);
    auto copy = [&](const std::vector<double>& from, std::vector<double>& to) {
      to.assign(from.begin() + static_cast<std::ptrdiff_t>(first * stride),
                from.begin() + static_cast<std::ptrdiff_t>((first + count) * stride));
    };
    if (fields.contains(Field::position)) copy(m_arrays->position, out.position);
    if (fields.contains(Field::velocity)) copy(m_arrays->velocity, out.velocity);
    if (!m_info.box.edges.empty())
      for (std::size_t t = 0; t < count; ++t)
        out.box_edges.insert(out.box_edges.end(), m_info.box.edges.begin(), m_info.box.edges.end());
  }

 private:
  std::shared_ptr<const TrajectoryArrays> m_arrays;
};

}  // namespace

std::filesystem::path register_arrays(TrajectoryArrays arrays, const std::string& label) {
  check(arrays);
  auto& r = registry();
  std::lock_guard lock(r.mutex);
  const std::string name = "<" + label + " " + std::to_string(r.next++) + ">";
  r.arrays[name] = std::make_shared<const TrajectoryArrays>(std::move(arrays));
  return name;
}

void release_arrays(const std::filesystem::path& name) {
  auto& r = registry();
  std::lock_guard lock(r.mutex);
  r.arrays.erase(name.string());
}

std::shared_ptr<const TrajectoryArrays> registered_arrays(const std::filesystem::path& name) {
  auto& r = registry();
  std::lock_guard lock(r.mutex);
  const auto it = r.arrays.find(name.string());
  return it == r.arrays.end() ? nullptr : it->second;
}

namespace detail {

std::unique_ptr<TrajectoryReader> open_arrays(const std::filesystem::path& name,
                                              std::shared_ptr<const TrajectoryArrays> arrays,
                                              const ReaderOptions& options) {
  return std::make_unique<ArrayReader>(name, std::move(arrays), options);
}

}  // namespace detail

}  // namespace granfd
