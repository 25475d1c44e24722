#include "edmd.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "granfd/formats/error.hpp"
#include "granfd/simulate/collision.hpp"
#include "granfd/simulate/driving.hpp"

namespace granfd {

namespace {
// Nearest periodic image of a separation that is within one box length (neighbour cells):
// two compares instead of nearbyint, which is a libm call without -ffast-math.
inline double nearest(double r, double L) {
  if (r > 0.5 * L) return r - L;
  if (r < -0.5 * L) return r + L;
  return r;
}
constexpr std::uint32_t collapse_window = 64;  // collisions per particle between rate checks
constexpr double rebase_after = 1e3;           // rebase the time origin after this many dt
}  // namespace

void place_without_overlap(ParticleState& st, const std::vector<double>& diameter, RandomStream& rng) {
  const double L = st.box;
  double largest = 0;
  for (double s : diameter) largest = std::max(largest, s);
  const auto n_c = std::max<std::size_t>(1, static_cast<std::size_t>(L / largest));
  const double side = L / static_cast<double>(n_c);
  std::vector<std::vector<std::size_t>> cells(n_c * n_c);
  auto cell_of = [&](double x, double y) {
    return std::min(n_c - 1, static_cast<std::size_t>(y / side)) * n_c +
           std::min(n_c - 1, static_cast<std::size_t>(x / side));
  };
  auto fits = [&](std::size_t i, double x, double y) {
    const auto cx = static_cast<std::int64_t>(std::min(n_c - 1, static_cast<std::size_t>(x / side)));
    const auto cy = static_cast<std::int64_t>(std::min(n_c - 1, static_cast<std::size_t>(y / side)));
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        const auto n = static_cast<std::int64_t>(n_c);
        const std::size_t c =
            static_cast<std::size_t>(((cy + dy) % n + n) % n) * n_c + static_cast<std::size_t>(((cx + dx) % n + n) % n);
        for (std::size_t j : cells[c]) {
          double rx = st.position[2 * j] - x, ry = st.position[2 * j + 1] - y;
          rx -= L * std::nearbyint(rx / L), ry -= L * std::nearbyint(ry / L);
          const double s = 0.5 * (diameter[static_cast<std::size_t>(st.species[i])] +
                                  diameter[static_cast<std::size_t>(st.species[j])]);
          if (rx * rx + ry * ry < s * s) return false;
        }
      }
    return true;
  };
  bool jammed = false;
  for (std::size_t i = 0; i < st.n && !jammed; ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < 10000 && !placed; ++attempt) {
      const double x = rng.uniform() * L, y = rng.uniform() * L;
      if (fits(i, x, y)) {
        st.position[2 * i] = x, st.position[2 * i + 1] = y;
        cells[cell_of(x, y)].push_back(i);
        placed = true;
      }
    }
    jammed = !placed;
  }
  if (!jammed) return;
  // Random sequential addition jammed: a hexagonal lattice, sites in random order.
  const auto rows = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(st.n) * 2.0 / std::sqrt(3.0))));
  const auto cols = (st.n + rows - 1) / rows;
  const double ax = L / static_cast<double>(cols), ay = L / static_cast<double>(rows);
  if (std::min(ax, ay) < largest)
    throw InputError("edmd: cannot place " + std::to_string(st.n) + " disks without overlap in a box of side " +
                     number_text(L));
  std::vector<std::size_t> site(rows * cols);
  for (std::size_t k = 0; k < site.size(); ++k) site[k] = k;
  for (std::size_t k = site.size(); k > 1; --k) std::swap(site[k - 1], site[rng.below(k)]);
  for (std::size_t i = 0; i < st.n; ++i) {
    const std::size_t r = site[i] / cols, c = site[i] % cols;
    st.position[2 * i] = std::fmod((static_cast<double>(c) + 0.5 * static_cast<double>(r % 2) + 0.25) * ax, L);
    st.position[2 * i + 1] = (static_cast<double>(r) + 0.5) * ay;
  }
}

