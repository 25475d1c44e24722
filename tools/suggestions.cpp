#include "suggestions.hpp"

#include <algorithm>
#include <string_view>

namespace granfd::cli {

namespace {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::size_t> d((n + 1) * (m + 1));
  auto at = [&](std::size_t i, std::size_t j) -> std::size_t& { return d[i * (m + 1) + j]; };
  for (std::size_t i = 0; i <= n; ++i) at(i, 0) = i;
  for (std::size_t j = 0; j <= m; ++j) at(0, j) = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      at(i, j) = std::min({at(i - 1, j) + 1, at(i, j - 1) + 1, at(i - 1, j - 1) + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) at(i, j) = std::min(at(i, j), at(i - 2, j - 2) + 1);
    }
  return at(n, m);
}

}  // namespace

std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = SIZE_MAX;
  for (const auto& c : candidates) {
    const std::size_t e = edit_distance(word, c);
    if (e < best_distance) best = c, best_distance = e;
  }
  const std::size_t allowed = std::min<std::size_t>(2, std::max<std::size_t>(1, word.size() / 3));
  return best_distance <= allowed && best_distance > 0 ? best : std::string();
}

std::string suggestion(const CLI::App& app, int argc, const char* const* argv) {
  if (argc < 2) return "";
  const std::string first = argv[1];
  std::vector<std::string> names;
  const CLI::App* sub = nullptr;
  for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; })) {
    names.push_back(s->get_name());
    for (const auto& alias : s->get_aliases()) names.push_back(alias);
    if (s->check_name(first)) sub = s;
  }
  if (sub == nullptr) {
    if (first.rfind('-', 0) == 0) return "";
    const std::string near = nearest(first, names);
    return "; '" + first + "' is not a subcommand" + (near.empty() ? " (granfd --help lists them)" : ": did you mean '" + near + "'?");
  }
  std::vector<std::string> options;
  for (const CLI::Option* o : sub->get_options())
    for (const auto& l : o->get_lnames()) options.push_back("--" + l);
  for (int k = 2; k < argc; ++k) {
    std::string word = argv[k];
    if (word.rfind("--", 0) != 0 || word == "--") continue;
    word = word.substr(0, word.find('='));
    if (std::find(options.begin(), options.end(), word) != options.end()) continue;
    const std::string near = nearest(word, options);
    if (!near.empty()) return "; did you mean " + near + " (not " + word + ")?";
  }
  return "";
}

}  // namespace granfd::cli
