#pragma once
// Analysis results as an H5MD file: /observables/analysis/<name>/{lag_time, value, error, count}
// for each curve, /observables/analysis/scalars/<name> = [value, error] for each number (attributes
// `samples`, and `warning` when the number is flagged), and the whole JSON document of the
// analysis as bytes in /parameters/granfd/analysis_json (uint8[n], UTF-8): the file holds
// everything the JSON does.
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
  std::size_t samples = 0;
  std::string warning;  ///< empty when the number can be trusted
};

/// Writes (truncates) `path`; FormatError naming the file when it cannot.
void write_results(const std::filesystem::path& path, const std::vector<ResultCurve>& curves,
                   const std::vector<ResultScalar>& scalars, const std::string& provenance,
                   const std::string& json = "");

}  // namespace granfd
