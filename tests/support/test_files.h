// Files of the running test (running the `heli` executable: cli_runner.h).
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace heli {
namespace testing {

// A temporary file of the running test: CTest runs the tests of one binary in parallel
// processes, so every test gets its own names, and the process id keeps apart two builds'
// suites running at once on one machine (the same test in two checkouts).
inline std::string TempPath(const std::string& name) {
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string owner = test != nullptr ? std::string(test->test_suite_name()) + "." + test->name() + "_" : "";
  for (char& c : owner) {
    if (c == '/') c = '_';  // parameterised tests are named Suite/Test/param
  }
  return ::testing::TempDir() + "heli_" + std::to_string(getpid()) + "_" + owner + name;
}

namespace internal {

// Removes, when the test program ends, every file and directory that TempPath named for
// this process ("heli_<pid>_..."): a test's files outlive the test (a suite's tests may
// share a cached log), not its process.
class TempFileRemover : public ::testing::EmptyTestEventListener {
 public:
  void OnTestProgramEnd(const ::testing::UnitTest&) override {
    const std::string prefix = "heli_" + std::to_string(getpid()) + "_";
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(::testing::TempDir(), error)) {
      if (entry.path().filename().string().rfind(prefix, 0) == 0) std::filesystem::remove_all(entry.path(), error);
    }
  }
};

inline const bool kTempFileRemoverRegistered = [] {
  ::testing::UnitTest::GetInstance()->listeners().Append(new TempFileRemover);  // gtest owns it
  return true;
}();

}  // namespace internal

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

// A directory of the running test, created empty and removed with all it holds when the
// object goes (the test's end): the files a test writes live and die there.
class TestDirectory {
 public:
  explicit TestDirectory(const std::string& name = "dir") : path_(TempPath(name)) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TestDirectory() {
    std::error_code error;
    std::filesystem::remove_all(path_, error);
  }
  TestDirectory(const TestDirectory&) = delete;
  TestDirectory& operator=(const TestDirectory&) = delete;

  const std::string& path() const { return path_; }
  // The path of `file` in the directory.
  std::string operator/(const std::string& file) const { return path_ + "/" + file; }
  // Writes `text` to `file` in the directory; returns its path.
  std::string Write(const std::string& file, const std::string& text) const {
    const std::string path = *this / file;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

 private:
  std::string path_;
};

}  // namespace testing
}  // namespace heli
