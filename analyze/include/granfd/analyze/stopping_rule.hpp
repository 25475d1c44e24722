#pragma once
// granfd measure's sequential rule: after each batch of realizations the ensemble is analysed and
// every target's error compared with its goal; the run stops when all are met. The next batch is
// what the worst unmet target still needs if errors fall as 1/√n — n·(shortfall − 1), where
// shortfall = (error / goal)² — but at most n (the batches at most double, so the rule looks about
// log₂ n times), at least one realization per core and rank, in whole multiples of them.
//
// Stopping on one's own error estimate is optional stopping: a look whose error happens to be low
// stops the run, so the final error bars are too small on average (on Gaussian samples with
// 8-realization first batches: 63 % coverage with 0.88 of the true width at n ≈ 26). A target is
// therefore judged by the larger of its error now and the error the previous look predicts for
// now (its error scaled by √(n_then / n_now) and the t quantiles' ratio): a run stops when two
// looks agree that the goal is met, and the final interval covers at its nominal rate (ctest
// Coverage.TheStoppingRule*; real runs: bench/measure_coverage.sh).
#include <cstddef>
#include <optional>

namespace granfd {

/// The realizations the next batch adds after `done`, when the worst unmet target's shortfall is
/// `shortfall` ((error / goal)², ≥ 1), for `width` realizations at a time (cores × ranks, ≥ 1).
[[nodiscard]] std::size_t next_batch_size(std::size_t done, double shortfall, std::size_t width);

/// A target's error at an earlier look, and the realizations it had.
struct Look {
  double error = 0;
  std::size_t realizations = 0;
};

/// The error a target is judged by at `realizations`: max(error, what `previous` predicts).
[[nodiscard]] double judged_error(double error, std::size_t realizations, const std::optional<Look>& previous);

}  // namespace granfd
