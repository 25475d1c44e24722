#pragma once
// Direct Simulation Monte Carlo of the Enskog–Boltzmann equation (Bird 1994), no-time-counter
// scheme per species pair: each step, in each cell of volume V_c, for each pair (r, s),
//   candidates = N_r N_s (or N_r(N_r − 1)/2) · β_d σ_rs^{d−1} g_max dt / V_c   (β_2 = 2, β_3 = π),
// rounded at random in homogeneous DSMC (so that a lone particle's candidates are memoryless),
// fractional parts carried to the next step in cells; a candidate (i, j) drawn uniformly collides with
// probability |v_ij| / g_max, with σ̂ drawn from the kernel Θ(σ̂·v_ij)(σ̂·v_ij). g_max, the
// majorant, adapts to the largest relative speed seen among at least 1000 candidates of the
// pair; candidates above it are counted
// (EngineCounters::majorant_exceeded) and reported.
//   homogeneous: one cell, the whole box (any pair may collide); positions are streamed
//                passively for MSD and staggered observables, by the bridge (driving.hpp:
//                exact at each settle_positions()), and not at all when the scene's
//                measurements need none (positions_needed, scene.hpp).
//   cells:       a periodic grid of cells no larger than the mean free path; collisions within
//                each cell. Each particle's last collision partner is kept, and collisions of
//                two particles that last collided with each other are counted
//                (EngineCounters::repeated_collisions): in cells of about one particle such a
//                pair stays in its cell, correlated (after an inelastic collision their relative
//                velocity is small), and collides again, which dissipates less than a collision
//                with an uncorrelated partner. With avoid_repeat_collisions a candidate pair of
//                such partners is replaced by the next pair of its cell (another partner for the
//                second particle in the cell's list) when the cell has one.
// Test particles (scene.hpp) are drawn as partners like any other, at the density of the
// species they meet, but a collision of a test particle changes its velocity alone, and two test
// particles never collide: the energy a test particle gains or loses is counted as dissipated, so
// that the energy balance stays exact.
#include <cstdint>
#include <vector>

#include "granfd/simulate/integrator.hpp"
#include "granfd/simulate/random.hpp"

namespace granfd {

class Dsmc final : public Integrator {
 public:
  Dsmc(const Scene& scene, ParticleState state, std::uint64_t realization, bool cells);
  void advance(std::int64_t steps) override;
  void settle_positions() override;
  [[nodiscard]] std::string describe() const override;
  /// The collision phase of one step alone (benchmarks).
  void collision_phase();

 private:
  void sort_into_cells();
  void collide_in_cell(std::size_t slot);  // the cell m_busy[slot]
  // Which of a colliding pair changes velocity: both, or the test particle alone (of species r or s).
  enum class Felt : std::uint8_t { by_both, by_r_only, by_s_only };
  // The particles of species r and s in one cell (r = s: same_species), pair index p.
  struct SpeciesPair {
    const std::uint32_t* list_r;
    const std::uint32_t* list_s;
    std::size_t n_r, n_s;
    bool same_species;
    std::size_t index;
    double mass_r, mass_s;
    Felt felt;
  };
  // The NTC acceptance and the collisions of `candidates` pairs drawn from `pair`, in dimension D
  // (a template, so that the loops over components unroll).
  template <std::size_t D>
  void collide_candidates(const SpeciesPair& pair, std::uint64_t candidates);
  void adapt_majorants();

  double m_dt;
  std::size_t m_species;
  std::size_t m_pairs;
  std::vector<double> m_species_mass;   // per species (every particle of a species has its mass)
  std::vector<double> m_alpha;          // per pair
  std::vector<double> m_cross_section;  // β_d σ_rs^{d−1}, per pair (0 between test particles)
  std::vector<Felt> m_felt;             // per pair
  std::vector<double> m_g_max;          // per pair
  std::vector<double> m_g_seen;         // largest g among candidates since the last adaptation
  std::vector<std::uint64_t> m_seen_count;  // candidates since the last adaptation
  std::vector<double> m_remainder;          // per cell and pair (cells: the carried fractional candidates)
  bool m_cells;
  std::size_t m_cells_per_axis = 1;
  std::size_t m_n_cells = 1;
  double m_cell_side;
  double m_cell_volume;
  double m_mean_free_path;
  std::vector<std::uint32_t> m_busy;    // the cells holding two or more particles, in order: [0, m_busy_count)
  std::size_t m_busy_count = 0;
  std::vector<std::uint32_t> m_order;   // the particles by (cell, species), each group in index order
  std::vector<std::uint32_t> m_start;   // [cell · S + s] → first index into m_order; size cells·S + 1
  std::vector<std::uint32_t> m_key_of;  // scratch: cell · S + species of each particle
  RandomStream m_noise;           // the thermostat's velocity noise
  RandomStream m_position_noise;  // the free flight's position noise (N2)
  RandomStream m_random;
  std::vector<std::uint64_t> m_bits;  // scratch: the draws of one (cell, pair) batch of candidates
  bool m_avoid_repeats = false;
  std::vector<std::uint32_t> m_last_partner;  // cells: each particle's last collision partner (or itself)
  std::int64_t m_steps_since_adaptation = 0;
};

}  // namespace granfd
