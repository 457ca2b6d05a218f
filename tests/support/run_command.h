#pragma once
// Runs a shell command for the CLI tests: exit code and combined stdout+stderr.

#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace pullbounds::test {

struct RunResult {
  int code;
  std::string out;
};

inline RunResult run_command(const std::string& cmd) {
  std::array<char, 4096> buf{};
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return {-1, "popen failed: " + cmd};
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

}  // namespace pullbounds::test
