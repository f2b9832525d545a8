#include "identification/frequency_domain/frequency_response.h"

#include <cmath>

#include "identification/logs/signals.h"
#include "identification/logs/units.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/json_input.h"

namespace heli {
namespace ident {

using Json = nlohmann::ordered_json;

namespace {

constexpr const char* kFormat = "heli-frequency-responses-1";
// Bounds on a response file's values: |H| from 1e-20 to 1e20, and an unwrapped phase of
// at most this many degrees (1 s of delay at 1000 rad/s is 57 000 deg).
constexpr double kMaxMagnitudeDb = 400.0;
constexpr double kMaxPhaseDeg = 1e6;
// The highest sample rate a response file may state [Hz].
constexpr double kMaxSampleRateHz = 1e6;

const char* ConditioningName(Conditioning c) { return c == Conditioning::kMiso ? "miso" : "siso"; }

const Json& Require(const Json& object, const char* key, const std::string& where) {
  if (!object.is_object() || !object.contains(key)) throw InputError(where + ": " + key + ": missing");
  return object[key];
}

std::string RequireString(const Json& object, const char* key, const std::string& where) {
  const Json& v = Require(object, key, where);
  if (!v.is_string()) throw InputError(where + ": " + key + ": expected a string");
  return v.get<std::string>();
}

std::vector<std::string> RequireStrings(const Json& object, const char* key, const std::string& where) {
  const Json& v = Require(object, key, where);
  if (!v.is_array() || v.size() > static_cast<std::size_t>(kMaxPairs)) {
    throw InputError(where + ": " + key + ": expected an array of at most " + std::to_string(kMaxPairs) + " names");
  }
  std::vector<std::string> out;
  for (const Json& s : v) {
    if (!s.is_string()) throw InputError(where + ": " + key + ": expected names (strings)");
    out.push_back(s.get<std::string>());
  }
  return out;
}

std::vector<double> RequireNumbers(const Json& object, const char* key, const std::string& where) {
  const Json& v = Require(object, key, where);
  if (!v.is_array() || v.empty() || v.size() > static_cast<std::size_t>(kMaxFrequencyPoints)) {
    throw InputError(where + ": " + key + ": expected an array of 1 to " + std::to_string(kMaxFrequencyPoints) +
                     " numbers");
  }
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) {
      throw InputError(where + ": " + key + "[" + std::to_string(i) + "]: expected a finite number");
    }
    out.push_back(v[i].get<double>());
  }
  return out;
}

// The factor from `unit` to the SI unit of signal `name`; throws naming `key` unless the
// unit is one the log mappings know and of the signal's quantity (a response in deg/s per
// unit is converted, never fitted as rad/s).
double UnitToSi(const std::string& name, const std::string& unit, const std::string& key) {
  UnitConversion conversion;
  if (!LookupUnit(unit, &conversion)) {
    throw InputError(key + ": unknown unit '" + PrintableText(unit) + "' (known: " + KnownUnitList() + ")");
  }
  const SignalInfo* signal = FindSignal(name);
  if (signal != nullptr && conversion.si_unit != signal->unit) {
    throw InputError(key + ": '" + PrintableText(unit) + "' is not a unit of " + name + " (" + signal->unit + ")");
  }
  return conversion.factor;
}

FrequencyResponse ReadPair(const Json& pair, const std::string& where, double sample_rate_hz) {
  FrequencyResponse r;
  r.input = RequireString(pair, "input", where);
  r.output = RequireString(pair, "output", where);
  r.input_unit = RequireString(pair, "input_unit", where);
  r.output_unit = RequireString(pair, "output_unit", where);
  // H in output units per input unit: to SI by the output's factor over the input's.
  const double to_si = UnitToSi(r.output, r.output_unit, where + ".output_unit") /
                       UnitToSi(r.input, r.input_unit, where + ".input_unit");
  UnitConversion si;
  if (LookupUnit(r.input_unit, &si)) r.input_unit = si.si_unit;
  if (LookupUnit(r.output_unit, &si)) r.output_unit = si.si_unit;
  r.frequency_rad_s = RequireNumbers(pair, "frequency_rad_s", where);
  const std::vector<double> magnitude_db = RequireNumbers(pair, "magnitude_db", where);
  const std::vector<double> phase_deg = RequireNumbers(pair, "phase_deg", where);
  r.coherence = RequireNumbers(pair, "coherence", where);
  r.random_error = RequireNumbers(pair, "random_error", where);
  const std::size_t n = r.frequency_rad_s.size();
  const std::vector<const std::vector<double>*> columns = {&magnitude_db, &phase_deg, &r.coherence, &r.random_error};
  for (const std::vector<double>* other : columns) {
    if (other->size() != n) {
      throw InputError(where + ": the arrays have unequal lengths (frequency_rad_s has " + std::to_string(n) + ")");
    }
  }
  // Data sampled at f_s holds no response above its Nyquist frequency, pi f_s rad/s.
  const double nyquist_rad_s = M_PI * sample_rate_hz;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string at = where + ": [" + std::to_string(i) + "]: ";
    const std::string index = "[" + std::to_string(i) + "]";
    if (r.frequency_rad_s[i] <= 0.0 || (i > 0 && r.frequency_rad_s[i] <= r.frequency_rad_s[i - 1])) {
      throw InputError(at + "frequency_rad_s must be positive and strictly increasing");
    }
    if (r.frequency_rad_s[i] > nyquist_rad_s) {
      throw InputError(where + ".frequency_rad_s" + index + ": " + FormatNumber(r.frequency_rad_s[i]) +
                       " rad/s is above the Nyquist frequency of the data (sample_rate_hz " +
                       FormatNumber(sample_rate_hz) + ": " + FormatNumber(nyquist_rad_s) + " rad/s)");
    }
    if (!(std::abs(magnitude_db[i]) <= kMaxMagnitudeDb)) {
      throw InputError(where + ".magnitude_db" + index + ": " + FormatNumber(magnitude_db[i]) + " dB: expected " +
                       "within +-" + FormatNumber(kMaxMagnitudeDb) + " dB (a gain of 1e-20 to 1e20)");
    }
    if (!(std::abs(phase_deg[i]) <= kMaxPhaseDeg)) {
      throw InputError(where + ".phase_deg" + index + ": " + FormatNumber(phase_deg[i]) + " deg: expected within +-" +
                       FormatNumber(kMaxPhaseDeg) + " deg");
    }
    if (r.coherence[i] < 0.0 || r.coherence[i] > 1.0) throw InputError(at + "coherence outside [0, 1]");
    if (r.random_error[i] < 0.0) throw InputError(at + "random_error is negative");
    r.response.push_back(to_si * std::polar(std::pow(10.0, magnitude_db[i] / 20.0), phase_deg[i] * M_PI / 180.0));
  }
  return r;
}

}  // namespace

