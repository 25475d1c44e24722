#pragma once
// The memory a command may allocate for what a file or a scene claims: checked before the
// allocation, so that a header that lies is refused in one line naming the dataset and the size,
// not met by "out of memory". Half the machine's physical memory unless set (`granfd
// --max-memory 4G …`, or the environment's GRANFD_MAX_MEMORY, bytes with an optional K, M, G or T).
#include <cstdint>
#include <string>

namespace granfd {

/// The budget in bytes.
[[nodiscard]] std::uint64_t memory_budget();
/// Sets it from text ("4G", "512M", "1000000"); InputError naming `option` when it is not one.
void set_memory_budget(const std::string& text, const std::string& option);
/// "4.3 GB": a byte count for messages.
[[nodiscard]] std::string byte_text(double bytes);

}  // namespace granfd
