#pragma once
// The body shared by the trajectory fuzz targets: the input bytes as a file, opened as `format`,
// every frame read (bounded), a granfd::Error being the expected answer to bad bytes.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "granfd/core/error.hpp"
#include "granfd/formats/trajectory.hpp"
#include "granfd/formats/unwrap.hpp"

namespace granfd::fuzz {

inline int read_trajectory(const std::uint8_t* data, std::size_t size, FileFormat format, const char* extension) {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("granfd-fuzz-" + std::to_string(::getpid()) + extension);
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    return 0;
  }
  try {
    ReaderOptions options;
    options.format = format;
    options.dt = 0.001;  // text formats have no time
    auto reader = open_trajectory(path, options);
    const auto& info = reader->info();
    (void)incompleteness(info);
    // Whole file only when small: a fuzzer's memory limit is not what this target tests.
    if (info.n_particles * static_cast<std::size_t>(info.dimension) * info.n_frames > (std::size_t{1} << 24U)) return 0;
    Unwrapper unwrapper(info, UnwrapMode::automatic);
    FieldSet fields = info.fields;
    if (info.n_frames > 0) {
      const FrameBlock block = reader->read(0, info.n_frames, fields);
      if (info.fields.contains(Field::position))
        (void)unwrapper.unwrap(reader->read(0, info.n_frames, unwrapper.required_fields()));
      (void)block;
    }
  } catch (const Error&) {
  }
  return 0;
}

}  // namespace granfd::fuzz
