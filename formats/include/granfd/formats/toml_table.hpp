#pragma once
// Reading TOML files (scenes, perturbation protocols) with messages that name the file, the key
// and the value: a table that knows its dotted path and refuses keys nobody read, the UTF-8
// check toml11 needs, and a parse whose syntax error is one line. Header-only over toml11.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <toml.hpp>
#include <vector>

#include "granfd/core/error.hpp"

namespace granfd {

// TOML is UTF-8 text without control characters other than tab and line ends. Checked before
// toml11 sees the text: on malformed UTF-8 inside a literal string its parser reads past its
// buffer (found by scripts/fuzz scene; tests/corpus/findings/scene-invalid-utf8.toml).
inline void require_utf8_text(const std::string& text, const std::string& name) {
  std::size_t line = 1;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    const std::string where = name + ":" + std::to_string(line) + ": ";
    if (c < 0x80) {
      if (c == '\n') ++line;
      if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f)
        throw InputError(where + "control character " + std::to_string(c) + " (TOML is text)");
      ++i;
      continue;
    }
    const std::size_t length = c >= 0xf0 && c <= 0xf4 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 && c <= 0xdf ? 2 : 0;
    bool valid = length > 0 && i + length <= text.size();
    for (std::size_t k = 1; valid && k < length; ++k) valid = (static_cast<unsigned char>(text[i + k]) & 0xc0) == 0x80;
    if (valid && length == 3) {  // no overlong forms, no surrogates
      const auto c1 = static_cast<unsigned char>(text[i + 1]);
      valid = !(c == 0xe0 && c1 < 0xa0) && !(c == 0xed && c1 >= 0xa0);
    }
    if (valid && length == 4) {  // no overlong forms, nothing above U+10FFFF
      const auto c1 = static_cast<unsigned char>(text[i + 1]);
      valid = !(c == 0xf0 && c1 < 0x90) && !(c == 0xf4 && c1 >= 0x90);
    }
    if (!valid) throw InputError(where + "byte " + std::to_string(i) + " is not UTF-8 (TOML is UTF-8 text)");
    i += length;
  }
}

/// The text parsed as TOML; a syntax error is an InputError of one line naming `name`.
inline toml::value parse_toml_text(const std::string& text, const std::string& name) {
  require_utf8_text(text, name);
  try {
    std::istringstream in(text);
    return toml::parse(in, name);
  } catch (const toml::syntax_error& e) {
    std::string what = e.what();
    std::replace(what.begin(), what.end(), '\n', ' ');
    throw InputError(name + ": TOML syntax error: " + what.substr(0, 300));
  }
}

// A TOML table with the file name and its dotted path, for messages; remembers the keys read so
// that the unknown ones can be refused.
class TomlTable {
 public:
  TomlTable(const toml::value& v, std::string file, std::string path)
      : m_v(v), m_file(std::move(file)), m_path(std::move(path)) {
    if (!v.is_table()) throw InputError(m_file + ": " + where() + " is not a table");
  }
  [[nodiscard]] std::string where() const { return m_path.empty() ? "top level" : "[" + m_path + "]"; }
  [[nodiscard]] std::string key_name(const std::string& key) const {
    return m_path.empty() ? key : "[" + m_path + "] " + key;
  }
  [[nodiscard]] bool has(const std::string& key) const { return m_v.as_table().count(key) > 0; }
  [[nodiscard]] InputError error(const std::string& key, const std::string& what) const {
    return InputError(m_file + ": " + key_name(key) + " " + what);
  }
  const toml::value& get(const std::string& key) {
    m_seen.insert(key);
    return m_v.as_table().at(key);
  }
  double number(const std::string& key, std::optional<double> fallback, double lo, double hi, bool open_lo = false) {
    if (!has(key)) {
      if (!fallback) throw error(key, "is missing");
      return *fallback;
    }
    const auto& v = get(key);
    double x = 0.0;
    if (v.is_floating())
      x = v.as_floating();
    else if (v.is_integer())
      x = static_cast<double>(v.as_integer());
    else
      throw error(key, "= " + toml::format(v) + " is not a number");
    // A subnormal value (5e-324) has lost its precision and its inverse overflows: a mass, ζ or γ
    // of it turns positions into NaN mid-run. No physical scale of a scene is one.
    if (x != 0.0 && std::isfinite(x) && !std::isnormal(x))
      throw error(key, "= " + number_text(x) + " is subnormal (nonzero below " + number_text(DBL_MIN) +
                           "): no scale of a scene is; give 0 or a normal number");
    const bool below = open_lo ? !(x > lo) : !(x >= lo);
    if (below || !(x <= hi) || !std::isfinite(x))
      throw error(key, "= " + number_text(x) + " is outside " + (open_lo ? "(" : "[") + number_text(lo) + ", " +
                           number_text(hi) + "]");
    return x;
  }
  std::int64_t integer(const std::string& key, std::optional<std::int64_t> fallback, std::int64_t lo, std::int64_t hi) {
    if (!has(key)) {
      if (!fallback) throw error(key, "is missing");
      return *fallback;
    }
    const auto& v = get(key);
    if (!v.is_integer()) throw error(key, "= " + toml::format(v) + " is not an integer");
    const auto x = v.as_integer();
    if (x < lo || x > hi)
      throw error(key,
                  "= " + std::to_string(x) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return x;
  }
  std::string string(const std::string& key, std::optional<std::string> fallback,
                     const std::vector<std::string>& allowed = {}) {
    if (!has(key)) {
      if (!fallback) throw error(key, "is missing");
      return *fallback;
    }
    const auto& v = get(key);
    if (!v.is_string()) throw error(key, "= " + toml::format(v) + " is not a string");
    std::string s = v.as_string();
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw error(key, "= \"" + s + "\" is not one of " + list);
    }
    return s;
  }
  bool boolean(const std::string& key, bool fallback) {
    if (!has(key)) return fallback;
    const auto& v = get(key);
    if (!v.is_boolean()) throw error(key, "= " + toml::format(v) + " is not true or false");
    return v.as_boolean();
  }
  std::optional<TomlTable> table(const std::string& key) {
    if (!has(key)) return std::nullopt;
    return TomlTable(get(key), m_file, m_path.empty() ? key : m_path + "." + key);
  }
  void refuse_unknown() const {
    for (const auto& [key, value] : m_v.as_table())
      if (!m_seen.count(key)) throw InputError(m_file + ": " + key_name(key) + " is not a known key");
  }
  [[nodiscard]] const std::string& file() const { return m_file; }

 private:
  const toml::value& m_v;
  std::string m_file, m_path;
  std::set<std::string> m_seen;
};

}  // namespace granfd
