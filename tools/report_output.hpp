#pragma once
// What `analyze` and `measure` print and write from an AnalysisReport: one table, one JSON.
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "granfd/analyze/report.hpp"
#include "granfd/formats/results_writer.hpp"

namespace granfd::cli {

/// The curves of a report (B_s, χ_s, R_s, C_s and the global ones) by their JSON names.
[[nodiscard]] std::vector<ResultCurve> curves_of(const AnalysisReport& report, const Ensemble& ensemble);
/// The table, the ratio lines, the footnotes of flagged numbers, the checks and the notes, to
/// `out`; each flagged number also as "warning: …" on stderr.
void print_table(const AnalysisReport& report, std::ostream& out);
/// The JSON document (README: JSON schema); `measure`, when given, is a JSON object added as the
/// member "measure" (granfd measure's stopping record).
[[nodiscard]] std::string report_json(const AnalysisReport& report, const std::vector<ResultCurve>& curves,
                                      const std::vector<std::filesystem::path>& files, const std::string& measure = "");

}  // namespace granfd::cli
