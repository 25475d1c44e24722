// granfd info FILE [--json]: what a trajectory holds.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "report_output.hpp"
#include "reader_options.hpp"

namespace granfd::cli {

namespace {

struct InfoOptions {
  std::string file;
  bool json = false;
  ReaderFlags reader;
};

const char* convention_name(PositionConvention c) {
  switch (c) {
    case PositionConvention::wrapped:
      return "wrapped";
    case PositionConvention::unwrapped:
      return "unwrapped";
    case PositionConvention::open:
      return "open box";
  }
  return "";
}

// Frame spacing: {min, max} of the time (or step) differences.
std::pair<double, double> spacing(const TrajectoryInfo& info) {
  double lo = INFINITY, hi = -INFINITY;
  const std::size_t T = info.n_frames;
  for (std::size_t t = 1; t < T; ++t) {
    const double dt =
        info.has_time() ? info.time[t] - info.time[t - 1] : static_cast<double>(info.step[t] - info.step[t - 1]);
    lo = std::min(lo, dt);
    hi = std::max(hi, dt);
  }
  return {lo, hi};
}

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

void print_text(const TrajectoryInfo& info) {
  std::ostringstream o;
  o << "file:        " << info.path.string() << '\n';
  o << "format:      " << info.format << (info.format_version.empty() ? "" : " " + info.format_version) << '\n';
  if (!info.creator.empty())
    o << "creator:     " << info.creator << (info.creator_version.empty() ? "" : " " + info.creator_version) << '\n';
  if (!info.particle_group.empty()) {
    o << "group:       " << info.particle_group;
    if (info.particle_groups.size() > 1) {
      o << " (groups:";
      for (const auto& g : info.particle_groups) o << ' ' << g;
      o << ')';
    }
    o << '\n';
  }
  o << "particles:   N = " << info.n_particles << ", d = " << info.dimension;
  if (info.stored_dimension > info.dimension)
    o << " (" << info.stored_dimension << " axes stored; "
      << (info.system_dimension ? "the rest are padding, flat" : "the rest are flat or left out") << ')';
  o << '\n';
  o << "box:         ";
  if (info.box.edges.empty()) o << "open";
  for (std::size_t a = 0; a < info.box.edges.size(); ++a)
    o << (a ? " x " : "") << number(info.box.edges[a]) << (info.box.periodic[a] ? "" : " (open)");
  if (info.box_varies) o << " (first frame; varies in time)";
  o << '\n';
  if (info.n_frames == 0)
    o << "frames:      0 (a run stopped before its first frame was written, or an empty file)\n";
  else
    o << "frames:      " << info.n_frames << ", steps " << info.step.front() << " … " << info.step.back() << '\n';
  if (const auto why = incompleteness(info); !why.empty()) o << "status:      " << why << '\n';
  const auto [lo, hi] = spacing(info);
  if (info.has_time()) {
    o << "time:        " << number(info.time.front()) << " … " << number(info.time.back())
      << (info.time_from_dt ? " (step · dt)" : "");
    if (info.n_frames > 1)
      o << ", spacing "
        << (std::abs(hi - lo) <= 1e-9 * std::abs(hi) ? number(lo) : number(lo) + " … " + number(hi) + " (non-uniform)");
    o << '\n';
  } else {
    o << "time:        absent (give --dt)";
    if (info.n_frames > 1) o << ", step spacing " << (lo == hi ? number(lo) : number(lo) + " … " + number(hi));
    o << '\n';
  }
  o << "fields:      " << info.fields.names() << '\n';
  if (info.fields.contains(Field::position)) o << "positions:   " << convention_name(info.positions) << '\n';
  o << "species:     " << info.n_species() << '\n';
  for (std::size_t s = 0; s < info.n_species(); ++s) {
    const auto si = static_cast<std::int32_t>(s);
    const double m = info.species_mass(si);
    o << "  " << info.species_names[s] << ": count " << info.count(si);
    if (info.system_count(si) != info.count(si))
      o << " of " << info.system_count(si) << (info.count(si) == 0 ? " (not written per particle)" : " (written)");
    o << ", mass "
      << (info.has_mass() ? (std::isnan(m) ? std::string("varies") : number(m)) : std::string("unknown")) << '\n';
  }
  const auto& mk = info.markers;
  if (mk.has_drag) {
    o << "drag:        " << mk.drag.tagged.size() << " tagged particles, force (";
    for (std::size_t a = 0; a < mk.drag.force.size(); ++a) o << (a ? ", " : "") << number(mk.drag.force[a]);
    o << "), " << mk.drag.segments.size() << " segments\n";
  }
  if (mk.has_kicks) {
    o << "kicks:       " << mk.kick.kicks.size();
    if (!mk.kick.kicks.empty())
      o << ", first at t = " << number(mk.kick.kicks.front().time)
        << ", xi = " << number(mk.kick.kicks.front().amplitude) << ", n_k = " << mk.kick.kicks.front().mode;
    o << '\n';
  }
  if (!info.method.empty()) o << "method:      " << info.method << '\n';
  if (info.seed) o << "seed:        " << *info.seed << '\n';
  for (const auto& w : info.warnings) o << "warning:     " << w << '\n';
  std::cout << o.str();
}

void print_json(const TrajectoryInfo& info) {
  Json o = {{"file", info.path.string()},
            {"format", info.format},
            {"format_version", info.format_version},
            {"creator", info.creator},
            {"creator_version", info.creator_version},
            {"particle_group", info.particle_group},
            {"n_particles", info.n_particles},
            {"dimension", info.dimension},
            {"stored_dimension", info.stored_dimension},
            {"n_frames", info.n_frames}};
  Json edges = Json::array(), periodic = Json::array();
  for (double e : info.box.edges) edges.push_back(json_number(e));
  for (bool p : info.box.periodic) periodic.push_back(p);
  o["box"] = {{"edges", edges}, {"periodic", periodic}, {"varies", info.box_varies}};
  o["complete"] = info.complete ? Json(*info.complete) : Json(nullptr);
  o["planned_frames"] = info.planned_frames ? Json(*info.planned_frames) : Json(nullptr);
  o["step"] = info.n_frames > 0 ? Json{{"first", info.step.front()}, {"last", info.step.back()}} : Json(nullptr);
  if (info.has_time()) {
    const auto [lo, hi] = spacing(info);
    o["time"] = {{"first", json_number(info.time.front())},
                 {"last", json_number(info.time.back())},
                 {"spacing_min", json_number(info.n_frames > 1 ? lo : 0.0)},
                 {"spacing_max", json_number(info.n_frames > 1 ? hi : 0.0)},
                 {"from_dt", info.time_from_dt}};
  } else {
    o["time"] = nullptr;
  }
  o["fields"] = Json::array();
  for (auto [f, name] : {std::pair{Field::position, "position"}, std::pair{Field::image, "image"},
                         std::pair{Field::velocity, "velocity"}})
    if (info.fields.contains(f)) o["fields"].push_back(name);
  o["positions"] = convention_name(info.positions);
  o["species"] = Json::array();
  for (std::size_t s = 0; s < info.n_species(); ++s) {
    const auto si = static_cast<std::int32_t>(s);
    o["species"].push_back({{"name", info.species_names[s]},
                            {"count", info.count(si)},
                            {"system_count", info.system_count(si)},
                            {"mass", json_number(info.species_mass(si))}});
  }
  o["markers"] = {
      {"drag_segments", info.markers.has_drag ? Json(info.markers.drag.segments.size()) : Json(nullptr)},
      {"kicks", info.markers.has_kicks ? Json(info.markers.kick.kicks.size()) : Json(nullptr)}};
  o["warnings"] = info.warnings;
  std::cout << json_text(o);
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  auto* cmd = app.add_subcommand("info", "Describe a trajectory: format, particles, frames, fields, species, markers");
  cmd->add_option("file", options->file, "trajectory (H5MD, LAMMPS dump, extended XYZ)")->required();
  cmd->add_flag("--json", options->json, "print JSON instead of text");
  add_reader_flags(*cmd, options->reader);
  cmd->callback([options] {
    auto reader = open_trajectory(options->file, to_reader_options(options->reader));
    if (options->json)
      print_json(reader->info());
    else
      print_text(reader->info());
  });
}

}  // namespace granfd::cli
