// Fuzz target: excitation specifications, as `heli excitation` reads them
// (LoadExcitationFile, runtime/scenario/scenario.h): the input is the YAML (a scenario or a
// file holding only `excitation:`), then optionally a line "#@set" and one KEY=VALUE a line.
#include "fuzz/fuzz_input.h"
#include "runtime/scenario/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const heli::fuzz::SplitInput input = heli::fuzz::SplitAtLine(data, size, "#@set");
  const std::string path = heli::fuzz::WriteScratchFile("excitation.yaml", input.head);
  heli::fuzz::ExpectInputErrorAtMost("LoadExcitationFile", [&] { heli::LoadExcitationFile(path, input.lines); });
  return 0;
}
