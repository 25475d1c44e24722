#pragma once
// A stable 64-bit digest of bytes (FNV-1a), as 16 hex digits: the same input gives the same
// digest on every machine and in every version, which std::hash and boost::hash do not promise.
// It identifies runs and detects copies; it is not cryptographic.
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace granfd {

class Digest {
 public:
  Digest& add(std::string_view bytes) {
    for (unsigned char c : bytes) m_state = (m_state ^ c) * 0x100000001b3ULL;
    return *this;
  }
  Digest& add(const void* data, std::size_t size) {
    return add(std::string_view(static_cast<const char*>(data), size));
  }
  [[nodiscard]] std::string hex() const {
    char out[17];
    std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(m_state));
    return out;
  }

 private:
  std::uint64_t m_state = 0xcbf29ce484222325ULL;
};

/// The run id of a simulated realization: a digest of the scene's digest, the seed and the
/// realization index. Not random, so a rerun of the same scene and seed has the same id (and
/// the same bytes), and two files with one id are one run.
[[nodiscard]] inline std::string run_id(const std::string& scene_digest, std::uint64_t seed,
                                        std::uint64_t realization) {
  return Digest().add(scene_digest + ":" + std::to_string(seed) + ":" + std::to_string(realization)).hex();
}

}  // namespace granfd
