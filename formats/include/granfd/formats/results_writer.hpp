#pragma once
// Analysis results as an H5MD file: /observables/analysis/<name>/{lag_time, value, error, count}
// for each curve, and /observables/analysis/scalars/<name> = [value, error] for each number.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace granfd {

struct ResultCurve {
  std::string name;
  std::vector<double> lag_time, value, error;
  std::vector<std::size_t> count;
};

struct ResultScalar {
  std::string name;
  double value = 0, error = 0;
};

/// Writes (truncates) `path`; FormatError naming the file when it cannot.
void write_results(const std::filesystem::path& path, const std::vector<ResultCurve>& curves,
                   const std::vector<ResultScalar>& scalars, const std::string& provenance);

}  // namespace granfd
