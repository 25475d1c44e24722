// Uses each installed library once: a scene is parsed and run (simulate), its file read back
// (formats) and its temperatures analysed (analyze). Prints "consumer ok" and T_A.
#include <cstdio>
#include <filesystem>

#include "granfd/analyze/report.hpp"
#include "granfd/simulate/run.hpp"
#include "granfd/simulate/scene.hpp"

int main(int argc, char** argv) {
  const std::filesystem::path file = argc > 1 ? argv[1] : "consumer.h5";
  const auto scene = granfd::parse_scene(
      "method = \"dsmc-homogeneous\"\nseed = 1\n[box]\nnumber_density = 0.1\n[[species]]\nname = \"A\"\ncount = 50\n"
      "mass = 1.0\n[restitution]\nall = 0.9\n[thermostat]\nkind = \"white-noise\"\nxi0_squared = 0.01\n[time]\n"
      "dt = 0.05\nequilibration = 10\nproduction = 50\n",
      "consumer.toml");
  (void)granfd::run_realization(scene, 0, file);
  granfd::Ensemble ensemble({file}, granfd::AnalysisOptions{});
  const auto report = granfd::analyze(ensemble, granfd::ObservableSet::of({"temperature"}), true);
  std::printf("consumer ok: T_A = %s\n", granfd::format_estimate(*report.species[0].temperature).c_str());
  return 0;
}
