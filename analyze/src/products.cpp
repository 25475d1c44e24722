#include "products.hpp"

#include <sstream>

#include "granfd/core/error.hpp"

namespace granfd::detail {

void put_curves(Archive& a, const std::string& key, const std::vector<std::vector<double>>& curves) {
  std::vector<double> lengths, values;
  for (const auto& c : curves) lengths.push_back(static_cast<double>(c.size())), values.insert(values.end(), c.begin(), c.end());
  a.numbers[key + "/lengths"] = std::move(lengths);
  a.numbers[key + "/values"] = std::move(values);
}

std::vector<std::vector<double>> get_curves(const Archive& a, const std::string& key, const std::string& where) {
  const auto& lengths = a.number_array(key + "/lengths", where);
  const auto& values = a.number_array(key + "/values", where);
  std::vector<std::vector<double>> out;
  std::size_t at = 0;
  for (double l : lengths) {
    const auto n = static_cast<std::size_t>(l);
    if (!(l >= 0) || n > values.size() - at) throw FormatError(where + ": " + key + " holds fewer values than its lengths");
    out.emplace_back(values.begin() + static_cast<std::ptrdiff_t>(at), values.begin() + static_cast<std::ptrdiff_t>(at + n));
    at += n;
  }
  if (at != values.size()) throw FormatError(where + ": " + key + " holds more values than its lengths");
  return out;
}

void put_curve_sets(Archive& a, const std::string& key, const std::vector<std::vector<std::vector<double>>>& sets) {
  a.numbers[key + "/count"] = {static_cast<double>(sets.size())};
  for (std::size_t j = 0; j < sets.size(); ++j) put_curves(a, key + "/" + std::to_string(j), sets[j]);
}

std::vector<std::vector<std::vector<double>>> get_curve_sets(const Archive& a, const std::string& key,
                                                             const std::string& where) {
  std::vector<std::vector<std::vector<double>>> sets;
  const auto n = static_cast<std::size_t>(a.number(key + "/count", where));
  for (std::size_t j = 0; j < n; ++j) sets.push_back(get_curves(a, key + "/" + std::to_string(j), where));
  return sets;
}

void put_lines(Archive& a, const std::string& key, const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& l : lines) text += (text.empty() ? "" : "\n") + l;
  a.texts[key] = text;
  a.numbers[key + "_count"] = {static_cast<double>(lines.size())};
}

std::vector<std::string> get_lines(const Archive& a, const std::string& key, const std::string& where) {
  const auto n = static_cast<std::size_t>(a.number(key + "_count", where));
  std::vector<std::string> out;
  std::stringstream in(a.text(key, where));
  for (std::string l; out.size() < n && std::getline(in, l);) out.push_back(l);
  while (out.size() < n) out.emplace_back();
  return out;
}

void mark_done(Ensemble& e, std::size_t k, const std::string& name) {
  e.products().numbers[Ensemble::product_key(k, name + "/done")] = {1.0};
}

bool all_done(const Ensemble& e, const std::string& name) {
  for (std::size_t k = 0; k < e.size(); ++k)
    if (!e.products().has(Ensemble::product_key(k, name + "/done"))) return false;
  return true;
}

}  // namespace granfd::detail
