// granfd simulate SCENE.toml -o OUT.h5 [--realizations a:b] [--jobs N]: run a scene, write its
// trajectories (realizations in parallel processes, parallel_runs.hpp).
#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>

#include "cluster.hpp"
#include "commands.hpp"
#include "granfd/core/error.hpp"
#include "granfd/simulate/integrator.hpp"
#include "granfd/simulate/run.hpp"
#include "granfd/simulate/scene.hpp"
#include "output_files.hpp"
#include "parallel_runs.hpp"
#include "run_command.hpp"

namespace granfd::cli {

namespace {

struct SimulateOptions {
  std::string scene;
  std::string output;
  std::string realizations;
  bool quiet = false;
  bool overwrite = false;
  bool check = false;
  std::size_t jobs = 0;  // 0: every available core (under MPI: one per rank)
  std::string schedule = "dynamic";  // under MPI: dynamic or static
  std::vector<std::string> overrides;
};

// "a:b" → [a, b), "a" → [a, a+1), "" → all of the scene's realizations; strictly decimal digits,
// inside [0, count].
std::pair<std::size_t, std::size_t> parse_range(const std::string& text, std::size_t count) {
  if (text.empty()) return {0, count};
  const std::string usage = "--realizations '" + text + "' is not a:b (0-based, b excluded, decimal digits only)";
  auto number = [&](const std::string& part) {
    std::size_t value = 0;
    const auto [ptr, ec] = std::from_chars(part.data(), part.data() + part.size(), value);
    if (part.empty() || ec != std::errc() || ptr != part.data() + part.size()) throw InputError(usage);
    return value;
  };
  const auto colon = text.find(':');
  const std::size_t a = number(text.substr(0, colon));
  const std::size_t b = colon == std::string::npos ? a + 1 : number(text.substr(colon + 1));
  if (b <= a) throw InputError("--realizations " + text + ": the range is empty");
  if (b > count)
    throw InputError("--realizations " + text + ": the scene has " + std::to_string(count) + " realizations (0 … " +
                     std::to_string(count - 1) + "); raise its realizations key for more");
  return {a, b};
}

std::filesystem::path output_for(const std::filesystem::path& base, std::size_t r, bool several) {
  if (!several) return base;
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, ".r%04zu", r);
  auto p = base;
  p.replace_filename(base.stem().string() + suffix + base.extension().string());
  return p;
}

std::string describe_run(const Scene& scene, const RunSummary& s) {
  std::ostringstream o;
  o << "realization " << s.realization << " -> " << s.output.string() << ": " << s.frames << " frames ("
    << s.fields.names() << "), " << number_text(s.wall_seconds) << " s\n";
  o << "  engine:     " << s.engine << '\n';
  o << "  collisions: " << s.collisions << " in production (";
  const std::size_t S = scene.species.size();
  for (std::size_t r = 0, first = 1; r < S; ++r)
    for (std::size_t q = r; q < S; ++q, first = 0)
      o << (first ? "" : ", ") << scene.species[r].name << "-" << scene.species[q].name << " "
        << s.pair_collisions[pair_index(r, q, S)];
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.3g", s.collisions_per_second / 1e6);
  o << "), " << rate << " M collisions/s\n";
  o << "  energy:     injected " << number_text(s.energy_injected) << ", dissipated "
    << number_text(s.energy_dissipated) << " (production)\n";
  o << "  species     count  mass        T_s (time average, error from tau_int)\n";
  for (const auto& sp : s.species) {
    char line[160];
    std::snprintf(line, sizeof line, "  %-10s %6zu  %-10s  %s\n", sp.name.c_str(), sp.count,
                  number_text(sp.mass).c_str(), format_estimate(sp.temperature).c_str());
    o << line;
  }
  return o.str();
}

// Rank 0 prints every rank's summaries in realization order, then what each rank did.
void print_rank_summaries(const Cluster& world, const std::string& mine, std::size_t runs, double seconds) {
  const auto all = world.gather(mine);
  const auto loads = world.gather(std::to_string(runs) + ' ' + number_text(seconds));
  if (world.rank() != 0) return;
  std::map<std::size_t, std::string> by_realization;
  for (const auto& text : all)
    for (std::size_t at = 0; at < text.size();) {
      const std::size_t unit = text.find('\x1f', at), end = text.find('\x1e', unit);
      by_realization[std::stoull(text.substr(at, unit - at))] = text.substr(unit + 1, end - unit - 1);
      at = end + 1;
    }
  for (const auto& [r, summary] : by_realization) std::cout << summary;
  std::cout << world.size() << " MPI ranks:";
  for (std::size_t k = 0; k < loads.size(); ++k) {
    const auto space = loads[k].find(' ');
    std::cout << (k ? ";" : "") << " rank " << k << " ran " << loads[k].substr(0, space) << " realizations in "
              << loads[k].substr(space + 1) << " s";
  }
  std::cout << '\n' << std::flush;
}

// Under MPI: realizations [first, last) over the ranks, --jobs at a time on each (one by
// default), either drawn by whichever rank is free (dynamic) or realization first + k on rank
// k mod K (static); rank 0 prints the summaries.
void run_over_ranks(const Cluster& world, const Scene& scene, const SimulateOptions& o, std::size_t first,
                    std::size_t last, bool several) {
  const std::size_t jobs = o.jobs > 0 ? o.jobs : 1;
  std::string summaries;  // "realization \x1f summary \x1e", for rank 0
  std::size_t ran = 0;
  const auto started = std::chrono::steady_clock::now();
  auto describe = [&scene](const RunSummary& s) { return describe_run(scene, s); };
  auto finished = [&](const FinishedRun& f) {
    summaries += std::to_string(f.realization) + '\x1f' + f.summary + '\x1e';
    ++ran;
  };
  if (o.schedule == "static") {
    std::vector<RealizationRun> runs;
    for (std::size_t r = first; r < last; ++r)
      if ((r - first) % world.size() == world.rank()) runs.push_back({r, output_for(o.output, r, several)});
    run_realizations(scene, runs, std::max<std::size_t>(1, std::min(jobs, runs.size())), describe, finished);
  } else {  // dynamic (CLI11 admits no other value)
    SharedCounter next(world, first);
    for (std::size_t a = next.take(jobs); a < last; a = next.take(jobs)) {
      std::vector<RealizationRun> runs;
      for (std::size_t r = a; r < std::min(a + jobs, last); ++r) runs.push_back({r, output_for(o.output, r, several)});
      run_realizations(scene, runs, runs.size(), describe, finished);
    }
  }
  print_rank_summaries(world, summaries, ran,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  auto* cmd = app.add_subcommand("simulate", "Run a scene (TOML) and write its trajectory (H5MD)");
  cmd->add_option("scene", options->scene, "scene file (TOML), see README 'Scenes'")->required();
  cmd->add_option("-o,--output", options->output, "output H5MD file (with several realizations: OUT.r0000.h5, …)");
  cmd->add_option("--realizations", options->realizations,
                  "a:b runs realizations a … b-1 (default: all of the scene's)");
  cmd->add_option("-j,--jobs", options->jobs,
                  "realizations run at once, each in its own process (default: every available core)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--schedule", options->schedule,
                  "under mpirun: dynamic (default: the next realization to whichever rank is free) or static "
                  "(realization first + k on rank k mod K)")
      ->check(CLI::IsMember({"dynamic", "static"}));
  cmd->add_flag("-q,--quiet", options->quiet, "no progress bar");
  cmd->add_flag("--overwrite", options->overwrite, "replace existing output files");
  cmd->add_flag("--check", options->check, "parse and check the scene, print what it describes, run nothing");
  cmd->add_option("--set", options->overrides,
                  "KEY=VALUE: override a scene value (time.dt=0.1, seed=7, species.1.mass=5.0); repeatable");
  cmd->callback([options] {
    const Cluster& world = Cluster::world();
    const Scene scene = load_scene(options->scene, options->overrides);
    const auto [first, last] = parse_range(options->realizations, scene.realizations);
    const bool several = last - first > 1 || (!options->realizations.empty() && scene.realizations > 1);
    if (world.rank() == 0)
      std::cout << options->scene << ": " << scene.method_name() << ", d = " << scene.dimension
              << ", N = " << scene.n_particles() << ", L = " << number_text(scene.box) << ", packing fraction "
              << number_text(scene.packing_fraction()) << ", thermostat: " << scene.thermostat_description() << '\n';
    if (options->check) return;
    if (options->output.empty()) throw InputError("simulate: -o OUT.h5 is required (or --check)");
    std::vector<std::filesystem::path> inputs{options->scene};
    if (!scene.initial_state.empty()) inputs.push_back(scene.initial_state);
    std::vector<OutputLock> locks;  // held until every realization is written
    for (std::size_t r = first; r < last; ++r) {
      const auto out = output_for(options->output, r, several);
      refuse_input_as_output("-o", out, inputs);
      if (!world.distributed()) locks.emplace_back("-o", out);
      refuse_existing("-o", out, options->overwrite);
    }
    if (world.distributed()) {
      world.barrier();  // every rank has looked at every output before any rank writes one
      run_over_ranks(world, scene, *options, first, last, several);
      return;
    }
    // Said before a large write begins, so that a full disk is not the first news of it.
    const std::uintmax_t bytes = planned_trajectory_bytes(scene) * (last - first);
    if (bytes > std::uintmax_t{1000000000})
      std::cerr << "simulate: about " << short_number(static_cast<double>(bytes) / 1e9) << " GB to write ("
                << short_number(static_cast<double>(planned_trajectory_bytes(scene)) / 1e9)
                << " GB a realization; fewer fields, frames or particles, or [output] deflate, make it less)\n";
    const bool bar = !options->quiet && (isatty(STDERR_FILENO) != 0 || progress_without_a_terminal());
    std::vector<RealizationRun> runs;
    for (std::size_t r = first; r < last; ++r) runs.push_back({r, output_for(options->output, r, several)});
    const std::size_t jobs = std::min(options->jobs > 0 ? options->jobs : available_cores(), last - first);
    auto progress_of = [bar](std::size_t r) {
      Progress progress;
      if (bar) {
        // Redrawn when the percentage changes and at most five times a second, with the time left
        // estimated from the rate so far.
        progress = [r, start = std::chrono::steady_clock::now(), last_percent = -1,
                    last_draw = std::chrono::steady_clock::time_point{}](double f) mutable {
          const auto now = std::chrono::steady_clock::now();
          const int percent = static_cast<int>(100 * f);
          if (percent == last_percent || now - last_draw < std::chrono::milliseconds(200)) return;
          last_percent = percent, last_draw = now;
          const double elapsed = std::chrono::duration<double>(now - start).count();
          const int width = 40, filled = static_cast<int>(f * width);
          char eta[32] = "";
          if (f > 0.01) std::snprintf(eta, sizeof eta, ", %.0f s left", elapsed * (1 - f) / f);
          char line[128];
          std::snprintf(line, sizeof line, "\r  realization %zu [%.*s%*s] %3d%%%-16s", r, filled,
                        "########################################", width - filled, "", percent, eta);
          std::cerr << line << std::flush;
        };
      }
      return progress;
    };
    std::size_t done = 0;
    const auto started = std::chrono::steady_clock::now();
    if (jobs > 1 && bar)
      std::cerr << "  " << runs.size() << " realizations, " << jobs << " at a time\r" << std::flush;
    run_realizations(
        scene, runs, jobs, [&scene](const RunSummary& s) { return describe_run(scene, s); },
        [&](const FinishedRun& f) {
          ++done;
          if (bar) std::cerr << '\r' << std::string(76, ' ') << '\r' << std::flush;
          std::cout << f.summary << std::flush;
          if (jobs > 1 && bar) {
            const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
            char line[96];
            std::snprintf(line, sizeof line, "  %zu of %zu realizations done, %.0f s left\r", done, runs.size(),
                          elapsed * static_cast<double>(runs.size() - done) / static_cast<double>(done));
            std::cerr << line << std::flush;
          }
        },
        progress_of);
    if (jobs > 1 && bar) std::cerr << '\r' << std::string(76, ' ') << '\r' << std::flush;
  });
}

}  // namespace granfd::cli
