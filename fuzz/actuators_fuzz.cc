// Fuzz target: actuator presets (LoadActuatorFile, runtime/simulation/actuators.h).
#include "fuzz/fuzz_input.h"
#include "runtime/simulation/actuators.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // A path with a slash: a bare name would be looked up among the shipped presets.
  const std::string path = heli::fuzz::WriteScratchFile("actuators.yaml", data, size);
  heli::fuzz::ExpectInputErrorAtMost("LoadActuatorFile", [&] { heli::LoadActuatorFile(path); });
  return 0;
}
