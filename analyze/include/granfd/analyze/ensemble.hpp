#pragma once
// The input of every analysis: one trajectory, or several files forming an ensemble of
// independent realizations (never concatenated), with the options every analysis shares.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "granfd/formats/archive.hpp"
#include "granfd/core/estimate.hpp"
#include "granfd/formats/trajectory.hpp"
#include "granfd/formats/unwrap.hpp"

namespace granfd {

/// Where χ_s comes from: the drag markers, or the Malliavin weights of an unperturbed run.
enum class MobilityMethod {
  automatic,   ///< the weights when every file has them, else the drag
  drag,        ///< compute_mobility
  zero_field,  ///< compute_zero_field_mobility
};

struct AnalysisOptions {
  ReaderOptions reader;
  UnwrapMode unwrap = UnwrapMode::automatic;
  std::optional<double> window_begin, window_end;  ///< time window of the steady part (origins and lags)
  std::optional<double> max_lag;                   ///< longest lag τ of MSD, χ, R, C
  std::optional<double> fit_begin, fit_end;        ///< lag window of the D and μ fits (default: automatic)
  bool direct = false;                             ///< MSD and C by the direct O(T·τ_max) sum, not FFT
  MobilityMethod mobility = MobilityMethod::automatic;
  /// R_s with the pre-kick part of each kick subtracted as a control variate (response.cpp).
  bool response_control_variate = true;
  std::size_t threads = 1;
  std::size_t blocks = 8;                               ///< time blocks, for error bars from a single file
  std::size_t current_modes = 4;                        ///< n = 1 … this for the current spectra
  std::size_t memory_budget = std::size_t{192} << 20U;  ///< bytes of per-particle time series held at once
};

/// A curve f(τ) with its standard error and the number of samples behind each point.
struct Curve {
  std::vector<double> lag_time;
  std::vector<double> value;
  std::vector<double> error;
  std::vector<std::size_t> count;
};

/// What an analysis does with what it takes from each file (its per-file products: a file's
/// temperature means, correlation curves, drag segments, kicks), for map–reduce (granfd analyze
/// --partial, granfd merge) and MPI (ARCHITECTURE.md, "Map–reduce": every number and error is a
/// function of them):
enum class ProductMode {
  compute,  ///< compute them and use them (one analysis)
  record,   ///< compute them, use them and keep them in products(), the files taken as part of a
            ///< larger ensemble (no origin blocks for one file)
  replay,   ///< take them from products(): an ensemble rebuilt from partials, without its files
};

class Ensemble {
 public:
  Ensemble(const std::vector<std::filesystem::path>& files, AnalysisOptions options,
           ProductMode mode = ProductMode::compute);
  /// The ensemble of every file of `partials` (partial_archive() of each, in order), replaying
  /// their products; FormatError naming `where` when they are not one ensemble (other species or
  /// options, a file twice, fewer than two files).
  Ensemble(const std::vector<Archive>& partials, const std::vector<std::string>& where);
  Ensemble(Ensemble&&) noexcept = default;

  [[nodiscard]] ProductMode product_mode() const { return m_mode; }
  [[nodiscard]] Archive& products() { return m_products; }
  [[nodiscard]] const Archive& products() const { return m_products; }
  /// Record mode: what the files are (path, species, box, times in the window, run parameters,
  /// digests, notes), the options that shape the products, and the products.
  [[nodiscard]] Archive partial_archive() const;
  /// The key of a product of file k: "file/000003/<name>".
  [[nodiscard]] static std::string product_key(std::size_t k, const std::string& name);
  /// Where file k's products come from, for messages: its path, or in replay "PARTIAL, its file
  /// j (PATH), file k of the merge" (the products' keys are numbered by k).
  [[nodiscard]] std::string product_source(std::size_t k) const;

  [[nodiscard]] std::size_t size() const { return m_readers.size(); }
  [[nodiscard]] TrajectoryReader& reader(std::size_t k) { return *m_readers[k]; }
  [[nodiscard]] const TrajectoryInfo& info(std::size_t k) const { return m_readers[k]->info(); }
  [[nodiscard]] const AnalysisOptions& options() const { return m_options; }

