// Fuzz target: frequency-response files, as `heli freq-fit` reads them
// (identification/frequency_domain/frequency_response.h, through runtime/io/json_input.h).
#include "fuzz/fuzz_input.h"
#include "identification/frequency_domain/frequency_response.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = heli::fuzz::WriteScratchFile("responses.json", data, size);
  heli::fuzz::ExpectInputErrorAtMost("ReadFrequencyResponseSet", [&] { heli::ident::ReadFrequencyResponseSet(path); });
  return 0;
}
