// libFuzzer target: the h5md reader on arbitrary bytes (scripts/fuzz h5md SECONDS).
#include "fuzz_trajectory.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return granfd::fuzz::read_trajectory(data, size, granfd::FileFormat::h5md, ".h5");
}
