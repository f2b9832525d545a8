// Running the `heli` executable from a test: the one runner of the CLI tests.  The build
// names the executable (HELI_CLI_PATH, tests/CMakeLists.txt) for every test that runs it.
#pragma once

#ifndef HELI_CLI_PATH
#error "HELI_CLI_PATH must name the heli executable (tests/CMakeLists.txt)"
#endif

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "tests/support/test_files.h"

namespace heli {
namespace testing {

// Runs `heli <args>` (through the shell: quote what needs it) and returns its exit status,
// -1 if it did not exit (a signal); stderr and stdout go to *err, *out.
inline int RunHeli(const std::string& args, std::string* err = nullptr, std::string* out = nullptr) {
  const std::string err_path = TempPath("cli_stderr.txt"), out_path = TempPath("cli_stdout.txt");
  const std::string command = std::string(HELI_CLI_PATH) + " " + args + " > " + out_path + " 2> " + err_path;
  const int status = std::system(command.c_str());
  if (err) *err = ReadText(err_path);
  if (out) *out = ReadText(out_path);
  std::remove(err_path.c_str());
  std::remove(out_path.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Starts `heli <args>` as a child process with stdout to /dev/null and the default action
// for `signal_number` (whatever the test runner's), for a test that signals it; returns its
// process id (waitpid it).
inline pid_t StartHeli(const std::vector<std::string>& args, int signal_number) {
  const pid_t child = fork();
  if (child != 0) return child;
  std::signal(signal_number, SIG_DFL);
  if (std::freopen("/dev/null", "w", stdout) == nullptr) _exit(126);
  std::vector<char*> argv = {const_cast<char*>(HELI_CLI_PATH)};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  execv(HELI_CLI_PATH, argv.data());
  _exit(127);
}

}  // namespace testing
}  // namespace heli
