#include "granfd/simulate/driving.hpp"

#include <algorithm>
#include <cmath>

namespace granfd {

Driving::Driving(const Scene& scene, const ParticleState& state)
    : m_spec(scene.thermostat),
      m_dimension(scene.dimension),
      m_species(scene.species),
      m_coefficients(scene.species.size()),
      m_mass(state.mass),
      m_force_x(state.n, 0.0) {}

void Driving::prepare(double h) {
  if (h == m_prepared_h) return;
  m_prepared_h = h;
  for (std::size_t s = 0; s < m_species.size(); ++s) {
    Coefficients& c = m_coefficients[s];
    const double m = m_species[s].mass;
    c = Coefficients{};
    c.coupled = m_species[s].coupled && m_spec.kind != ThermostatKind::none;
    if (!c.coupled) {
      c.drift = h;
      continue;
    }
    double q = 0.0;
    if (m_spec.kind == ThermostatKind::white_noise) {
      q = m_spec.xi0_squared;
      c.a = m_spec.zeta / m;
    } else {
      q = 2.0 * m_spec.gamma * m_spec.temperature / (m * m);
      c.a = m_spec.gamma / m;
    }
    double var_v = 0.0, var_x = 0.0, cov = 0.0;
    const double y = c.a * h;
    if (y == 0.0) {
      c.decay = 1.0;
      c.drift = h;
      var_v = q * h;
      var_x = q * h * h * h / 3.0;
      cov = 0.5 * q * h * h;
    } else {
      const double s2 = q / (2.0 * c.a);
      c.decay = std::exp(-y);
      const double one_minus = -std::expm1(-y);
      c.drift = one_minus / c.a;
      var_v = s2 * -std::expm1(-2.0 * y);
      cov = s2 / c.a * one_minus * one_minus;
      // 2y − 3 + 4e^{−y} − e^{−2y} cancels to O(y³): use its series for small y.
      const double bracket = y < 1e-2 ? y * y * y * (2.0 / 3.0 - y * (0.5 - y * (7.0 / 30.0 - y / 12.0)))
                                      : 2.0 * y - 3.0 + 4.0 * std::exp(-y) - std::exp(-2.0 * y);
      var_x = s2 / (c.a * c.a) * bracket;
    }
    c.sv = std::sqrt(var_v);
    c.cx = c.sv > 0.0 ? cov / c.sv : 0.0;
    c.sx = std::sqrt(std::max(0.0, var_x - c.cx * c.cx));
    // The shift of the mean per unit force, b = (drift, (h − drift)/a)/m; (h − drift)/a cancels to
    // O(y) for small y = ah: its series h²(1/2 − y/6 + y²/24 − y³/120).
    const double b_v = c.drift / m;
    const double b_x = (y < 1e-2 ? h * h * (0.5 - y * (1.0 / 6.0 - y * (1.0 / 24.0 - y / 120.0))) : (h - c.drift) / c.a) / m;
    if (c.sv > 0.0) {
      c.u1 = b_v / c.sv;
      // a = 0: b_x = cx u1 exactly (the position noise is the integral of the velocity's), u2 = 0.
      c.u2 = y > 0.0 && c.sx > 0.0 ? (b_x - c.cx * c.u1) / c.sx : 0.0;
    }
  }
}

namespace {

// One coordinate back into [0, L): a step moves far less than L, so one test each way.
inline void wrap(double& x, std::int32_t& n, double L) {
  if (x >= L) {
    x -= L, ++n;
    if (x >= L) x = std::fmod(x, L), n += static_cast<std::int32_t>(std::floor((x + L) / L)) - 1;  // never in practice
  } else if (x < 0.0) {
    x += L, --n;
    if (x < 0.0 || x >= L) {  // a huge step, or −tiny + L rounding up to L
      const double k = std::floor(x / L);
      x -= k * L, n += static_cast<std::int32_t>(k);
      if (x >= L) x = 0.0, ++n;
    }
  }
}

// Components [first, last) back into [0, L) when the block's least or greatest position left it.
inline void wrap_block_if_outside(double* x, std::int32_t* image, std::size_t first, std::size_t last, double lowest,
                                  double highest, double L) {
  if (lowest < 0.0 || highest >= L) [[unlikely]]
    for (std::size_t k = first; k < last; ++k)
      if (x[k] >= L || x[k] < 0.0) wrap(x[k], image[k], L);
}

// Σ values[k] in four fixed partial sums (k mod 4), whatever the vector width of the caller.
inline double sum_in_four(const double* values, std::size_t n) {
  double de[4] = {0, 0, 0, 0};
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4)
    for (std::size_t j = 0; j < 4; ++j) de[j] += values[k + j];
  for (std::size_t j = 0; k + j < n; ++j) de[j] += values[k + j];
  return (de[0] + de[1]) + (de[2] + de[3]);
}

// The exact Ornstein–Uhlenbeck step of components [0, n) of a coupled species without drag:
// v ← e^{−ah} v + sv N1, x ← x + v (1 − e^{−ah})/a + cx N1 + sx N2 (a = 0: e^{−ah} = 1,
// (1 − e^{−ah})/a = h, the same arithmetic), with normals[k], normals[n + k] the N1, N2 of
// component k (two blocks, so that the loads are contiguous). Returns Σ (v'² − v²). Written so
// that it vectorises: in blocks of 64 components, the positions are stored unwrapped and a block
// in which one left [0, L) (about one in fifty at N = 5000; told by the block's least and
// greatest position, two vector instructions a step) is wrapped afterwards by wrap(), so that
// the images are touched only then; each component's v'² − v² replaces its N1 in `normals` and
// is summed afterwards in four fixed partial sums, so the numbers do not depend on the vector
// width of the clone that runs (and no clone fuses a multiply-add: -ffp-contract=off).
__attribute__((target_clones("avx2", "default"))) double ornstein_uhlenbeck_step(
    double* __restrict x, double* __restrict v, std::int32_t* __restrict image, double* __restrict normals,
    std::size_t n, double decay, double drift, double sv, double cx, double sx, double L) {
  constexpr std::size_t block = 64;
  for (std::size_t first = 0; first < n; first += block) {
    const std::size_t last = std::min(n, first + block);
    double lowest = 0.0, highest = 0.0;
#pragma omp simd reduction(min : lowest) reduction(max : highest)
    for (std::size_t k = first; k < last; ++k) {
      const double n1 = normals[k], n2 = normals[n + k];
      const double v0 = v[k];
      const double v1 = v0 * decay + sv * n1;
      const double r = x[k] + (v0 * drift + cx * n1 + sx * n2);
      lowest = std::min(lowest, r);
      highest = std::max(highest, r);
      x[k] = r;
      v[k] = v1;
      normals[k] = v1 * v1 - v0 * v0;
    }
    wrap_block_if_outside(x, image, first, last, lowest, highest, L);
  }
  return sum_in_four(normals, n);
}

// The step without position noise, normals[k] the N1 of component k: v ← e^{−ah} v + sv N1 and,
// with mean_path (the bridge), x ← x + v (1 − e^{−ah})/a + cx N1, not wrapped (settle_positions()
// wraps, once a frame); without, the positions are not touched (not streamed). Returns
// Σ (v'² − v²), summed as above.
template <bool mean_path>
__attribute__((target_clones("avx2", "default"))) double ornstein_uhlenbeck_step_without_position_noise(
    double* __restrict x, double* __restrict v, double* __restrict normals, std::size_t n, double decay, double drift,
    double sv, double cx) {
#pragma omp simd
  for (std::size_t k = 0; k < n; ++k) {
    const double n1 = normals[k];
    const double v0 = v[k];
    const double v1 = v0 * decay + sv * n1;
    if constexpr (mean_path) x[k] += v0 * drift + cx * n1;
    v[k] = v1;
    normals[k] = v1 * v1 - v0 * v0;
  }
  return sum_in_four(normals, n);
}

// x ← x + scale · normals[k] for components [0, n), then each back into [0, L) (the bridge's
// settle: the mean path went unwrapped), in blocks of 64 told by their least and greatest
// position as in ornstein_uhlenbeck_step.
__attribute__((target_clones("avx2", "default"))) void shift_and_wrap(double* __restrict x,
                                                                      std::int32_t* __restrict image,
                                                                      const double* __restrict normals, std::size_t n,
                                                                      double scale, double L) {
  constexpr std::size_t block = 64;
  for (std::size_t first = 0; first < n; first += block) {
    const std::size_t last = std::min(n, first + block);
    double lowest = 0.0, highest = 0.0;
#pragma omp simd reduction(min : lowest) reduction(max : highest)
    for (std::size_t k = first; k < last; ++k) {
      const double r = x[k] + scale * normals[k];
      lowest = std::min(lowest, r);
      highest = std::max(highest, r);
      x[k] = r;
    }
    wrap_block_if_outside(x, image, first, last, lowest, highest, L);
  }
}

}  // namespace