Edmd::Edmd(const Scene& scene, ParticleState state, std::uint64_t realization)
    : Integrator(std::move(state), nullptr),
      m_dt(scene.dt),
      m_tc(scene.edmd.tc),
      m_check_interval(scene.edmd.check_interval),
      m_noise(scene.seed, StreamPurpose::thermostat, realization) {
  if (m_state.dimension != 2) throw InputError("edmd: dimension must be 2");
  m_driving = std::make_unique<Driving>(scene, m_state);
  for (const auto& sp : scene.species) m_diameter.push_back(sp.diameter);
  m_alpha = scene.alpha;
  const std::size_t N = m_state.n, S = scene.species.size();
  RandomStream placement(scene.seed, StreamPurpose::initial_state, realization + 0x5eed);
  m_initial_file = scene.initial_state.string();
  if (scene.initial_state.empty()) place_without_overlap(m_state, m_diameter, placement);
  std::fill(m_state.image.begin(), m_state.image.end(), 0);
  m_local_time.assign(N, 0.0);
  m_count.assign(N, 0);
  m_last_collision.assign(N, -INFINITY);
  m_recent.assign(N, 0);
  m_mark.assign(N, 0.0);
  m_counters.collisions.assign(S * (S + 1) / 2, 0);
  // The automatic collapse bound: 10⁶ times the Enskog collision frequency at the initial
  // temperature (2nσχ√(πT/m) with the Henderson contact value).
  double m_mean = 0, sigma_mean = 0;
  for (std::size_t i = 0; i < N; ++i)
    m_mean += m_state.mass[i], sigma_mean += m_diameter[static_cast<std::size_t>(m_state.species[i])];
  m_mean /= static_cast<double>(N), sigma_mean /= static_cast<double>(N);
  const double phi = scene.packing_fraction(), n = scene.number_density();
  const double chi = (1.0 - 7.0 * phi / 16.0) / ((1.0 - phi) * (1.0 - phi));
  const double enskog = 2.0 * n * sigma_mean * chi * std::sqrt(std::numbers::pi * scene.initial_temperature / m_mean);
  m_max_rate = scene.edmd.max_collision_rate > 0 ? scene.edmd.max_collision_rate : 1e6 * enskog;
  m_driven = !m_driving->idle();
  m_next_kick = 0;
  m_next_kick_time = 0.5 * m_dt / static_cast<double>(N);
  build_cells();
  const auto overlap = find_overlap(1e-12);
  if (overlap.first < N)
    throw InputError((m_initial_file.empty() ? std::string("edmd") : m_initial_file) + ": particles " +
                     std::to_string(overlap.first) + " and " + std::to_string(overlap.second) +
                     " overlap in the initial state");
  rebuild();
}

double Edmd::sigma(std::size_t i, std::size_t j) const {
  return 0.5 * (m_diameter[static_cast<std::size_t>(m_state.species[i])] +
                m_diameter[static_cast<std::size_t>(m_state.species[j])]);
}

void Edmd::build_cells() {
  double largest = 0;
  for (double s : m_diameter) largest = std::max(largest, s);
  // Cells no smaller than a diameter, and about one particle per cell: smaller cells mean more
  // crossing events, larger ones more pairs to predict per event (measured: bench_edmd).
  const double n = static_cast<double>(m_state.n) / (m_state.box * m_state.box);
  const double side = std::max(largest, 1.0 / std::sqrt(n));
  m_cells_per_axis = static_cast<std::size_t>(m_state.box / side);
  if (m_cells_per_axis < 3)
    throw InputError("edmd: the box side " + number_text(m_state.box) + " is below three diameters");
  m_cell_side = m_state.box / static_cast<double>(m_cells_per_axis);
  m_head.assign(m_cells_per_axis * m_cells_per_axis, -1);
  // The 3 × 3 neighbourhood of every cell, periodic, computed once.
  const std::size_t n_c = m_cells_per_axis;
  m_neighbours.resize(9 * n_c * n_c);
  for (std::size_t cy = 0; cy < n_c; ++cy)
    for (std::size_t cx = 0; cx < n_c; ++cx)
      for (std::size_t dy = 0; dy < 3; ++dy)
        for (std::size_t dx = 0; dx < 3; ++dx)
          m_neighbours[9 * (cy * n_c + cx) + 3 * dy + dx] =
              static_cast<std::uint32_t>(((cy + n_c + dy - 1) % n_c) * n_c + (cx + n_c + dx - 1) % n_c);
  m_next.assign(m_state.n, -1);
  m_prev.assign(m_state.n, -1);
  m_cell.assign(m_state.n, 0);
  for (std::size_t i = 0; i < m_state.n; ++i) {
    const auto cx = std::min(m_cells_per_axis - 1, static_cast<std::size_t>(m_state.position[2 * i] / m_cell_side));
    const auto cy = std::min(m_cells_per_axis - 1, static_cast<std::size_t>(m_state.position[2 * i + 1] / m_cell_side));
    insert(i, cy * m_cells_per_axis + cx);
  }
}

