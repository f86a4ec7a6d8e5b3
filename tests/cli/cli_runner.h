// Runs the `hotrack` tool as a user runs it: a process, its exit code, stdout and stderr.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "support/test_support.h"

namespace hotrack_test {

struct CliRun {
  int exit_code = -1;
  bool signalled = false;  ///< killed by a signal: a crash
  std::string out, err;
};

inline CliRun runCli(const std::string& args, const TempDir& scratch) {
  const std::string out = scratch.file("stdout.txt"), err = scratch.file("stderr.txt");
  const std::string command =
      std::string(HOTRACK_CLI_PATH) + " " + args + " > '" + out + "' 2> '" + err + "'";
  const int status = std::system(command.c_str());
  CliRun run;
  // std::system runs /bin/sh, which reports a child killed by signal N as exit code 128 + N.
  if (WIFEXITED(status)) {
    run.exit_code = WEXITSTATUS(status);
    run.signalled = run.exit_code > 128;
  } else {
    run.signalled = true;
  }
  run.out = readTextFile(out);
  run.err = readTextFile(err);
  return run;
}

}  // namespace hotrack_test