double Driving::free_flight(ParticleState& state, double h, RandomStream& velocity_noise,
                            RandomStream& position_noise) {
  if (h != m_prepared_h) settle_positions(state, position_noise);  // the pending noise is that of the old h
  prepare(h);
  const auto d = static_cast<std::size_t>(m_dimension);
  const double L = state.box;
  const bool positions = m_positions != PositionStreaming::off;
  const bool exact = m_positions == PositionStreaming::exact;  // N2 drawn each step
  double injected = 0.0;
  for (std::size_t s = 0; s < m_coefficients.size(); ++s) {
    const Coefficients& c = m_coefficients[s];
    const std::size_t begin = state.species_begin[s] * d, end = state.species_begin[s + 1] * d;
    const std::size_t count = end - begin;
    double* v = state.velocity.data();
    double* x = state.position.data();
    std::int32_t* image = state.image.data();
    double e_before = 0.0, e_after = 0.0;
    // The drag acts along x (axis 0) only: f = F_x,i / m_i for component k = i·d.
    auto force = [&](std::size_t k) { return m_drag && k % d == 0 ? m_force_x[k / d] : 0.0; };
    if (c.coupled) {
      m_normals.resize(exact ? 2 * count : count);
      velocity_noise.fill_normals({m_normals.data(), count});
      if (exact) position_noise.fill_normals({m_normals.data() + count, count});
      if (!m_weight.empty()) {  // before the step, which overwrites the normals
        double* q = m_weight.data() + begin;
        const double* n1 = m_normals.data();
        if (exact && c.u2 != 0.0) {
          const double* n2 = m_normals.data() + count;
          for (std::size_t k = 0; k < count; ++k) q[k] += c.u1 * n1[k] + c.u2 * n2[k];
        } else {
          for (std::size_t k = 0; k < count; ++k) q[k] += c.u1 * n1[k];
        }
      }
    }
    if (c.coupled && !m_drag) {
      // The common case: the vectorised step.
      double* n1 = m_normals.data();
      const double de = exact       ? ornstein_uhlenbeck_step(x + begin, v + begin, image + begin, n1, count, c.decay,
                                                              c.drift, c.sv, c.cx, c.sx, L)
                        : positions ? ornstein_uhlenbeck_step_without_position_noise<true>(
                                          x + begin, v + begin, n1, count, c.decay, c.drift, c.sv, c.cx)
                                    : ornstein_uhlenbeck_step_without_position_noise<false>(
                                          nullptr, v + begin, n1, count, c.decay, c.drift, c.sv, c.cx);
      injected += 0.5 * m_species[s].mass * de;
      continue;
    } else if (c.coupled) {
      for (std::size_t k = begin; k < end; ++k) {
        const double f = force(k);
        const double n1 = m_normals[k - begin];  // then m_normals[count + k - begin]: component k's N2
        const double v0 = v[k];
        double mean_v, dx;
        if (c.a == 0.0) {
          mean_v = v0 + f * h;
          dx = v0 * h + 0.5 * f * h * h;
        } else {
          const double v_inf = f / c.a;
          mean_v = v_inf + (v0 - v_inf) * c.decay;
          dx = v_inf * h + (v0 - v_inf) * c.drift;
        }
        const double v1 = mean_v + c.sv * n1;
        v[k] = v1;
        e_before += v0 * v0, e_after += v1 * v1;
        if (positions) {
          x[k] += dx + c.cx * n1 + (exact ? c.sx * m_normals[count + k - begin] : 0.0);
          wrap(x[k], image[k], L);
        }
      }
    } else {
      for (std::size_t k = begin; k < end; ++k) {
        const double f = force(k);
        const double v0 = v[k];
        v[k] = v0 + f * h;
        e_before += v0 * v0, e_after += v[k] * v[k];
        if (positions) {
          x[k] += v0 * h + 0.5 * f * h * h;
          wrap(x[k], image[k], L);
        }
      }
    }
    injected += 0.5 * m_species[s].mass * (e_after - e_before);
  }
  if (m_positions == PositionStreaming::bridged) ++m_pending_steps;
  return injected;
}