void Edmd::insert(std::size_t i, std::size_t cell) {
  m_cell[i] = cell;
  m_prev[i] = -1;
  m_next[i] = m_head[cell];
  if (m_head[cell] >= 0) m_prev[static_cast<std::size_t>(m_head[cell])] = static_cast<std::int64_t>(i);
  m_head[cell] = static_cast<std::int64_t>(i);
}

void Edmd::remove(std::size_t i) {
  if (m_prev[i] >= 0)
    m_next[static_cast<std::size_t>(m_prev[i])] = m_next[i];
  else
    m_head[m_cell[i]] = m_next[i];
  if (m_next[i] >= 0) m_prev[static_cast<std::size_t>(m_next[i])] = m_prev[i];
}

void Edmd::move_to(std::size_t i, double t) {
  const double h = t - m_local_time[i];
  m_state.position[2 * i] += m_state.velocity[2 * i] * h;
  m_state.position[2 * i + 1] += m_state.velocity[2 * i + 1] * h;
  m_local_time[i] = t;
}

void Edmd::push(const Event& e) {
  m_heap.push_back(e);
  std::push_heap(m_heap.begin(), m_heap.end(), std::greater<>{});
}

template <class F>
void Edmd::for_each_neighbour(std::size_t i, double xi, double yi, F&& visit) const {
  const double L = m_state.box;
  const std::uint32_t* cells = m_neighbours.data() + 9 * m_cell[i];
  for (std::size_t k = 0; k < 9; ++k) {
    for (std::int64_t jj = m_head[cells[k]]; jj >= 0; jj = m_next[static_cast<std::size_t>(jj)]) {
      const auto j = static_cast<std::size_t>(jj);
      if (j == i) continue;
      const double rx = m_state.position[2 * j] + m_state.velocity[2 * j] * (m_now - m_local_time[j]) - xi;
      const double ry = m_state.position[2 * j + 1] + m_state.velocity[2 * j + 1] * (m_now - m_local_time[j]) - yi;
      visit(j, nearest(rx, L), nearest(ry, L));
    }
  }
}

double Edmd::next_kick_of(std::size_t i) const {
  if (!m_driven) return INFINITY;
  const std::size_t N = m_state.n;
  const std::size_t ahead = (i + N - m_next_kick) % N;  // kicks before particle i's own
  return m_next_kick_time + static_cast<double>(ahead) * m_dt / static_cast<double>(N);
}

void Edmd::predict(std::size_t i) {
  // An event after the next kick of i (or of its partner) is stale before it happens: the kick
  // re-predicts. Not pushing it keeps the heap small (thermostat kicks outnumber collisions).
  const double horizon_i = next_kick_of(i);
  const double* vi = m_state.velocity.data() + 2 * i;
  // Position of i now (it may be behind: positions are advanced lazily).
  const double xi = m_state.position[2 * i] + vi[0] * (m_now - m_local_time[i]);
  const double yi = m_state.position[2 * i + 1] + vi[1] * (m_now - m_local_time[i]);
  for_each_neighbour(i, xi, yi, [&](std::size_t j, double rx, double ry) {
    const double* vj = m_state.velocity.data() + 2 * j;
    const double ux = vj[0] - vi[0], uy = vj[1] - vi[1];
    const double b = rx * ux + ry * uy;  // r·v, < 0 when approaching
    if (b >= 0) return;
    const double s = sigma(i, j);
    const double r2 = rx * rx + ry * ry, u2 = ux * ux + uy * uy;
    const double gap = r2 - s * s;
    double t;
    if (gap <= 0) {
      t = 0;  // overlapping by round-off and approaching: collide now
    } else {
      const double disc = b * b - u2 * gap;
      if (disc <= 0) return;
      t = gap / (-b + std::sqrt(disc));  // the stable root of u²t² + 2bt + gap = 0
    }
    if (m_now + t > horizon_i || m_now + t > next_kick_of(j)) return;
    push({m_now + t, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j), m_count[i], m_count[j]});
  });
  const std::size_t n_c = m_cells_per_axis;
  const std::size_t cx = m_cell[i] % n_c, cy = m_cell[i] / n_c;
  // Cell crossing: the first axis whose cell wall is reached.
  double t_cross = INFINITY;
  for (int a = 0; a < 2; ++a) {
    const double x = a == 0 ? xi : yi;
    const double v = vi[a];
    const std::size_t c = a == 0 ? cx : cy;
    if (v > 0)
      t_cross = std::min(t_cross, (m_cell_side * static_cast<double>(c + 1) - x) / v);
    else if (v < 0)
      t_cross = std::min(t_cross, (m_cell_side * static_cast<double>(c) - x) / v);
  }
  if (std::isfinite(t_cross) && m_now + t_cross <= horizon_i)
    push({m_now + std::max(0.0, t_cross), static_cast<std::uint32_t>(i), crossing, m_count[i], 0});
}

