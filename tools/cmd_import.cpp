// granfd import IN -o OUT.h5: any supported trajectory to an H5MD file of the granfd contract.
#include <iostream>

#include "commands.hpp"
#include "granfd/formats/import.hpp"
#include "output_files.hpp"
#include "reader_options.hpp"

namespace granfd::cli {

namespace {
struct ImportOptions {
  std::string input;
  std::string output;
  ReaderFlags reader;
  bool overwrite = false;
};
}  // namespace

void add_import_command(CLI::App& app) {
  auto options = std::make_shared<ImportOptions>();
  auto* cmd =
      app.add_subcommand("import", "Convert a LAMMPS dump, extended XYZ or foreign H5MD file to the granfd contract");
  cmd->add_option("input", options->input, "input trajectory")->required();
  cmd->add_option("-o,--output", options->output, "output H5MD file")->required();
  cmd->add_flag("--overwrite", options->overwrite, "replace an existing output file");
  add_reader_flags(*cmd, options->reader);
  cmd->callback([options] {
    refuse_input_as_output("-o", options->output, {options->input});
    refuse_existing("-o", options->output, options->overwrite);
    // Written under a partial name and renamed when complete: a failed import leaves nothing.
    const auto partial = partial_path(options->output);
    ImportSummary summary;
    try {
      summary = import_trajectory(options->input, partial, to_reader_options(options->reader));
    } catch (...) {
      std::filesystem::remove(partial);
      throw;
    }
    publish(partial, options->output);
    for (const auto& w : summary.warnings) std::cerr << "granfd: warning: " << w << '\n';
    std::cout << options->output << ": " << summary.n_frames << " frames of " << summary.n_particles << " particles\n";
  });
}

}  // namespace granfd::cli
