// The frequency-response file that `heli freq-response` writes and the frequency-domain fit
// reads: a set survives the round trip to JSON (the complex response to 1e-12 through dB and
// unwrapped degrees), the phase is unwrapped across the +-180 degree cut, and bad files are
// refused with the key that is wrong.
#include "identification/frequency_domain/frequency_response.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "runtime/common/errors.h"
#include "tests/support/test_files.h"

namespace heli {
namespace {

using ident::FrequencyResponse;
using ident::FrequencyResponseSet;

// A first-order lag with a 50 ms delay: its phase passes -180 degrees inside the range.
FrequencyResponseSet LagWithDelay() {
  FrequencyResponseSet set;
  set.log_path = "flight.csv";
  set.mapping_path = "map.yaml";
  set.sample_rate_hz = 100.0;
  set.conditioning = ident::Conditioning::kMiso;
  set.inputs = {"delta_lat"};
  set.outputs = {"roll_rate"};
  FrequencyResponse r;
  r.input = "delta_lat";
  r.output = "roll_rate";
  r.input_unit = "1";
  r.output_unit = "rad/s";
  for (double w = 0.5; w < 120.0; w *= 1.1) {
    const std::complex<double> s(0.0, w);
    r.frequency_rad_s.push_back(w);
    r.response.push_back(8.0 / (0.1 * s + 1.0) * std::exp(-0.05 * s));
    r.coherence.push_back(0.9);
    r.random_error.push_back(0.05);
  }
  set.pairs.push_back(r);
  return set;
}

TEST(FrequencyResponseTest, PhaseIsUnwrappedAcrossTheCut) {
  const FrequencyResponseSet set = LagWithDelay();
  const FrequencyResponse& r = set.pairs[0];
  const std::vector<double> phase = r.PhaseDeg();
  for (std::size_t i = 0; i < phase.size(); ++i) {
    const double w = r.frequency_rad_s[i];
    const double expected = (-std::atan(0.1 * w) - 0.05 * w) * 180.0 / M_PI;
    EXPECT_NEAR(phase[i], expected, 1e-9) << w;
  }
  EXPECT_LT(phase.back(), -180.0);  // the test covers the cut
}

TEST(FrequencyResponseTest, JsonRoundTripKeepsTheResponse) {
  const FrequencyResponseSet set = LagWithDelay();
  const std::string path = testing::WriteText("fr.json", ident::FrequencyResponseSetJson(set).dump(1));
  const FrequencyResponseSet back = ident::ReadFrequencyResponseSet(path);
  EXPECT_EQ(back.conditioning, ident::Conditioning::kMiso);
  EXPECT_EQ(back.inputs, set.inputs);
  ASSERT_NE(back.Find("delta_lat", "roll_rate"), nullptr);
  EXPECT_EQ(back.Find("roll_rate", "delta_lat"), nullptr);
  const FrequencyResponse& a = set.pairs[0];
  const FrequencyResponse& b = back.pairs[0];
  ASSERT_EQ(a.response.size(), b.response.size());
  for (std::size_t i = 0; i < a.response.size(); ++i) {
    EXPECT_NEAR(std::abs(a.response[i] - b.response[i]), 0.0, 1e-12 * std::abs(a.response[i]));
  }
}

TEST(FrequencyResponseTest, BadFilesNameTheKey) {
  nlohmann::ordered_json j = ident::FrequencyResponseSetJson(LagWithDelay());
  const auto expect_error = [](const nlohmann::ordered_json& bad, const std::string& fragment) {
    const std::string path = testing::WriteText("bad.json", bad.dump());
    try {
      ident::ReadFrequencyResponseSet(path);
      ADD_FAILURE() << "accepted; expected an error with '" << fragment << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  auto wrong_format = j;
  wrong_format["format"] = "something-else";
  expect_error(wrong_format, "format");
  auto coherence = j;
  coherence["pairs"][0]["coherence"][3] = 1.5;
  expect_error(coherence, "coherence outside [0, 1]");
  auto unequal = j;
  unequal["pairs"][0]["phase_deg"].erase(0);
  expect_error(unequal, "unequal lengths");
  auto decreasing = j;
  decreasing["pairs"][0]["frequency_rad_s"][2] = 0.1;
  expect_error(decreasing, "strictly increasing");
  auto missing = j;
  missing["pairs"][0].erase("output");
  expect_error(missing, "pairs[0]: output: missing");
  const std::string not_json = testing::WriteText("not.json", "{\"format\": ");
  EXPECT_THROW(ident::ReadFrequencyResponseSet(not_json), InputError);
}

// Values that would reach the fit as infinities or as the wrong quantity are input errors
// naming the file and the key (issue 26).
TEST(FrequencyResponseTest, ImpossibleValuesNameTheFileAndTheKey) {
  const nlohmann::ordered_json j = ident::FrequencyResponseSetJson(LagWithDelay());
  testing::TestDirectory dir;
  const auto error_of = [&](const nlohmann::ordered_json& bad) {
    const std::string path = dir.Write("bad.json", bad.dump());
    try {
      ident::ReadFrequencyResponseSet(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string path = dir / "bad.json";
  auto huge = j;
  huge["pairs"][0]["magnitude_db"][2] = 1e308;
  EXPECT_EQ(error_of(huge),
            path + ": pairs[0].magnitude_db[2]: 1e+308 dB: expected within +-400 dB (a gain of " + "1e-20 to 1e20)");
  auto nyquist = j;
  nyquist["pairs"][0]["frequency_rad_s"].back() = 400.0;
  EXPECT_NE(error_of(nyquist).find(
                "frequency_rad_s[" + std::to_string(j["pairs"][0]["frequency_rad_s"].size() - 1) +
                "]: 400 rad/s is above the Nyquist frequency of the data (sample_rate_hz 100: " + "314.2 rad/s)"),
            std::string::npos)
      << error_of(nyquist);
  auto twice = j;
  twice["pairs"].push_back(j["pairs"][0]);
  EXPECT_EQ(error_of(twice), path + ": pairs[1]: the pair delta_lat -> roll_rate is given twice");
  auto length = j;
  length["pairs"][0]["output_unit"] = "m";
  EXPECT_EQ(error_of(length), path + ": pairs[0].output_unit: 'm' is not a unit of roll_rate (rad/s)");
  auto unknown = j;
  unknown["pairs"][0]["output_unit"] = "furlong/s";
  EXPECT_NE(error_of(unknown).find("pairs[0].output_unit: unknown unit 'furlong/s'"), std::string::npos);
  const std::string duplicate = dir.Write("dup.json", j.dump().replace(1, 0, "\"sample_rate_hz\": 1, "));
  EXPECT_THROW(ident::ReadFrequencyResponseSet(duplicate), InputError);
}

// A response in deg/s per unit is converted to rad/s per unit on reading, not fitted as it is.
TEST(FrequencyResponseTest, ResponsesInOtherUnitsAreConvertedToSi) {
  FrequencyResponseSet set = LagWithDelay();
  FrequencyResponseSet degrees = set;
  degrees.pairs[0].output_unit = "deg/s";
  for (auto& h : degrees.pairs[0].response) h *= 180.0 / M_PI;
  testing::TestDirectory dir;
  const FrequencyResponseSet back =
      ident::ReadFrequencyResponseSet(dir.Write("deg.json", ident::FrequencyResponseSetJson(degrees).dump()));
  EXPECT_EQ(back.pairs[0].output_unit, "rad/s");
  for (std::size_t i = 0; i < set.pairs[0].response.size(); ++i) {
    EXPECT_NEAR(std::abs(back.pairs[0].response[i] - set.pairs[0].response[i]), 0.0,
                1e-12 * std::abs(set.pairs[0].response[i]));
  }
}

}  // namespace
}  // namespace heli
