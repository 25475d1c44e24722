// The analysis report as the table, its footnotes and checks, and the JSON (README: JSON schema).
#include "report_output.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "granfd/core/error.hpp"
#include "granfd/version.hpp"

namespace granfd::cli {

namespace {

// A flagged number is marked "*" in the table, attached to its error so that the columns stay
// whitespace-separated fields for scripts; the footnotes below the table say why.
std::string cell(const std::optional<Estimate>& e) {
  if (!e) return "-";
  return format_estimate(*e) + (e->warning.empty() ? "" : "*");
}

Json json_estimate(const std::optional<Estimate>& e) {
  if (!e) return nullptr;
  Json out = {{"value", json_number(e->value)}, {"error", json_number(e->error)}, {"samples", e->samples}};
  if (!e->warning.empty()) out["warning"] = e->warning;
  return out;
}

}  // namespace

std::vector<ResultCurve> curves_of(const AnalysisReport& r, const Ensemble&) {
  std::vector<ResultCurve> out;
  for (const auto& [name, species, c] : r.curves) out.push_back({name, c.lag_time, c.value, c.error, c.count});
  return out;
}

// The table goes to `out`: stdout, or stderr when the JSON itself goes to stdout (--json -).
namespace {
// What the readers guessed or fixed (a flat axis dropped, unwrapped positions, masses given) is
// in the notes and, since it changes what the numbers mean, on stderr too.
void print_reader_warnings(const AnalysisReport& r) {
  for (const auto& n : r.notes)
    if (n.rfind("warning: ", 0) == 0) std::cerr << one_line(n) << '\n';
}
}  // namespace

namespace {

// The Gaussian theory's T_s to the decimals of the measured T_s beside it (it has no error bar of
// its own: it is not a measurement), else to four significant digits.
std::string theory_cell(const SpeciesReport& sp) {
  if (!sp.theory_temperature) return "-";
  char b[32];
  const auto& t = sp.temperature;
  if (t && std::isfinite(t->error) && t->error > 0) {
    const int decimals = std::max(0, 1 - static_cast<int>(std::floor(std::log10(t->error))));
    std::snprintf(b, sizeof b, "%.*f", decimals, *sp.theory_temperature);
  } else {
    std::snprintf(b, sizeof b, "%.4g", *sp.theory_temperature);
  }
  return b;
}

// Columns on a terminal: UTF-8 characters, not bytes (±, τ, ≥ take one each).
std::size_t columns(const std::string& text) {
  std::size_t n = 0;
  for (const char c : text) n += (static_cast<unsigned char>(c) & 0xC0U) != 0x80U ? 1 : 0;
  return n;
}

// A line of text wrapped at `width` columns between words, continued with two spaces.
std::string wrapped(const std::string& text, std::size_t width) {
  if (columns(text) <= width) return text;
  std::string out, line;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find(' ', at);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(at, end - at);
    if (!line.empty() && columns(line) + 1 + columns(word) > width) {
      out += line + "\n";
      line = "  " + word;
    } else {
      line += (line.empty() ? "" : " ") + word;
    }
    at = end + 1;
  }
  return out + line;
}

}  // namespace

