#include "output_files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "granfd/core/error.hpp"

namespace granfd::cli {

void refuse_input_as_output(const std::string& option, const std::filesystem::path& output,
                            const std::vector<std::filesystem::path>& inputs) {
  std::error_code ec;
  for (const auto& in : inputs)
    if (std::filesystem::equivalent(output, in, ec))
      throw InputError(option + " " + output.string() + " is one of the inputs (" + in.string() +
                       "); it would be overwritten");
}

OutputLock::OutputLock(const std::string& option, const std::filesystem::path& output) {
  m_path = output;
  m_path += ".lock";
  // Retried when the lock file was removed between our open and our flock (its holder finished):
  // a lock on an unlinked file would exclude no one.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(m_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) return;  // no folder, or not writable: creating the output fails next, with its reason
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int why = errno;
      char pid[32] = {};
      const ssize_t n = ::pread(fd, pid, sizeof pid - 1, 0);
      ::close(fd);
      if (why == EWOULDBLOCK) {
        std::string holder = n > 0 ? std::string(pid, static_cast<std::size_t>(n)) : "";
        while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
        throw InputError(option + " " + output.string() + ": another granfd process" +
                         (holder.empty() ? "" : " (pid " + holder + ")") +
                         " is writing it; wait for it to finish or choose another name");
      }
      throw WriteError(option + " " + output.string() + ": cannot lock " + m_path.string() + ": " + std::strerror(why));
    }
    struct stat held{}, named{};
    if (::fstat(fd, &held) == 0 && ::stat(m_path.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
        held.st_dev == named.st_dev) {
      const std::string me = std::to_string(::getpid()) + "\n";
      if (::ftruncate(fd, 0) == 0) (void)!::pwrite(fd, me.data(), me.size(), 0);
      m_fd = fd;
      return;
    }
    ::close(fd);
  }
  throw WriteError(option + " " + output.string() + ": cannot hold its lock " + m_path.string());
}

OutputLock::~OutputLock() {
  if (m_fd < 0) return;
  ::unlink(m_path.c_str());  // while held: a newcomer that opened it re-checks the name and retries
  ::close(m_fd);
}

OutputLock::OutputLock(OutputLock&& other) noexcept : m_fd(other.m_fd), m_path(std::move(other.m_path)) {
  other.m_fd = -1;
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
