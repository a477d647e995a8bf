#pragma once
// Runs the gmaponet executable and captures exit code, stdout and stderr.

#include <sys/wait.h>

#include <cstdlib>
#include <string>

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

}  // namespace gmaponet::test
