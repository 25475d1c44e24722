#pragma once
// What `analyze` and `measure` print and write from an AnalysisReport: one table, one JSON.
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "granfd/analyze/report.hpp"
#include "granfd/formats/results_writer.hpp"

namespace granfd::cli {

/// The curves of a report (B_s, χ_s, R_s, C_s and the global ones) by their JSON names.
[[nodiscard]] std::vector<ResultCurve> curves_of(const AnalysisReport& report, const Ensemble& ensemble);
/// The table, the ratio lines, the footnotes of flagged numbers, the checks and the notes, to
/// `out`; each flagged number also as "warning: …" on stderr.
/// Two tables of at most 100 columns (T, D, μ; then T_Einstein, T_RC, their ratios to T_s and the
/// Gaussian theory's T_s) and the lines below wrapped at 100; `wide`: one table, one line each.
void print_table(const AnalysisReport& report, std::ostream& out, bool wide = false);
/// `granfd fdr`: per species T_s, T_Einstein, T_Einstein/T_s, T_RC, T_RC/T_s; the global T, D/μ and
/// Eq. (global); then the checks in words and the footnotes of flagged numbers.
void print_fd_checks(const AnalysisReport& report, std::ostream& out);
/// JSON documents keep their members in the order written (README: JSON schema).
using Json = nlohmann::ordered_json;
/// The JSON document of a report (README: JSON schema); `measure`, when not null, is added as the
/// member "measure" (granfd measure's stopping record).
[[nodiscard]] Json report_json(const AnalysisReport& report, const std::vector<ResultCurve>& curves,
                               const std::vector<std::filesystem::path>& files, const Json& measure = nullptr);
/// A finite number, or null (JSON has no NaN or infinity).
[[nodiscard]] Json json_number(double x);
/// The text of a document: indented by 2, a newline at the end; bytes that are not UTF-8 (a file
/// name, say) replaced rather than refused.
[[nodiscard]] std::string json_text(const Json& document);

}  // namespace granfd::cli
