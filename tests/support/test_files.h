// Files of the running test, and running the `heli` executable.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace heli {
namespace testing {

// A temporary file of the running test: CTest runs the tests of one binary in parallel
// processes, so every test gets its own names.
inline std::string TempPath(const std::string& name) {
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string owner = test != nullptr ? std::string(test->test_suite_name()) + "." + test->name() + "_" : "";
  for (char& c : owner) {
    if (c == '/') c = '_';  // parameterised tests are named Suite/Test/param
  }
  return ::testing::TempDir() + "heli_" + owner + name;
}

inline std::string WriteText(const std::string& name, const std::string& text) {
  const std::string path = TempPath(name);
  std::ofstream(path) << text;
  return path;
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline bool FileExists(const std::string& path) { return std::ifstream(path).good(); }

#ifdef HELI_CLI_PATH
// Runs `heli <args>` and returns its exit status; stderr and stdout go to *err, *out.
inline int RunHeli(const std::string& args, std::string* err = nullptr, std::string* out = nullptr) {
  const std::string err_path = TempPath("cli_stderr.txt"), out_path = TempPath("cli_stdout.txt");
  const std::string command = std::string(HELI_CLI_PATH) + " " + args + " > " + out_path + " 2> " + err_path;
  const int status = std::system(command.c_str());
  if (err) *err = ReadText(err_path);
  if (out) *out = ReadText(out_path);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
#endif

}  // namespace testing
}  // namespace heli
