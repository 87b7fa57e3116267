#include "study/Process.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace dlm::study {

namespace {

using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void record_stop_signal(int sig) {
  g_stop_signal = sig;
}

std::vector<char*> c_strings(std::vector<std::string>& v) {
  std::vector<char*> out;
  for (auto& s : v) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

int open_output(const std::string& path) {
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  return fd;
}

ChildExit exit_from(int status, double wall, long max_rss_kib) {
  ChildExit e;
  if (WIFEXITED(status)) e.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
  e.wall_seconds = wall;
  e.peak_rss_mb = static_cast<double>(max_rss_kib) / 1024.0;  // Linux: ru_maxrss in KiB
  return e;
}

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

}  // namespace

Child spawn(const ChildSpec& spec) {
  if (spec.argv.empty()) throw std::invalid_argument("spawn: empty argv");
  std::vector<std::string> args = spec.argv;
  std::vector<std::string> env = spec.environment;
  std::vector<char*> argv = c_strings(args);
  std::vector<char*> envp = c_strings(env);
  char** child_env = env.empty() ? environ : envp.data();
  const std::string program = spec.program.empty() ? spec.argv[0] : spec.program;
  int out = -1, err = -1;
  try {
    if (!spec.stdout_file.empty()) out = open_output(spec.stdout_file);
    if (!spec.stderr_file.empty())
      err = spec.stderr_file == spec.stdout_file ? out : open_output(spec.stderr_file);
  } catch (...) {
    if (out >= 0) close(out);
    throw;
  }
  Child child;
  child.own_process_group = spec.own_process_group;
  child.start = Clock::now();
  child.pid = fork();
  if (child.pid < 0) {
    const int e = errno;
    if (out >= 0) close(out);
    if (err >= 0 && err != out) close(err);
    throw std::runtime_error(std::string("fork failed: ") + std::strerror(e));
  }
  if (child.pid == 0) {  // child: only async-signal-safe calls until exec
    if (spec.own_process_group) setpgid(0, 0);
    if (out >= 0) dup2(out, 1);
    if (err >= 0) dup2(err, 2);
    if (spec.search_path)
      execvpe(program.c_str(), argv.data(), child_env);
    else
      execve(program.c_str(), argv.data(), child_env);
    _exit(127);
  }
  if (spec.own_process_group) setpgid(child.pid, child.pid);  // either side may win the race
  if (out >= 0) close(out);
  if (err >= 0 && err != out) close(err);
  return child;
}

ChildExit wait_child(const Child& child, double timeout_seconds) {
  int status = 0;
  struct rusage ru {};
  bool timed_out = false;
  if (timeout_seconds == std::numeric_limits<double>::infinity()) {
    while (wait4(child.pid, &status, 0, &ru) < 0) {
      if (errno != EINTR) throw std::runtime_error(std::string("wait4: ") + std::strerror(errno));
    }
  } else {
    for (;;) {
      const pid_t w = wait4(child.pid, &status, WNOHANG, &ru);
      if (w == child.pid) break;
      if (w < 0 && errno != EINTR)
        throw std::runtime_error(std::string("wait4: ") + std::strerror(errno));
      if (seconds_since(child.start) > timeout_seconds) {
        kill(child.own_process_group ? -child.pid : child.pid, SIGKILL);
        while (wait4(child.pid, &status, 0, &ru) < 0 && errno == EINTR) {
        }
        timed_out = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  ChildExit e = exit_from(status, seconds_since(child.start), ru.ru_maxrss);
  e.timed_out = timed_out;
  return e;
}

std::optional<Reaped> wait_any_child() {
  Reaped r;
  struct rusage ru {};
  r.pid = wait4(-1, &r.status, 0, &ru);
  if (r.pid < 0) {
    if (errno == EINTR) return std::nullopt;
    throw std::runtime_error(std::string("wait4 failed: ") + std::strerror(errno));
  }
  r.max_rss_kib = ru.ru_maxrss;
  return r;
}

ChildExit exit_of(const Child& child, const Reaped& reaped) {
  return exit_from(reaped.status, seconds_since(child.start), reaped.max_rss_kib);
}

std::vector<std::string> environment_with(
    const std::vector<std::pair<std::string, std::string>>& set,
    const std::vector<std::pair<std::string, std::string>>& defaults) {
  auto name_of = [](const std::string& entry) { return entry.substr(0, entry.find('=')); };
  auto listed = [](const std::vector<std::pair<std::string, std::string>>& v,
                   const std::string& name) {
    return std::any_of(v.begin(), v.end(), [&](const auto& p) { return p.first == name; });
  };
  std::vector<std::string> env;
  std::vector<std::string> present;
  for (char** e = environ; e && *e; ++e) {
    const std::string s = *e;
    const std::string name = name_of(s);
    present.push_back(name);
    if (!listed(set, name)) env.push_back(s);
  }
  for (const auto& [name, value] : set) env.push_back(name + "=" + value);
  for (const auto& [name, value] : defaults)
    if (!listed(set, name) && std::find(present.begin(), present.end(), name) == present.end())
      env.push_back(name + "=" + value);
  return env;
}

int available_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
}

StopSignals::StopSignals(Restart restart) {
  g_stop_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = record_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = restart == Restart::syscalls ? SA_RESTART : 0;
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

int StopSignals::signal() const {
  return g_stop_signal;
}

}  // namespace dlm::study