void print_table(const AnalysisReport& r, std::ostream& out, bool wide) {
  std::ostringstream o;
  char line[512];
  auto mass_text = [](const SpeciesReport& sp) {
    return std::isnan(sp.mass) ? std::string("-") : number_text(sp.mass);
  };
  if (wide) {
    std::snprintf(line, sizeof line, "%-8s %6s %-7s %-21s %-21s %-21s %-21s %-19s %-21s %-19s %-9s\n", "species", "N",
                  "mass", "T", "D", "mu", "T_Einstein=D/mu", "T_Einstein/T", "T_RC", "T_RC/T", "T_Gauss");
    o << line;
    for (const auto& sp : r.species) {
      std::snprintf(line, sizeof line, "%-8s %6zu %-7s %-21s %-21s %-21s %-21s %-19s %-21s %-19s %-9s\n",
                    sp.name.c_str(), sp.count, mass_text(sp).c_str(), cell(sp.temperature).c_str(),
                    cell(sp.diffusion).c_str(), cell(sp.mobility).c_str(), cell(sp.einstein_temperature).c_str(),
                    cell(sp.einstein_ratio).c_str(), cell(sp.rc_temperature).c_str(), cell(sp.rc_ratio).c_str(),
                    theory_cell(sp).c_str());
      o << line;
    }
    std::snprintf(line, sizeof line, "%-8s %6s %-7s %-21s %-21s %-21s %-21s %-19s %-21s\n", "global", "", "",
                  cell(r.global.temperature).c_str(), cell(r.global.diffusion).c_str(), cell(r.global.mobility).c_str(),
                  cell(r.global.einstein_temperature).c_str(), "", cell(r.global.rc_temperature).c_str());
    o << line;
  } else {
    // Two tables of at most 100 columns: what was measured, then the FD temperatures.
    std::snprintf(line, sizeof line, "%-8s %6s %-7s %-19s %-19s %-19s\n", "species", "N", "mass", "T", "D", "mu");
    o << line;
    for (const auto& sp : r.species) {
      std::snprintf(line, sizeof line, "%-8s %6zu %-7s %-19s %-19s %-19s\n", sp.name.c_str(), sp.count,
                    mass_text(sp).c_str(), cell(sp.temperature).c_str(), cell(sp.diffusion).c_str(),
                    cell(sp.mobility).c_str());
      o << line;
    }
    std::snprintf(line, sizeof line, "%-8s %6s %-7s %-19s %-19s %-19s\n", "global", "", "",
                  cell(r.global.temperature).c_str(), cell(r.global.diffusion).c_str(),
                  cell(r.global.mobility).c_str());
    o << line;
    std::snprintf(line, sizeof line, "%-8s %-19s %-16s %-19s %-16s %-9s\n", "species", "T_Einstein=D/mu",
                  "T_Einstein/T", "T_RC", "T_RC/T", "T_Gauss");
    o << line;
    for (const auto& sp : r.species) {
      std::snprintf(line, sizeof line, "%-8s %-19s %-16s %-19s %-16s %-9s\n", sp.name.c_str(),
                    cell(sp.einstein_temperature).c_str(), cell(sp.einstein_ratio).c_str(),
                    cell(sp.rc_temperature).c_str(), cell(sp.rc_ratio).c_str(), theory_cell(sp).c_str());
      o << line;
    }
    std::snprintf(line, sizeof line, "%-8s %-19s %-16s %-19s\n", "global", cell(r.global.einstein_temperature).c_str(),
                  "", cell(r.global.rc_temperature).c_str());
    o << line;
  }
  for (const auto& sp : r.species)
    if (sp.temperature_ratio)
      o << "T_" << sp.name << "/T_" << r.species.front().name << " = " << cell(sp.temperature_ratio) << '\n';
  if (r.global.einstein_prediction)
    o << "Eq. (global) prediction of D/mu from D_s, T_s: " << format_estimate(*r.global.einstein_prediction)
      << (r.global.einstein_temperature ? ", measured " + format_estimate(*r.global.einstein_temperature)
                                        : std::string())
      << '\n';
  if (r.global.rc_curvature)
    o << "global R(C) curvature (0 for a straight line): " << format_estimate(*r.global.rc_curvature) << '\n';
  o << "D in the standard convention <|dr|^2> = 2dD t (the paper's D is half); T_Einstein = D/mu (= 2D/mu in\n"
       "the paper's). T_Gauss: the Gaussian Enskog-Boltzmann theory's stationary T_s (not measured).\n";
  const std::size_t width = wide ? std::string::npos : 100;
  const auto flagged = r.warnings();
  for (const auto& w : flagged) o << wrapped("* " + w, width) << '\n';
  for (const auto& c : r.checks) o << wrapped(c.text, width) << '\n';
  for (const auto& n : r.notes) o << wrapped(n, width) << '\n';
  out << o.str();
  out.flush();
  for (const auto& w : flagged) std::cerr << "warning: " << one_line(w) << '\n';
  print_reader_warnings(r);
}

void print_fd_checks(const AnalysisReport& r, std::ostream& out) {
  std::ostringstream o;
  char line[512];
  std::snprintf(line, sizeof line, "%-8s %-18s %-18s %-16s %-18s %-16s\n", "species", "T", "T_Einstein=D/mu",
                "T_Einstein/T", "T_RC", "T_RC/T");
  o << line;
  for (const auto& sp : r.species) {
    std::snprintf(line, sizeof line, "%-8s %-18s %-18s %-16s %-18s %-16s\n", sp.name.c_str(),
                  cell(sp.temperature).c_str(), cell(sp.einstein_temperature).c_str(), cell(sp.einstein_ratio).c_str(),
                  cell(sp.rc_temperature).c_str(), cell(sp.rc_ratio).c_str());
    o << line;
  }
  std::snprintf(line, sizeof line, "%-8s %-18s %-18s %-16s %-18s\n", "global", cell(r.global.temperature).c_str(),
                cell(r.global.einstein_temperature).c_str(), "", cell(r.global.rc_temperature).c_str());
  o << line;
  if (r.global.einstein_prediction) o << "Eq. (global): " << format_estimate(*r.global.einstein_prediction) << '\n';
  if (r.checks.empty()) o << "no FD check: the files give neither D and mu nor R and C (see granfd analyze)\n";
  for (const auto& c : r.checks) o << wrapped(c.text, 100) << '\n';
  const auto flagged = r.warnings();
  for (const auto& w : flagged) o << wrapped("* " + w, 100) << '\n';
  out << o.str();
  out.flush();
  for (const auto& w : flagged) std::cerr << "warning: " << one_line(w) << '\n';
  print_reader_warnings(r);
}

