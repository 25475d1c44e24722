// granfd export IN -o OUT --to lammps|extxyz: a trajectory as text for OVITO, VMD and ASE.
#include <iostream>

#include "commands.hpp"
#include "granfd/formats/error.hpp"
#include "granfd/formats/export.hpp"
#include "output_files.hpp"
#include "reader_options.hpp"

namespace granfd::cli {

namespace {
struct ExportOptions {
  std::string input;
  std::string output;
  std::string format;
  ReaderFlags reader;
  bool overwrite = false;
};
}  // namespace

void add_export_command(CLI::App& app) {
  auto options = std::make_shared<ExportOptions>();
  auto* cmd = app.add_subcommand("export", "Write a trajectory as a LAMMPS dump or extended XYZ (OVITO, VMD, ASE)");
  cmd->add_option("input", options->input, "input trajectory")->required();
  cmd->add_option("-o,--output", options->output, "output text file")->required();
  cmd->add_option("--to", options->format, "the output format: lammps (a dump with image flags) or extxyz")->required();
  cmd->add_flag("--overwrite", options->overwrite, "replace an existing output file");
  add_reader_flags(*cmd, options->reader);
  cmd->callback([options] {
    ExportFormat format = ExportFormat::lammps_dump;
    if (options->format == "extxyz")
      format = ExportFormat::extxyz;
    else if (options->format != "lammps")
      throw InputError("--to '" + options->format + "' is not one of lammps, extxyz");
    refuse_input_as_output("-o", options->output, {options->input});
    refuse_existing("-o", options->output, options->overwrite);
    const auto partial = partial_path(options->output);
    ExportSummary summary;
    try {
      summary = export_trajectory(options->input, partial, format, to_reader_options(options->reader));
    } catch (...) {
      std::filesystem::remove(partial);
      throw;
    }
    publish(partial, options->output);
    std::cout << options->output << ": " << summary.n_frames << " frames of " << summary.n_particles << " particles ("
              << (format == ExportFormat::lammps_dump ? "LAMMPS dump" : "extended XYZ") << ")\n";
  });
}

}  // namespace granfd::cli
