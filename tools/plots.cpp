#include "plots.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include "granfd/core/error.hpp"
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

// The data sets of one .dat file, gnuplot's `index` blocks: a set without points is not
// written (an empty block would shift the index of every later one), so each set's index is
// returned, or −1 for none.
class DataBlocks {
 public:
  // y(x) with its errors: columns x y dy.
  int curve(const Curve& c) {
    std::ostringstream block;
    for (std::size_t m = 1; m < c.value.size(); ++m)
      if (std::isfinite(c.value[m])) block << c.lag_time[m] << ' ' << c.value[m] << ' ' << c.error[m] << '\n';
    return add(block.str());
  }
  // Two curves on their common lags: columns x y dx dy.
  int pair(const Curve& x, const Curve& y, double x_scale, double y_scale) {
    std::ostringstream block;
    for (std::size_t m = 0; m < x.value.size() && m < y.value.size(); ++m)
      if (std::isfinite(x.value[m]) && std::isfinite(y.value[m]))
        block << x_scale * x.value[m] << ' ' << y_scale * y.value[m] << ' ' << x_scale * x.error[m] << ' '
              << y_scale * y.error[m] << '\n';
    return add(block.str());
  }
  [[nodiscard]] std::string text() const { return m_text.str(); }

 private:
  int add(const std::string& block) {
    if (block.empty()) return -1;
    m_text << block << "\n\n";
    return m_count++;
  }
  std::ostringstream m_text;
  int m_count = 0;
};

// ", " between the items of a plot command.
void append(std::string& plot, const std::string& item) { plot += (plot.empty() ? "" : ", ") + item; }

}  // namespace

void write_plots(const std::filesystem::path& dir, const AnalysisReport& r) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw StateError("--plot " + dir.string() + ": cannot create the folder: " + ec.message());
  const std::size_t S = r.species.size();
  auto temperature = [](const std::optional<Estimate>& T) { return std::to_string(T->value); };
  if (r.msd) {
    DataBlocks data;
    std::string plot;
    for (std::size_t s = 0; s < S; ++s)
      if (const int k = data.curve(r.msd->msd[s]); k >= 0)
        append(plot, "'msd.dat' index " + std::to_string(k) + " using 1:2:3 with yerrorbars title '" +
                         r.species[s].name + "'");
    write_text("--plot", dir / "msd.dat", data.text());
    if (!plot.empty())
      render(dir, "msd", "set logscale xy\nset xlabel 'τ'\nset ylabel 'B_s(τ)'\nset key top left\nplot " + plot + "\n");
  }
  if (r.msd && r.mobility) {
    DataBlocks data;
    std::string plot;
    for (std::size_t s = 0; s < S; ++s) {
      const int k = data.pair(r.msd->msd[s], r.mobility->chi[s], 1.0, 1.0);
      if (k < 0) continue;  // no χ for this species (not dragged, or not driven at zero field)
      append(plot, "'einstein.dat' index " + std::to_string(k) + " using 1:2:3:4 with xyerrorbars title '" +
                       r.species[s].name + "'");
      if (r.species[s].temperature)
        append(plot, "x/(2*" + temperature(r.species[s].temperature) + ") with lines dt 2 title 'slope 1/(2T_{" +
                         r.species[s].name + "})'");
    }
    if (const int k = data.pair(r.msd->global_msd, r.mobility->global_chi, 1.0, 1.0); k >= 0) {
      append(plot, "'einstein.dat' index " + std::to_string(k) + " using 1:2:3:4 with xyerrorbars title 'global'");
      if (r.global.temperature)
        append(plot, "x/(2*" + temperature(r.global.temperature) + ") with lines lw 2 title 'slope 1/(2T)'");
      if (r.global.einstein_prediction)
        append(plot, "x/(2*" + temperature(r.global.einstein_prediction) +
                         ") with lines dt 3 lw 2 title 'Eq. (global)'");
    }
    write_text("--plot", dir / "einstein.dat", data.text());
    if (!plot.empty())
      render(dir, "einstein", "set xlabel 'B(τ)'\nset ylabel 'χ(τ)'\nset key top left\nplot " + plot + "\n");
  }
  if (r.response) {
    DataBlocks data;
    std::string plot;
    for (std::size_t s = 0; s < S; ++s) {
      const double m = r.species[s].mass;
      const int k = data.pair(r.response->correlation[s], r.response->response[s], m, 2 * m);
      if (k < 0) continue;
      append(plot, "'response.dat' index " + std::to_string(k) + " using 1:2:3:4 with xyerrorbars title '" +
                       r.species[s].name + "'");
      if (r.species[s].temperature)
        append(plot, "x/" + temperature(r.species[s].temperature) + " with lines dt 2 title 'slope 1/T_{" +
                         r.species[s].name + "}'");
    }
    if (const int k = data.pair(r.response->global_correlation, r.response->global_response, 1.0, 2.0); k >= 0) {
      append(plot, "'response.dat' index " + std::to_string(k) + " using 1:2:3:4 with xyerrorbars title 'global'");
      if (r.global.temperature)
        append(plot, "x/" + temperature(r.global.temperature) + " with lines lw 2 title 'slope 1/T'");
    }
    write_text("--plot", dir / "response.dat", data.text());
    if (!plot.empty())
      render(dir, "response",
             "set xlabel 'm_s C_s(τ)   (global: C)'\nset ylabel '2 m_s R_s(τ)   (global: 2R)'\nset key top left\nplot " +
                 plot + "\n");
  }
}

}  // namespace granfd::cli
