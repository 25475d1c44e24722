#include "granfd/formats/protocol_file.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "granfd/core/error.hpp"
#include "granfd/formats/input_file.hpp"
#include "granfd/formats/toml_table.hpp"

namespace granfd {

namespace {

constexpr const char* axis_names[] = {"x", "y", "z"};

// The trajectory as a protocol names it: particles by id, steps with their times.
class Run {
 public:
  explicit Run(const TrajectoryInfo& info) : m_info(info) {
    for (std::size_t r = 0; r < info.n_particles; ++r) {
      const std::int64_t id = info.id.empty() ? static_cast<std::int64_t>(r + 1) : info.id[r];
      if (!m_row.emplace(id, r).second)
        throw FormatError(info.path.string() + ": particle id " + std::to_string(id) +
                          " appears twice: a protocol cannot name its particles");
    }
  }
  [[nodiscard]] std::size_t row(const TomlTable& t, const std::string& key, std::int64_t id) const {
    const auto it = m_row.find(id);
    if (it == m_row.end())
      throw t.error(key, "holds id " + std::to_string(id) + ", which " + m_info.path.string() + " does not hold" +
                             (m_info.id.empty() ? " (it has no ids: particle k is id k + 1)" : ""));
    return it->second;
  }
  /// Rows in increasing id order (the order of a kick's signs).
  [[nodiscard]] std::vector<std::size_t> rows_by_id() const {
    std::vector<std::size_t> rows;
    for (const auto& [id, r] : m_row) rows.push_back(r);
    return rows;
  }
  /// The time at a step: the frame's, or interpolated between the frames around it (a step past
  /// the last frame is extrapolated from the last two).
  [[nodiscard]] double time_at(std::int64_t step) const {
    const auto& s = m_info.step;
    const auto& t = m_info.time;
    const auto it = std::lower_bound(s.begin(), s.end(), step);
    if (it != s.end() && *it == step) return t[static_cast<std::size_t>(it - s.begin())];
    if (s.size() < 2) return t.front();
    std::size_t hi = std::clamp<std::size_t>(static_cast<std::size_t>(it - s.begin()), 1, s.size() - 1);
    const std::size_t lo = hi - 1;
    const double f = static_cast<double>(step - s[lo]) / static_cast<double>(s[hi] - s[lo]);
    return t[lo] + f * (t[hi] - t[lo]);
  }
  [[nodiscard]] bool is_frame(std::int64_t step) const {
    return std::binary_search(m_info.step.begin(), m_info.step.end(), step);
  }
  [[nodiscard]] const TrajectoryInfo& info() const { return m_info; }