void Driving::settle_positions(ParticleState& state, RandomStream& position_noise) {
  if (m_positions != PositionStreaming::bridged || m_pending_steps == 0) return;
  const double root_n = std::sqrt(static_cast<double>(m_pending_steps));
  m_pending_steps = 0;
  const auto d = static_cast<std::size_t>(m_dimension);
  const double L = state.box;
  for (std::size_t s = 0; s < m_coefficients.size(); ++s) {
    const Coefficients& c = m_coefficients[s];
    if (!c.coupled) continue;  // uncoupled particles fly exactly, wrapped every step
    const std::size_t begin = state.species_begin[s] * d, count = state.species_begin[s + 1] * d - begin;
    double* x = state.position.data() + begin;
    std::int32_t* image = state.image.data() + begin;
    if (c.sx == 0.0) {  // no noise to add (ξ0 = 0): the mean path, wrapped
      for (std::size_t k = 0; k < count; ++k)
        if (x[k] >= L || x[k] < 0.0) wrap(x[k], image[k], L);
      continue;
    }
    m_normals.resize(count);
    position_noise.fill_normals({m_normals.data(), count});
    shift_and_wrap(x, image, m_normals.data(), count, root_n * c.sx, L);
    if (const double u2 = root_n * c.u2; !m_weight.empty() && u2 != 0.0)
      for (std::size_t k = 0; k < count; ++k) m_weight[begin + k] += u2 * m_normals[k];
  }
}

