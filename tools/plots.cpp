#include "plots.hpp"

#include <cstdlib>
#include <fstream>

#include "granfd/formats/error.hpp"

namespace granfd::cli {

namespace {

void render(const std::filesystem::path& dir, const std::string& name, const std::string& script) {
  const auto gp = dir / (name + ".gp");
  std::ofstream(gp) << "set terminal pngcairo size 900,650 font 'sans,11'\nset output '" << (dir / (name + ".png")).string() << "'\n"
                    << script;
  const std::string command = "gnuplot '" + gp.string() + "' 2>" + (dir / (name + ".log")).string();
  if (std::system(command.c_str()) != 0)
    throw InputError("--plot: gnuplot failed on " + gp.string() + " (is gnuplot installed? see " + (dir / (name + ".log")).string() + ")");
}

// Pairs two curves on their common lags: columns x ± dx, y ± dy.
void pair_columns(std::ofstream& out, const Curve& x, const Curve& y, double x_scale, double y_scale) {
  for (std::size_t m = 0; m < x.value.size() && m < y.value.size(); ++m)
    out << x_scale * x.value[m] << ' ' << y_scale * y.value[m] << ' ' << x_scale * x.error[m] << ' ' << y_scale * y.error[m] << '\n';
  out << "\n\n";
}

}  // namespace

void write_plots(const std::filesystem::path& dir, const AnalysisReport& r) {
  std::filesystem::create_directories(dir);
  const std::size_t S = r.species.size();
  if (r.msd) {
    std::ofstream data(dir / "msd.dat");
    for (std::size_t s = 0; s < S; ++s) {
      const auto& c = r.msd->msd[s];
      for (std::size_t m = 1; m < c.value.size(); ++m) data << c.lag_time[m] << ' ' << c.value[m] << ' ' << c.error[m] << '\n';
      data << "\n\n";
    }
    data.close();
    std::string plot = "set logscale xy\nset xlabel 'τ'\nset ylabel 'B_s(τ)'\nset key top left\nplot ";
    for (std::size_t s = 0; s < S; ++s)
      plot += (s ? ", " : "") + std::string("'") + (dir / "msd.dat").string() + "' index " + std::to_string(s) +
              " using 1:2:3 with yerrorbars title '" + r.species[s].name + "'";
    render(dir, "msd", plot + "\n");
  }
  if (r.msd && r.mobility) {
    std::ofstream data(dir / "einstein.dat");
    for (std::size_t s = 0; s < S; ++s) pair_columns(data, r.msd->msd[s], r.mobility->chi[s], 1.0, 1.0);
    if (!r.mobility->global_chi.value.empty()) pair_columns(data, r.msd->global_msd, r.mobility->global_chi, 1.0, 1.0);
    data.close();
    std::string plot = "set xlabel 'B(τ)'\nset ylabel 'χ(τ)'\nset key top left\nplot ";
    for (std::size_t s = 0; s < S; ++s) {
      plot += (s ? ", " : "") + std::string("'") + (dir / "einstein.dat").string() + "' index " + std::to_string(s) +
              " using 1:2:3:4 with xyerrorbars title '" + r.species[s].name + "'";
      if (r.species[s].temperature)
        plot += ", x/(2*" + std::to_string(r.species[s].temperature->value) + ") with lines dt 2 title 'slope 1/(2T_{" + r.species[s].name + "})'";
    }
    if (!r.mobility->global_chi.value.empty()) {
      plot += ", '" + (dir / "einstein.dat").string() + "' index " + std::to_string(S) + " using 1:2:3:4 with xyerrorbars title 'global'";
      if (r.global.temperature) plot += ", x/(2*" + std::to_string(r.global.temperature->value) + ") with lines lw 2 title 'slope 1/(2T)'";
      if (r.global.einstein_prediction)
        plot += ", x/(2*" + std::to_string(r.global.einstein_prediction->value) + ") with lines dt 3 lw 2 title 'Eq. (global)'";
    }
    render(dir, "einstein", plot + "\n");
  }
  if (r.response) {
    std::ofstream data(dir / "response.dat");
    for (std::size_t s = 0; s < S; ++s) {
      const double m = r.species[s].mass;
      pair_columns(data, r.response->correlation[s], r.response->response[s], m, 2 * m);
    }
    pair_columns(data, r.response->global_correlation, r.response->global_response, 1.0, 2.0);
    data.close();
    std::string plot = "set xlabel 'm_s C_s(τ)   (global: C)'\nset ylabel '2 m_s R_s(τ)   (global: 2R)'\nset key top left\nplot ";
    for (std::size_t s = 0; s < S; ++s) {
      plot += (s ? ", " : "") + std::string("'") + (dir / "response.dat").string() + "' index " + std::to_string(s) +
              " using 1:2:3:4 with xyerrorbars title '" + r.species[s].name + "'";
      if (r.species[s].temperature)
        plot += ", x/" + std::to_string(r.species[s].temperature->value) + " with lines dt 2 title 'slope 1/T_{" + r.species[s].name + "}'";
    }
    plot += ", '" + (dir / "response.dat").string() + "' index " + std::to_string(S) + " using 1:2:3:4 with xyerrorbars title 'global'";
    if (r.global.temperature) plot += ", x/" + std::to_string(r.global.temperature->value) + " with lines lw 2 title 'slope 1/T'";
    render(dir, "response", plot + "\n");
  }
}

}  // namespace granfd::cli
