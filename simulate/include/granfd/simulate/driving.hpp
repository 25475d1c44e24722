#pragma once
// Free flight under the driving between collisions, integrated exactly over a time step h for
// every particle (Ornstein–Uhlenbeck process of (x, v) jointly; Gillespie, Am. J. Phys. 64, 225
// (1996)). Per axis, with a = ζ/m (white noise) or γ/m (heat bath), noise intensity q
// (white noise: q = ξ0²; heat bath: q = 2γT_b/m²), stationary variance s² = q/(2a), and a
// constant force per unit mass f (the drag):
//   v' = v∞ + (v − v∞) e^{−ah} + ξ_v,          v∞ = f/a
//   x' = x + v∞ h + (v − v∞)(1 − e^{−ah})/a + ξ_x
//   ⟨ξ_v²⟩ = s²(1 − e^{−2ah}),  ⟨ξ_x²⟩ = (s²/a²)(2ah − 3 + 4e^{−ah} − e^{−2ah}),  ⟨ξ_x ξ_v⟩ = (s²/a)(1 − e^{−ah})²
// and the a → 0 limits (pure random kicks: ⟨ξ_v²⟩ = qh, ⟨ξ_x²⟩ = qh³/3, ⟨ξ_xξ_v⟩ = qh²/2).
// Uncoupled particles (the thermometer) fly ballistically, with the drag if they are tagged.
// ξ_v = sv N1 and ξ_x = cx N1 + sx N2: N1 comes from the velocity-noise stream and N2 from the
// position-noise stream, so that the velocities a run produces do not depend on whether its
// positions are streamed (PositionStreaming).
//
// The bridge (PositionStreaming::bridged): given the velocities at both ends of a step, the
// position increment is Gaussian, its mean v·drift + cx N1 (N1 fixed by the end velocity) and
// sx N2 its independent rest. The rests of the steps between two reads of the positions add up
// to one Gaussian of variance n sx² (n steps of one h), so each step moves x by the mean alone
// and settle_positions() adds √n sx Z, Z one normal per component: the positions and velocities
// at every settle have exactly the joint law of the step-by-step process, for one normal per
// component and step instead of two (positions between settles are the mean path: nothing may
// read them there). The Malliavin weight's share u2 N2 of each step is the same N2 scaled, so it
// gets √n u2 Z at the settle.
//
// Malliavin weights (accumulate_malliavin_weights): a constant force F_i,a on particle i along axis
// a would shift the step's Gaussian mean by b = ∂(v', x')/∂F = (drift/m, (h − drift)/(m a))
// ((h/m, h²/(2m)) for a = 0; EDMD's kick: the velocity alone), so the step's log-likelihood
// changes by ∂ ln P/∂F = bᵀ Σ⁻¹ ξ = u1 N1 + u2 N2 with (u1, u2) = L⁻¹ b, L the Cholesky factor
// above. Summed over the steps, Q_i,a(t) gives the response of any observable A to that force
// from the unperturbed run alone: ∂⟨A(t)⟩/∂F = ⟨A(t) [Q(t) − Q(t0)]⟩ for a force switched on at t0
// (Warren & Allen, PRL 109, 250601 (2012)). Collisions add nothing: their law depends on the state
// only. White noise with ζ = 0 gives u1 N1 = ΔW/(m ξ0²) and u2 = 0.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "granfd/simulate/particle_state.hpp"
#include "granfd/simulate/random.hpp"
#include "granfd/simulate/scene.hpp"

namespace granfd {

class Driving {
 public:
  Driving(const Scene& scene, const ParticleState& state);

  /// Advances every particle over h; returns the kinetic energy the driving added (may be < 0).
  /// N1 (the velocity's noise) from velocity_noise, N2 from position_noise (not drawn from when
  /// positions are not streamed).
  double free_flight(ParticleState& state, double h, RandomStream& velocity_noise, RandomStream& position_noise);
  /// How free_flight advances the positions; the velocities are the same in every mode.
  enum class PositionStreaming {
    exact,    ///< the exact joint step every step (the default): positions right at every step (DSMC cells)
    bridged,  ///< the mean path each step, the noise at settle_positions() (homogeneous DSMC)
    off,      ///< not at all: positions and images keep their initial values (nothing reads them)
  };
  void stream_positions(PositionStreaming mode) { m_positions = mode; }
  [[nodiscard]] PositionStreaming position_streaming() const { return m_positions; }
  /// Bridged streaming: adds the position noise of the steps since the last settle (one normal
  /// per coupled component, from position_noise), so that the positions are exact again. A no-op
  /// when nothing is pending; free_flight settles itself before a step of another h.
  void settle_positions(ParticleState& state, RandomStream& position_noise);
  /// Event-driven MD: the driving of particle i (of the given species and mass, velocity v) over
  /// the interval h as one impulsive kick at its end, v' = v∞ + (v − v∞) e^{−ah} + ξ_v (the exact
  /// velocity marginal of the process above; positions fly ballistically between kicks). The
  /// engine passes the velocity it keeps itself, so that a kick touches no per-particle array in
  /// identity order (cache misses at N = 10⁵, 10⁶). Returns the kinetic energy added.
  double kick(std::span<double> v, std::size_t i, std::size_t species, double mass, double h, RandomStream& noise);
  /// True when no species is driven and no drag acts: kicks would change nothing.
  [[nodiscard]] bool idle() const;
  /// Removes the centre-of-mass velocity if the scene asks for it; returns the energy removed.
  double remove_com_velocity(ParticleState& state) const;

  /// Switches the drag on: force γ_i ξ e_x on each tagged particle.
  void drag_on(std::span<const std::size_t> tagged, std::span<const std::int8_t> sign, double amplitude);
  void drag_off();

  /// From now on, accumulate every coupled particle's Malliavin weights Q_i,a (above) into
  /// malliavin_weights(), [N][d] in identity order, starting from 0; uncoupled particles keep 0.
  void accumulate_malliavin_weights();
  [[nodiscard]] std::span<const double> malliavin_weights() const { return m_weight; }

 private:
  struct Coefficients {  // per species, for the current h
    bool coupled = false;
    double a = 0.0, decay = 1.0, drift = 0.0;  // a, e^{−ah}, (1 − e^{−ah})/a
    double sv = 0.0, cx = 0.0, sx = 0.0;       // Cholesky of the noise: ξ_v = sv N1, ξ_x = cx N1 + sx N2
    double u1 = 0.0, u2 = 0.0;  // Malliavin weight of the step per unit force: u1 N1 + u2 N2 (a kick: u1 N1)
  };
  void prepare(double h);

  ThermostatSpec m_spec;
  int m_dimension;
  std::vector<SpeciesSpec> m_species;
  std::vector<Coefficients> m_coefficients;
  double m_prepared_h = -1.0;
  std::vector<double> m_mass;     ///< m_i
  std::vector<double> m_force_x;  ///< f_i = F_x,i / m_i, per particle (0 when not dragged)
  bool m_drag = false;
  PositionStreaming m_positions = PositionStreaming::exact;
  std::int64_t m_pending_steps = 0;  ///< bridged: steps of m_prepared_h since the last settle
  std::vector<double> m_normals;  ///< scratch: the normals of one species block, drawn in a batch
  std::vector<double> m_weight;   ///< Q_i,a, [N][d]; empty when not accumulated
};

}  // namespace granfd