std::vector<double> UnwrappedPhaseDeg(const std::vector<std::complex<double>>& response) {
  std::vector<double> phase;
  phase.reserve(response.size());
  for (std::size_t i = 0; i < response.size(); ++i) {
    const double wrapped = std::arg(response[i]) * 180.0 / M_PI;
    if (i == 0) {
      phase.push_back(wrapped);
      continue;
    }
    // The step from the previous point taken in (-180, 180].
    double step = std::remainder(wrapped - phase.back(), 360.0);
    if (step == -180.0) step = 180.0;
    phase.push_back(phase.back() + step);
  }
  return phase;
}

std::vector<double> FrequencyResponse::MagnitudeDb() const {
  std::vector<double> out;
  out.reserve(response.size());
  for (const auto& h : response) out.push_back(20.0 * std::log10(std::abs(h)));
  return out;
}

std::vector<double> FrequencyResponse::PhaseDeg() const { return UnwrappedPhaseDeg(response); }

const FrequencyResponse* FrequencyResponseSet::Find(const std::string& input, const std::string& output) const {
  for (const auto& p : pairs) {
    if (p.input == input && p.output == output) return &p;
  }
  return nullptr;
}

Json FrequencyResponseSetJson(const FrequencyResponseSet& set) {
  Json out;
  out["format"] = kFormat;
  out["log"] = set.log_path;
  out["mapping"] = set.mapping_path;
  out["sample_rate_hz"] = set.sample_rate_hz;
  out["conditioning"] = ConditioningName(set.conditioning);
  out["inputs"] = set.inputs;
  out["outputs"] = set.outputs;
  Json pairs = Json::array();
  for (const auto& p : set.pairs) {
    pairs.push_back({{"input", p.input},
                     {"output", p.output},
                     {"input_unit", p.input_unit},
                     {"output_unit", p.output_unit},
                     {"frequency_rad_s", p.frequency_rad_s},
                     {"magnitude_db", p.MagnitudeDb()},
                     {"phase_deg", p.PhaseDeg()},
                     {"coherence", p.coherence},
                     {"random_error", p.random_error}});
  }
  out["pairs"] = pairs;
  return out;
}

