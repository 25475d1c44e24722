// granfd analyze FILE… and the single analyzers msd | mobility | response | temperature | fdr:
// options to an Ensemble, one call to analyze(), then the table, JSON and results file.
#include <glob.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "granfd/analyze/report.hpp"
#include "granfd/formats/error.hpp"
#include "granfd/formats/results_writer.hpp"
#include "granfd/version.hpp"
#include "json.hpp"
#include "output_files.hpp"
#include "plots.hpp"
#include "reader_options.hpp"

namespace granfd::cli {

namespace {

struct AnalyzeOptions {
  std::vector<std::string> files;
  std::string observables;
  std::string json;
  std::string results;
  std::string plot;
  std::string window;
  std::string fit;
  std::optional<double> max_lag;
  std::string unwrap = "auto";
  std::string mobility = "auto";
  bool direct = false;
  std::size_t threads = 1;
  std::size_t blocks = 8;
  ReaderFlags reader;
};

// "a:b" with a < b, either side empty (−∞ or +∞); each side a whole number text ("2x" is not 2).
std::pair<double, double> parse_interval(const std::string& text, const std::string& option) {
  const auto colon = text.find(':');
  const std::string usage = option + " '" + text + "' is not a:b with a < b (either side may be empty)";
  auto number = [&](const std::string& part, double empty) {
    if (part.empty()) return empty;
    double x = 0;
    const char* begin = part.data() + (part.front() == '+' ? 1 : 0);
    const auto [ptr, ec] = std::from_chars(begin, part.data() + part.size(), x);
    if (ec != std::errc() || ptr != part.data() + part.size() || !std::isfinite(x)) throw InputError(usage);
    return x;
  };
  if (colon == std::string::npos) throw InputError(usage);
  const double a = number(text.substr(0, colon), -INFINITY), b = number(text.substr(colon + 1), INFINITY);
  if (!(b > a)) throw InputError(usage);
  return {a, b};
}

// Quoted globs ('runs/*.h5') are expanded here: the files are one ensemble of realizations.
std::vector<std::filesystem::path> expand(const std::vector<std::string>& patterns) {
  std::vector<std::filesystem::path> out;
  for (const auto& p : patterns) {
    if (p.find_first_of("*?[") == std::string::npos) {
      out.emplace_back(p);
      continue;
    }
    glob_t g{};
    if (::glob(p.c_str(), 0, nullptr, &g) != 0 || g.gl_pathc == 0) {
      globfree(&g);
      throw InputError(p + ": no file matches");
    }
    for (std::size_t k = 0; k < g.gl_pathc; ++k) out.emplace_back(g.gl_pathv[k]);
    globfree(&g);
  }
  return out;
}

// A flagged number is marked "*" in the table, attached to its error so that the columns stay
// whitespace-separated fields for scripts; the footnotes below the table say why.
std::string cell(const std::optional<Estimate>& e) {
  if (!e) return "-";
  return format_estimate(*e) + (e->warning.empty() ? "" : "*");
}

std::string json_estimate(const std::optional<Estimate>& e) {
  if (!e) return "null";
  std::string out = "{\"value\": " + json_number(e->value) + ", \"error\": " + json_number(e->error) +
                    ", \"samples\": " + std::to_string(e->samples);
  if (!e->warning.empty()) out += ", \"warning\": " + json_string(e->warning);
  return out + "}";
}

std::vector<ResultCurve> curves_of(const AnalysisReport& r, const Ensemble& ens) {
  std::vector<ResultCurve> out;
  auto add = [&](const std::string& name, const Curve& c) {
    out.push_back({name, c.lag_time, c.value, c.error, c.count});
  };
  for (std::size_t s = 0; s < ens.n_species(); ++s) {
    const std::string n = ens.species_name(s);
    if (r.msd) add("msd_" + n, r.msd->msd[s]);
    if (r.mobility) add("chi_" + n, r.mobility->chi[s]);
    if (r.response) add("response_" + n, r.response->response[s]), add("correlation_" + n, r.response->correlation[s]);
  }
  if (r.msd) add("msd_global", r.msd->global_msd);
  if (r.mobility && !r.mobility->global_chi.value.empty()) add("chi_global", r.mobility->global_chi);
  if (r.response)
    add("response_global", r.response->global_response), add("correlation_global", r.response->global_correlation);
  return out;
}

// The table goes to `out`: stdout, or stderr when the JSON itself goes to stdout (--json -).
void print_table(const AnalysisReport& r, std::ostream& out) {
  std::ostringstream o;
  char line[512];
  std::snprintf(line, sizeof line, "%-8s %6s %-7s %-21s %-21s %-21s %-21s %-19s %-21s %-19s %-9s\n", "species", "N",
                "mass", "T", "D", "mu", "T_Einstein=D/mu", "T_Einstein/T", "T_RC", "T_RC/T", "T_theory");
  o << line;
  for (const auto& sp : r.species) {
    std::snprintf(line, sizeof line, "%-8s %6zu %-7s %-21s %-21s %-21s %-21s %-19s %-21s %-19s %-9s\n", sp.name.c_str(),
                  sp.count, std::isnan(sp.mass) ? "-" : number_text(sp.mass).c_str(), cell(sp.temperature).c_str(),
                  cell(sp.diffusion).c_str(), cell(sp.mobility).c_str(), cell(sp.einstein_temperature).c_str(),
                  cell(sp.einstein_ratio).c_str(), cell(sp.rc_temperature).c_str(), cell(sp.rc_ratio).c_str(),
                  sp.theory_temperature ? number_text(*sp.theory_temperature).substr(0, 9).c_str() : "-");
    o << line;
  }
  std::snprintf(line, sizeof line, "%-8s %6s %-7s %-21s %-21s %-21s %-21s %-19s %-21s\n", "global", "", "",
                cell(r.global.temperature).c_str(), cell(r.global.diffusion).c_str(), cell(r.global.mobility).c_str(),
                cell(r.global.einstein_temperature).c_str(), "", cell(r.global.rc_temperature).c_str());
  o << line;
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
  o << "D in the standard convention <|dr|^2> = 2dD t (the paper's D is half); T_Einstein = D/mu (= 2D/mu in the "
       "paper's).\n";
  const auto flagged = r.warnings();
  for (const auto& w : flagged) o << "* " << w << '\n';
  for (const auto& c : r.checks) o << c.text << '\n';
  for (const auto& n : r.notes) o << n << '\n';
  out << o.str();
  out.flush();
  for (const auto& w : flagged) std::cerr << "warning: " << w << '\n';
}

void write_json(const std::string& path, const AnalysisReport& r, const std::vector<ResultCurve>& curves,
                const std::vector<std::filesystem::path>& files) {
  std::ostringstream o;
  o << "{\n  \"files\": [";
  for (std::size_t k = 0; k < files.size(); ++k) o << (k ? ", " : "") << json_string(files[k].string());
  o << "],\n  \"granfd_version\": " << json_string(code_version)
    << ", \"schema_version\": 2,\n  \"conventions\": {\"diffusion\": \"<|dr|^2> = 2 d D t\", \"einstein_temperature\": "
       "\"D / mobility\"},\n  "
       "\"species\": [\n";
  for (std::size_t s = 0; s < r.species.size(); ++s) {
    const auto& sp = r.species[s];
    o << "    {\"name\": " << json_string(sp.name) << ", \"count\": " << sp.count
      << ", \"mass\": " << json_number(sp.mass) << ", \"fraction\": " << json_number(sp.fraction)
      << ", \"temperature\": " << json_estimate(sp.temperature)
      << ", \"temperature_ratio\": " << json_estimate(sp.temperature_ratio)
      << ", \"diffusion\": " << json_estimate(sp.diffusion)
      << ", \"mobility\": " << json_estimate(sp.mobility)
      << ", \"einstein_temperature\": " << json_estimate(sp.einstein_temperature)
      << ", \"einstein_ratio\": " << json_estimate(sp.einstein_ratio)
      << ", \"rc_temperature\": " << json_estimate(sp.rc_temperature)
      << ", \"rc_ratio\": " << json_estimate(sp.rc_ratio) << ", \"theory_temperature\": "
      << (sp.theory_temperature ? json_number(*sp.theory_temperature) : std::string("null")) << "}"
      << (s + 1 < r.species.size() ? "," : "") << '\n';
  }
  const auto& g = r.global;
  o << "  ],\n  \"global\": {\"temperature\": " << json_estimate(g.temperature)
    << ", \"diffusion\": " << json_estimate(g.diffusion) << ", \"mobility\": " << json_estimate(g.mobility)
    << ", \"einstein_temperature\": " << json_estimate(g.einstein_temperature)
    << ", \"einstein_prediction\": " << json_estimate(g.einstein_prediction)
    << ", \"rc_temperature\": " << json_estimate(g.rc_temperature)
    << ", \"rc_curvature\": " << json_estimate(g.rc_curvature) << "},\n  \"series\": {\n";
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const auto& c = curves[k];
    auto list = [&](const auto& v) {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json_number(static_cast<double>(v[i]));
      return s + "]";
    };
    o << "    " << json_string(c.name) << ": {\"lag_time\": " << list(c.lag_time) << ", \"value\": " << list(c.value)
      << ", \"error\": " << list(c.error) << ", \"count\": " << list(c.count) << "}"
      << (k + 1 < curves.size() ? "," : "") << '\n';
  }
  // The fit windows as data: lags [begin, end], the crossover τ_c, and the window's own flag.
  auto window = [](const LinearFitWindow& w) {
    std::string out = "{\"begin\": " + json_number(w.begin) + ", \"end\": " + json_number(w.end) +
                      ", \"crossover\": " + json_number(w.crossover);
    if (!w.warning.empty()) out += ", \"warning\": " + json_string(w.warning);
    return out + "}";
  };
  auto fits = [&](const char* name, const std::vector<LinearFitWindow>& per_species, const LinearFitWindow& global,
                  bool with_global) {
    std::string out = std::string("\"") + name + "\": {";
    for (std::size_t s = 0; s < per_species.size() && s < r.species.size(); ++s)
      out += (s ? ", " : "") + json_string(r.species[s].name) + ": " + window(per_species[s]);
    if (with_global) out += std::string(per_species.empty() ? "" : ", ") + "\"global\": " + window(global);
    return out + "}";
  };
  o << "  },\n  \"fits\": {";
  if (r.msd) o << fits("diffusion", r.msd->fits, r.msd->global_fit, true);
  if (r.mobility)
    o << (r.msd ? ", " : "")
      << fits("mobility", r.mobility->fits, r.mobility->global_fit, std::isfinite(r.mobility->global_mobility.value));
  o << "},\n  \"checks\": [";
  for (std::size_t k = 0; k < r.checks.size(); ++k) {
    const auto& c = r.checks[k];
    o << (k ? "," : "") << "\n    {\"subject\": " << json_string(c.subject)
      << ", \"relation\": " << json_string(c.relation) << ", \"sigmas\": " << json_number(c.sigmas)
      << ", \"verdict\": " << json_string(c.verdict) << ", \"text\": " << json_string(c.text);
    if (!c.warning.empty()) o << ", \"warning\": " << json_string(c.warning);
    o << "}";
  }
  o << (r.checks.empty() ? "" : "\n  ") << "],\n  \"notes\": [";
  for (std::size_t k = 0; k < r.notes.size(); ++k) o << (k ? ", " : "") << json_string(r.notes[k]);
  o << "]\n}\n";
  if (path == "-") {
    std::cout << o.str() << std::flush;
    if (!std::cout) throw StateError("--json -: cannot write to standard output");
    return;
  }
  write_text("--json", path, o.str());
}

void run(const AnalyzeOptions& o, ObservableSet wanted, bool strict) {
  AnalysisOptions a;
  a.reader = to_reader_options(o.reader);
  a.unwrap = parse_unwrap_mode(o.unwrap);
  if (!o.window.empty()) {
    const auto [lo, hi] = parse_interval(o.window, "--window");
    if (std::isfinite(lo)) a.window_begin = lo;
    if (std::isfinite(hi)) a.window_end = hi;
  }
  if (!o.fit.empty()) {
    const auto [lo, hi] = parse_interval(o.fit, "--fit");
    a.fit_begin = std::isfinite(lo) ? lo : 0.0;
    if (std::isfinite(hi))
      a.fit_end = hi;
    else
      a.fit_end = 1e300;
  }
  if (o.max_lag && !(*o.max_lag > 0 && std::isfinite(*o.max_lag)))
    throw InputError("--max-lag " + number_text(*o.max_lag) + " is not a positive number");
  a.max_lag = o.max_lag;
  if (o.threads < 1) throw InputError("--threads 0: at least one thread");
  if (o.blocks < 1) throw InputError("--blocks 0: at least one block");
  a.direct = o.direct;
  if (o.mobility == "auto")
    a.mobility = MobilityMethod::automatic;
  else if (o.mobility == "drag")
    a.mobility = MobilityMethod::drag;
  else if (o.mobility == "zero-field")
    a.mobility = MobilityMethod::zero_field;
  else
    throw InputError("--mobility '" + o.mobility + "' is not one of auto, drag, zero-field");
  a.threads = o.threads;
  a.blocks = o.blocks;
  if (!o.observables.empty()) {
    wanted = {};
    strict = true;
    std::stringstream list(o.observables);
    std::string item;
    while (std::getline(list, item, ',')) {
      if (item == "temperature")
        wanted.temperature = true;
      else if (item == "msd")
        wanted.msd = true;
      else if (item == "mobility")
        wanted.mobility = true;
      else if (item == "response")
        wanted.response = true;
      else
        throw InputError("--observables: '" + item + "' is not one of temperature, msd, mobility, response");
    }
  }
  const auto files = expand(o.files);
  if (!o.json.empty() && o.json != "-") refuse_input_as_output("--json", o.json, files);
  if (!o.results.empty()) refuse_input_as_output("-o", o.results, files);
  if (!o.plot.empty()) refuse_input_as_output("--plot", o.plot, files);
  Ensemble ensemble(files, a);
  const AnalysisReport report = analyze(ensemble, wanted, strict);
  const auto curves = curves_of(report, ensemble);
  print_table(report, o.json == "-" ? std::cerr : std::cout);
  if (!o.json.empty()) write_json(o.json, report, curves, files);
  if (!o.plot.empty()) write_plots(o.plot, report);
  if (!o.results.empty()) {
    std::vector<ResultScalar> scalars;
    auto add = [&](const std::string& name, const std::optional<Estimate>& e) {
      if (e) scalars.push_back({name, e->value, e->error});
    };
    for (const auto& sp : report.species) {
      add("temperature_" + sp.name, sp.temperature), add("diffusion_" + sp.name, sp.diffusion),
          add("mobility_" + sp.name, sp.mobility);
      add("einstein_temperature_" + sp.name, sp.einstein_temperature),
          add("rc_temperature_" + sp.name, sp.rc_temperature);
    }
    add("temperature_global", report.global.temperature), add("diffusion_global", report.global.diffusion);
    add("mobility_global", report.global.mobility),
        add("einstein_temperature_global", report.global.einstein_temperature);
    add("einstein_prediction_global", report.global.einstein_prediction),
        add("rc_temperature_global", report.global.rc_temperature);
    std::string provenance;
    for (const auto& n : report.notes) provenance += n + "\n";
    const auto partial = partial_path(o.results);
    try {
      write_results(partial, curves, scalars, provenance);
    } catch (...) {
      std::filesystem::remove(partial);
      throw;
    }
    publish(partial, o.results);
  }
}

void add_one(CLI::App& app, const std::string& name, const std::string& help, ObservableSet wanted, bool strict) {
  auto options = std::make_shared<AnalyzeOptions>();
  auto* cmd = app.add_subcommand(name, help);
  if (name == "analyze") cmd->alias("analyse");
  cmd->add_option("files", options->files,
                  "trajectories; several files (or a quoted glob) are one ensemble of realizations")
      ->required();
  if (name == "analyze")
    cmd->add_option("--observables", options->observables,
                    "comma list of temperature, msd, mobility, response (default: what the input allows)");
  cmd->add_option("--json", options->json,
                  "write the results as JSON (README: JSON schema); '-': to stdout, the table to stderr");
  cmd->add_option("-o,--output", options->results, "write the curves and numbers as H5MD observables/analysis/<name>");
  cmd->add_option("--plot", options->plot, "write PNG plots (chi vs B, 2mR vs mC, B(t)) and their gnuplot scripts to this folder");
  cmd->add_option("--window", options->window, "a:b time window of the steady part (either side may be empty)");
  cmd->add_option("--max-lag", options->max_lag,
                  "longest lag time of the curves (default: half an origin block for one file, a quarter of the window "
                  "for several)");
  cmd->add_option("--fit", options->fit, "a:b lag window of the D and mu fits (default: automatic, reported)");
  cmd->add_option("--unwrap", options->unwrap, "auto, images, minimum-image or none");
  cmd->add_option("--mobility", options->mobility,
                  "where mu comes from: drag (markers), zero-field (Malliavin weights), auto (the weights when the "
                  "files have them)");
  cmd->add_flag("--direct", options->direct, "MSD and C by the direct sum instead of FFT (for checks)");
  cmd->add_option("--threads", options->threads, "threads for the FFT correlations")->check(CLI::Range(1, 256));
  cmd->add_option("--blocks", options->blocks,
                  "origin blocks for the error bars of B and C from a single file (the values use every origin)")
      ->check(CLI::Range(1, 1000000));
  add_reader_flags(*cmd, options->reader);
  cmd->callback([options, wanted, strict] { run(*options, wanted, strict); });
}

}  // namespace

void add_analyze_commands(CLI::App& app) {
  add_one(app, "analyze",
          "Everything the input allows: T_s, MSD and D_s, mobility, R and C, FD ratios, global quantities",
          {true, true, true, true}, false);
  add_one(app, "temperature", "Partial temperatures T_s and the global T", {true, false, false, false}, true);
  add_one(app, "msd", "Mean-square displacement B_s(t) and D_s", {false, true, false, false}, true);
  add_one(app, "mobility", "Mobility chi_s(t) and mu_s from the drag markers", {false, false, true, false}, true);
  add_one(app, "response", "Staggered response R_s(t) and correlation C_s(t) from the kick markers",
          {false, false, false, true}, true);
  add_one(app, "fdr", "FD checks: Einstein (D/mu) and R-C temperatures against T_s, and the global Eq. (global)",
          {true, true, true, true}, false);
}

}  // namespace granfd::cli
