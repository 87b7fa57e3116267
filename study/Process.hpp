#pragma once
/// \file Process.hpp
/// Child processes and stop signals, shared by `dlmfd study` (the ladder's child runs, the plot
/// script), `dlmfd run` (SIGINT/SIGTERM stop) and bench_stability (child runs with a timeout).
/// POSIX only (fork, exec, wait4, sigaction).
///
/// A child is started by spawn() (fork, then only async-signal-safe calls until exec) with its
/// stdout and stderr redirected to files opened before the fork (an error there is reported in
/// the parent), then reaped by wait_child() (blocking, or polled against a timeout after which
/// the child, or its process group, gets SIGKILL) or by wait_any_child() (any child, returns
/// on a signal so the caller can react). Both measure the child's wall time (steady clock,
/// spawn to reap) and peak resident memory (wait4 rusage ru_maxrss).

#include <sys/types.h>

#include <chrono>
#include <csignal>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dlm::study {

/// What to start.
struct ChildSpec {
  std::vector<std::string> argv;  ///< argv[0] first (the name the child sees)
  std::string program;            ///< file to execute; empty: argv[0]
  bool search_path = false;       ///< look `program` up on the PATH (execvpe)
  /// The child's environment as NAME=value entries; empty: this process's environment.
  std::vector<std::string> environment;
  std::string stdout_file;  ///< truncated; empty: inherit
  std::string stderr_file;  ///< truncated; equal to stdout_file: one file for both; empty: inherit
  bool own_process_group = false;  ///< setpgid: a timeout kill reaches the child's children
};

struct Child {
  pid_t pid = -1;
  std::chrono::steady_clock::time_point start;
  bool own_process_group = false;
};

/// How a child ended.
struct ChildExit {
  int exit_code = -1;      ///< exit status, -1 if it did not exit normally
  int signal = 0;          ///< terminating signal, 0 if none
  bool timed_out = false;  ///< killed by wait_child after its timeout
  double wall_seconds = 0.0;
  double peak_rss_mb = std::numeric_limits<double>::quiet_NaN();  ///< MiB (Linux: KiB / 1024)
  /// The exit code, or 128 + signal as a shell reports it, -1 otherwise.
  int code() const { return exit_code >= 0 ? exit_code : signal > 0 ? 128 + signal : -1; }
};

/// Starts the child. Throws std::runtime_error naming the file or the call that failed (an
/// output file that cannot be written, fork). A program that cannot be executed makes the child
/// exit with code 127.
Child spawn(const ChildSpec& spec);

/// Waits for `child` (retrying when a signal interrupts the wait). With a finite timeout the
/// child is polled every 20 ms and killed with SIGKILL (its process group if it has one) once
/// `timeout_seconds` have passed since spawn.
ChildExit wait_child(const Child& child,
                     double timeout_seconds = std::numeric_limits<double>::infinity());

/// Waits for any child of this process. Returns its pid and raw wait status with its rusage,
/// or nullopt when a signal interrupted the wait (a StopSignals without restart lets the
/// caller see it). Throws std::runtime_error on other errors (e.g. no child left).
struct Reaped {
  pid_t pid = -1;
  int status = 0;
  long max_rss_kib = 0;
};
std::optional<Reaped> wait_any_child();
/// The ChildExit of a child reaped by wait_any_child (wall time from child.start to now).
ChildExit exit_of(const Child& child, const Reaped& reaped);

/// This process's environment with `set` (NAME, value) replacing or adding entries, and
/// `defaults` added only where the name is not set at all.
std::vector<std::string> environment_with(
    const std::vector<std::pair<std::string, std::string>>& set,
    const std::vector<std::pair<std::string, std::string>>& defaults = {});

/// Number of CPUs this process may run on (sched_getaffinity; at least 1).
int available_cpus();

/// Catches SIGINT and SIGTERM while it lives, recording the last one (signal()), and restores
/// the previous handlers when destroyed. One at a time per process.
///  - Restart::syscalls: interrupted system calls resume (SA_RESTART), so a run's file I/O
///    never sees EINTR; the loop polls signal() (`dlmfd run`).
///  - Restart::none: blocking calls such as wait_any_child() return early, so a waiting parent
///    can forward the stop to its children at once (`dlmfd study`).
class StopSignals {
 public:
  enum class Restart { syscalls, none };
  explicit StopSignals(Restart restart);
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  /// The last signal caught, 0 if none.
  int signal() const;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace dlm::study
