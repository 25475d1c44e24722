#include "plots.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include "granfd/formats/error.hpp"
#include "output_files.hpp"

extern char** environ;

namespace granfd::cli {

namespace {

// Writes NAME.gp and runs gnuplot on it inside `dir`: no shell, and file names relative to the
// folder, so that any folder name works (spaces, quotes). gnuplot's messages go to NAME.log and
// are repeated on stderr.
void render(const std::filesystem::path& dir, const std::string& name, const std::string& script) {
  const std::string gp = name + ".gp", log = name + ".log", png = name + ".png";
  write_text("--plot", dir / gp,
             "set terminal pngcairo size 900,650 font 'sans,11'\nset output '" + png + "'\n" + script);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::string program = "gnuplot", argument = gp;
  char* argv[] = {program.data(), argument.data(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw StateError("--plot: cannot run gnuplot: " + std::string(std::strerror(spawned)));
  int status = 0;
  waitpid(pid, &status, 0);
  std::ifstream messages(dir / log);
  std::string line, first;
  while (std::getline(messages, line)) {
    if (line.find_first_not_of(" \t^") == std::string::npos) continue;
    if (first.empty()) first = line;
    std::cerr << "warning: gnuplot (" << (dir / gp).string() << "): " << line << '\n';
  }
  std::error_code ec;
  const auto size = std::filesystem::file_size(dir / png, ec);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || ec || size == 0)
    throw StateError("--plot: gnuplot failed on " + (dir / gp).string() + (first.empty() ? "" : ": " + first));
}

// Pairs two curves on their common lags: columns x ± dx, y ± dy.
void pair_columns(std::ostringstream& out, const Curve& x, const Curve& y, double x_scale, double y_scale) {
  for (std::size_t m = 0; m < x.value.size() && m < y.value.size(); ++m)
    out << x_scale * x.value[m] << ' ' << y_scale * y.value[m] << ' ' << x_scale * x.error[m] << ' '
        << y_scale * y.error[m] << '\n';
  out << "\n\n";
}

}  // namespace

void write_plots(const std::filesystem::path& dir, const AnalysisReport& r) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw StateError("--plot " + dir.string() + ": cannot create the folder: " + ec.message());
  const std::size_t S = r.species.size();
  if (r.msd) {
    std::ostringstream data;
    for (std::size_t s = 0; s < S; ++s) {
      const auto& c = r.msd->msd[s];
      for (std::size_t m = 1; m < c.value.size(); ++m) data << c.lag_time[m] << ' ' << c.value[m] << ' ' << c.error[m] << '\n';
      data << "\n\n";
    }
    write_text("--plot", dir / "msd.dat", data.str());
    std::string plot = "set logscale xy\nset xlabel 'τ'\nset ylabel 'B_s(τ)'\nset key top left\nplot ";
    for (std::size_t s = 0; s < S; ++s)
      plot += (s ? ", " : "") + std::string("'msd.dat' index ") + std::to_string(s) +
              " using 1:2:3 with yerrorbars title '" + r.species[s].name + "'";
    render(dir, "msd", plot + "\n");
  }
  if (r.msd && r.mobility) {
    std::ostringstream data;
    for (std::size_t s = 0; s < S; ++s) pair_columns(data, r.msd->msd[s], r.mobility->chi[s], 1.0, 1.0);
    if (!r.mobility->global_chi.value.empty()) pair_columns(data, r.msd->global_msd, r.mobility->global_chi, 1.0, 1.0);
    write_text("--plot", dir / "einstein.dat", data.str());
    std::string plot = "set xlabel 'B(τ)'\nset ylabel 'χ(τ)'\nset key top left\nplot ";
    for (std::size_t s = 0; s < S; ++s) {
      plot += (s ? ", " : "") + std::string("'einstein.dat' index ") + std::to_string(s) +
              " using 1:2:3:4 with xyerrorbars title '" + r.species[s].name + "'";
      if (r.species[s].temperature)
        plot += ", x/(2*" + std::to_string(r.species[s].temperature->value) + ") with lines dt 2 title 'slope 1/(2T_{" +
                r.species[s].name + "})'";
    }
    if (!r.mobility->global_chi.value.empty()) {
      plot += ", 'einstein.dat' index " + std::to_string(S) + " using 1:2:3:4 with xyerrorbars title 'global'";
      if (r.global.temperature)
        plot += ", x/(2*" + std::to_string(r.global.temperature->value) + ") with lines lw 2 title 'slope 1/(2T)'";
      if (r.global.einstein_prediction)
        plot += ", x/(2*" + std::to_string(r.global.einstein_prediction->value) +
                ") with lines dt 3 lw 2 title 'Eq. (global)'";
    }
    render(dir, "einstein", plot + "\n");
  }
  if (r.response) {
    std::ostringstream data;
    for (std::size_t s = 0; s < S; ++s) {
      const double m = r.species[s].mass;
      pair_columns(data, r.response->correlation[s], r.response->response[s], m, 2 * m);
    }
    pair_columns(data, r.response->global_correlation, r.response->global_response, 1.0, 2.0);
    write_text("--plot", dir / "response.dat", data.str());
    std::string plot =
        "set xlabel 'm_s C_s(τ)   (global: C)'\nset ylabel '2 m_s R_s(τ)   (global: 2R)'\nset key top left\nplot ";
    for (std::size_t s = 0; s < S; ++s) {
      plot += (s ? ", " : "") + std::string("'response.dat' index ") + std::to_string(s) +
              " using 1:2:3:4 with xyerrorbars title '" + r.species[s].name + "'";
      if (r.species[s].temperature)
        plot += ", x/" + std::to_string(r.species[s].temperature->value) + " with lines dt 2 title 'slope 1/T_{" +
                r.species[s].name + "}'";
    }
    plot += ", 'response.dat' index " + std::to_string(S) + " using 1:2:3:4 with xyerrorbars title 'global'";
    if (r.global.temperature)
      plot += ", x/" + std::to_string(r.global.temperature->value) + " with lines lw 2 title 'slope 1/T'";
    render(dir, "response", plot + "\n");
  }
}

}  // namespace granfd::cli
