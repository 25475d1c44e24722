#pragma once
// Two JSON documents of granfd (analyze, merge, measure) compared number by number.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace granfd::test {

// Every number of `a` within `tolerance` of `b` (relative, at least 1 in size); other values
// equal, the same keys; keys in `skip` not compared. Returns how many numbers were compared.
inline std::size_t expect_same_numbers(const nlohmann::json& a, const nlohmann::json& b, const std::string& path,
                                       double tolerance = 1e-12, const std::vector<std::string>& skip = {}) {
  std::size_t compared = 0;
  if (a.is_object()) {
    for (auto it = b.begin(); it != b.end(); ++it)
      if (!a.contains(it.key()) && std::find(skip.begin(), skip.end(), it.key()) == skip.end())
        ADD_FAILURE() << path << "/" << it.key() << " is not expected";
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (std::find(skip.begin(), skip.end(), it.key()) != skip.end()) continue;
      if (!b.contains(it.key())) {
        ADD_FAILURE() << path << "/" << it.key() << " is missing";
        continue;
      }
      compared += expect_same_numbers(it.value(), b.at(it.key()), path + "/" + it.key(), tolerance, skip);
    }
  } else if (a.is_array()) {
    if (a.size() != b.size()) {
      ADD_FAILURE() << path << ": " << a.size() << " entries against " << b.size();
      return compared;
    }
    for (std::size_t k = 0; k < a.size(); ++k)
      compared += expect_same_numbers(a[k], b[k], path + "[" + std::to_string(k) + "]", tolerance, skip);
  } else if (a.is_number_float()) {
    const double x = a.get<double>(), y = b.get<double>();
    EXPECT_LE(std::abs(x - y), tolerance * std::max(1.0, std::abs(x))) << path << ": " << x << " against " << y;
    ++compared;
  } else {
    EXPECT_EQ(a, b) << path;
  }
  return compared;
}

}  // namespace granfd::test
