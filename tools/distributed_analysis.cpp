#include "distributed_analysis.hpp"

#include <string>

#include "analysis_outputs.hpp"
#include "granfd/formats/archive.hpp"

namespace granfd::cli {

DistributedAnalysis analyze_over_ranks(const Cluster& world, const std::vector<std::filesystem::path>& files,
                                       const AnalysisOptions& options, ObservableSet wanted, bool strict) {
  const std::size_t K = world.size(), k = world.rank(), n = files.size();
  const std::vector<std::filesystem::path> mine(files.begin() + static_cast<std::ptrdiff_t>(k * n / K),
                                                files.begin() + static_cast<std::ptrdiff_t>((k + 1) * n / K));
  std::string bytes;
  if (!mine.empty()) bytes = to_bytes(partial_analysis(mine, options, wanted, strict));
  const auto all = world.gather(bytes);
  DistributedAnalysis out;
  if (world.rank() != 0) return out;
  std::vector<Archive> partials;
  std::vector<std::string> names;
  for (std::size_t r = 0; r < all.size(); ++r)
    if (!all[r].empty()) {
      names.push_back("rank " + std::to_string(r));
      partials.push_back(from_bytes(all[r], names.back()));
    }
  out.ensemble.emplace(partials, names);
  out.report = analyze(*out.ensemble, wanted, strict);
  return out;
}

}  // namespace granfd::cli
