#include "parallel_runs.hpp"

#include <sched.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <map>
#include <vector>

#include "granfd/core/error.hpp"

namespace granfd::cli {

std::size_t available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<std::size_t>(n) : 1;
}

namespace {

double seconds(const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); }

// The child's report through its pipe: one letter (O ok, I input, F format, S state), then text.
void write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

std::string read_all(int fd) {
  std::string out;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    out.append(buffer, static_cast<std::size_t>(n));
  }
  return out;
}

[[noreturn]] void child(const Scene& scene, const RealizationRun& run,
                        const std::function<std::string(const RunSummary&)>& describe, int fd) {
  char kind = 'O';
  std::string text;
  try {
    text = describe(run_realization(scene, run.realization, run.output));
  } catch (const InputError& e) {
    kind = 'I', text = e.what();
  } catch (const FormatError& e) {
    kind = 'F', text = e.what();
  } catch (const std::exception& e) {
    kind = 'S', text = e.what();
  }
  write_all(fd, std::string(1, kind) + text);
  ::close(fd);
  std::fflush(nullptr);
  _exit(kind == 'O' ? 0 : 1);  // no atexit handlers: they belong to the parent
}

// SIGINT or SIGTERM to the parent while realizations run in children: noted, so that the parent
// stops them, says what finished, and then dies of the same signal.
volatile std::sig_atomic_t interrupted = 0;
extern "C" void note_interruption(int signal) { interrupted = signal; }

// While alive, the handlers for SIGINT and SIGTERM (without SA_RESTART: waiting is interrupted).
class InterruptionWatch {
 public:
  InterruptionWatch() {
    interrupted = 0;
    struct sigaction a {};
    a.sa_handler = note_interruption;
    sigemptyset(&a.sa_mask);
    ::sigaction(SIGINT, &a, &m_int);
    ::sigaction(SIGTERM, &a, &m_term);
  }
  ~InterruptionWatch() {
    ::sigaction(SIGINT, &m_int, nullptr);
    ::sigaction(SIGTERM, &m_term, nullptr);
  }
  InterruptionWatch(const InterruptionWatch&) = delete;
  InterruptionWatch& operator=(const InterruptionWatch&) = delete;

 private:
  struct sigaction m_int {
  }, m_term{};
};

[[noreturn]] void rethrow(char kind, const std::string& text) {
  if (kind == 'I') throw InputError(text);
  if (kind == 'F') throw FormatError(text);
  throw StateError(text);
}

}  // namespace

void run_realizations(const Scene& scene, const std::vector<RealizationRun>& runs, std::size_t jobs,
                      const std::function<std::string(const RunSummary&)>& describe,
                      const std::function<void(const FinishedRun&)>& finished,
                      const std::function<Progress(std::size_t)>& progress) {
  if (jobs <= 1 || runs.size() <= 1) {
    for (const auto& run : runs) {
      rusage before{}, after{};
      getrusage(RUSAGE_SELF, &before);
      const auto summary =
          run_realization(scene, run.realization, run.output, progress ? progress(run.realization) : Progress{});
      getrusage(RUSAGE_SELF, &after);
      const double cpu = seconds(after.ru_utime) - seconds(before.ru_utime) + seconds(after.ru_stime) -
                         seconds(before.ru_stime);
      finished({run.realization, run.output, describe(summary), cpu});
    }
    return;
  }
  struct Running {
    std::size_t index;
    int fd;
  };
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  char failure_kind = 0;
  std::string failure;
  std::vector<std::size_t> done;  // realizations finished
  auto stop_all = [&] {
    for (const auto& [pid, r] : running) ::kill(pid, SIGTERM);
  };
  const InterruptionWatch watch;
  const pid_t parent = ::getpid();
  while (next < runs.size() || !running.empty()) {
    if (interrupted != 0 && failure_kind == 0) {
      failure_kind = 'X';
      stop_all();
    }
    while (failure_kind == 0 && next < runs.size() && running.size() < jobs) {
      int fds[2];
      if (::pipe(fds) != 0) throw StateError(std::string("cannot create a pipe: ") + std::strerror(errno));
      std::fflush(nullptr);
      const pid_t pid = ::fork();
      if (pid < 0) {
        ::close(fds[0]), ::close(fds[1]);
        stop_all();
        throw StateError(std::string("cannot start a process for realization ") +
                         std::to_string(runs[next].realization) + ": " + std::strerror(errno));
      }
      if (pid == 0) {
        // A child ends with its parent, however the parent ends (SIGKILL included).
        ::signal(SIGINT, SIG_DFL), ::signal(SIGTERM, SIG_DFL);  // not the parent's handlers
        ::prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (::getppid() != parent) _exit(1);
        ::close(fds[0]);
        for (const auto& [other, r] : running) ::close(r.fd);
        child(scene, runs[next], describe, fds[1]);
      }
      ::close(fds[1]);
      running[pid] = {next, fds[0]};
      ++next;
    }
    if (running.empty()) break;
    int status = 0;
    rusage usage{};
    const pid_t pid = ::wait4(-1, &status, 0, &usage);
    if (pid < 0) {
      if (errno == EINTR) continue;  // a signal: the loop's head stops the others
      throw StateError(std::string("waiting for the runs: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Running r = it->second;
    running.erase(it);
    // The report is small (a summary, or one error line): it waits whole in the pipe's buffer.
    const std::string report = read_all(r.fd);
    ::close(r.fd);
    const RealizationRun& run = runs[r.index];
    if (failure_kind != 0) continue;  // stopping: the others' reports do not matter
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && !report.empty() && report[0] == 'O') {
      done.push_back(run.realization);
      finished({run.realization, run.output, report.substr(1), seconds(usage.ru_utime) + seconds(usage.ru_stime)});
      continue;
    }
    if (!report.empty() && report[0] != 'O') {
      failure_kind = report[0], failure = report.substr(1);
    } else {
      failure_kind = 'S';
      failure = "realization " + std::to_string(run.realization) + " (" + run.output.string() + "): the process " +
                (WIFSIGNALED(status) ? "was killed by signal " + std::to_string(WTERMSIG(status))
                                     : "exited with status " + std::to_string(WEXITSTATUS(status)));
    }
    stop_all();
  }
  if (failure_kind == 'X') {
    // Every child is gone: say what finished, then die of the signal, as the shell expects.
    std::string finished_list, stopped_list;
    for (std::size_t k = 0; k < next; ++k) {
      const bool ok = std::find(done.begin(), done.end(), runs[k].realization) != done.end();
      std::string& list = ok ? finished_list : stopped_list;
      list += (list.empty() ? "" : ", ") + std::to_string(runs[k].realization);
    }
    const int signal = interrupted;
    std::fprintf(stderr,
                 "granfd: interrupted by signal %d: realizations finished: %s; stopped (their files kept, marked "
                 "incomplete): %s; not started: %zu\n",
                 signal, finished_list.empty() ? "none" : finished_list.c_str(),
                 stopped_list.empty() ? "none" : stopped_list.c_str(), runs.size() - next);
    std::fflush(stderr);
    ::signal(signal, SIG_DFL);
    ::raise(signal);
    _exit(128 + signal);
  }
  if (failure_kind != 0) rethrow(failure_kind, failure);
}

}  // namespace granfd::cli
