// granfd measure SCENE.toml --target NAME=GOAL … [--max-time S] -o DIR: realizations of a scene in
// batches on every core, the ensemble analysed after each batch, until every target is met or the
// time is up. The composition of simulate and analyze; neither knows of the other. Each
// realization is analysed into its partial (the per-file products of analyze --partial) as soon
// as it is written, and its trajectory deleted unless --keep-trajectories: the ensemble of every
// round is rebuilt from the partials (what granfd merge does), so the disk holds megabytes.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include "analysis_outputs.hpp"
#include "cluster.hpp"
#include "commands.hpp"
#include "granfd/analyze/report.hpp"
#include "granfd/analyze/stopping_rule.hpp"
#include "granfd/core/error.hpp"
#include "output_files.hpp"
#include "parallel_runs.hpp"
#include "plots.hpp"
#include "report_output.hpp"

namespace granfd::cli {

namespace {

struct MeasureOptions {
  std::string scene;
  std::string output;
  std::vector<std::string> targets;
  std::vector<std::string> overrides;
  double max_time = 600;
  std::size_t jobs = 0;
  std::size_t min_realizations = 8;
  std::size_t max_realizations = 100000;
  std::optional<double> max_lag;  // as for analyze
  std::string plot;               // --plot DIR, as for analyze
  bool wide = false;              // --wide, as for analyze
  bool keep_trajectories = false;
  bool overwrite = false;
  bool quiet = false;
};

// One goal: a relative standard error, or a check decided at a number of sigmas.
struct Target {
  std::string text;     // as given
  std::string name;     // temperature, einstein_ratio, global.mobility, global_einstein, …
  std::string species;  // "" = every species (per-species names), or one
  double goal = 0;
  bool sigmas = false;  // goal is "Zsigma": |ratio − 1| / error ≥ Z (a check decided as violated)
};

const std::vector<std::string> species_names{"temperature",          "temperature_ratio", "diffusion",
                                             "mobility",             "einstein_temperature",
                                             "einstein_ratio",       "rc_temperature",    "rc_ratio"};
const std::vector<std::string> global_names{"global.temperature",          "global.diffusion",
                                            "global.mobility",             "global.einstein_temperature",
                                            "global.einstein_prediction",  "global.rc_temperature"};
const std::vector<std::string> check_names{"global_einstein", "global_equation"};

bool one_of(const std::string& s, const std::vector<std::string>& list) {
  return std::find(list.begin(), list.end(), s) != list.end();
}

Target parse_target(const std::string& text) {
  const auto eq = text.find('=');
  const std::string usage = "--target '" + text +
                            "' is not NAME[:SPECIES]=GOAL (GOAL a relative error such as 0.01, or Zsigma for a "
                            "check; README: granfd measure)";
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) throw InputError(usage);
  Target t;
  t.text = text;
  std::string name = text.substr(0, eq), goal = text.substr(eq + 1);
  if (const auto colon = name.find(':'); colon != std::string::npos)
    t.species = name.substr(colon + 1), name = name.substr(0, colon);
  t.name = name;
  if (goal.size() > 5 && goal.compare(goal.size() - 5, 5, "sigma") == 0) t.sigmas = true, goal.resize(goal.size() - 5);
  std::size_t used = 0;
  try {
    t.goal = std::stod(goal, &used);
  } catch (const std::exception&) {
    throw InputError(usage);
  }
  if (used != goal.size() || !std::isfinite(t.goal) || !(t.goal > 0)) throw InputError(usage);
  const bool per_species = one_of(name, species_names), global = one_of(name, global_names),
             check = one_of(name, check_names);
  if (!per_species && !global && !check) {
    std::string all;
    for (const auto* list : {&species_names, &global_names, &check_names})
      for (const auto& n : *list) all += (all.empty() ? "" : ", ") + n;
    throw InputError("--target '" + text + "': " + name + " is not one of " + all);
  }
  if (!t.species.empty() && !per_species)
    throw InputError("--target '" + text + "': " + name + " has no species (it is global)");
  if (t.sigmas && !(check || name == "einstein_ratio" || name == "rc_ratio"))
    throw InputError("--target '" + text + "': a goal in sigmas is for a check (einstein_ratio, rc_ratio, " +
                     "global_einstein, global_equation); give " + name + " a relative error");
  if (check && !t.sigmas)
    throw InputError("--target '" + text + "': " + name + " is a check; give its goal in sigmas (" + name +
                     "=5sigma)");
  return t;
}

// Where a target stands after a batch: one line per number it covers.
struct Standing {
  std::string label;     // "einstein_ratio:A"
  std::string reached;   // "1.4 % (goal 1 %)", "6.2 sigma (goal 5)"
  bool met = false;
  double value = NAN;     // what was reached: the relative error (0.014), or the sigmas (6.2)
  double goal = NAN;      // and the goal, in the same unit
  const char* unit = "";  // "relative error" or "sigma"
  double shortfall = 1;  // (reached error / goal)², the factor of realizations still needed (≥ 1 when unmet)
  std::string why;       // not met although the number is there: a warning, or missing
  bool missing = false;  // the analysis gave no such number (or check) at all
};

std::string percent(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g %%", 100 * x);
  return b;
}

std::optional<Estimate> species_value(const SpeciesReport& sp, const std::string& name) {
  if (name == "temperature") return sp.temperature;
  if (name == "temperature_ratio") return sp.temperature_ratio;
  if (name == "diffusion") return sp.diffusion;
  if (name == "mobility") return sp.mobility;
  if (name == "einstein_temperature") return sp.einstein_temperature;
  if (name == "einstein_ratio") return sp.einstein_ratio;
  if (name == "rc_temperature") return sp.rc_temperature;
  return sp.rc_ratio;
}

std::optional<Estimate> global_value(const GlobalReport& g, const std::string& name) {
  if (name == "global.temperature") return g.temperature;
  if (name == "global.diffusion") return g.diffusion;
  if (name == "global.mobility") return g.mobility;
  if (name == "global.einstein_temperature") return g.einstein_temperature;
  if (name == "global.einstein_prediction") return g.einstein_prediction;
  return g.rc_temperature;
}

Standing judge_relative(const std::string& label, const std::optional<Estimate>& e, double goal) {
  Standing s{label, "-", false, NAN, goal, "relative error", 4.0, "", false};
  if (!e || !std::isfinite(e->error)) {
    s.why = "no number (see the notes)";
    s.missing = true;
    return s;
  }
  const double rel = e->error / std::abs(e->value);
  s.reached = percent(rel) + " (goal " + percent(goal) + ")";
  s.value = rel;
  s.shortfall = (rel / goal) * (rel / goal);
  s.met = rel <= goal && e->warning.empty();
  if (!e->warning.empty()) s.why = "flagged: " + e->warning;
  return s;
}

Standing judge_sigmas(const std::string& label, const std::optional<Check>& c, double goal) {
  Standing s{label, "-", false, NAN, goal, "sigma", 4.0, "", false};
  if (!c) {
    s.why = "no check (see the notes)";
    s.missing = true;
    return s;
  }
  char b[64];
  std::snprintf(b, sizeof b, "%.3g sigma (goal %.3g)", c->sigmas, goal);
  s.reached = b;
  s.value = c->sigmas;
  // σ grows like √n: (goal/sigmas)² more realizations, if the difference is real.
  s.shortfall = c->sigmas > 0 ? (goal / c->sigmas) * (goal / c->sigmas) : 4.0;
  s.met = c->sigmas >= goal && c->warning.empty();
  if (!c->warning.empty()) s.why = "flagged: " + c->warning;
  return s;
}

std::optional<Check> find_check(const AnalysisReport& r, const std::string& subject, const std::string& relation) {
  for (const auto& c : r.checks)
    if (c.subject == subject && c.relation == relation) return c;
  return std::nullopt;
}

std::vector<Standing> judge(const Target& t, const AnalysisReport& r) {
  std::vector<Standing> out;
  if (t.name == "global_einstein") {
    out.push_back(judge_sigmas(t.name, find_check(r, "global", "D/mu = T"), t.goal));
  } else if (t.name == "global_equation") {
    out.push_back(judge_sigmas(t.name, find_check(r, "global", "D/mu = Eq. (global)"), t.goal));
  } else if (one_of(t.name, global_names)) {
    out.push_back(judge_relative(t.name, global_value(r.global, t.name), t.goal));
  } else {
    bool found = false;
    for (std::size_t s = 0; s < r.species.size(); ++s) {
      const auto& sp = r.species[s];
      if (!t.species.empty() && sp.name != t.species) continue;
      if (t.name == "temperature_ratio" && s == 0) continue;  // T_0/T_0 = 1 exactly
      found = true;
      const std::string label = t.name + ":" + sp.name;
      if (t.sigmas)
        out.push_back(judge_sigmas(label, find_check(r, sp.name, t.name == "einstein_ratio" ? "D/mu" : "T_RC"),
                                   t.goal));
      else
        out.push_back(judge_relative(label, species_value(sp, t.name), t.goal));
    }
    if (!found) throw InputError("--target '" + t.text + "': the scene has no species " + t.species);
  }
  return out;
}

double cpu_seconds_of_this_process() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// The options, checked; the targets parsed.
std::vector<Target> checked_targets(const MeasureOptions& o) {
  if (o.targets.empty()) throw InputError("measure: give at least one --target NAME=GOAL");
  std::vector<Target> targets;
  for (const auto& t : o.targets) targets.push_back(parse_target(t));
  if (!(o.max_time > 0) || !std::isfinite(o.max_time))
    throw InputError("--max-time " + number_text(o.max_time) + " is not a positive number of seconds");
  if (o.min_realizations < 2) throw InputError("--min-realizations " + std::to_string(o.min_realizations) +
                                               ": an error bar over realizations needs at least 2");
  if (o.max_realizations < o.min_realizations)
    throw InputError("--max-realizations " + std::to_string(o.max_realizations) + " is below --min-realizations " +
                     std::to_string(o.min_realizations));
  if (o.output.empty()) throw InputError("measure: -o DIR is required");
  return targets;
}

struct NextBatch {
  std::optional<std::size_t> batch;  ///< none: stop
  std::string why;                   ///< why not
};

// The next batch: next_batch_size() for the worst target, and no more than the `left` seconds
// allow at `seconds_per_realization`.
NextBatch next_batch(const MeasureOptions& o, const std::vector<Standing>& standing, std::size_t done,
                     std::size_t width, double left, double seconds_per_realization) {
  double factor = 1;
  for (const auto& s : standing)
    if (!s.met) factor = std::max(factor, s.shortfall);
  const std::size_t needed = next_batch_size(done, factor, width);
  const double affordable = left > 0 ? std::floor(left / std::max(seconds_per_realization, 1e-9)) : 0.0;
  const std::size_t affordable_batch =
      static_cast<std::size_t>(std::min(affordable, static_cast<double>(o.max_realizations))) / width * width;
  if (affordable_batch == 0)
    return {std::nullopt, "--max-time " + number_text(o.max_time) + " s: another " + std::to_string(width) +
                              " realizations would take about " +
                              short_number(seconds_per_realization * static_cast<double>(width)) + " s, and " +
                              short_number(std::max(0.0, left)) + " s are left"};
  return {std::min(needed, affordable_batch), ""};
}

// What a measure leaves in its folder.
struct Kept {
  bool trajectories = false;
  std::uintmax_t trajectory_bytes = 0, partial_bytes = 0;  // written; the trajectories deleted unless kept
  std::size_t partials = 0;
};

std::string size_text(std::uintmax_t bytes) {
  const double b = static_cast<double>(bytes);
  char text[32];
  std::snprintf(text, sizeof text, b >= 1e9 ? "%.3g GB" : "%.3g MB", b >= 1e9 ? b / 1e9 : b / 1e6);
  return text;
}

// The table, the outcome in words, and measure.json; `stopped` empty when every target is met.
void write_outcome(const AnalysisReport& report, const std::vector<ResultCurve>& curves,
                   const std::vector<Standing>& standing, const std::string& stopped,
                   const std::vector<std::filesystem::path>& files, double wall, double cpu, std::size_t width,
                   std::size_t ranks, const std::filesystem::path& dir, const std::string& stem, const Kept& kept,
                   bool wide) {
  const bool met = stopped.empty();
  const std::string& stop_reason = stopped;
  const auto json_path = dir / "measure.json";
  print_table(report, std::cout, wide);
  std::ostringstream o_text;
  o_text << (met ? "measure: every target met" : "measure: targets NOT met (" + stop_reason + ")") << " with "
         << files.size() << " realizations in " << short_number(wall) << " s wall, " << short_number(cpu)
         << " s CPU (" << width << " at a time" << (ranks > 1 ? ", over " + std::to_string(ranks) + " MPI ranks" : std::string()) << ")\n";
  for (const auto& s : standing)
    o_text << "  " << s.label << ": " << s.reached << (s.met ? ", met" : ", NOT met") << (s.why.empty() ? "" : "; " + s.why)
           << '\n';
  std::cout << o_text.str() << std::flush;
  Json record = {{"met", met},
                 {"stopped", met ? "targets met" : stop_reason},
                 {"realizations", files.size()},
                 {"wall_seconds", json_number(wall)},
                 {"cpu_seconds", json_number(cpu)},
                 {"jobs", width},
                 {"mpi_ranks", ranks},
                 {"kept",
                  {{"trajectories", kept.trajectories},
                   {"trajectory_bytes", kept.trajectory_bytes},
                   {"partials", kept.partials},
                   {"partial_bytes", kept.partial_bytes}}},
                 {"targets", Json::array()}};
  for (const auto& s : standing) {
    Json target = {{"name", s.label},
                   {"reached", json_number(s.value)},
                   {"goal", json_number(s.goal)},
                   {"unit", s.unit},
                   {"text", s.reached},
                   {"met", s.met}};
    if (!s.why.empty()) target["why"] = s.why;
    record["targets"].push_back(std::move(target));
  }
  write_text("-o", json_path, json_text(report_json(report, curves, files, record)));
  const std::string folder = dir.string() + "/" + stem;
  if (kept.trajectories)
    std::cout << "kept: the trajectories " << folder << ".r*.h5 (" << size_text(kept.trajectory_bytes)
              << ") and their partials " << folder << ".partial.r*.h5 (" << size_text(kept.partial_bytes) << ")";
  else
    std::cout << "kept: the partials " << folder << ".partial.r*.h5 (" << size_text(kept.partial_bytes)
              << "; granfd merge reads them); the trajectories (" << size_text(kept.trajectory_bytes)
              << ") were deleted once analysed (--keep-trajectories keeps them)";
  std::cout << "; results: " << json_path.string() << '\n';
}

// Every observable, computed where the runs allow it (a target names what it needs).
const ObservableSet everything = ObservableSet::defaults();

// Each realization of `runs` (this rank's) analysed into its partial, written beside it; the
// trajectory then deleted unless it is kept. Returns the bytes the trajectories held.
std::uintmax_t analyse_into_partials(const std::vector<RealizationRun>& runs, const AnalysisOptions& options,
                                     bool keep_trajectories,
                                     const std::function<std::filesystem::path(std::size_t)>& partial_of) {
  std::uintmax_t bytes = 0;
  for (const auto& run : runs) {
    const Archive archive = partial_analysis({run.output}, options, everything, false);
    const auto partial = partial_path(partial_of(run.realization));
    try {
      write_archive(partial, partial_root, partial_kind, archive);
    } catch (...) {
      std::filesystem::remove(partial);
      throw;
    }
    publish(partial, partial_of(run.realization));
    std::error_code ec;
    bytes += std::filesystem::file_size(run.output, ec);
    if (!keep_trajectories && !std::filesystem::remove(run.output, ec))
      throw WriteError("measure: " + run.output.string() +
                       ": cannot delete the trajectory after its partial: " + ec.message());
  }
  return bytes;
}

// The analysis of every realization so far, from their partials (rank 0 reads them all).
void analyse_partials(const std::vector<std::filesystem::path>& partials, std::vector<Archive>& archives,
                      std::optional<AnalysisReport>& report, std::vector<ResultCurve>& curves,
                      std::vector<std::filesystem::path>& files) {
  for (std::size_t k = archives.size(); k < partials.size(); ++k)
    archives.push_back(read_archive(partials[k], partial_root, partial_kind));
  std::vector<std::string> names;
  for (const auto& p : partials) names.push_back(p.string());
  Ensemble ensemble(archives, names);
  report = analyze(ensemble, everything, false);
  curves = curves_of(*report, ensemble);
  files.clear();
  for (std::size_t k = 0; k < ensemble.size(); ++k) files.push_back(ensemble.info(k).path);
}

// The stopping rule's second look (stopping_rule.hpp): a target met now stays unmet when its
// previous look predicts an error above the goal for this many realizations. A check's sigmas
// grow as its error falls: it is judged by the inverse.
void judge_by_two_looks(std::vector<Standing>& standing, std::size_t realizations, std::map<std::string, Look>& looks) {
  for (auto& s : standing) {
    if (!std::isfinite(s.value) || s.value <= 0) continue;
    const bool sigmas = std::string(s.unit) == "sigma";
    const double error = sigmas ? 1 / s.value : s.value;  // in units of the goal's
    const auto previous = looks.find(s.label);
    const double judged =
        judged_error(error, realizations, previous == looks.end() ? std::nullopt : std::optional<Look>(previous->second));
    looks[s.label] = Look{error, realizations};
    if (judged <= error) continue;
    const double as_reached = sigmas ? 1 / judged : judged;
    const bool met = sigmas ? as_reached >= s.goal : as_reached <= s.goal;
    if (s.met && !met) {
      s.met = false;
      s.reached += sigmas ? "; the previous look predicts " + short_number(as_reached) + " sigma"
                          : "; the previous look predicts " + percent(as_reached);
    }
    if (!s.met) s.shortfall = std::max(s.shortfall, sigmas ? (s.goal / as_reached) * (s.goal / as_reached)
                                                           : (as_reached / s.goal) * (as_reached / s.goal));
  }
}

// Each target's standing. A number the scene's files cannot give (no drag, no kicks, …) will not
// come with more of them: after the first round that is an error, not a run to the time limit.
std::vector<Standing> standing_of(const std::vector<Target>& targets, const AnalysisReport& report, bool first_round) {
  std::vector<Standing> standing;
  for (const auto& t : targets)
    for (auto& s : judge(t, report)) standing.push_back(std::move(s));
  if (first_round)
    for (const auto& s : standing)
      if (s.missing) {
        std::string skipped;
        for (const auto& n : report.notes)
          if (n.rfind("skipped", 0) == 0) skipped += (skipped.empty() ? "" : "; ") + n;
        throw InputError("--target " + s.label + ": the scene's runs give no such number" +
                         (skipped.empty() ? std::string() : " (" + skipped + ")"));
      }
  return standing;
}

void run(const MeasureOptions& o) {
  const std::vector<Target> targets = checked_targets(o);
  Scene scene = load_scene(o.scene, o.overrides);
  scene.realizations = o.max_realizations;
  const std::filesystem::path dir = o.output;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError("-o " + dir.string() + ": cannot create the folder (" + ec.message() + ")");
  const std::string stem = std::filesystem::path(o.scene).stem().string();
  auto file_of = [&](std::size_t r) {
    char name[64];
    std::snprintf(name, sizeof name, ".r%04zu.h5", r);
    return dir / (stem + name);
  };
  const std::function<std::filesystem::path(std::size_t)> partial_of = [&](std::size_t r) {
    char name[64];
    std::snprintf(name, sizeof name, ".partial.r%04zu.h5", r);  // not matched by the trajectories' <scene>.r*.h5
    return dir / (stem + name);
  };
  const auto json_path = dir / "measure.json";
  // One measure per folder: its realizations' files and measure.json are this run's alone.
  std::optional<OutputLock> lock;
  if (!Cluster::world().distributed()) lock.emplace("-o", json_path);
  refuse_existing("-o", json_path, o.overwrite);
  // Under MPI, every rank runs its share of each round's realizations (realization r on rank
  // r mod K, --jobs at a time, one by default) and analyses them into their partials; rank 0
  // reads every partial, judges, prints and tells the others what comes next.
  const Cluster& world = Cluster::world();
  AnalysisOptions analysis;
  if (o.max_lag && !(*o.max_lag > 0 && std::isfinite(*o.max_lag)))
    throw InputError("--max-lag " + number_text(*o.max_lag) + " is not a positive number");
  analysis.max_lag = o.max_lag;
  const std::size_t jobs = o.jobs > 0 ? o.jobs : world.distributed() ? 1 : available_cores();
  const std::size_t width = jobs * world.size();  // realizations at a time over the job
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const double cpu_at_start = cpu_seconds_of_this_process();
  double run_cpu = 0;  // the realizations' processes
  std::vector<std::filesystem::path> files, partials;  // files: what the partials were made from
  std::vector<Archive> archives;                       // rank 0: the partials read so far
  std::uintmax_t trajectory_bytes = 0;                 // this rank's trajectories, before deletion
  std::size_t done = 0;                                // realizations run
  std::optional<AnalysisReport> report;
  std::vector<ResultCurve> curves;
  std::vector<Standing> standing;
  bool met = false;
  std::string stop_reason;
  std::size_t batch = std::max(o.min_realizations, width);
  batch = (batch + width - 1) / width * width;
  double seconds_per_realization = 0;  // wall, with `jobs` at a time
  std::map<std::string, Look> looks;  // each target's error at the previous look
  for (std::size_t round = 1;; ++round) {
    batch = std::min(batch, o.max_realizations - done);
    std::vector<RealizationRun> runs;
    for (std::size_t k = 0; k < batch; ++k) {
      const std::size_t r = done + k;
      refuse_existing("-o", file_of(r), o.overwrite);
      refuse_existing("-o", partial_of(r), o.overwrite);
      if (r % world.size() == world.rank()) runs.push_back({r, file_of(r)});
    }
    world.barrier();  // every rank has looked at every output before any rank writes one
    const double batch_start = elapsed();
    run_realizations(
        scene, runs, std::max<std::size_t>(1, std::min(jobs, runs.size())),
        [](const RunSummary&) { return std::string(); }, [&](const FinishedRun& f) { run_cpu += f.cpu_seconds; });
    trajectory_bytes += analyse_into_partials(runs, analysis, o.keep_trajectories, partial_of);
    for (std::size_t k = 0; k < batch; ++k) partials.push_back(partial_of(done + k));
    done += batch;
    world.barrier();  // every rank's partials written before rank 0 reads them
    seconds_per_realization = (elapsed() - batch_start) / static_cast<double>(batch);
    if (world.rank() != 0) {  // rank 0 says what comes next
      const std::string next = world.broadcast("");
      if (next == "stop") break;
      batch = std::stoull(next);
      continue;
    }
    analyse_partials(partials, archives, report, curves, files);
    standing = standing_of(targets, *report, round == 1);
    judge_by_two_looks(standing, files.size(), looks);
    met = std::all_of(standing.begin(), standing.end(), [](const Standing& s) { return s.met; });
    if (!o.quiet) {
      std::ostringstream line;
      line << "round " << round << ": " << files.size() << " realizations, " << short_number(elapsed()) << " s:";
      for (const auto& s : standing) line << "  " << s.label << " " << s.reached << (s.met ? " met" : "");
      std::cerr << line.str() << '\n';
    }
    auto stop = [&] {
      if (world.distributed()) (void)world.broadcast("stop");
    };
    if (met) {
      stop();
      break;
    }
    if (done >= o.max_realizations) {
      stop_reason = "--max-realizations " + std::to_string(o.max_realizations) + " reached";
      stop();
      break;
    }
    const auto next = next_batch(o, standing, done, width, o.max_time - elapsed(), seconds_per_realization);
    if (!next.batch) {
      stop_reason = next.why;
      stop();
      break;
    }
    batch = *next.batch;
    if (world.distributed()) (void)world.broadcast(std::to_string(batch));
  }
  if (world.distributed()) {  // every rank's realizations' CPU time and trajectory bytes, on rank 0
    const auto cpus = world.gather(number_text(run_cpu + cpu_seconds_of_this_process() - cpu_at_start));
    const auto bytes = world.gather(std::to_string(trajectory_bytes));
    if (world.rank() != 0) return;
    run_cpu = -(cpu_seconds_of_this_process() - cpu_at_start);  // so that cpu below is the sum of the ranks'
    for (const auto& c : cpus) run_cpu += std::stod(c);
    trajectory_bytes = 0;
    for (const auto& b : bytes) trajectory_bytes += std::stoull(b);
  }
  const double wall = elapsed();
  const double cpu = run_cpu + cpu_seconds_of_this_process() - cpu_at_start;
  std::uintmax_t partial_bytes = 0;
  for (const auto& p : partials) partial_bytes += std::filesystem::file_size(p, ec);
  const Kept kept{o.keep_trajectories, trajectory_bytes, partial_bytes, partials.size()};
  write_outcome(*report, curves, standing, met ? "" : stop_reason, files, wall, cpu, width, world.size(), dir, stem,
                kept, o.wide);
  if (!o.plot.empty()) write_plots(o.plot, *report);
}

}  // namespace

