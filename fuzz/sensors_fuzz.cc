// Fuzz target: sensor presets (LoadSensorOptionsFile, runtime/scenario/sensor_files.h).
#include "fuzz/fuzz_input.h"
#include "runtime/scenario/sensor_files.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = heli::fuzz::WriteScratchFile("sensors.yaml", data, size);
  heli::fuzz::ExpectInputErrorAtMost("LoadSensorOptionsFile", [&] { heli::LoadSensorOptionsFile(path); });
  return 0;
}