void Edmd::rebuild() {
  m_heap.clear();
  for (std::size_t i = 0; i < m_state.n; ++i) ++m_count[i];
  for (std::size_t i = 0; i < m_state.n; ++i) predict(i);
}

void Edmd::execute_collision(const Event& e) {
  const std::size_t i = e.i, j = e.j;
  move_to(i, e.time);
  move_to(j, e.time);
  const double L = m_state.box;
  double rx = m_state.position[2 * j] - m_state.position[2 * i];
  double ry = m_state.position[2 * j + 1] - m_state.position[2 * i + 1];
  rx -= L * std::nearbyint(rx / L), ry -= L * std::nearbyint(ry / L);
  const double r = std::sqrt(rx * rx + ry * ry);
  const double n[2] = {rx / r, ry / r};
  double* vi = m_state.velocity.data() + 2 * i;
  double* vj = m_state.velocity.data() + 2 * j;
  const auto si = static_cast<std::size_t>(m_state.species[i]), sj = static_cast<std::size_t>(m_state.species[j]);
  double alpha = m_alpha[si][sj];
  const double now = m_now;  // relative to the origin, like every stored time
  if (m_tc > 0 && (now - m_last_collision[i] < m_tc || now - m_last_collision[j] < m_tc)) alpha = 1.0;
  if (n[0] * (vi[0] - vj[0]) + n[1] * (vi[1] - vj[1]) > 0)
    m_counters.energy_dissipated += collide({vi, 2}, {vj, 2}, m_state.mass[i], m_state.mass[j], alpha, {n, 2});
  ++m_counters.collisions[pair_index(si, sj, m_diameter.size())];
  m_last_collision[i] = m_last_collision[j] = now;
  for (std::size_t p : {i, j}) {
    if (++m_recent[p] == collapse_window) {
      const double span = now - m_mark[p];
      if (m_tc == 0 && span < static_cast<double>(collapse_window) / m_max_rate) {
        std::ostringstream o;
        o << "edmd: inelastic collapse: particle " << p << " (last with " << (p == i ? j : i) << ") collided "
          << collapse_window << " times in " << number_text(span)
          << " time units at t = " << number_text(m_origin + now)
          << "; set [edmd] tc > 0 for the TC model, or raise max_collision_rate";
        throw StateError(o.str());
      }
      m_recent[p] = 0;
      m_mark[p] = now;
    }
  }
  ++m_count[i], ++m_count[j];
  predict(i);
  predict(j);
}

void Edmd::execute_crossing(const Event& e) {
  const std::size_t i = e.i;
  move_to(i, e.time);
  const std::size_t n_c = m_cells_per_axis;
  std::size_t cx = m_cell[i] % n_c, cy = m_cell[i] / n_c;
  const double* v = m_state.velocity.data() + 2 * i;
  double* x = m_state.position.data() + 2 * i;
  // Which wall: the axis whose wall is nearest in time.
  const double tx = v[0] > 0   ? (m_cell_side * static_cast<double>(cx + 1) - x[0]) / v[0]
                    : v[0] < 0 ? (m_cell_side * static_cast<double>(cx) - x[0]) / v[0]
                               : INFINITY;
  const double ty = v[1] > 0   ? (m_cell_side * static_cast<double>(cy + 1) - x[1]) / v[1]
                    : v[1] < 0 ? (m_cell_side * static_cast<double>(cy) - x[1]) / v[1]
                               : INFINITY;
  const int axis = std::abs(tx) <= std::abs(ty) ? 0 : 1;
  std::size_t& c = axis == 0 ? cx : cy;
  const double L = m_state.box;
  if (v[axis] > 0) {
    if (++c == n_c) c = 0, x[axis] -= L, ++m_state.image[2 * i + static_cast<std::size_t>(axis)];
  } else {
    if (c == 0) c = n_c, x[axis] += L, --m_state.image[2 * i + static_cast<std::size_t>(axis)];
    --c;
  }
  remove(i);
  insert(i, cy * n_c + cx);
  ++m_count[i];  // the crossing is consumed; pair events of i stay valid only if re-predicted
  predict(i);
}

