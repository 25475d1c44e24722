// granfd export IN -o OUT --to lammps|extxyz|h5md3: a trajectory for ASE, MDAnalysis and LAMMPS.
#include <iostream>

#include "commands.hpp"
#include "granfd/core/error.hpp"
#include "granfd/formats/export.hpp"
#include "granfd/formats/import.hpp"
#include "granfd/formats/protocol_file.hpp"
#include "output_files.hpp"
#include "reader_options.hpp"

namespace granfd::cli {

namespace {
struct ExportOptions {
  std::string input;
  std::string output;
  std::string format;
  ReaderFlags reader;
  std::vector<std::string> elements;
  std::string write_protocol;
  bool overwrite = false;
};
}  // namespace

void add_export_command(CLI::App& app) {
  auto options = std::make_shared<ExportOptions>();
  auto* cmd = app.add_subcommand(
      "export", "Write a trajectory as a LAMMPS dump, extended XYZ or 3-D H5MD (ASE, MDAnalysis, LAMMPS)");
  cmd->add_option("input", options->input, "input trajectory")->required();
  cmd->add_option("-o,--output", options->output, "output text file")->required();
  cmd->add_option("--to", options->format,
                  "the output format: lammps (a dump with image flags), extxyz (ASE's), h5md3 (H5MD with three axes, "
                  "z flat for a 2-D run: MDAnalysis)")
      ->required();
  cmd->add_option("--element", options->elements,
                  "NAME=SYMBOL: the chemical symbol of species NAME in extended XYZ (repeatable; ASE needs symbols)");
  cmd->add_option("--write-protocol", options->write_protocol,
                  "P.toml: the input's drag and kicks as a protocol for the exported file's ids (lammps, extxyz), "
                  "for granfd import --protocol");
  cmd->add_flag("--overwrite", options->overwrite, "replace an existing output file");
  add_reader_flags(*cmd, options->reader);
  cmd->callback([options] {
    ExportFormat format = ExportFormat::lammps_dump;
    const bool h5md3 = options->format == "h5md3";
    if (options->format == "extxyz")
      format = ExportFormat::extxyz;
    else if (options->format != "lammps" && !h5md3)
      throw InputError("--to '" + options->format + "' is not one of lammps, extxyz, h5md3");
    refuse_input_as_output("-o", options->output, {options->input});
    refuse_existing("-o", options->output, options->overwrite);
    if (!options->write_protocol.empty()) {
      if (h5md3) throw InputError("--write-protocol: an h5md3 export keeps the markers in the file");
      refuse_input_as_output("--write-protocol", options->write_protocol, {options->input, options->output});
      refuse_existing("--write-protocol", options->write_protocol, options->overwrite);
    }
    const auto partial = partial_path(options->output);
    std::size_t frames = 0, particles = 0;
    std::vector<std::string> notes;
    try {
      if (h5md3) {
        const auto summary = import_trajectory(options->input, partial, to_reader_options(options->reader), 3);
        frames = summary.n_frames, particles = summary.n_particles;
      } else {
        ElementMap elements;
        for (const auto& item : options->elements) {
          const auto eq = item.find('=');
          if (eq == std::string::npos || eq == 0 || eq + 1 == item.size())
            throw InputError("--element '" + item + "' is not of the form NAME=SYMBOL");
          elements[item.substr(0, eq)] = item.substr(eq + 1);
        }
        const auto summary =
            export_trajectory(options->input, partial, format, to_reader_options(options->reader), elements);
        frames = summary.n_frames, particles = summary.n_particles;
        notes = summary.notes;
      }
    } catch (...) {
      std::filesystem::remove(partial);
      throw;
    }
    publish(partial, options->output);
    if (!options->write_protocol.empty()) {
      const auto reader = open_trajectory(options->input, to_reader_options(options->reader));
      const TrajectoryInfo& info = reader->info();
      if (!info.markers.has_drag && !info.markers.has_kicks)
        throw FormatError("--write-protocol: " + options->input + " records no drag and no kicks");
      // The ids the exported file holds: the dump's id column, or extended XYZ's rows from 1.
      std::vector<std::int64_t> ids = lammps_ids(info);
      if (format == ExportFormat::extxyz)
        for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<std::int64_t>(i + 1);
      write_text("--write-protocol", options->write_protocol, protocol_text(info, ids));
      notes.push_back("protocol " + options->write_protocol + ": the drag and kicks for granfd --protocol");
    }
    std::cout << options->output << ": " << frames << " frames of " << particles << " particles ("
              << (h5md3                                 ? "H5MD, three axes"
                  : format == ExportFormat::lammps_dump ? "LAMMPS dump"
                                                        : "extended XYZ")
              << ")\n";
    for (const auto& note : notes) std::cout << "  " << note << '\n';
  });
}

}  // namespace granfd::cli
