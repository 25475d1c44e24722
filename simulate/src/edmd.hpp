#pragma once
// Event-driven molecular dynamics of inelastic hard disks (d = 2) in a periodic square box.
// Exact free flight between events; events are pair collisions (the shared collision rule),
// cell crossings and thermostat kicks.
//
// Calendar: every particle keeps only its earliest predicted pair collision (with a named
// partner) and its next cell crossing, and a tournament tree over the particles gives the
// earliest event of all (EventTree). After a particle's velocity changes its event is predicted afresh
// over the 3 × 3 cells around it; an event whose partner has changed velocity since the
// prediction (per-particle velocity-change counters) is stale when it comes up, and its owner is
// simply predicted again. Every pair is still found in time: when i is predicted, its stored time
// is at most its time to meet any neighbour j, and that stays true until i is predicted again.
// Thermostat kicks are per particle, staggered over the interval dt (disk p at phase
// (p + ½)dt/N, in memory order, re-phased after every sort), so one kick re-predicts one
// particle; their schedule is a cyclic index, not tree entries. An event later than the next
// kick of either particle is not stored: the kick re-predicts.
//
// Memory layout: the particles' hot data (position, velocity, local time, next kick time,
// radius, counter, cell) in one 64-byte record each, the records sorted by cell along a
// Z-order curve every `sort_interval` dt so that a particle's neighbours are near it in memory
// (the N = 10⁵, 10⁶ cases); particle identities (the output order) are kept in a separate map.
// Cells are about one particle wide (at most three smallest diameters), each a member list of
// half a cache line (CellGrid, cell_grid.hpp). After a crossing only the three cells that entered
// the neighbourhood are scanned.
//
// Numerical guards: a pair found overlapping and approaching collides at once (never a negative
// time, never a missed collision); an overlap check of all pairs every `check_interval`, and of the
// colliding pair's neighbourhood after every collision in debug builds; inelastic collapse (a
// particle colliding faster than max_collision_rate) stops the run with a StateError naming the
// particles and the time, unless the TC model is on (α = 1 for a particle within t_c of its last
// collision; Luding & McNamara, Gran. Matter 1, 113 (1998)). Times are kept relative to a recent
// origin, rebased now and then, so positions and times keep full precision over long runs.
#include <cstdint>
#include <span>
#include <vector>

#include "cell_grid.hpp"
#include "disk.hpp"
#include "event_tree.hpp"
#include "granfd/simulate/integrator.hpp"
#include "granfd/simulate/random.hpp"

namespace granfd {

class Edmd final : public Integrator {
 public:
  Edmd(const Scene& scene, ParticleState state, std::uint64_t realization);
  void advance(std::int64_t steps) override;
  void velocities_changed() override;
  [[nodiscard]] std::string describe() const override;

  /// The first overlapping pair (i, j) (particle identities) with |r_ij| < σ_ij (1 − tolerance),
  /// or (N, N).
  [[nodiscard]] std::pair<std::size_t, std::size_t> find_overlap(double tolerance) const;
  /// Events executed: collisions, crossings, kicks and re-predictions of stale events.
  [[nodiscard]] std::uint64_t events() const { return m_events; }
  [[nodiscard]] std::uint64_t kicks() const { return m_kicks; }
  [[nodiscard]] std::uint64_t stale_events() const { return m_stale; }
  /// How many disks a cell's member list has room for now (it doubles when a cell fills).
  [[nodiscard]] std::size_t cell_room() const { return m_cells.room(); }
  /// Times the pairs without AVX2 even where the processor has it (for the test that the two
  /// paths give the same trajectory).
  void use_portable_path_only() { m_portable_only = true; }

