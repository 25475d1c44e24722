#pragma once
// Whitespace tokenising and checked number parsing for the text importers.
#include <charconv>
#include <cstdint>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

#include "granfd/core/error.hpp"

namespace granfd::detail {

/// One line of a text trajectory without its line end: a trailing '\r' (CRLF files, as Windows
/// tools write them) and a UTF-8 byte-order mark at its start are dropped.
inline bool read_line(std::istream& in, std::string& line) {
  if (!std::getline(in, line)) return false;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
  return true;
}

/// Splits on blanks and tabs into `out` (cleared first); views point into `line`.
inline void split_words(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
}

/// A double, or FormatError naming `where` and the text received.
inline double parse_double(std::string_view word, const std::string& where) {
  double value = 0.0;
  const char* begin = word.data();
  if (!word.empty() && word.front() == '+') ++begin;
  auto [ptr, ec] = std::from_chars(begin, word.data() + word.size(), value);
  if (ec != std::errc() || ptr != word.data() + word.size())
    throw FormatError(where + ": '" + std::string(word) + "' is not a number");
  return value;
}

inline std::int64_t parse_int(std::string_view word, const std::string& where) {
  std::int64_t value = 0;
  const char* begin = word.data();
  if (!word.empty() && word.front() == '+') ++begin;
  auto [ptr, ec] = std::from_chars(begin, word.data() + word.size(), value);
  if (ec != std::errc() || ptr != word.data() + word.size())
    throw FormatError(where + ": '" + std::string(word) + "' is not an integer");
  return value;
}

}  // namespace granfd::detail
