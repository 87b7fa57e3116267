#pragma once
/// \file Shell.hpp
/// Runs a shell command for the end-to-end tests of the `dlmfd` executable, capturing its exit
/// code and its stdout and stderr together.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace dlm::test {

struct Result {
  int code = -1;
  std::string output;  // stdout and stderr
};

inline Result shell(const std::string& cmd_line) {
  Result r;
  const std::string cmd = cmd_line + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  while (p && fgets(buf, sizeof buf, p)) r.output += buf;
  const int status = p ? pclose(p) : -1;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace dlm::test
