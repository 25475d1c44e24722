#include "reader_options.hpp"

#include <charconv>
#include <cmath>

#include "granfd/core/error.hpp"

namespace granfd::cli {

void add_reader_flags(CLI::App& command, ReaderFlags& flags) {
  command.add_option("--format", flags.format, "input format: auto (from the file's content), h5md, lammps, extxyz")
      ->check(CLI::IsMember({"auto", "h5md", "lammps", "extxyz"}));
  command.add_option("--dt", flags.dt, "time step: time = step * dt, for files without time");
  command.add_option("--mass", flags.masses, "LABEL=M: mass of species LABEL (repeatable), for files without masses");
  command.add_option("--species-map", flags.species_map, "FROM=TO[,FROM=TO…]: rename (or merge) species labels");
  command.add_option("--group", flags.group, "H5MD particle group (default: the only one, or 'all')");
  command
      .add_option("--dimension", flags.dimension, "the d axes to analyse (default: the stored ones but any flat axis)")
      ->check(CLI::Range(1, 3));
  command.add_option("--protocol", flags.protocol,
                     "P.toml: the drag and kicks the run applied, which its file does not record (docs/protocol.md)");
}

static std::pair<std::string, std::string> split_pair(const std::string& item, const std::string& option) {
  const auto eq = item.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
    throw InputError(option + " '" + item + "' is not of the form LABEL=VALUE");
  return {item.substr(0, eq), item.substr(eq + 1)};
}

ReaderOptions to_reader_options(const ReaderFlags& flags) {
  ReaderOptions o;
  if (flags.format == "h5md")
    o.format = FileFormat::h5md;
  else if (flags.format == "lammps")
    o.format = FileFormat::lammps_dump;
  else if (flags.format == "extxyz")
    o.format = FileFormat::extxyz;
  if (flags.dt && !(*flags.dt > 0.0 && std::isfinite(*flags.dt)))
    throw InputError("--dt " + number_text(*flags.dt) + " is not a positive number");
  o.dt = flags.dt;
  for (const auto& item : flags.masses) {
    auto [label, text] = split_pair(item, "--mass");
    double m = 0.0;
    auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), m);
    if (ec != std::errc() || ptr != text.data() + text.size())
      throw InputError("--mass " + item + ": '" + text + "' is not a number");
    o.masses[label] = m;
  }
  std::size_t start = 0;
  while (start < flags.species_map.size()) {
    auto end = flags.species_map.find(',', start);
    if (end == std::string::npos) end = flags.species_map.size();
    auto [from, to] = split_pair(flags.species_map.substr(start, end - start), "--species-map");
    o.species_map[from] = to;
    start = end + 1;
  }
  o.particle_group = flags.group;
  if (flags.dimension) o.dimension = *flags.dimension;
  o.protocol = flags.protocol;
  return o;
}

}  // namespace granfd::cli