void add_measure_command(CLI::App& app) {
  auto options = std::make_shared<MeasureOptions>();
  auto* cmd = app.add_subcommand(
      "measure", "Run realizations of a scene in batches on every core until each target precision is reached");
  cmd->add_option("scene", options->scene, "scene file (TOML); each realization is one run of it")->required();
  cmd->add_option("-o,--output", options->output, "folder for the partials (and trajectories) and measure.json")
      ->required();
  cmd->add_option("--target", options->targets,
                  "NAME[:SPECIES]=GOAL: a relative standard error (einstein_ratio=0.01, temperature_ratio:B=0.003), "
                  "or Zsigma for a check (global_einstein=5sigma); repeatable")
      ->required();
  cmd->add_option("--max-time", options->max_time, "wall-clock seconds after which no new batch starts (default 600)");
  cmd->add_option("-j,--jobs", options->jobs, "realizations run at once (default: every available core)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--min-realizations", options->min_realizations,
                  "realizations before the first verdict (default 8: error bars over files need a few)");
  cmd->add_option("--max-realizations", options->max_realizations, "at most this many realizations (default 100000)");
  cmd->add_option("--set", options->overrides, "KEY=VALUE: override a scene value, as for simulate; repeatable");
  cmd->add_option("--max-lag", options->max_lag,
                  "longest lag time of the curves, as for analyze (default: a quarter of the window)");
  cmd->add_option("--plot", options->plot, "write PNG plots and their gnuplot scripts to this folder, as analyze");
  cmd->add_flag("--wide", options->wide, "the table in one block and the notes unwrapped (default: 100 columns)");
  cmd->add_flag("--keep-trajectories", options->keep_trajectories,
                "keep each realization's trajectory (default: deleted once analysed into its partial)");
  cmd->add_flag("--overwrite", options->overwrite, "replace existing files in the folder");
  cmd->add_flag("-q,--quiet", options->quiet, "no line per round on stderr");
  cmd->callback([options] { run(*options); });
}

}  // namespace granfd::cli
