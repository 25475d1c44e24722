#pragma once
// How each analysis keeps and takes back what it takes from one file (Ensemble's ProductMode):
// curves as their lengths and their values end to end, lines of text joined by newlines.
#include <string>
#include <vector>

#include "granfd/analyze/ensemble.hpp"

namespace granfd::detail {

[[nodiscard]] inline bool recording(const Ensemble& e) { return e.product_mode() == ProductMode::record; }
[[nodiscard]] inline bool replaying(const Ensemble& e) { return e.product_mode() == ProductMode::replay; }

void put_curves(Archive& a, const std::string& key, const std::vector<std::vector<double>>& curves);
[[nodiscard]] std::vector<std::vector<double>> get_curves(const Archive& a, const std::string& key,
                                                          const std::string& where);
/// A list of curve sets (a file's drag segments, its kicks: [j][curve][m]): key/count, then key/<j>.
void put_curve_sets(Archive& a, const std::string& key, const std::vector<std::vector<std::vector<double>>>& sets);
[[nodiscard]] std::vector<std::vector<std::vector<double>>> get_curve_sets(const Archive& a, const std::string& key,
                                                                           const std::string& where);
void put_lines(Archive& a, const std::string& key, const std::vector<std::string>& lines);
[[nodiscard]] std::vector<std::string> get_lines(const Archive& a, const std::string& key, const std::string& where);

/// Marks observable `name`'s products of file k complete (record), so that a replay knows an
/// observable the partial skipped from one whose reduction failed.
void mark_done(Ensemble& e, std::size_t k, const std::string& name);
/// Whether every file's products of `name` are there.
[[nodiscard]] bool all_done(const Ensemble& e, const std::string& name);

/// File k's products of analysis `name`, the one place record and replay happen: taken back from
/// a partial (`get()`) when the ensemble replays one, else computed (`compute()`) and, when it
/// records one, kept (`put(products)`) and marked done. An analysis gives its per-file step and
/// how its products are kept and read back; what it does with them after is the same either way.
template <class Compute, class Put, class Get>
auto per_file(Ensemble& ens, std::size_t k, const std::string& name, Compute compute, Put put, Get get) {
  if (replaying(ens)) return get();
  auto products = compute();
  if (recording(ens)) put(products), mark_done(ens, k, name);
  return products;
}

}  // namespace granfd::detail
