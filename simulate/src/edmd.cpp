#include "edmd.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <numbers>
#include <sstream>

#include "granfd/core/contact_value.hpp"
#include "granfd/core/error.hpp"
#include "granfd/simulate/collision.hpp"
#include "cpu_features.hpp"
#include "granfd/simulate/driving.hpp"
#include "pair_timing.hpp"


namespace granfd {

namespace {
constexpr std::uint32_t collapse_window = 64;  // collisions per particle between rate checks
constexpr double rebase_after = 1e3;           // rebase the time origin after this many dt
constexpr double sort_interval = 10.0;         // re-sort the disks by cell after this many dt
}  // namespace

Edmd::Edmd(const Scene& scene, ParticleState state, std::uint64_t realization)
    : Integrator(std::move(state), nullptr),
      m_dt(scene.dt),
      m_tc(scene.edmd.tc),
      m_check_interval(scene.edmd.check_interval),
      m_noise(scene.seed, StreamPurpose::thermostat, realization) {
  if (m_state.dimension != 2) throw InputError("edmd: dimension must be 2");
  m_has_avx2 = cpu::supports_avx2();
  if (scene.species.size() > UINT16_MAX) throw InputError("edmd: more than 65535 species");
  m_driving = std::make_unique<Driving>(scene, m_state);
  std::vector<double> diameter;
  for (const auto& sp : scene.species) diameter.push_back(sp.diameter), m_radius.push_back(0.5 * sp.diameter);
  const std::size_t N = m_state.n, S = scene.species.size();
  m_n_species = S;
  m_alpha.resize(S * S);
  for (std::size_t r = 0; r < S; ++r)
    for (std::size_t s = 0; s < S; ++s) m_alpha[r * S + s] = scene.alpha[r][s];
  m_initial_file = scene.initial_state.string();
  std::fill(m_state.image.begin(), m_state.image.end(), 0);
  m_counters.collisions.assign(S * (S + 1) / 2, 0);
  // The automatic collapse bound: 10⁶ times the Enskog collision frequency at the initial
  // temperature (2nσχ√(πT/m) with the Henderson contact value).
  double m_mean = 0, sigma_mean = 0;
  for (std::size_t i = 0; i < N; ++i)
    m_mean += m_state.mass[i], sigma_mean += diameter[static_cast<std::size_t>(m_state.species[i])];
  m_mean /= static_cast<double>(N), sigma_mean /= static_cast<double>(N);
  const double phi = scene.packing_fraction(), n = scene.number_density();
  const double chi = henderson_contact_value(phi);
  const double enskog = 2.0 * n * sigma_mean * chi * std::sqrt(std::numbers::pi * scene.initial_temperature / m_mean);
  m_max_rate = scene.edmd.max_collision_rate > 0 ? scene.edmd.max_collision_rate : 1e6 * enskog;
  // The drag acts through the kicks too: a scene with a drag kicks even without a thermostat.
  m_driven = !m_driving->idle() || scene.drag.enabled;
  m_next_kick = 0;

  m_disk.resize(N);
  m_book.resize(N);
  m_id.resize(N);
  m_slot.resize(N);
  for (std::size_t i = 0; i < N; ++i) {
    Disk& d = m_disk[i];
    d.x = m_state.position[2 * i], d.y = m_state.position[2 * i + 1];
    d.vx = m_state.velocity[2 * i], d.vy = m_state.velocity[2 * i + 1];
    d.t = 0.0;
    d.kick_time = INFINITY;  // schedule_kicks, once sorted
    d.radius = m_radius[static_cast<std::size_t>(m_state.species[i])];
    d.count = 0;
    m_book[i] = Bookkeeping{.mass = m_state.mass[i],
                            .kick_interval = 0.0,
                            .last_collision = -INFINITY,
                            .mark = 0.0,
                            .image = {0, 0},
                            .recent = 0,
                            .species = static_cast<std::uint32_t>(m_state.species[i])};
    m_id[i] = m_slot[i] = static_cast<std::uint32_t>(i);
  }
  m_predicted.assign(N, Predicted{});
  m_tree.reset(N);
  build_cells();
  sort_by_cell();
  schedule_kicks();  // the last "kick" of every particle at t = 0
  const auto overlap = find_overlap(1e-12);
  if (overlap.first < N)
    throw InputError((m_initial_file.empty() ? std::string("edmd") : m_initial_file) + ": particles " +
                     std::to_string(overlap.first) + " and " + std::to_string(overlap.second) +
                     " overlap in the initial state");
  rebuild();
}

void Edmd::build_cells() {
  double largest = 0;
  for (const double r : m_radius) largest = std::max(largest, 2.0 * r);
  // Cells no smaller than a diameter, and about one particle per cell: smaller cells mean more
  // crossing events, larger ones more pairs to predict per event (measured: bench_edmd).
  const double n = static_cast<double>(m_state.n) / (m_state.box * m_state.box);
  double smallest = INFINITY;
  for (const double r : m_radius) smallest = std::min(smallest, 2.0 * r);
  // At most 3 smallest diameters, so that a cell's member list fits one cache line (cell_grid.hpp);
  // the cap and the occupancy were chosen by bench_edmd (docs/performance.md, "EDMD choices").
  const double side = std::max({largest, std::min(1.0 / std::sqrt(n), 3.0 * smallest),
                                m_state.box / static_cast<double>(UINT16_MAX)});
  const auto per_axis = static_cast<std::size_t>(m_state.box / side);
  if (per_axis < 3) throw InputError("edmd: the box side " + number_text(m_state.box) + " is below three diameters");
  m_cells = CellGrid(m_state.box, per_axis, smallest);
  m_candidates.resize(9 * (m_cells.capacity_bound() + 1) + 4);  // + the padding of four (scan)
  for (std::size_t p = 0; p < m_disk.size(); ++p) {
    Disk& d = m_disk[p];
    d.cx = m_cells.cell_of(d.x);
    d.cy = m_cells.cell_of(d.y);
    insert(p);
  }
}

void Edmd::insert(std::size_t p) {
  const Disk& d = m_disk[p];
  if (m_cells.insert(m_cells.index(d.cx, d.cy), static_cast<std::uint32_t>(p))) return;
  if (m_events == 0)
    throw InputError((m_initial_file.empty() ? std::string("edmd") : m_initial_file) + ": more disks in cell (" +
                     std::to_string(d.cx) + ", " + std::to_string(d.cy) +
                     ") than fit without overlaps: the initial state overlaps (particle " + std::to_string(m_id[p]) + ")");
  throw StateError("edmd: cell (" + std::to_string(d.cx) + ", " + std::to_string(d.cy) + ") already holds " +
                   std::to_string(m_cells.capacity_bound()) + " disks, the most it can without overlaps, at t = " +
                   number_text(m_origin + m_now) + " entering particle " + std::to_string(m_id[p]) +
                   " (a missed collision: please report)");
}

void Edmd::remove(std::size_t p) {
  const Disk& d = m_disk[p];
  m_cells.remove(m_cells.index(d.cx, d.cy), static_cast<std::uint32_t>(p));
}

void Edmd::sort_by_cell() {
  // Counting sort of the disks by the Z-order rank of their cell. Stored events name disks, so
  // the caller predicts everything afresh (rebuild).
  const std::size_t N = m_disk.size(), cells = m_cells.size();
  std::vector<std::uint32_t> start(cells + 1, 0);
  auto rank = [&](const Disk& d) { return m_cells.z_rank(m_cells.index(d.cx, d.cy)); };
  for (const Disk& d : m_disk) ++start[rank(d) + 1];
  for (std::size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
  std::vector<std::uint32_t> to(N);  // new place of disk p
  for (std::size_t p = 0; p < N; ++p) to[p] = start[rank(m_disk[p])]++;
  std::vector<Disk> disk(N);
  std::vector<Bookkeeping> book(N);
  for (std::size_t p = 0; p < N; ++p) {
    disk[to[p]] = m_disk[p];
    book[to[p]] = m_book[p];
    m_slot[m_id[p]] = to[p];
  }
  m_disk = std::move(disk);
  m_book = std::move(book);
  for (std::size_t id = 0; id < N; ++id) m_id[m_slot[id]] = static_cast<std::uint32_t>(id);
  // Cell lists in increasing disk order.
  m_cells.clear();
  for (std::size_t p = 0; p < N; ++p) insert(p);
}

void Edmd::schedule_kicks() {
  // Kicks in memory order, disk p at phase (p + ½)dt/N after now, so that consecutive kicks
  // touch neighbouring memory (in identity order each kick was a cache miss at N = 10⁶). The
  // first interval runs from the disk's last kick, between 0 and 2 dt; the driving integrates
  // the kick over exactly that interval. Stored events were pruned at the old kick times: the
  // caller predicts everything afresh.
  if (!m_driven) return;
  const std::size_t N = m_disk.size();
  for (std::size_t p = 0; p < N; ++p) {
    Disk& d = m_disk[p];
    const double last_kick = std::isfinite(d.kick_time) ? d.kick_time - m_book[p].kick_interval : m_now;
    d.kick_time = m_now + (static_cast<double>(p) + 0.5) * m_dt / static_cast<double>(N);
    m_book[p].kick_interval = d.kick_time - last_kick;
  }
  m_next_kick = 0;
}

void Edmd::move_to(Disk& d, double t) {
  const double h = t - d.t;
  d.x += d.vx * h;
  d.y += d.vy * h;
  d.t = t;
}

template <class F>
void Edmd::for_each_neighbour(std::size_t p, double x, double y, F&& visit) const {
  const double L = m_state.box;
  const std::size_t n_c = m_cells.per_axis();
  std::uint32_t rows[3], columns[3];
  m_cells.neighbourhood(m_disk[p].cx, m_disk[p].cy, rows, columns);
  for (std::size_t row : rows)
    for (std::size_t column : columns)
      for (const std::uint32_t q : m_cells.members(row * n_c + column)) {
        if (q == p) continue;
        const Disk& e = m_disk[q];
        const double h = m_now - e.t;
        visit(q, nearest(e.x + e.vx * h - x, L), nearest(e.y + e.vy * h - y, L));
      }
}

void Edmd::scan(std::size_t p, const std::uint32_t* rows, std::size_t n_rows, const std::uint32_t* columns,
                std::size_t n_columns) {
  // Branch-free on purpose: whether a pair approaches is a coin toss, and mispredicted branches
  // (cell occupancies, approach tests, the running minimum) were most of this loop's cost
  // (valgrind --branch-sim: 18 mispredictions per scan before).
  std::uint32_t* candidate = m_candidates.data();
  std::size_t n = 0;
  const std::size_t n_c = m_cells.per_axis(), stride = m_cells.stride();
  for (std::size_t r = 0; r < n_rows; ++r) {
    const std::uint32_t* row = m_cells.list(rows[r] * n_c);
    for (std::size_t c = 0; c < n_columns; ++c) {
      const std::uint32_t* cell = row + columns[c] * stride;
      const std::uint32_t count = cell[0];
      std::memcpy(candidate + n, cell + 1, 4 * sizeof(std::uint32_t));  // most cells hold ≤ 4
      if (count > 4) [[unlikely]]
        std::memcpy(candidate + n + 4, cell + 5, (count - 4) * sizeof(std::uint32_t));
      n += count;
    }
  }
  // Padded with p (which never meets itself) to a multiple of four. (Padding full scans to 12
  // so that the loops run a predictable number of times was slower: docs/performance.md.)
  const std::size_t slots = (n + 3) / 4 * 4;
  const auto self = static_cast<std::uint32_t>(p);
  for (std::size_t k = 0; k < 4; ++k) candidate[n + k] = self;  // four, not up to `slots`: a fixed count is no branch
  const EarliestCollision e =
      m_has_avx2 && !m_portable_only
          ? earliest_collision_avx2(m_disk.data(), p, m_candidates.data(), slots, m_now, m_state.box)
          : earliest_collision_portable(m_disk.data(), p, m_candidates.data(), slots, m_now, m_state.box);
  if (e.time < m_predicted[p].pair_time) {
    const std::uint32_t q = candidate[e.k];
    m_predicted[p].pair_time = e.time;
    m_predicted[p].partner = q;
    m_predicted[p].partner_count = m_disk[q].count;
  }
}

void Edmd::next_crossing(std::size_t p) {
  const Disk& a = m_disk[p];
  const double h = m_now - a.t;
  const double x = a.x + a.vx * h, y = a.y + a.vy * h;
  // The wall ahead on each axis, and the first one reached; without branches, as the signs of
  // the velocity are coin tosses.
  const unsigned right = a.vx > 0, up = a.vy > 0;
  const double wall_x = m_cells.side() * static_cast<double>(a.cx + right);
  const double wall_y = m_cells.side() * static_cast<double>(a.cy + up);
  const double to_wall_x = (wall_x - x) / a.vx, to_wall_y = (wall_y - y) / a.vy;
  const double tx = std::abs(a.vx) > 0 ? to_wall_x : INFINITY;  // not "!= 0": that compiles to a branch
  const double ty = std::abs(a.vy) > 0 ? to_wall_y : INFINITY;
  Predicted& e = m_predicted[p];
  const unsigned along_y = ty < tx;
  e.cross_axis = static_cast<std::int8_t>(along_y);
  // The step's sign by bits: as a select GCC branches on ty < tx, a coin toss.
  const unsigned sign = (up & along_y) | (right & (along_y ^ 1U));
  e.cross_step = static_cast<std::int8_t>(2 * static_cast<int>(sign) - 1);
  e.cross_time = m_now + std::max(0.0, std::min(tx, ty));
}

void Edmd::predict(std::size_t p) {
  std::uint32_t rows[3], columns[3];
  m_cells.neighbourhood(m_disk[p].cx, m_disk[p].cy, rows, columns);
  m_predicted[p] = Predicted{};
  scan(p, rows, 3, columns, 3);
  next_crossing(p);
}

void Edmd::predict_after_crossing(std::size_t p, int axis, int step) {
  const Disk& a = m_disk[p];
  std::uint32_t around_y[3], around_x[3];
  m_cells.neighbourhood(a.cx, a.cy, around_y, around_x);
  if (axis == 0) {
    const std::uint32_t column = m_cells.shifted(a.cx, step);
    scan(p, around_y, 3, &column, 1);
  } else {
    const std::uint32_t row = m_cells.shifted(a.cy, step);
    scan(p, &row, 1, around_x, 3);
  }
  next_crossing(p);
}

double Edmd::event_time(std::size_t p) const {
  const Predicted& e = m_predicted[p];
  const double t = std::min(e.pair_time, e.cross_time);
  // Nothing is stored past the particle's own next kick: the kick re-predicts.
  return t > m_disk[p].kick_time ? INFINITY : t;
}

void Edmd::rebuild() {
  for (std::size_t p = 0; p < m_disk.size(); ++p) {
    predict(p);
    m_tree.set_without_replay(p, event_time(p));
  }
  m_tree.rebuild();
}

void Edmd::check_collapse(std::size_t p, std::size_t q, double now) {
  for (const std::size_t k : {p, q}) {
    Bookkeeping& b = m_book[k];
    if (++b.recent < collapse_window) continue;
    const double span = now - b.mark;
    if (m_tc == 0 && span < static_cast<double>(collapse_window) / m_max_rate) {
      std::ostringstream o;
      o << "edmd: inelastic collapse: particle " << m_id[k] << " (last with " << m_id[k == p ? q : p]
        << ") collided " << collapse_window << " times in " << number_text(span)
        << " time units at t = " << number_text(m_origin + now)
        << "; set [edmd] tc > 0 for the TC model, or raise max_collision_rate";
      throw StateError(o.str());
    }
    b.recent = 0;
    b.mark = now;
  }
}

void Edmd::execute_collision(std::size_t p, std::size_t q) {
  Disk& a = m_disk[p];
  Disk& b = m_disk[q];
  move_to(a, m_now);
  move_to(b, m_now);
  const double L = m_state.box;
  const double rx = nearest(b.x - a.x, L), ry = nearest(b.y - a.y, L);
  const double r = std::sqrt(rx * rx + ry * ry);
  const double n[2] = {rx / r, ry / r};
  Bookkeeping &book_a = m_book[p], &book_b = m_book[q];
  const std::size_t si = book_a.species, sj = book_b.species;
  double alpha = m_alpha[si * m_n_species + sj];
  const double now = m_now;  // relative to the origin, like every stored time
  if (m_tc > 0 && (now - book_a.last_collision < m_tc || now - book_b.last_collision < m_tc)) alpha = 1.0;
  if (n[0] * (a.vx - b.vx) + n[1] * (a.vy - b.vy) > 0)
    m_counters.energy_dissipated += collide({&a.vx, 2}, {&b.vx, 2}, book_a.mass, book_b.mass, alpha, {n, 2});
  ++m_counters.collisions[pair_index(si, sj, m_n_species)];
  book_a.last_collision = book_b.last_collision = now;
  check_collapse(p, q, now);
  ++a.count, ++b.count;
#ifndef NDEBUG
  check_overlaps_near(p);
  check_overlaps_near(q);
#endif
  predict(p);
  predict(q);
  schedule(p);
  schedule(q);
}

void Edmd::check_overlaps_near(std::size_t p) const {
  const Disk& a = m_disk[p];
  const double h = m_now - a.t;
  for_each_neighbour(p, a.x + a.vx * h, a.y + a.vy * h, [&](std::size_t q, double rx, double ry) {
    const double s = (a.radius + m_disk[q].radius) * (1.0 - 1e-9);
    if (rx * rx + ry * ry < s * s)
      throw StateError("edmd: particles " + std::to_string(m_id[p]) + " and " + std::to_string(m_id[q]) +
                       " overlap at t = " + number_text(m_origin + m_now) + " (a missed collision: please report)");
  });
}

void Edmd::execute_crossing(std::size_t p) {
  Disk& d = m_disk[p];
  move_to(d, m_now);
  const int axis = m_predicted[p].cross_axis, step = m_predicted[p].cross_step;  // as predicted
  remove(p);
  // Without branches (axis and direction are coin tosses): the new cell along the axis, and
  // wrap = ±1 when it passes a periodic wall, which moves the position by ∓L (exactly as
  // x ∓ L; a zero shift leaves the other coordinate as it is).
  const auto n_c = static_cast<int>(m_cells.per_axis());
  const bool along_y = axis != 0;
  const int cell = (along_y ? d.cy : d.cx) + step;
  const int wrap = static_cast<int>(cell >= n_c) - static_cast<int>(cell < 0);
  const auto new_cell = static_cast<std::uint16_t>(cell - wrap * n_c);
  d.cx = along_y ? d.cx : new_cell;
  d.cy = along_y ? new_cell : d.cy;
  const double shift = static_cast<double>(wrap) * m_state.box;
  d.x -= static_cast<double>(!along_y) * shift;
  d.y -= static_cast<double>(along_y) * shift;
  m_book[p].image[axis] += wrap;
  insert(p);
  predict_after_crossing(p, axis, step);
  schedule(p);  // the velocity is unchanged: events of others with p stay valid
}

void Edmd::execute_kick() {
  const std::size_t p = m_next_kick;
  Disk& d = m_disk[p];
  Bookkeeping& book = m_book[p];
  move_to(d, d.kick_time);
  m_counters.energy_injected +=
      m_driving->kick({&d.vx, 2}, m_id[p], book.species, book.mass, book.kick_interval, m_noise);
  ++m_kicks;
  ++d.count;
  d.kick_time += m_dt;  // before predicting: the new horizon is this particle's next kick
  book.kick_interval = m_dt;
  if (++m_next_kick == m_state.n) m_next_kick = 0;
  predict(p);
  schedule(p);
}

void Edmd::synchronise(double t) {
  const double L = m_state.box;
  for (std::size_t p = 0; p < m_disk.size(); ++p) {
    Disk& d = m_disk[p];
    move_to(d, t);
    const std::size_t id = m_id[p];
    const double x[2] = {d.x, d.y};
    for (std::size_t a = 0; a < 2; ++a) {
      // Within its cell up to round-off, so possibly a hair outside [0, L) at a periodic wall
      // whose crossing is due: folded for the output only, so that the disk stays with its cell.
      double r = x[a];
      std::int32_t fold = 0;
      if (r >= L)
        r -= L, fold = 1;
      else if (r < 0)
        r += L, fold = -1;
      if (r >= L) r = std::nextafter(L, 0.0);
      m_state.position[2 * id + a] = r;
      m_state.image[2 * id + a] = m_book[p].image[a] + fold;
    }
    m_state.velocity[2 * id] = d.vx, m_state.velocity[2 * id + 1] = d.vy;
  }
}

void Edmd::rebase() {
  const double shift = m_now;
  m_tree.shift(shift);  // a uniform shift keeps the tree's order
  for (Disk& d : m_disk) d.t -= shift, d.kick_time -= shift;
  for (Predicted& e : m_predicted) e.pair_time -= shift, e.cross_time -= shift;  // a crossing merges with the stored pair time
  for (Bookkeeping& b : m_book) b.last_collision -= shift, b.mark -= shift;
  m_origin += shift;
  m_now = 0;
}

void Edmd::advance(std::int64_t steps) {
  const double target = m_now + static_cast<double>(steps) * m_dt;
  for (;;) {
    const EventTree::Node& top = m_tree.earliest();
    const double t_kick = m_driven ? m_disk[m_next_kick].kick_time : INFINITY;
    const double t_next = std::min(top.time, t_kick);
    if (t_next > target) break;
    m_now = t_next;
    ++m_events;
    if (t_kick <= top.time) {
      execute_kick();
      continue;
    }
    const std::size_t p = top.slot;
    // The record, the bookkeeping and the tree's path are needed whichever the event, but
    // only after the branch on its kind, a coin toss that waits on the prediction: asked for
    // now, their cache misses overlap that one (docs/performance.md, "EDMD choices").
    __builtin_prefetch(&m_disk[p]);
    __builtin_prefetch(&m_book[p]);
    m_tree.prefetch(p);
    const Predicted& e = m_predicted[p];
    if (e.cross_time <= e.pair_time) {
      execute_crossing(p);
      continue;
    }
    const std::uint32_t q = e.partner;
    __builtin_prefetch(&m_book[q]);  // as above, for the collision's partner
    __builtin_prefetch(&m_predicted[q]);
    m_tree.prefetch(q);
    if (m_disk[q].count != e.partner_count) {
      ++m_stale;  // the partner changed course since: predict p again
      predict(p);
      schedule(p);
    } else {
      execute_collision(p, q);
    }
  }
  m_now = target;
  synchronise(target);
  m_state.step += steps;
  m_state.time = static_cast<double>(m_state.step) * m_dt;
  m_since_check += static_cast<double>(steps) * m_dt;
  if (m_check_interval == 0 || m_since_check >= m_check_interval) {
    m_since_check = 0;
    const auto overlap = find_overlap(1e-9);
    if (overlap.first < m_state.n)
      throw StateError("edmd: particles " + std::to_string(overlap.first) + " and " + std::to_string(overlap.second) +
                       " overlap at t = " + number_text(m_origin + m_now) + " (a missed collision: please report)");
  }
  bool predict_all = false;
  m_since_sort += static_cast<double>(steps) * m_dt;
  if (m_since_sort >= sort_interval * m_dt) {
    sort_by_cell();
    schedule_kicks();
    predict_all = true;
    m_since_sort = 0;
  }
  m_since_com += static_cast<double>(steps) * m_dt;
  if (m_since_com >= 10 * m_dt) {  // the centre-of-mass removal, at most every 10 dt: it re-predicts all
    const double removed = m_driving->remove_com_velocity(m_state);
    if (removed != 0.0) {
      m_counters.energy_injected += removed;
      load_velocities();
      predict_all = true;
    }
    m_since_com = 0;
  }
  if (predict_all) rebuild();
  if (m_now > rebase_after * m_dt) rebase();
}

void Edmd::load_velocities() {
  for (std::size_t p = 0; p < m_disk.size(); ++p) {
    m_disk[p].vx = m_state.velocity[2 * m_id[p]];
    m_disk[p].vy = m_state.velocity[2 * m_id[p] + 1];
  }
}

void Edmd::velocities_changed() {
  load_velocities();
  rebuild();
}

std::pair<std::size_t, std::size_t> Edmd::find_overlap(double tolerance) const {
  const std::size_t N = m_disk.size(), n_c = m_cells.per_axis();
  const double L = m_state.box;
  auto overlapping = [&](std::size_t p, double x, double y, std::size_t q) {
    const Disk& b = m_disk[q];
    const double h = m_now - b.t;
    const double rx = nearest(b.x + b.vx * h - x, L), ry = nearest(b.y + b.vy * h - y, L);
    const double s = (m_disk[p].radius + b.radius) * (1.0 - tolerance);
    return rx * rx + ry * ry < s * s;
  };
  // Each pair once: a cell's members against each other and against those of four of its eight
  // neighbours (east, north-west, north, north-east; eight distinct cells, as build_cells makes
  // at least three per axis), so that an empty cell, most of them at φ = 0.1, costs one load.
  // Checked at every output frame by default, the walk over every disk's nine cells was a third
  // of examples/md-mixture's run time.
  for (std::size_t cy = 0; cy < n_c; ++cy) {
    const std::size_t north = cy + 1 == n_c ? 0 : cy + 1;
    for (std::size_t cx = 0; cx < n_c; ++cx) {
      const auto here = m_cells.members(cy * n_c + cx);
      if (here.empty()) continue;
      const std::size_t east = cx + 1 == n_c ? 0 : cx + 1, west = cx == 0 ? n_c - 1 : cx - 1;
      const std::size_t around[4] = {cy * n_c + east, north * n_c + west, north * n_c + cx, north * n_c + east};
      for (std::size_t k = 0; k < here.size(); ++k) {
        const std::size_t p = here[k];
        const Disk& a = m_disk[p];
        const double h = m_now - a.t, x = a.x + a.vx * h, y = a.y + a.vy * h;
        for (std::size_t j = k + 1; j < here.size(); ++j)
          if (overlapping(p, x, y, here[j])) return std::minmax<std::size_t>(m_id[p], m_id[here[j]]);
        for (const std::size_t cell : around)
          for (const std::uint32_t q : m_cells.members(cell))
            if (overlapping(p, x, y, q)) return std::minmax<std::size_t>(m_id[p], m_id[q]);
      }
    }
  }
  return {N, N};
}

std::string Edmd::describe() const {
  std::uint64_t collisions = 0;
  for (auto c : m_counters.collisions) collisions += c;
  std::ostringstream o;
  o << "event-driven MD, " << m_cells.per_axis() << "x" << m_cells.per_axis() << " cells of side "
    << number_text(m_cells.side()) << " (room for " << cell_room() << " disks each), " << m_events << " events ("
    << m_kicks << " thermostat kicks, " << m_stale << " stale predictions renewed), "
    << (collisions ? number_text(static_cast<double>(m_events) / static_cast<double>(collisions)) : std::string("-"))
    << " events per collision" << (m_tc > 0 ? ", TC model t_c = " + number_text(m_tc) : std::string());
  return o.str();
}

}  // namespace granfd
