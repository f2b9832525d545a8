// What every fuzz target of the input readers shares (fuzz/README.md): the readers take
// paths, so the fuzz input is written to a file in a directory of this process, and the
// project's InputError is the expected way to refuse it.  Anything else (another
// exception, a crash, a sanitizer report, a leak, a timeout) is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace heli {
namespace fuzz {

// This process's scratch directory ($TMPDIR or /dev/shm, "heli_fuzz_<pid>"), created on
// first use and removed at exit.
const std::string& ScratchDirectory();

// Writes `size` bytes to `name` in the scratch directory (replacing it); returns its path.
std::string WriteScratchFile(const std::string& name, const uint8_t* data, size_t size);
std::string WriteScratchFile(const std::string& name, std::string_view text);

// Runs `load`: returns normally when it returns or throws heli::InputError; any other
// exception is reported with its message and aborts (a finding for libFuzzer).  With
// HELI_FUZZ_VERBOSE set, the InputError's message is printed (to see which seeds load).
void ExpectInputErrorAtMost(const char* what, const std::function<void()>& load);

// The input split at the first line that is exactly `separator`: the text before it, and
// the lines after it (without their line ends).
struct SplitInput {
  std::string head;
  std::vector<std::string> lines;
};
SplitInput SplitAtLine(const uint8_t* data, size_t size, std::string_view separator);

// A file of the source tree (HELI_SOURCE_DIR), e.g. "identification/mappings/px4_sample.yaml".
std::string SourceFile(const std::string& relative_path);

}  // namespace fuzz
}  // namespace heli

// libFuzzer's entry point, defined by each target.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
