#pragma once
// PNG plots of the paper's kind, rendered by gnuplot from data and script files left beside them
// (so a user can restyle and re-run): χ_s vs B_s with slopes 1/(2T_s), 2m_sR_s vs m_sC_s with
// slopes 1/T_s, the global ones with 1/(2T) and the Eq. (global) slope, and B_s(τ).
#include <filesystem>

#include "granfd/analyze/report.hpp"

namespace granfd::cli {

/// Writes DIR/{msd,einstein,response}.{dat,gp,png} for what the report holds; InputError when
/// gnuplot is missing or fails.
void write_plots(const std::filesystem::path& dir, const AnalysisReport& report);

}  // namespace granfd::cli
