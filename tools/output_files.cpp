#include "output_files.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "granfd/formats/error.hpp"

namespace granfd::cli {

void refuse_input_as_output(const std::string& option, const std::filesystem::path& output,
                            const std::vector<std::filesystem::path>& inputs) {
  std::error_code ec;
  for (const auto& in : inputs)
    if (std::filesystem::equivalent(output, in, ec))
      throw InputError(option + " " + output.string() + " is one of the inputs (" + in.string() +
                       "); it would be overwritten");
}

void refuse_existing(const std::string& option, const std::filesystem::path& output, bool overwrite) {
  std::error_code ec;
  if (!overwrite && std::filesystem::exists(output, ec))
    throw InputError(option + " " + output.string() + " exists; give --overwrite to replace it");
}

std::filesystem::path partial_path(const std::filesystem::path& output) {
  auto p = output;
  p += ".partial-" + std::to_string(::getpid());
  return p;
}

void publish(const std::filesystem::path& partial, const std::filesystem::path& output) {
  if (std::rename(partial.c_str(), output.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(partial.c_str());
    throw WriteError(output.string() + ": cannot write: " + why);
  }
}

void write_text(const std::string& option, const std::filesystem::path& output, const std::string& text) {
  const auto partial = partial_path(output);
  std::FILE* f = std::fopen(partial.c_str(), "wb");
  if (!f) throw WriteError(option + " " + output.string() + ": cannot write: " + std::strerror(errno));
  const bool written =
      std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const int error = errno;
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) {
    std::remove(partial.c_str());
    throw WriteError(option + " " + output.string() + ": cannot write: " + std::strerror(written ? errno : error));
  }
  publish(partial, output);
}

}  // namespace granfd::cli