 private:
  const TrajectoryInfo& m_info;
  std::map<std::int64_t, std::size_t> m_row;
};

std::vector<std::int64_t> integers(TomlTable& t, const std::string& key) {
  const auto& v = t.get(key);
  if (!v.is_array()) throw t.error(key, "= " + toml::format(v) + " is not a list of integers");
  std::vector<std::int64_t> out;
  for (const auto& x : v.as_array()) {
    if (!x.is_integer()) throw t.error(key, "holds " + toml::format(x) + ", not an integer");
    out.push_back(x.as_integer());
  }
  return out;
}

std::vector<std::int8_t> signs(TomlTable& t, const std::string& key, std::size_t expected, const std::string& of) {
  const auto list = integers(t, key);
  if (list.size() != expected)
    throw t.error(key, "holds " + std::to_string(list.size()) + " signs for " + std::to_string(expected) + " " + of);
  std::vector<std::int8_t> out;
  for (auto g : list) {
    if (g != 1 && g != -1) throw t.error(key, "holds " + std::to_string(g) + ", not +1 or -1");
    out.push_back(static_cast<std::int8_t>(g));
  }
  return out;
}

int axis(TomlTable& t, const std::string& key, int fallback, int d) {
  std::vector<std::string> allowed(axis_names, axis_names + d);
  const std::string name = t.string(key, std::string(axis_names[fallback]), allowed);
  return static_cast<int>(std::find(allowed.begin(), allowed.end(), name) - allowed.begin());
}

// An amplitude, which the mobility or the response (`divides`) divides by.
double nonzero(TomlTable& t, const std::string& key, std::optional<double> fallback, const char* divides) {
  const double x = t.number(key, fallback, -1e300, 1e300);
  if (x == 0) throw t.error(key, std::string("= 0: the ") + divides + " divides by it");
  return x;
}

std::int64_t step_inside(TomlTable& t, const std::string& key, const Run& run, bool past_end_allowed) {
  const auto& s = run.info().step;
  const std::int64_t step = t.integer(key, std::nullopt, INT64_MIN, INT64_MAX);
  if (step < s.front() || (!past_end_allowed && step > s.back()))
    throw t.error(key, "= " + std::to_string(step) + " is outside the trajectory's steps " + std::to_string(s.front()) +
                           " … " + std::to_string(s.back()));
  return step;
}

void read_drag(TomlTable& drag, const Run& run, PerturbationMarkers& m) {
  const TrajectoryInfo& info = run.info();
  const auto d = static_cast<std::size_t>(info.dimension);
  m.has_drag = true;
  if (drag.has("force")) {
    const auto& v = drag.get("force");
    if (!v.is_array() || v.as_array().size() != d)
      throw drag.error("force", "= " + toml::format(v) + " is not " + std::to_string(d) +
                                    " numbers (d = " + std::to_string(d) + ")");
    for (const auto& x : v.as_array()) {
      if (!x.is_floating() && !x.is_integer()) throw drag.error("force", "holds " + toml::format(x) + ", not a number");
      m.drag.force.push_back(x.is_floating() ? x.as_floating() : static_cast<double>(x.as_integer()));
    }
    if (drag.has("amplitude") || drag.has("axis"))
      throw drag.error("force", "is given with amplitude or axis: one of them");
  } else {
    const double amplitude = nonzero(drag, "amplitude", std::nullopt, "mobility");
    m.drag.force.assign(d, 0.0);
    m.drag.force[static_cast<std::size_t>(axis(drag, "axis", 0, static_cast<int>(d)))] = amplitude;
  }
  double norm = 0;
  for (double f : m.drag.force) norm += f * f;
  if (!(norm > 0) || !std::isfinite(norm))
    throw drag.error("force", "is zero or not finite: the mobility divides by it");
  // The tagged particles in increasing row order, with their default signs.
  std::vector<std::pair<std::size_t, std::int8_t>> tagged;
  if (drag.has("particles")) {
    if (drag.has("plus") || drag.has("minus"))
      throw drag.error("particles", "is given with plus or minus: one of them");
    const auto ids = integers(drag, "particles");
    const auto g = drag.has("signs") ? signs(drag, "signs", ids.size(), "particles") : std::vector<std::int8_t>();
    for (std::size_t k = 0; k < ids.size(); ++k)
      tagged.emplace_back(run.row(drag, "particles", ids[k]), g.empty() ? std::int8_t{0} : g[k]);
  } else {
    if (!drag.has("plus") && !drag.has("minus")) throw drag.error("plus", "and minus are missing (or give particles)");
    for (const auto& [key, g] : {std::pair{"plus", std::int8_t{1}}, std::pair{"minus", std::int8_t{-1}}})
      if (drag.has(key))
        for (auto id : integers(drag, key)) tagged.emplace_back(run.row(drag, key, id), g);
  }
  if (tagged.empty()) throw drag.error("particles", "names no particle");
  std::vector<std::size_t> order(tagged.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return tagged[a].first < tagged[b].first; });
  std::vector<std::int8_t> default_signs;
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (k > 0 && tagged[order[k]].first == tagged[order[k - 1]].first)
      throw drag.error("particles", "names particle row " + std::to_string(tagged[order[k]].first) + " twice");
    m.drag.tagged.push_back(static_cast<std::int64_t>(tagged[order[k]].first));
    default_signs.push_back(tagged[order[k]].second);
  }
  if (!drag.has("segment")) throw drag.error("segment", "is missing: [[drag.segment]] with on (and off) steps");
  const auto& list = drag.get("segment");
  if (!list.is_array()) throw drag.error("segment", "is not a list of tables ([[drag.segment]])");
  for (std::size_t k = 0; k < list.as_array().size(); ++k) {
    TomlTable seg(list.as_array()[k], drag.file(), "drag.segment." + std::to_string(k));
    DragSegment s;
    s.step_on = step_inside(seg, "on", run, false);
    s.time_on = run.time_at(s.step_on);
    if (seg.has("off")) {
      s.step_off = step_inside(seg, "off", run, true);
      if (s.step_off <= s.step_on)
        throw seg.error("off", "= " + std::to_string(s.step_off) + " is not after on = " + std::to_string(s.step_on));
      s.time_off = run.time_at(s.step_off);
    }
    if (!m.drag.segments.empty()) {
      const auto& before = m.drag.segments.back();
      if (before.step_off < 0 || s.step_on < before.step_off)
        throw seg.error("on", "= " + std::to_string(s.step_on) + " is before the previous segment is switched off");
    }
    if (seg.has("signs")) {
      // Given per segment in the order the tagged ids were listed; stored in row order.
      const auto given = signs(seg, "signs", order.size(), "tagged particles");
      for (const std::size_t listed : order) s.sign.push_back(given[listed]);
    } else {
      if (std::find(default_signs.begin(), default_signs.end(), std::int8_t{0}) != default_signs.end())
        throw seg.error("signs", "is missing: [drag] gives particles without signs");
      s.sign = default_signs;
    }
    seg.refuse_unknown();
    m.drag.segments.push_back(std::move(s));
  }
  if (m.drag.segments.empty()) throw drag.error("segment", "is empty");
  drag.refuse_unknown();
}

