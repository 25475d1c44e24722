#pragma once
// What `analyze`, `merge` and rank 0 of `mpirun … analyze` do with an AnalysisReport: the table
// (or the FD checks alone), the JSON document, the results file (-o) and the plots.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "granfd/formats/archive.hpp"

#include "granfd/analyze/report.hpp"

namespace granfd::cli {

struct AnalysisOutputs {
  std::string json;     ///< --json FILE, "-" for stdout (the table then goes to stderr), "" for none
  std::string results;  ///< -o FILE.h5
  std::string plot;     ///< --plot DIR
  bool fd_only = false;  ///< `fdr`: the FD checks instead of the table
  bool wide = false;     ///< --wide: the table in one block, the lines below unwrapped
};

void write_analysis_outputs(const AnalysisOutputs& out, const AnalysisReport& report, const Ensemble& ensemble,
                            const std::vector<std::filesystem::path>& files);

/// Which observables a partial analysis computed, and whether strictly (an error, not a note, for
/// one the input cannot give): the merge computes the same.
void add_analysis_choice(Archive& archive, const ObservableSet& wanted, bool strict);
[[nodiscard]] std::pair<ObservableSet, bool> analysis_choice(const Archive& archive, const std::string& where);

/// The partial analysis of `files` (record mode): what `merge` and rank 0 of an MPI analysis
/// reduce, with the observables chosen; the report's notes into `notes` when given.
[[nodiscard]] Archive partial_analysis(const std::vector<std::filesystem::path>& files, const AnalysisOptions& options,
                                       ObservableSet wanted, bool strict, std::vector<std::string>* notes = nullptr);

/// The root group and kind of a partial analysis file (granfd analyze --partial).
inline constexpr const char* partial_root = "/granfd_partial";
inline constexpr const char* partial_kind = "granfd analysis partial";

}  // namespace granfd::cli
