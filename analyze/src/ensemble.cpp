#include "granfd/analyze/ensemble.hpp"

#include <algorithm>
#include <cmath>

#include "granfd/core/digest.hpp"
#include "granfd/core/error.hpp"

namespace granfd {

namespace {

// What the first and last frames hold, with N and the times: equal for two copies of one file.
std::string content_digest(TrajectoryReader& reader) {
  const auto& info = reader.info();
  Digest d;
  d.add(std::to_string(info.n_particles) + ":" + std::to_string(info.n_frames));
  if (!info.time.empty()) d.add(info.time.data(), info.time.size() * sizeof(double));
  d.add(info.step.data(), info.step.size() * sizeof(std::int64_t));
  FieldSet fields;
  for (Field f : {Field::position, Field::velocity})
    if (info.fields.contains(f)) fields = fields | f;
  if (info.n_frames > 0 && (fields.contains(Field::position) || fields.contains(Field::velocity)))
    for (std::size_t frame : {std::size_t{0}, info.n_frames - 1}) {
      const FrameBlock b = reader.read(frame, 1, fields);
      d.add(b.position.data(), b.position.size() * sizeof(double));
      d.add(b.velocity.data(), b.velocity.size() * sizeof(double));
    }
  return d.hex();
}

// Two files that are one realization would be counted as two and shrink every error bar.
// Returns the files' content digests.
std::vector<std::string> refuse_duplicates(const std::vector<std::filesystem::path>& files,
                                           std::vector<std::unique_ptr<TrajectoryReader>>& readers) {
  std::vector<std::string> digests;
  for (std::size_t k = 0; k < readers.size(); ++k) {
    const auto& info = readers[k]->info();
    digests.push_back(content_digest(*readers[k]));
    for (std::size_t j = 0; j < k; ++j) {
      const auto& other = readers[j]->info();
      const std::string both = files[k].string() + " and " + files[j].string();
      std::error_code ec;
      if (std::filesystem::equivalent(files[k], files[j], ec))
        throw FormatError(both + " are the same file: one realization given twice is not an ensemble");
      if (!info.run_id.empty() && info.run_id == other.run_id)
        throw FormatError(both + " are the same run (run id " + info.run_id +
                          "): one realization twice is not an ensemble");
      if (digests[k] == digests[j])
        throw FormatError(both + " hold the same data (content digest " + digests[k] +
                          "): copies of one realization are not an ensemble");
    }
  }
  return digests;
}

}  // namespace

Ensemble::Ensemble(const std::vector<std::filesystem::path>& files, AnalysisOptions options, ProductMode mode)
    : m_options(std::move(options)), m_mode(mode) {
  if (mode == ProductMode::replay) throw StateError("an ensemble of files does not replay: give it the partials");
  if (files.empty()) throw InputError("no input file");
  for (const auto& f : files) m_readers.push_back(open_trajectory(f, m_options.reader));
  if (files.size() > 1 || mode == ProductMode::record) m_digests = refuse_duplicates(files, m_readers);
  const TrajectoryInfo& first = m_readers.front()->info();
  m_dimension = first.dimension;
  m_names = first.species_names;
  for (std::size_t s = 0; s < m_names.size(); ++s) {
    m_counts.push_back(first.count(static_cast<std::int32_t>(s)));
    m_system_counts.push_back(first.system_count(static_cast<std::int32_t>(s)));
    m_masses.push_back(first.species_mass(static_cast<std::int32_t>(s)));
  }
  for (const auto& r : m_readers) {
    const auto& info = r->info();
    const std::string where = info.path.string();
    std::vector<std::string> notes;
    for (const auto& w : info.warnings) notes.push_back("warning: " + w);
    if (const auto why = incompleteness(info); !why.empty()) notes.push_back("warning: " + where + ": " + why);
    m_notes.insert(m_notes.end(), notes.begin(), notes.end());
    m_file_notes.push_back(std::move(notes));
    if (info.dimension != m_dimension || info.species_names != m_names)
      throw FormatError(where + ": its dimension or species differ from " + first.path.string() +
                        "'s; not one ensemble");
    for (std::size_t s = 0; s < m_names.size(); ++s) {
      const auto si = static_cast<std::int32_t>(s);
      if (info.count(si) != m_counts[s] || info.system_count(si) != m_system_counts[s])
        throw FormatError(where + ": species " + m_names[s] + " has " + std::to_string(info.count(si)) + " of " +
                          std::to_string(info.system_count(si)) + " particles, " + first.path.string() + " " +
                          std::to_string(m_counts[s]) + " of " + std::to_string(m_system_counts[s]));
      const double m = info.species_mass(si);
      if (!(std::isnan(m) && std::isnan(m_masses[s])) && m != m_masses[s])
        throw FormatError(where + ": species " + m_names[s] + " has mass " + number_text(m) + ", " +
                          first.path.string() + " " + number_text(m_masses[s]));
    }
    if (info.n_frames == 0) throw FormatError(where + ": holds no frame");
    if (!info.has_time()) throw FormatError(where + ": has no time; give " + option_name("dt") + " (time = step · dt)");
    // Window
    std::size_t a = 0, b = info.n_frames;
    if (m_options.window_begin)
      a = static_cast<std::size_t>(std::lower_bound(info.time.begin(), info.time.end(), *m_options.window_begin) -
                                   info.time.begin());
    if (m_options.window_end)
      b = static_cast<std::size_t>(std::upper_bound(info.time.begin(), info.time.end(), *m_options.window_end) -
                                   info.time.begin());
    if (b <= a + 1)
      throw InputError(where + ": has fewer than 2 frames" +
                       (m_options.window_begin || m_options.window_end ? " in the " + option_name("window") : ""));
    m_frames.emplace_back(a, b);
  }
  compute_spacing();
  compute_fractions();
}

void Ensemble::compute_spacing() {
  // Uniform spacing (relative tolerance 1e-9), the same in every file.
  std::optional<double> spacing;
  bool uniform = true;
  for (std::size_t k = 0; k < m_readers.size() && uniform; ++k) {
    const auto& t = info(k).time;
    const auto [a, b] = m_frames[k];
    const double h = t[a + 1] - t[a];
    for (std::size_t i = a + 1; i < b; ++i)
      if (std::abs(t[i] - t[i - 1] - h) > 1e-9 * std::abs(h)) uniform = false;
    if (spacing && std::abs(*spacing - h) > 1e-9 * h) uniform = false;
    spacing = h;
  }
  if (uniform) m_spacing = spacing;
}

void Ensemble::compute_fractions() {
  const auto& physics = info(0).physics;
  auto acts = [&](std::size_t r) { return !physics || !physics->are_test_particles(r); };  // infinite dilution
  std::size_t n = 0;
  for (std::size_t r = 0; r < m_system_counts.size(); ++r) n += acts(r) ? m_system_counts[r] : 0;
  m_fractions.clear();
  for (std::size_t s = 0; s < m_system_counts.size(); ++s)
    m_fractions.push_back(acts(s) ? static_cast<double>(m_system_counts[s]) / static_cast<double>(n) : 0.0);
}

void Ensemble::require(FieldSet fields, const std::string& what) const {
  for (const auto& r : m_readers) {
    const auto& info = r->info();
    for (Field f : {Field::position, Field::velocity, Field::malliavin_weight}) {
      if (fields.contains(f) && !info.fields.contains(f))
        throw InputError(info.path.string() + ": " + what + " needs " + FieldSet(f).names() +
                         ", which the file lacks (fields: " + info.fields.names() + ")" +
                         (f == Field::malliavin_weight
                              ? "; granfd simulate writes it for measurements = [\"zero-field-mobility\"]"
                              : ""));
    }
  }
}

void Ensemble::require_masses(const std::string& what) const {
  for (std::size_t s = 0; s < m_masses.size(); ++s)
    if (std::isnan(m_masses[s]))
      throw InputError(info(0).path.string() + ": " + what + " needs the mass of species " + m_names[s] + "; give " +
                       option_name("mass") + " " + m_names[s] + "=M");
}

void CurveSamples::add(const std::vector<double>& value, const std::vector<double>& weight) {
  m_values.push_back(value);
  m_weights.push_back(weight);
}

Curve CurveSamples::result(double lag_step) const {
  std::size_t length = 0;
  for (const auto& v : m_values) length = std::max(length, v.size());
  Curve c;
  for (std::size_t m = 0; m < length; ++m) {
    double w = 0, wx = 0, w2 = 0;
    std::size_t k_count = 0;
    for (std::size_t k = 0; k < m_values.size(); ++k) {
      if (m >= m_values[k].size() || m_weights[k][m] <= 0) continue;
      w += m_weights[k][m], wx += m_weights[k][m] * m_values[k][m], w2 += m_weights[k][m] * m_weights[k][m];
      ++k_count;
    }
    if (k_count == 0) break;
    const double mean = wx / w;
    double spread = 0;
    for (std::size_t k = 0; k < m_values.size(); ++k) {
      if (m >= m_values[k].size() || m_weights[k][m] <= 0) continue;
      spread += m_weights[k][m] * m_weights[k][m] * (m_values[k][m] - mean) * (m_values[k][m] - mean);
    }
    // Weighted standard error of the mean of independent samples.
    const double se =
        k_count > 1 ? student_t_factor(k_count) *
                          std::sqrt(spread / (w * w) * static_cast<double>(k_count) / static_cast<double>(k_count - 1))
                    : std::nan("");
    c.lag_time.push_back(static_cast<double>(m) * lag_step);
    c.value.push_back(mean);
    c.error.push_back(se);
    c.count.push_back(k_count);
  }
  return c;
}

std::vector<double> CurveSamples::mean(std::size_t leave_out) const {
  std::size_t length = 0;
  for (const auto& v : m_values) length = std::max(length, v.size());
  std::vector<double> out(length, std::nan(""));
  for (std::size_t m = 0; m < length; ++m) {
    double w = 0, wx = 0;
    for (std::size_t k = 0; k < m_values.size(); ++k) {
      if (k == leave_out || m >= m_values[k].size() || !(m_weights[k][m] > 0)) continue;
      w += m_weights[k][m], wx += m_weights[k][m] * m_values[k][m];
    }
    if (w > 0) out[m] = wx / w;
  }
  return out;
}

}  // namespace granfd