void read_kicks(TomlTable& kicks, const Run& run, PerturbationMarkers& m) {
  const TrajectoryInfo& info = run.info();
  const int d = info.dimension;
  if (d < 2) throw kicks.error("axis", "needs two axes (the kicked one and the wave vector's); d = 1");
  m.has_kicks = true;
  m.kick.kick_axis = axis(kicks, "axis", 1, d);
  m.kick.wave_axis = axis(kicks, "wave_axis", 0, d);
  if (m.kick.kick_axis == m.kick.wave_axis)
    throw kicks.error("axis", "is the wave vector's axis: a transverse kick needs two");
  if (info.box.edges.size() != static_cast<std::size_t>(d) ||
      !info.box.periodic[static_cast<std::size_t>(m.kick.wave_axis)])
    throw kicks.error("wave_axis", "is not a periodic axis of " + info.path.string() + ": cos(k x) needs k = 2π n/L");
  std::optional<double> amplitude;
  if (kicks.has("amplitude")) amplitude = nonzero(kicks, "amplitude", std::nullopt, "response");
  const std::int64_t mode = kicks.integer("mode", 1, 1, 1000000);
  if (!kicks.has("kick")) throw kicks.error("kick", "is missing: [[kicks.kick]] with a step and signs");
  const auto& list = kicks.get("kick");
  if (!list.is_array()) throw kicks.error("kick", "is not a list of tables ([[kicks.kick]])");
  const auto by_id = run.rows_by_id();
  for (std::size_t k = 0; k < list.as_array().size(); ++k) {
    TomlTable t(list.as_array()[k], kicks.file(), "kicks.kick." + std::to_string(k));
    Kick kick;
    kick.step = step_inside(t, "step", run, false);
    if (!run.is_frame(kick.step))
      throw t.error("step", "= " + std::to_string(kick.step) +
                                " is no frame's step: R(τ) starts at the frame that shows the kick");
    if (!m.kick.kicks.empty() && kick.step <= m.kick.kicks.back().step)
      throw t.error("step", "= " + std::to_string(kick.step) + " is not after the previous kick's");
    kick.time = run.time_at(kick.step);
    kick.amplitude = nonzero(t, "amplitude", amplitude, "response");
    kick.mode = static_cast<std::int32_t>(t.integer("mode", mode, 1, 1000000));
    kick.sign.assign(info.n_particles, 0);
    if (t.has("signs")) {
      if (t.has("sign")) throw t.error("sign", "is given with signs: one of them");
      const auto g = signs(t, "signs", info.n_particles, "particles");
      for (std::size_t j = 0; j < by_id.size(); ++j) kick.sign[by_id[j]] = g[j];
    } else {
      const std::int64_t g = t.integer("sign", std::nullopt, -1, 1);
      if (g == 0) throw t.error("sign", "= 0, not +1 or -1");
      kick.sign.assign(info.n_particles, static_cast<std::int8_t>(g));
    }
    t.refuse_unknown();
    m.kick.kicks.push_back(std::move(kick));
  }
  if (m.kick.kicks.empty()) throw kicks.error("kick", "is empty");
  kicks.refuse_unknown();
}

}  // namespace

