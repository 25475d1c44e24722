// granfd merge PARTIAL…: the ensemble analysis of every file behind some partial analyses
// (granfd analyze --partial), with analyze's outputs: what a job array does after its jobs.
#include <iostream>

#include "analysis_outputs.hpp"
#include "commands.hpp"
#include "granfd/analyze/report.hpp"
#include "granfd/core/error.hpp"
#include "output_files.hpp"

namespace granfd::cli {

namespace {

struct MergeOptions {
  std::vector<std::string> partials;
  AnalysisOutputs outputs;
  bool overwrite = false;
};

void run(const MergeOptions& o) {
  std::vector<Archive> partials;
  std::vector<std::string> names;
  std::vector<std::filesystem::path> inputs;
  for (const auto& p : o.partials) {
    inputs.emplace_back(p);
    names.push_back(p);
    partials.push_back(read_archive(p, partial_root, partial_kind));
  }
  if (!o.outputs.json.empty() && o.outputs.json != "-") refuse_input_as_output("--json", o.outputs.json, inputs);
  if (!o.outputs.results.empty()) refuse_input_as_output("-o", o.outputs.results, inputs);
  if (!o.outputs.json.empty() && o.outputs.json != "-") refuse_existing("--json", o.outputs.json, o.overwrite);
  if (!o.outputs.results.empty()) refuse_existing("-o", o.outputs.results, o.overwrite);
  const auto [wanted, strict] = analysis_choice(partials.front(), names.front());
  for (std::size_t k = 1; k < partials.size(); ++k) {
    const auto [w, s] = analysis_choice(partials[k], names[k]);
    if (w != wanted || s != strict)
      throw InputError(names[k] + ": it analysed other observables than " + names.front() +
                       " (give every partial the same --observables)");
  }
  Ensemble ensemble(partials, names);
  const AnalysisReport report = analyze(ensemble, wanted, strict);
  std::vector<std::filesystem::path> files;
  for (std::size_t k = 0; k < ensemble.size(); ++k) files.push_back(ensemble.info(k).path);
  write_analysis_outputs(o.outputs, report, ensemble, files);
}

}  // namespace

void add_merge_command(CLI::App& app) {
  auto options = std::make_shared<MergeOptions>();
  auto* cmd = app.add_subcommand(
      "merge", "Combine partial analyses (analyze --partial) into the analysis of all their files, as analyze prints it");
  cmd->add_option("partials", options->partials, "partial analyses (granfd analyze FILE… --partial PART.h5)")
      ->required();
  cmd->add_option("--json", options->outputs.json,
                  "write the results as JSON (README: JSON schema); '-': to stdout, the table to stderr");
  cmd->add_option("-o,--output", options->outputs.results,
                  "write the curves and numbers as H5MD observables/analysis/<name>");
  cmd->add_option("--plot", options->outputs.plot, "write PNG plots and their gnuplot scripts to this folder");
  cmd->add_flag("--fd-only", options->outputs.fd_only, "the FD checks alone (as granfd fdr prints them)");
  cmd->add_flag("--overwrite", options->overwrite, "replace existing output files (--json, -o)");
  cmd->add_flag("--wide", options->outputs.wide,
                "the table in one block and the notes unwrapped (default: 100 columns)");
  cmd->callback([options] { run(*options); });
}

}  // namespace granfd::cli