Json json_number(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

std::string json_text(const Json& document) {
  return document.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

Json report_json(const AnalysisReport& r, const std::vector<ResultCurve>& curves,
                 const std::vector<std::filesystem::path>& files, const Json& measure) {
  Json o;
  o["files"] = Json::array();
  for (const auto& f : files) o["files"].push_back(f.string());
  o["granfd_version"] = code_version;
  o["schema_version"] = 2;
  o["conventions"] = {{"diffusion", "<|dr|^2> = 2 d D t"}, {"einstein_temperature", "D / mobility"}};
  o["species"] = Json::array();
  for (const auto& sp : r.species)
    o["species"].push_back({{"name", sp.name},
                            {"count", sp.count},
                            {"mass", json_number(sp.mass)},
                            {"fraction", json_number(sp.fraction)},
                            {"temperature", json_estimate(sp.temperature)},
                            {"temperature_ratio", json_estimate(sp.temperature_ratio)},
                            {"diffusion", json_estimate(sp.diffusion)},
                            {"mobility", json_estimate(sp.mobility)},
                            {"einstein_temperature", json_estimate(sp.einstein_temperature)},
                            {"einstein_ratio", json_estimate(sp.einstein_ratio)},
                            {"rc_temperature", json_estimate(sp.rc_temperature)},
                            {"rc_ratio", json_estimate(sp.rc_ratio)},
                            {"theory_temperature", sp.theory_temperature ? json_number(*sp.theory_temperature)
                                                                         : Json(nullptr)}});
  const auto& g = r.global;
  o["global"] = {{"temperature", json_estimate(g.temperature)},
                 {"diffusion", json_estimate(g.diffusion)},
                 {"mobility", json_estimate(g.mobility)},
                 {"einstein_temperature", json_estimate(g.einstein_temperature)},
                 {"einstein_prediction", json_estimate(g.einstein_prediction)},
                 {"rc_temperature", json_estimate(g.rc_temperature)},
                 {"rc_curvature", json_estimate(g.rc_curvature)}};
  auto list = [](const auto& v) {
    Json out = Json::array();
    for (const auto& x : v) out.push_back(json_number(static_cast<double>(x)));
    return out;
  };
  o["series"] = Json::object();
  for (const auto& c : curves)
    o["series"][c.name] = {
        {"lag_time", list(c.lag_time)}, {"value", list(c.value)}, {"error", list(c.error)}, {"count", list(c.count)}};
  // The fit windows as data: lags [begin, end], the crossover τ_c, and the window's own flag.
  auto window = [](const LinearFitWindow& w) {
    Json out = {{"begin", json_number(w.begin)}, {"end", json_number(w.end)}, {"crossover", json_number(w.crossover)}};
    if (!w.warning.empty()) out["warning"] = w.warning;
    return out;
  };
  o["fits"] = Json::object();
  for (const auto& [quantity, windows] : r.fits) {
    Json out = Json::object();
    for (std::size_t s = 0; s < windows.species.size() && s < r.species.size(); ++s)
      out[r.species[s].name] = window(windows.species[s]);
    if (windows.with_global) out["global"] = window(windows.global);
    o["fits"][quantity] = std::move(out);
  }
  o["checks"] = Json::array();
  for (const auto& c : r.checks) {
    Json check = {{"subject", c.subject},
                  {"relation", c.relation},
                  {"sigmas", json_number(c.sigmas)},
                  {"verdict", c.verdict},
                  {"text", c.text}};
    if (!c.warning.empty()) check["warning"] = c.warning;
    if (!c.cause.empty()) check["cause"] = c.cause;
    if (c.predicted_excess) check["predicted_excess"] = json_estimate(*c.predicted_excess);
    o["checks"].push_back(std::move(check));
  }
  o["notes"] = r.notes;
  if (!measure.is_null()) o["measure"] = measure;
  return o;
}

}  // namespace granfd::cli
