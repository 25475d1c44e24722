#include "analysis_outputs.hpp"

#include <iostream>

#include "granfd/core/error.hpp"
#include "granfd/formats/results_writer.hpp"
#include "output_files.hpp"
#include "plots.hpp"
#include "report_output.hpp"

namespace granfd::cli {

void write_analysis_outputs(const AnalysisOutputs& o, const AnalysisReport& report, const Ensemble& ensemble,
                            const std::vector<std::filesystem::path>& files) {
  const auto curves = curves_of(report, ensemble);
  if (o.fd_only)
    print_fd_checks(report, o.json == "-" ? std::cerr : std::cout);
  else
    print_table(report, o.json == "-" ? std::cerr : std::cout, o.wide);
  const std::string text = json_text(report_json(report, curves, files));
  if (!o.json.empty()) {
    if (o.json == "-") {
      std::cout << text << std::flush;
      if (!std::cout) throw StateError("--json -: cannot write to standard output");
    } else {
      write_text("--json", o.json, text);
    }
  }
  if (!o.plot.empty()) write_plots(o.plot, report);
  if (!o.results.empty()) {
    std::vector<ResultScalar> scalars;
    auto add = [&](const std::string& name, const std::optional<Estimate>& e) {
      if (e) scalars.push_back({name, e->value, e->error, e->samples, e->warning});
    };
    for (const auto& sp : report.species) {
      add("temperature_" + sp.name, sp.temperature), add("diffusion_" + sp.name, sp.diffusion),
          add("mobility_" + sp.name, sp.mobility);
      add("einstein_temperature_" + sp.name, sp.einstein_temperature),
          add("rc_temperature_" + sp.name, sp.rc_temperature);
      add("temperature_ratio_" + sp.name, sp.temperature_ratio), add("einstein_ratio_" + sp.name, sp.einstein_ratio),
          add("rc_ratio_" + sp.name, sp.rc_ratio);
    }
    add("temperature_global", report.global.temperature), add("diffusion_global", report.global.diffusion);
    add("mobility_global", report.global.mobility),
        add("einstein_temperature_global", report.global.einstein_temperature);
    add("einstein_prediction_global", report.global.einstein_prediction),
        add("rc_temperature_global", report.global.rc_temperature);
    add("rc_curvature_global", report.global.rc_curvature);
    std::string provenance;
    for (const auto& n : report.notes) provenance += n + "\n";
    const auto partial = partial_path(o.results);
    try {
      write_results(partial, curves, scalars, provenance, text);
    } catch (...) {
      std::filesystem::remove(partial);
      throw;
    }
    publish(partial, o.results);
  }
}

Archive partial_analysis(const std::vector<std::filesystem::path>& files, const AnalysisOptions& options,
                         ObservableSet wanted, bool strict, std::vector<std::string>* notes) {
  Ensemble ensemble(files, options, ProductMode::record);
  const AnalysisReport report = analyze(ensemble, wanted, strict);
  if (notes != nullptr) *notes = report.notes;
  Archive archive = ensemble.partial_archive();
  add_analysis_choice(archive, wanted, strict);
  return archive;
}

void add_analysis_choice(Archive& archive, const ObservableSet& wanted, bool strict) {
  archive.numbers["analysis/wanted"] = wanted.flags();
  archive.numbers["analysis/strict"] = {strict ? 1.0 : 0.0};
}

std::pair<ObservableSet, bool> analysis_choice(const Archive& archive, const std::string& where) {
  return {ObservableSet::from_flags(archive.number_array("analysis/wanted", where), where),
          archive.number("analysis/strict", where) != 0};
}

}  // namespace granfd::cli
