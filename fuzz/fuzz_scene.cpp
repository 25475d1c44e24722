// libFuzzer target: the scene parser on arbitrary text (scripts/fuzz scene SECONDS).
#include <cstdint>
#include <string>

#include "granfd/core/error.hpp"
#include "granfd/simulate/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const granfd::Scene scene =
        granfd::parse_scene(std::string(reinterpret_cast<const char*>(data), size), "fuzz.toml");
    (void)scene.n_particles();
    (void)scene.packing_fraction();
  } catch (const granfd::Error&) {
  }
  return 0;
}
