#pragma once
// The analysis of an ensemble over the ranks of an MPI job: rank k records the per-file products
// of files [k n/K, (k+1) n/K) (Ensemble's record mode), rank 0 gathers them and reduces them
// (replay), so that its numbers are the serial analysis's: the same per-file products, summed in
// the same file order.
#include <filesystem>
#include <optional>
#include <vector>

#include "cluster.hpp"
#include "granfd/analyze/report.hpp"

namespace granfd::cli {

struct DistributedAnalysis {
  std::optional<Ensemble> ensemble;  ///< rank 0: rebuilt from the ranks' products
  std::optional<AnalysisReport> report;  ///< rank 0
};

[[nodiscard]] DistributedAnalysis analyze_over_ranks(const Cluster& world,
                                                     const std::vector<std::filesystem::path>& files,
                                                     const AnalysisOptions& options, ObservableSet wanted,
                                                     bool strict);

}  // namespace granfd::cli