 private:
  struct Bookkeeping {  // per disk, in the disks' order too: what collisions, kicks and crossings
                        // touch besides the record (in identity order each was a cache miss at N = 10⁵)
    double mass;
    double kick_interval;   // time since its last kick, at its next
    double last_collision;  // relative to the origin (−∞: none)
    double mark;            // time of the collapse mark
    std::int32_t image[2];  // periodic walls crossed (the state's image adds the output fold)
    std::uint32_t recent;   // collisions since the mark
    std::uint32_t species;
  };
  static constexpr std::uint32_t nobody = UINT32_MAX;
  struct Predicted {  // a particle's earliest pair event and its next cell crossing
    double pair_time = INFINITY;  // ∞: none before the next kick
    double cross_time = INFINITY;
    std::uint32_t partner = nobody;
    std::uint32_t partner_count = 0;
    std::int8_t cross_axis = 0;  // the wall crossed: axis and direction (±1)
    std::int8_t cross_step = 1;
  };
  void build_cells();
  void insert(std::size_t p);  // into its cell (d.cx, d.cy)
  void remove(std::size_t p);
  static void move_to(Disk& d, double t);  // advance a disk's position to time t
  /// Predicts disk p's events afresh from now, over the 3 × 3 cells around it.
  void predict(std::size_t p);
  /// After p crossed into a new cell along `axis` in direction `step` (±1): scans only the three
  /// cells that entered its neighbourhood; its stored pair event stays (its velocity is unchanged).
  void predict_after_crossing(std::size_t p, int axis, int step);
  /// The earliest collision of p with the disks of the given cells (rows × columns), merged
  /// into m_predicted[p].
  void scan(std::size_t p, const std::uint32_t* rows, std::size_t n_rows, const std::uint32_t* columns,
            std::size_t n_columns);
  void next_crossing(std::size_t p);
  [[nodiscard]] double event_time(std::size_t p) const;  // the earlier of the two, ∞ past the kick
  void schedule(std::size_t p) { m_tree.set(p, event_time(p)); }
  void rebuild();          // predict every disk afresh
  void load_velocities();  // the state's velocities into the disks
  void sort_by_cell();
  void schedule_kicks();  // the next kick of every disk, in memory order from now
  void execute_collision(std::size_t p, std::size_t q);
  void execute_crossing(std::size_t p);
  void execute_kick();
  void check_collapse(std::size_t p, std::size_t q, double now);
  void check_overlaps_near(std::size_t p) const;
  void synchronise(double t);
  void rebase();
  /// visit(q, r_x, r_y) for every disk q ≠ p in the 3 × 3 cells around p, with r = r_q(now) − (x, y)
  /// by the nearest image.
  template <class F>
  void for_each_neighbour(std::size_t p, double x, double y, F&& visit) const;

  double m_dt;
  double m_now = 0.0;     // time since the origin
  double m_origin = 0.0;  // absolute time of the origin
  std::vector<Disk> m_disk;              // in cell order
  std::vector<std::uint32_t> m_id;       // particle identity of disk p
  std::vector<std::uint32_t> m_slot;     // disk of particle id
  std::vector<Bookkeeping> m_book;       // per disk
  std::vector<Predicted> m_predicted;    // per disk
  EventTree m_tree;                      // per disk
  CellGrid m_cells;
  std::vector<std::uint32_t> m_candidates;  // scratch of scan(): the members of 3 × 3 cells
  // Species
  std::size_t m_n_species = 1;
  std::vector<double> m_radius;  // σ_s / 2
  std::vector<double> m_alpha;   // [S][S]
  // Kicks: disks in memory order, each at its kick_time
  std::size_t m_next_kick = 0;          // disk of the next kick
  bool m_driven = true;
  // Guards
  double m_tc;
  double m_max_rate;
  double m_check_interval;
  double m_since_check = 0.0;
  double m_since_com = 0.0;
  double m_since_sort = 0.0;
  std::string m_initial_file;            // the scene's initial_state, for messages
  RandomStream m_noise;
  std::uint64_t m_events = 0, m_kicks = 0, m_stale = 0;
  bool m_portable_only = false;
  bool m_has_avx2 = false;
};

}  // namespace granfd