namespace {

FrequencyResponseSet ReadFrequencyResponseSetJson(const std::string& path, const Json& j);

}  // namespace

FrequencyResponseSet ReadFrequencyResponseSet(const std::string& path) {
  const Json j = LoadJsonFile(path, "frequency-response");
  try {
    return ReadFrequencyResponseSetJson(path, j);
  } catch (const nlohmann::json::exception& e) {
    // A value of another type than the format's where the checks above do not look.
    throw InputError(path + ": not a frequency-response file (" + e.what() + ")");
  }
}

namespace {

FrequencyResponseSet ReadFrequencyResponseSetJson(const std::string& path, const Json& j) {
  const Json* format = j.is_object() && j.contains("format") ? &j["format"] : nullptr;
  if (format == nullptr || !format->is_string() || format->get<std::string>() != kFormat) {
    throw InputError(path + ": format: expected \"" + std::string(kFormat) + "\" (written by heli freq-response)");
  }
  FrequencyResponseSet set;
  set.log_path = RequireString(j, "log", path);
  set.mapping_path = RequireString(j, "mapping", path);
  const Json& rate = Require(j, "sample_rate_hz", path);
  if (!rate.is_number() || !(rate.get<double>() > 0.0) || !(rate.get<double>() <= kMaxSampleRateHz)) {
    throw InputError(path + ": sample_rate_hz: expected a positive number of at most " +
                     FormatNumber(kMaxSampleRateHz) + " Hz");
  }
  set.sample_rate_hz = rate.get<double>();
  const std::string conditioning = RequireString(j, "conditioning", path);
  if (conditioning != "siso" && conditioning != "miso") {
    throw InputError(path + ": conditioning: expected siso or miso, got '" + conditioning + "'");
  }
  set.conditioning = conditioning == "miso" ? Conditioning::kMiso : Conditioning::kSiso;
  set.inputs = RequireStrings(j, "inputs", path);
  set.outputs = RequireStrings(j, "outputs", path);
  const Json& pairs = Require(j, "pairs", path);
  if (!pairs.is_array() || pairs.size() > static_cast<std::size_t>(kMaxPairs)) {
    throw InputError(path + ": pairs: expected an array of at most " + std::to_string(kMaxPairs) + " pairs");
  }
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const std::string where = path + ": pairs[" + std::to_string(k) + "]";
    FrequencyResponse pair = ReadPair(pairs[k], where, set.sample_rate_hz);
    // A pair given twice would count twice in the fit (or one of them would be ignored).
    if (set.Find(pair.input, pair.output) != nullptr) {
      throw InputError(where + ": the pair " + PrintableText(pair.input) + " -> " + PrintableText(pair.output) +
                       " is given twice");
    }
    set.pairs.push_back(std::move(pair));
  }
  return set;
}

}  // namespace

}  // namespace ident
}  // namespace heli
