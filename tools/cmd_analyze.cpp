// granfd analyze FILE… and the single analyzers msd | mobility | response | temperature | fdr:
// options to an Ensemble, one call to analyze(), then the table, JSON and results file.
#include <glob.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "analysis_outputs.hpp"
#include "cluster.hpp"
#include "distributed_analysis.hpp"
#include "commands.hpp"
#include "granfd/analyze/report.hpp"
#include "granfd/formats/archive.hpp"
#include "granfd/core/error.hpp"
#include "granfd/formats/results_writer.hpp"
#include "granfd/version.hpp"
#include "output_files.hpp"
#include "plots.hpp"
#include "report_output.hpp"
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
  bool plain_response = false;
  std::size_t threads = 1;
  std::size_t blocks = 8;
  std::size_t modes = 4;
  bool fd_only = false;  // `fdr`: the FD checks alone
  bool wide = false;
  bool overwrite = false;
  std::string partial;   // --partial OUT.h5: the per-file products, for granfd merge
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
  a.response_control_variate = !o.plain_response;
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
  a.current_modes = o.modes;
  if (!o.observables.empty()) {
    wanted = ObservableSet::parse(o.observables, "--observables");
    strict = true;
  }
  const auto files = expand(o.files);
  // No output replaces an input, nor any existing file (another run's trajectory, a partial, an
  // earlier result) unless --overwrite.
  if (!o.json.empty() && o.json != "-") refuse_input_as_output("--json", o.json, files);
  if (!o.results.empty()) refuse_input_as_output("-o", o.results, files);
  if (!o.plot.empty()) refuse_input_as_output("--plot", o.plot, files);
  if (!o.json.empty() && o.json != "-") refuse_existing("--json", o.json, o.overwrite);
  if (!o.results.empty()) refuse_existing("-o", o.results, o.overwrite);
  if (!o.partial.empty()) refuse_existing("--partial", o.partial, o.overwrite);
  const AnalysisOutputs outputs{o.json, o.results, o.plot, o.fd_only, o.wide};
  const Cluster& world = Cluster::world();
  if (!o.partial.empty()) {
    if (!o.json.empty() || !o.results.empty() || !o.plot.empty())
      throw InputError("--partial writes the partial sums only: give --json, -o and --plot to granfd merge");
    refuse_input_as_output("--partial", o.partial, files);
    if (world.distributed()) throw InputError("--partial under mpirun: the ranks reduce among themselves; drop --partial");
    std::vector<std::string> notes;
    const Archive archive = partial_analysis(files, a, wanted, strict, &notes);
    const auto partial = partial_path(o.partial);
    try {
      write_archive(partial, partial_root, partial_kind, archive);
    } catch (...) {
      std::filesystem::remove(partial);
      throw;
    }
    publish(partial, o.partial);
    std::cout << "partial analysis of " << files.size() << " file" << (files.size() == 1 ? "" : "s") << " -> "
              << o.partial << " (granfd merge PARTIAL… combines partials into the ensemble's analysis)\n";
    for (const auto& n : notes)
      if (n.starts_with("skipped ")) std::cout << "  " << n << '\n';
    return;
  }
  if (world.distributed()) {
    const auto shared = analyze_over_ranks(world, files, a, wanted, strict);
    if (shared.report) write_analysis_outputs(outputs, *shared.report, *shared.ensemble, files);
    return;
  }
  Ensemble ensemble(files, a);
  const AnalysisReport report = analyze(ensemble, wanted, strict);
  write_analysis_outputs(outputs, report, ensemble, files);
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
                    "comma list of " + analysis_names() + " (default: what the input allows)");
  cmd->add_option("--json", options->json,
                  "write the results as JSON (README: JSON schema); '-': to stdout, the table to stderr");
  cmd->add_option("-o,--output", options->results, "write the curves and numbers as H5MD observables/analysis/<name>");
  cmd->add_option("--partial", options->partial,
                  "write the ensemble's partial sums (what every number and error needs from each file) to this "
                  "file instead of the results, for granfd merge (job arrays)");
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
  cmd->add_flag("--plain-response", options->plain_response,
                "R_s without the control variate (the pre-kick part of each kick is not subtracted)");
  cmd->add_flag("--overwrite", options->overwrite, "replace existing output files (--json, -o, --partial)");
  cmd->add_flag("--wide", options->wide, "the table in one block and the notes unwrapped (default: 100 columns)");
  cmd->add_flag("--direct", options->direct, "MSD and C by the direct sum instead of FFT (for checks)");
  cmd->add_option("--threads", options->threads, "threads for the FFT correlations")->check(CLI::Range(1, 256));
  cmd->add_option("--blocks", options->blocks,
                  "origin blocks for the error bars of B and C from a single file (the values use every origin)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--modes", options->modes,
                  "wave vectors k = 2πn/L, n = 1 … this, of the current spectra (--observables currents)")
      ->check(CLI::Range(1, 64));
  add_reader_flags(*cmd, options->reader);
  options->fd_only = name == "fdr";
  cmd->callback([options, wanted, strict] { run(*options, wanted, strict); });
}

}  // namespace

void add_analyze_commands(CLI::App& app) {
  add_one(app, "analyze",
          "Everything the input allows: T_s, MSD and D_s, mobility, R and C, FD ratios, global quantities",
          ObservableSet::defaults(), false);
  // One subcommand per analysis of the registry: that analysis alone.
  for (const Analysis& a : analyses()) {
    std::string help = a.summary;
    help[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(help[0])));
    add_one(app, a.name, help, ObservableSet::of({a.name}), true);
  }
  add_one(app, "fdr",
          "The FD checks alone: T_Einstein = D/mu and T_RC against T_s per species, the global D/mu against T and "
          "Eq. (global), in a short table and in words (the JSON as analyze's)",
          ObservableSet::defaults(), false);
}

}  // namespace granfd::cli