  [[nodiscard]] int dimension() const { return m_dimension; }
  [[nodiscard]] std::size_t n_species() const { return m_names.size(); }
  [[nodiscard]] const std::string& species_name(std::size_t s) const { return m_names[s]; }
  [[nodiscard]] std::size_t count(std::size_t s) const { return m_counts[s]; }  ///< N_s in the files
  /// N_s of the simulated system: more than count(s) when the files hold part of it
  /// ([output] particles), else count(s).
  [[nodiscard]] std::size_t system_count(std::size_t s) const { return m_system_counts[s]; }
  [[nodiscard]] bool holds_part_of_the_system() const { return m_system_counts != m_counts; }
  /// x_s = N_s/N of the system, N over the species that are not test particles (simulate's
  /// scene.hpp); 0 for test particles, which are at infinite dilution.
  [[nodiscard]] double fraction(std::size_t s) const { return m_fractions[s]; }
  [[nodiscard]] double mass(std::size_t s) const { return m_masses[s]; }        ///< m_s, NaN when unknown
  /// Frames [first, last) of file k inside the time window.
  [[nodiscard]] std::pair<std::size_t, std::size_t> frames(std::size_t k) const { return m_frames[k]; }
  /// The frame spacing Δt when it is uniform in every file (same Δt), else nullopt.
  [[nodiscard]] std::optional<double> frame_spacing() const { return m_spacing; }
  /// Throws InputError naming the file when a field or the time is missing for `what`.
  void require(FieldSet fields, const std::string& what) const;
  void require_masses(const std::string& what) const;
  /// What the readers guessed or fixed, per file ("warning: …"), and incompleteness.
  [[nodiscard]] std::vector<std::string>& notes() { return m_notes; }
  [[nodiscard]] const std::vector<std::string>& notes() const { return m_notes; }

 private:
  AnalysisOptions m_options;
  std::vector<std::unique_ptr<TrajectoryReader>> m_readers;
  std::vector<std::string> m_names;
  std::vector<std::size_t> m_counts, m_system_counts;
  std::vector<double> m_masses;
  std::vector<std::pair<std::size_t, std::size_t>> m_frames;
  std::optional<double> m_spacing;
  int m_dimension = 0;
  std::vector<std::string> m_notes;
  std::vector<double> m_fractions;
  void compute_spacing();    // m_spacing from the windows' times
  void compute_fractions();  // m_fractions from the system's counts and its test particles
  ProductMode m_mode = ProductMode::compute;
  Archive m_products;
  std::vector<std::string> m_digests;  // per file: content digest (duplicates across partials)
  std::vector<std::vector<std::string>> m_file_notes;  // per file: the reader's warnings, incompleteness
  std::vector<std::string> m_sources;                  // replay: per file, its partial and index there
};

/// Mean ± standard error over independent samples of a curve (each a vector over lags, possibly
/// of different lengths), each point weighted by its sample's count (origins, for the samples
/// of the correlation engine: their weighted mean is then the all-origins estimator). Errors are
/// widened by the Student-t factor of the point's sample count.
class CurveSamples {
 public:
  void add(const std::vector<double>& value, const std::vector<double>& weight);
  [[nodiscard]] Curve result(double lag_step) const;
  /// The weighted mean curve, without sample `leave_out` (for the jackknife); NaN where no
  /// sample has weight.
  [[nodiscard]] std::vector<double> mean(std::size_t leave_out = SIZE_MAX) const;
  [[nodiscard]] std::size_t samples() const { return m_values.size(); }
  [[nodiscard]] const std::vector<std::vector<double>>& values() const { return m_values; }
  /// Which samples these are ("files", "origin blocks"): numbers fitted to curves of the same
  /// samples are jackknifed jointly (Estimate::replicates). Empty: samples no other curve shares.
  void set_source(std::string source) { m_source = std::move(source); }
  [[nodiscard]] const std::string& source() const { return m_source; }
  /// For the origin blocks of one file: the time one block spans (its origins), so that a fit
  /// can correct its error for what neighbouring blocks share (fitted_slope); 0 for samples that
  /// share nothing (files, segments).
  void set_block_span(double span) { m_block_span = span; }
  [[nodiscard]] double block_span() const { return m_block_span; }

 private:
  std::vector<std::vector<double>> m_values, m_weights;
  std::string m_source;
  double m_block_span = 0;
};

}  // namespace granfd