double Driving::kick(std::span<double> v, std::size_t i, std::size_t species, double mass, double h,
                     RandomStream& noise) {
  prepare(h);
  const Coefficients& c = m_coefficients[species];
  double before = 0, after = 0;
  for (std::size_t a = 0; a < v.size(); ++a) {
    const double f = a == 0 && m_drag ? m_force_x[i] : 0.0;
    before += v[a] * v[a];
    if (!c.coupled) {
      v[a] += f * h;
    } else {
      const double n1 = noise.normal();
      if (c.a == 0.0) {
        v[a] += f * h + c.sv * n1;
      } else {
        const double v_inf = f / c.a;
        v[a] = v_inf + (v[a] - v_inf) * c.decay + c.sv * n1;
      }
      if (!m_weight.empty()) m_weight[i * v.size() + a] += c.u1 * n1;
    }
    after += v[a] * v[a];
  }
  return 0.5 * mass * (after - before);
}

bool Driving::idle() const {
  if (m_drag) return false;
  if (m_spec.kind == ThermostatKind::none) return true;
  for (const auto& s : m_species)
    if (s.coupled) return false;
  return true;
}

double Driving::remove_com_velocity(ParticleState& state) const {
  if (!m_spec.remove_com_velocity) return 0.0;
  const auto d = static_cast<std::size_t>(m_dimension);
  // Per species (one mass each) the velocity sums in twelve fixed partial sums, component k in
  // sum k mod 12 (a multiple of d = 2 and 3, so sum j holds axis j mod d): a loop that vectorises
  // with the same numbers at every width. The energy removed is exactly ½ M u², u = P/M, so
  // that no pass computes energies (this ran every step and was half of a temperature-only run).
  constexpr std::size_t width = 12;
  double momentum[3] = {0, 0, 0};
  double total_mass = 0.0;
  double* v = state.velocity.data();
  for (std::size_t s = 0; s < m_species.size(); ++s) {
    if (m_species[s].test_particles) continue;  // their momentum is not the gas's (nor conserved)
    const std::size_t begin = state.species_begin[s] * d, end = state.species_begin[s + 1] * d;
    double part[width] = {};
    std::size_t k = begin;
    for (; k + width <= end; k += width)
      for (std::size_t j = 0; j < width; ++j) part[j] += v[k + j];
    for (std::size_t j = 0; k + j < end; ++j) part[j] += v[k + j];
    const double m = m_species[s].mass;
    for (std::size_t j = 0; j < width; ++j) momentum[j % d] += m * part[j];  // begin is a multiple of d
    total_mass += m * static_cast<double>(state.species_begin[s + 1] - state.species_begin[s]);
  }
  double u[width], u2 = 0.0;
  for (std::size_t j = 0; j < width; ++j) u[j] = momentum[j % d] / total_mass;
  for (std::size_t a = 0; a < d; ++a) u2 += u[a] * u[a];
  for (std::size_t s = 0; s < m_species.size(); ++s) {
    if (m_species[s].test_particles) continue;
    const std::size_t end = state.species_begin[s + 1] * d;
    std::size_t k = state.species_begin[s] * d;  // a multiple of d: u[j] is axis j mod d
    for (; k + width <= end; k += width)
      for (std::size_t j = 0; j < width; ++j) v[k + j] -= u[j];
    for (std::size_t j = 0; k + j < end; ++j) v[k + j] -= u[j];
  }
  return -0.5 * total_mass * u2;
}

void Driving::drag_on(std::span<const std::size_t> tagged, std::span<const std::int8_t> sign, double amplitude) {
  std::fill(m_force_x.begin(), m_force_x.end(), 0.0);
  for (std::size_t k = 0; k < tagged.size(); ++k) m_force_x[tagged[k]] = sign[k] * amplitude / m_mass[tagged[k]];
  m_drag = true;
}

void Driving::accumulate_malliavin_weights() {
  m_weight.assign(m_mass.size() * static_cast<std::size_t>(m_dimension), 0.0);
}

void Driving::drag_off() {
  std::fill(m_force_x.begin(), m_force_x.end(), 0.0);
  m_drag = false;
}

}  // namespace granfd
