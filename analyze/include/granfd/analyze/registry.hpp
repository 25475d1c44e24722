#pragma once
// The analyses of `granfd analyze`, one entry each: its name (what `--observables`, the partials
// and the notes call it), a line of help, the per-file products that say its per-file step is
// complete (merge's skip rule), and its step: compute from the ensemble (each analysis records
// and replays its per-file products itself, products.hpp) and put into the report its result,
// its numbers in the species and global rows, its curves, its fit windows and its method notes.
// The command line's `--observables`, its help, the partials' choice of analyses, merge's
// comparison and measure's "everything" loop over this table; the JSON, the table, the results
// file and the checks read the report.
//
// Adding an analysis: a file analyze/src/<name>.cpp with its compute function and its report
// step, and one line in registry.cpp's table (docs/ARCHITECTURE.md, "How to add an analysis").
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace granfd {

class Ensemble;
struct AnalysisReport;

struct Analysis {
  std::string name;     ///< "msd": the --observables name, the skip note's ("skipped msd: …")
  std::string summary;  ///< one line, for --help
  /// The per-file products whose presence for every file means the per-file step is complete.
  std::function<std::vector<std::string>(const Ensemble&)> products;
  /// Computes the analysis and puts its result into the report (InputError: the input cannot give it).
  std::function<void(Ensemble&, AnalysisReport&)> run;
  /// Run by `granfd analyze` without --observables (else only when asked for by name).
  bool by_default = true;
};

/// Every analysis, in the order they run and are reported.
[[nodiscard]] const std::vector<Analysis>& analyses();

/// "temperature, msd, mobility, response": the names, for messages and help.
[[nodiscard]] std::string analysis_names();

/// A choice of analyses (by name, checked against the registry).
class ObservableSet {
 public:
  ObservableSet();  ///< none
  /// The analyses `granfd analyze` runs without --observables (by_default).
  [[nodiscard]] static ObservableSet defaults();
  /// The named analyses; InputError naming `option` and the unknown name.
  [[nodiscard]] static ObservableSet of(const std::vector<std::string>& names, const std::string& option = "analysis");
  /// A comma list ("temperature,msd") as given to `option`.
  [[nodiscard]] static ObservableSet parse(const std::string& comma_list, const std::string& option);
  [[nodiscard]] bool contains(std::string_view name) const;
  /// One flag (1 or 0) per analysis in registry order, as a partial stores it, and back
  /// (FormatError naming `where` when the count differs).
  [[nodiscard]] std::vector<double> flags() const;
  [[nodiscard]] static ObservableSet from_flags(const std::vector<double>& flags, const std::string& where);
  bool operator==(const ObservableSet&) const = default;

 private:
  std::vector<char> m_on;
};

}  // namespace granfd
