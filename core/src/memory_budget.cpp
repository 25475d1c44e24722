#include "granfd/core/memory_budget.hpp"

#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "granfd/core/error.hpp"

namespace granfd {

namespace {

std::optional<std::uint64_t> parse_bytes(const std::string& text) {
  if (text.empty()) return std::nullopt;
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(text, &used);
  } catch (...) {
    return std::nullopt;
  }
  double scale = 1;
  const std::string unit = text.substr(used);
  if (unit == "K" || unit == "k") scale = 1e3;
  else if (unit == "M") scale = 1e6;
  else if (unit == "G") scale = 1e9;
  else if (unit == "T") scale = 1e12;
  else if (!unit.empty()) return std::nullopt;
  if (!(x > 0) || !(x * scale < 1.8e19)) return std::nullopt;
  return static_cast<std::uint64_t>(x * scale);
}

std::optional<std::uint64_t>& budget() {
  static std::optional<std::uint64_t> value;
  return value;
}

}  // namespace

std::uint64_t memory_budget() {
  if (budget()) return *budget();
  if (const char* env = std::getenv("GRANFD_MAX_MEMORY"))
    if (const auto b = parse_bytes(env)) return *b;
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) / 2
                               : std::uint64_t{8} << 30;
}

void set_memory_budget(const std::string& text, const std::string& option) {
  const auto b = parse_bytes(text);
  if (!b) throw InputError(option + " '" + text + "' is not a positive byte count (like 4G, 512M, 1000000)");
  budget() = *b;
}

std::string byte_text(double bytes) {
  char b[32];
  if (bytes >= 1e9)
    std::snprintf(b, sizeof b, "%.3g GB", bytes / 1e9);
  else if (bytes >= 1e6)
    std::snprintf(b, sizeof b, "%.3g MB", bytes / 1e6);
  else
    std::snprintf(b, sizeof b, "%.0f bytes", bytes);
  return b;
}

}  // namespace granfd
