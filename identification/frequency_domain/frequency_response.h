// Frequency responses of logged flights, the data that `heli freq-response` writes and that
// the frequency-domain fit reads: for one input/output pair, the complex response
// H(jw) = output / input in SI units per input unit at a list of frequencies, with the
// coherence that says how much of the output the input explains there, and the normalised
// random error of the estimate.
//
// JSON (one file, `heli freq-response --json FILE`; format "heli-frequency-responses-1"):
//
//   {"format": "heli-frequency-responses-1", "log": "...", "mapping": "...",
//    "sample_rate_hz": 100, "conditioning": "siso" | "miso",
//    "inputs": ["delta_lat", ...], "outputs": ["roll_rate", ...],
//    "pairs": [{"input": "delta_lat", "output": "roll_rate",
//               "input_unit": "1", "output_unit": "rad/s",
//               "frequency_rad_s": [...], "magnitude_db": [...], "phase_deg": [...],
//               "coherence": [...], "random_error": [...]}, ...]}
//
// magnitude_db = 20 log10 |H|, phase_deg = arg H in degrees, unwrapped along frequency
// (continuous, starting in (-180, 180]); coherence in [0, 1] (ordinary for "siso",
// partial for "miso": the coherence of the output with this input once the other inputs'
// contributions are removed); random_error the normalised random error of |H|,
// sqrt(1 - coherence) / (sqrt(coherence) sqrt(2 n_d)) for n_d averaged segments.
//
// Reading (ReadFrequencyResponseSet) is strict: a key or an input/output pair given twice,
// a frequency above the Nyquist frequency pi * sample_rate_hz, |magnitude_db| > 400 or
// |phase_deg| > 1e6 are InputErrors naming the file and the key; a unit other than SI of
// the signal's quantity ("deg/s" for roll_rate) is converted to SI on reading, one of
// another quantity refused.
#pragma once

#include <complex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace heli {
namespace ident {

struct FrequencyResponse {
  std::string input, output;            // signal names (signals.h)
  std::string input_unit, output_unit;  // SI units of the signals ("1" for normalised inputs)
  std::vector<double> frequency_rad_s;  // strictly increasing, > 0
  std::vector<std::complex<double>> response;
  std::vector<double> coherence;     // [0, 1]
  std::vector<double> random_error;  // normalised random error of |H|, >= 0

  std::vector<double> MagnitudeDb() const;
  std::vector<double> PhaseDeg() const;  // unwrapped along frequency
};

enum class Conditioning { kSiso, kMiso };

struct FrequencyResponseSet {
  std::string log_path, mapping_path;
  double sample_rate_hz = 0.0;
  Conditioning conditioning = Conditioning::kSiso;
  std::vector<std::string> inputs, outputs;
  std::vector<FrequencyResponse> pairs;

  // The pair `input` -> `output`, or nullptr.
  const FrequencyResponse* Find(const std::string& input, const std::string& output) const;
};

// Phase in degrees of `response`, unwrapped along the list (each step taken in (-180, 180]).
std::vector<double> UnwrappedPhaseDeg(const std::vector<std::complex<double>>& response);

nlohmann::ordered_json FrequencyResponseSetJson(const FrequencyResponseSet& set);
// Reads what FrequencyResponseSetJson wrote; throws InputError "<path>: <key>: ..." on a
// wrong format, a missing key, arrays of unequal length, non-finite or out-of-range values
// (coherence outside [0, 1], frequencies not strictly increasing and positive), or more
// than kMaxFrequencyPoints points or kMaxPairs pairs.
FrequencyResponseSet ReadFrequencyResponseSet(const std::string& path);

inline constexpr int kMaxFrequencyPoints = 100000;
inline constexpr int kMaxPairs = 1000;

}  // namespace ident
}  // namespace heli
