#pragma once
// Event-driven molecular dynamics of inelastic hard disks (d = 2) in a periodic square box.
// Exact free flight between events; events are pair collisions (the shared collision rule),
// cell crossings and thermostat kicks. Predict / execute as in DynamO (getEvent / runEvent):
// after a particle's velocity changes, its events are predicted afresh and pushed on a binary
// heap; stale ones are recognised by per-particle event counters when popped (lazy
// invalidation), so an event costs O(log heap). Thermostat kicks are per particle, staggered over
// the interval dt (particle i at phase (i + ½)dt/N), so one kick re-predicts one particle; their
// schedule is a cyclic index, not heap entries.
// Numerical guards: a pair found overlapping and approaching collides at once (never a negative
// time, never a missed collision); an overlap check of all pairs every `check_interval`;
// inelastic collapse (a particle colliding faster than max_collision_rate) stops the run with a
// StateError naming the particles and the time, unless the TC model is on (α = 1 for a particle
// within t_c of its last collision; Luding & McNamara, Gran. Matter 1, 113 (1998)).
// Times are kept relative to a recent origin, rebased now and then, so positions and times keep
// full precision over very long runs.
#include <cstdint>
#include <vector>

#include "granfd/simulate/integrator.hpp"
#include "granfd/simulate/random.hpp"

namespace granfd {

class Edmd final : public Integrator {
 public:
  Edmd(const Scene& scene, ParticleState state, std::uint64_t realization);
  void advance(std::int64_t steps) override;
  void velocities_changed() override;
  [[nodiscard]] std::string describe() const override;

  /// The first overlapping pair (i, j) with |r_ij| < σ_ij (1 − tolerance), or (N, N).
  [[nodiscard]] std::pair<std::size_t, std::size_t> find_overlap(double tolerance) const;
  [[nodiscard]] std::uint64_t events() const { return m_events; }
  [[nodiscard]] std::uint64_t kicks() const { return m_kicks; }

 private:
  struct Event {
    double time;
    std::uint32_t i, j;  // j = crossing for a cell crossing
    std::uint32_t count_i, count_j;
    bool operator>(const Event& o) const { return time > o.time; }
  };
  static constexpr std::uint32_t crossing = UINT32_MAX;

  void build_cells();
  void insert(std::size_t i, std::size_t cell);
  void remove(std::size_t i);
  void move_to(std::size_t i, double t);  // advance particle i's position to time t
  void predict(std::size_t i);            // all events of particle i from now
  void push(const Event& e);
  void rebuild();  // forget all events, predict everything
  void execute_collision(const Event& e);
  void execute_crossing(const Event& e);
  void execute_kick();
  void synchronise(double t);
  void rebase();
  [[nodiscard]] double sigma(std::size_t i, std::size_t j) const;
  [[nodiscard]] double next_kick_of(std::size_t i) const;
  /// visit(j, r_x, r_y) for every j ≠ i in the 3 × 3 cells around i, with r = r_j(now) − (xi, yi)
  /// by the nearest image.
  template <class F>
  void for_each_neighbour(std::size_t i, double xi, double yi,
                          F&& visit) const;  ///< time of particle i's next thermostat kick

  double m_dt;
  double m_now = 0.0;                // time since the origin
  double m_origin = 0.0;             // absolute time of the origin
  std::vector<double> m_local_time;  // t_i: the time at which position i is current
  std::vector<std::uint32_t> m_count;
  std::vector<Event> m_heap;
  // Cells
  std::size_t m_cells_per_axis = 1;
  double m_cell_side = 0.0;
  std::vector<std::int64_t> m_head, m_next, m_prev;  // doubly linked lists per cell
  std::vector<std::size_t> m_cell;
  std::vector<std::uint32_t> m_neighbours;  // 9 cells around each cell
  // Species
  std::vector<double> m_diameter;  // σ_s
  std::vector<std::vector<double>> m_alpha;
  // Kicks
  std::size_t m_next_kick = 0;  // particle of the next kick
  double m_next_kick_time = 0.0;
  bool m_driven = true;
  // Guards
  double m_tc;
  double m_max_rate;
  double m_check_interval;
  double m_since_check = 0.0;
  double m_since_com = 0.0;
  std::vector<double> m_last_collision;  // absolute-relative time of the last collision (−inf: none)
  std::vector<std::uint32_t> m_recent;   // collisions since the mark
  std::vector<double> m_mark;            // time of the mark
  std::string m_initial_file;            // the scene's initial_state, for messages
  RandomStream m_noise;
  std::uint64_t m_events = 0, m_kicks = 0;
};

/// Random non-overlapping positions (random sequential addition; a hexagonal lattice with random
/// order when that jams), for φ ≤ 0.5.
void place_without_overlap(ParticleState& state, const std::vector<double>& diameter_of_species, RandomStream& rng);

}  // namespace granfd
