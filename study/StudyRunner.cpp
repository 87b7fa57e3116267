#include "study/StudyRunner.hpp"

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "io/JsonReader.hpp"
#include "io/RunRecord.hpp"
#include "study/Process.hpp"

namespace dlm::study {

using io::Json;
using io::utc_now;
using io::write_file_atomically;

namespace {

namespace fs = std::filesystem;
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string fmt(double x, const char* f = "%.3g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

}  // namespace

StudyRunner::StudyRunner(const StudyConfig& study, std::string dir, int jobs, bool force,
                         bool quiet)
    : study_(study), dir_(std::move(dir)), jobs_(std::max(1, jobs)), force_(force), quiet_(quiet) {}

std::string StudyRunner::run_dir(std::size_t i) const {
  return (fs::path(dir_) / "runs" / study_.runs.at(i).id).string();
}

bool StudyRunner::reusable(std::size_t i, RunOutcome& o) const {
  const fs::path d = run_dir(i);
  std::error_code ec;
  if (force_ || !fs::exists(d / "run.json", ec)) return false;
  const Json record = Json::parse(slurp(d / "run.json"), nullptr, false);
  if (record.is_discarded() || record.value("status", "") != "done" || !record.contains("scene"))
    return false;
  if (record["scene"] != Json::parse(study_.runs[i].resolved_json)) return false;
  o.status = "done";
  o.exit_code = 0;
  o.reused = true;
  o.steps = record.value("steps", 0LL);
  o.t_end = record.value("t_end", o.t_end);
  o.wall_seconds = record.value("wall_seconds", o.wall_seconds);
  const Json side = Json::parse(slurp(d / "study_run.json"), nullptr, false);
  if (!side.is_discarded() && side.is_object()) {  // measured by the study that ran it
    o.wall_seconds = side.value("wall_seconds", o.wall_seconds);
    o.peak_rss_mb = side.value("peak_rss_mb", o.peak_rss_mb);
  }
  o.message = "reused (same resolved scene, made by " +
              record.value("dlmfd_version", std::string("?")) + ")";
  return true;
}

void StudyRunner::finish(std::size_t i, const ChildExit& exit, RunOutcome& o) const {
  o.exit_code = exit.code();
  o.wall_seconds = exit.wall_seconds;
  o.peak_rss_mb = exit.peak_rss_mb;
  const fs::path d = run_dir(i);
  const Json record = Json::parse(slurp(d / "run.json"), nullptr, false);
  if (!record.is_discarded() && record.is_object()) {
    o.status = record.value("status", std::string("error"));
    o.steps = record.value("steps", 0LL);
    o.t_end = record.value("t_end", o.t_end);
    o.message = record.value("message", std::string());
  } else {
    o.status = "error";
  }
  if (o.exit_code != 0 && o.status == "done") o.status = "error";
  if (o.exit_code != 0 && o.message.empty()) {
    // the last line of the child's log says why (bad input, exec failure, crash)
    std::ifstream log(fs::path(dir_) / "runs" / (study_.runs[i].id + ".log"));
    std::string line, last;
    while (std::getline(log, line))
      if (!line.empty()) last = line;
    o.message = last.empty() ? "exit code " + std::to_string(o.exit_code) : last;
  }
  Json side = Json::object();
  side["exit_code"] = o.exit_code;
  side["wall_seconds"] = o.wall_seconds;
  side["peak_rss_mb"] = o.peak_rss_mb;
  side["finished"] = utc_now();
  std::error_code ec;
  if (fs::is_directory(d, ec))
    write_file_atomically((d / "study_run.json").string(), side.dump(2) + "\n");
}

std::vector<RunOutcome> StudyRunner::run() {
  const std::size_t n = study_.runs.size();
  std::vector<RunOutcome> out(n);
  fs::create_directories(fs::path(dir_) / "runs");
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < n; ++i) {
    if (reusable(i, out[i])) {
      if (!quiet_) std::cerr << "study: " << study_.runs[i].id << ": " << out[i].message << "\n";
    } else {
      todo.push_back(i);
    }
  }
  if (!quiet_)
    std::cerr << "study " << study_.name << ": " << n << " runs, " << todo.size() << " to run, "
              << jobs_ << " at a time, " << study_.threads << " thread(s) each; output in " << dir_
              << "\n";

  // OMP_WAIT_POLICY=passive unless the user set it: spinning OpenMP waits slow a shared
  // machine several times over.
  const std::vector<std::string> env = environment_with(
      {{"OMP_NUM_THREADS", std::to_string(study_.threads)}}, {{"OMP_WAIT_POLICY", "passive"}});
  std::map<pid_t, std::pair<std::size_t, Child>> running;  // pid -> run index, child
  StopSignals signals(StopSignals::Restart::none);         // wait_any_child returns on a signal
  std::size_t next = 0, done = 0;
  bool forwarded = false;
  while (next < todo.size() || !running.empty()) {
    while (signals.signal() == 0 && next < todo.size() &&
           static_cast<int>(running.size()) < jobs_) {
      const std::size_t i = todo[next++];
      const auto& r = study_.runs[i];
      ChildSpec spec;
      spec.argv = {"dlmfd", "run", study_.scene_file, "--quiet", "--force", "--out", run_dir(i)};
      for (const auto& o : r.overrides) {
        spec.argv.emplace_back("--set");
        spec.argv.push_back(o);
      }
      spec.program = "/proc/self/exe";
      spec.environment = env;
      spec.stdout_file = spec.stderr_file = (fs::path(dir_) / "runs" / (r.id + ".log")).string();
      const Child child = spawn(spec);
      running[child.pid] = {i, child};
      if (!quiet_) std::cerr << "study: started " << r.id << "\n";
    }
    if (running.empty()) break;
    if (signals.signal() != 0 && !forwarded) {  // ask the running children to stop cleanly
      for (const auto& [pid, info] : running) kill(pid, SIGTERM);
      forwarded = true;
    }
    const std::optional<Reaped> reaped = wait_any_child();
    if (!reaped) continue;  // a signal: forward it above
    const auto it = running.find(reaped->pid);
    if (it == running.end()) continue;
    const std::size_t i = it->second.first;
    const ChildExit exit = exit_of(it->second.second, *reaped);
    running.erase(it);
    finish(i, exit, out[i]);
    ++done;
    if (!quiet_) {
      const auto& o = out[i];
      std::cerr << "study: [" << done << "/" << todo.size() << "] " << study_.runs[i].id << " "
                << o.status << " (exit " << o.exit_code << "), " << fmt(o.wall_seconds) << " s, "
                << o.steps << " steps, " << fmt(o.peak_rss_mb) << " MB"
                << (o.message.empty() ? "" : ": " + o.message) << "\n";
    }
  }
  if (signals.signal() != 0) {
    interrupted_ = true;
    for (std::size_t k = next; k < todo.size(); ++k)
      out[todo[k]].message = "not started: the study was stopped by a signal";
  }
  return out;
}

}  // namespace dlm::study
