#pragma once
// Runs the gmaponet executable and captures exit code, stdout and stderr.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

#include "tests/test_util.hpp"

namespace gmaponet::test {

struct RunResult {
  int code = -1;
  std::string out;
  std::string err;
};

inline RunResult runGmaponet(const std::string& args, const TempDir& tmp) {
  const std::string out = tmp.file(".stdout");
  const std::string err = tmp.file(".stderr");
  const std::string cmd = std::string(GMAPONET_EXE) + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readAll(out);
  r.err = readAll(err);
  return r;
}

/// A gmaponet process running in the background (stdout and stderr to files of `tmp`).
struct Background {
  pid_t pid = -1;
  std::string out;
  std::string err;
};

inline Background startGmaponet(const std::string& args, const TempDir& tmp) {
  Background b{-1, tmp.file(".stdout"), tmp.file(".stderr")};
  const std::string cmd = "exec " + std::string(GMAPONET_EXE) + " " + args + " >" + b.out + " 2>" + b.err;
  b.pid = fork();
  if (b.pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return b;
}

/// Waits until the process catches `signal` (Linux: SigCgt of /proc/PID/status), i.e. has installed
/// its handler. False when it ended or `timeout_s` passed first.
inline bool waitUntilCatching(const Background& b, int signal, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < until) {
    std::ifstream status("/proc/" + std::to_string(b.pid) + "/status");
    std::string line;
    while (std::getline(status, line)) {
      if (line.rfind("SigCgt:", 0) != 0) continue;
      const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
      if (mask & (1ULL << (signal - 1))) return true;
    }
    if (waitpid(b.pid, nullptr, WNOHANG) == b.pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

/// Waits for the process; the exit code, or -1 when a signal ended it.
inline RunResult finish(const Background& b) {
  int status = 0;
  waitpid(b.pid, &status, 0);
  RunResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readAll(b.out);
  r.err = readAll(b.err);
  return r;
}

}  // namespace gmaponet::test