void Edmd::execute_kick() {
  const std::size_t i = m_next_kick;
  move_to(i, m_next_kick_time);
  m_counters.energy_injected += m_driving->kick(m_state, i, m_dt, m_noise);
  ++m_kicks;
  ++m_count[i];
  // The schedule moves on first, so that i's horizon is its next kick, dt later.
  if (++m_next_kick == m_state.n) m_next_kick = 0;
  m_next_kick_time += m_dt / static_cast<double>(m_state.n);
  predict(i);
}

void Edmd::synchronise(double t) {
  const double L = m_state.box;
  for (std::size_t i = 0; i < m_state.n; ++i) {
    move_to(i, t);
    for (std::size_t a = 0; a < 2; ++a) {
      double& x = m_state.position[2 * i + a];
      // Within the cell up to round-off; fold exactly into [0, L) for the output.
      if (x >= L)
        x -= L, ++m_state.image[2 * i + a];
      else if (x < 0)
        x += L, --m_state.image[2 * i + a];
      if (x >= L) x = std::nextafter(L, 0.0);
    }
  }
}

void Edmd::rebase() {
  const double shift = m_now;
  for (auto& e : m_heap) e.time -= shift;  // a uniform shift keeps the heap order
  for (auto& t : m_local_time) t -= shift;
  for (auto& t : m_last_collision) t -= shift;
  for (auto& t : m_mark) t -= shift;
  m_next_kick_time -= shift;
  m_origin += shift;
  m_now = 0;
}

void Edmd::advance(std::int64_t steps) {
  const double target = m_now + static_cast<double>(steps) * m_dt;
  for (;;) {
    while (!m_heap.empty()) {  // drop stale events
      const Event& top = m_heap.front();
      if (top.count_i == m_count[top.i] && (top.j == crossing || top.count_j == m_count[top.j])) break;
      std::pop_heap(m_heap.begin(), m_heap.end(), std::greater<>{});
      m_heap.pop_back();
    }
    const double t_event = m_heap.empty() ? INFINITY : m_heap.front().time;
    const double t_kick = m_driven ? m_next_kick_time : INFINITY;
    const double t_next = std::min(t_event, t_kick);
    if (t_next > target) break;
    m_now = t_next;
    ++m_events;
    if (t_kick <= t_event) {
      execute_kick();
      continue;
    }
    const Event e = m_heap.front();
    std::pop_heap(m_heap.begin(), m_heap.end(), std::greater<>{});
    m_heap.pop_back();
    if (e.j == crossing)
      execute_crossing(e);
    else
      execute_collision(e);
    if (m_heap.size() > 64 * m_state.n + 1024) rebuild();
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
  m_since_com += static_cast<double>(steps) * m_dt;
  if (m_since_com >= 10 * m_dt) {  // the centre-of-mass removal, at most every 10 dt: it re-predicts all
    const double removed = m_driving->remove_com_velocity(m_state);
    if (removed != 0.0) {
      m_counters.energy_injected += removed;
      rebuild();
    }
    m_since_com = 0;
  }
  if (m_now > rebase_after * m_dt) rebase();
}

void Edmd::velocities_changed() { rebuild(); }

std::pair<std::size_t, std::size_t> Edmd::find_overlap(double tolerance) const {
  for (std::size_t i = 0; i < m_state.n; ++i) {
    const double xi = m_state.position[2 * i] + m_state.velocity[2 * i] * (m_now - m_local_time[i]);
    const double yi = m_state.position[2 * i + 1] + m_state.velocity[2 * i + 1] * (m_now - m_local_time[i]);
    std::size_t found = m_state.n;
    for_each_neighbour(i, xi, yi, [&](std::size_t j, double rx, double ry) {
      const double s = sigma(i, j) * (1.0 - tolerance);
      if (j > i && rx * rx + ry * ry < s * s && found == m_state.n) found = j;
    });
    if (found < m_state.n) return {i, found};
  }
  return {m_state.n, m_state.n};
}

std::string Edmd::describe() const {
  std::uint64_t collisions = 0;
  for (auto c : m_counters.collisions) collisions += c;
  std::ostringstream o;
  o << "event-driven MD, " << m_cells_per_axis << "x" << m_cells_per_axis << " cells of side "
    << number_text(m_cell_side) << ", " << m_events << " events (" << m_kicks << " thermostat kicks), "
    << (collisions ? number_text(static_cast<double>(m_events) / static_cast<double>(collisions)) : std::string("-"))
    << " events per collision" << (m_tc > 0 ? ", TC model t_c = " + number_text(m_tc) : std::string());
  return o.str();
}

}  // namespace granfd