PerturbationMarkers read_protocol(const std::filesystem::path& path, const TrajectoryInfo& info) {
  const std::string file = path.string();
  if (const auto why = not_a_regular_file(path); !why.empty()) throw InputError(why);
  if (info.markers.has_drag || info.markers.has_kicks)
    throw InputError(option_name("protocol") + " " + file + ": " + info.path.string() +
                     " records its own perturbation markers; a protocol would replace them");
  if (!info.has_time())
    throw InputError(option_name("protocol") + " " + file + ": " + info.path.string() + " has no time; give " +
                     option_name("dt"));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(file + ": cannot open the protocol file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const toml::value root = parse_toml_text(buffer.str(), file);
  TomlTable top(root, file, "");
  const Run run(info);
  PerturbationMarkers m;
  m.location = "protocol " + file;
  m.from_protocol = true;
  if (auto drag = top.table("drag")) read_drag(*drag, run, m);
  if (auto kicks = top.table("kicks")) read_kicks(*kicks, run, m);
  top.refuse_unknown();
  if (!m.has_drag && !m.has_kicks) throw InputError(file + ": declares neither [drag] nor [kicks]");
  return m;
}

std::string protocol_text(const TrajectoryInfo& info, const std::vector<std::int64_t>& ids) {
  std::ostringstream o;
  o.precision(17);
  const auto& m = info.markers;
  auto list = [&](const auto& values) {
    o << '[';
    for (std::size_t k = 0; k < values.size(); ++k) o << (k ? ", " : "") << static_cast<long long>(values[k]);
    o << "]\n";
  };
  o << "# Perturbation protocol of " << info.path.filename().string()
    << " (granfd export): particles by the exported file's ids.\n";
  if (m.has_drag) {
    o << "\n[drag]\nforce = [";
    for (std::size_t a = 0; a < m.drag.force.size(); ++a) o << (a ? ", " : "") << m.drag.force[a];
    o << "]\nparticles = ";
    std::vector<std::int64_t> tagged;
    for (auto r : m.drag.tagged) tagged.push_back(ids[static_cast<std::size_t>(r)]);
    list(tagged);
    for (const auto& s : m.drag.segments) {
      o << "\n[[drag.segment]]\non = " << s.step_on << '\n';
      if (s.step_off >= 0) o << "off = " << s.step_off << '\n';
      o << "signs = ";
      list(s.sign);
    }
  }
  if (m.has_kicks) {
    o << "\n[kicks]\naxis = \"" << axis_names[m.kick.kick_axis] << "\"\nwave_axis = \"" << axis_names[m.kick.wave_axis]
      << "\"\n";
    // Signs in increasing id order.
    std::vector<std::size_t> by_id(ids.size());
    for (std::size_t r = 0; r < by_id.size(); ++r) by_id[r] = r;
    std::sort(by_id.begin(), by_id.end(), [&](auto a, auto b) { return ids[a] < ids[b]; });
    for (const auto& kick : m.kick.kicks) {
      o << "\n[[kicks.kick]]\nstep = " << kick.step << "\namplitude = " << kick.amplitude << "\nmode = " << kick.mode
        << "\nsigns = ";
      std::vector<std::int8_t> g;
      for (auto r : by_id) g.push_back(kick.sign[r]);
      list(g);
    }
  }
  return o.str();
}

}  // namespace granfd
