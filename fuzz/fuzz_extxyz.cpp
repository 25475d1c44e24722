// libFuzzer target: the extxyz reader on arbitrary bytes (scripts/fuzz extxyz SECONDS).
#include "fuzz_trajectory.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return granfd::fuzz::read_trajectory(data, size, granfd::FileFormat::extxyz, ".extxyz");
}
