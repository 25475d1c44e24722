// libFuzzer target: the lammps reader on arbitrary bytes (scripts/fuzz lammps SECONDS).
#include "fuzz_trajectory.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return granfd::fuzz::read_trajectory(data, size, granfd::FileFormat::lammps_dump, ".lammpstrj");
}
