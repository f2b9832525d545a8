// Validation (f) of issue 11, end to end through the command line: the shipped
// identification flight (scenarios/sysid_hover_sweeps.yaml: PID hover, 0.1-4 Hz sweeps on
// the lateral then the longitudinal cyclic) flown by `heli sim`, its log read by `heli
// freq-response` (MISO: the closed loop correlates the cyclic inputs), gives the roll- and
// pitch-rate responses of the helicopter model linearised about its hover trim (the
// analytic transfer functions, linear_model_response.h, with the half-sample delay of the
// simulator's zero-order hold) wherever the coherence is high; and `heli freq-fit` on those
// responses recovers rotor and linkage parameters started 25-30 % off within three reported
// standard deviations, with the hold's delay.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "identification/frequency_domain/frequency_response.h"
#include "identification/frequency_domain/linear_model_response.h"
#include "identification/pipeline/identify.h"
#include "identification/time_domain/ident_model.h"
#include "tests/support/cli_runner.h"
#include "tests/support/identification_support.h"
#include "tests/support/source_paths.h"

namespace heli {
namespace {

constexpr double kSampleTime_s = 0.01;  // the scenario's control step

// The sweep flight's frequency responses, computed once for the tests of this file.
const std::string& SweepResponses() {
  static const std::string path = [] {
    const std::string log = testing::TempPath("sweep_flight.csv"), fr = testing::TempPath("sweep_fr.json");
    std::string err;
    EXPECT_EQ(
        testing::RunHeli("sim " + testing::SourcePath("scenarios/sysid_hover_sweeps.yaml") + " --log " + log, &err), 0)
        << err;
    EXPECT_EQ(testing::RunHeli("freq-response " + log + " --mapping " + testing::Mapping("heli_sim_log.yaml") +
                                   " --inputs delta_lat,delta_lon --outputs roll_rate,pitch_rate --conditioning miso"
                                   " --json " +
                                   fr,
                               &err),
              0)
        << err;
    return fr;
  }();
  return path;
}

TEST(IdentificationSweepTest, MeasuredResponsesAreTheLinearisedModelsWhereCoherent) {
  const ident::FrequencyResponseSet set = ident::ReadFrequencyResponseSet(SweepResponses());
  const auto model = ident::MakeIdentModel("helicopter");
  const ident::ModelParameters p = ident::LoadIdentModelParameters(*model, model->default_parameter_set());
  const ident::OperatingPoint hover = ident::ComputeOperatingPoint(*model, p.values);
  const ident::StateSpace linear = ident::Linearize(*model, p.values, hover);
  for (const auto& [input, output] : {std::pair<std::string, std::string>{"delta_lat", "roll_rate"},
                                      std::pair<std::string, std::string>{"delta_lon", "pitch_rate"}}) {
    const ident::FrequencyResponse* measured = set.Find(input, output);
    ASSERT_NE(measured, nullptr) << input << " -> " << output;
    ident::ResponseChannels channels;
    channels.output_states = {ident::OutputStateOf(*model, output)};
    channels.inputs = {ident::InputOf(*model, input)};
    int compared = 0;
    double worst_magnitude = 0.0, worst_phase = 0.0, worst_w = 0.0;
    for (size_t k = 0; k < measured->frequency_rad_s.size(); ++k) {
      const double w = measured->frequency_rad_s[k];
      if (measured->coherence[k] < 0.9 || w < 0.7 || w > 25.0) continue;  // the sweep's band, 0.1-4 Hz
      const std::complex<double> h = ident::TransferMatrix(linear, channels, w, {0.5 * kSampleTime_s})(0, 0);
      const std::complex<double> ratio = measured->response[k] / h;
      if (std::abs(std::abs(ratio) - 1.0) > worst_magnitude) worst_w = w;
      worst_magnitude = std::max(worst_magnitude, std::abs(std::abs(ratio) - 1.0));
      worst_phase = std::max(worst_phase, std::abs(std::arg(ratio)) * 180.0 / M_PI);
      ++compared;
    }
    std::printf(
        "  %s -> %s: %d coherent points in 0.7-25 rad/s, worst |ratio| - 1 %.3f (at %.3g rad/s), phase %.2f deg\n",
        input.c_str(), output.c_str(), compared, worst_magnitude, worst_w, worst_phase);
    // Worst at the lightly damped pitch mode (15.6 rad/s, a 9.6 dB peak): 6.5 % and 2.9 deg,
    // the spectral window's resolution bias there; roll agrees to 0.4 % and 0.2 deg.
    EXPECT_GE(compared, 20) << output;
    EXPECT_LT(worst_magnitude, 0.08) << output;
    EXPECT_LT(worst_phase, 4.0) << output;
  }
}

TEST(IdentificationSweepTest, FrequencyDomainFitRecoversTheParametersOfTheFlight) {
  const std::string fit = testing::TempPath("sweep_fit.json");
  std::string err, out;
  ASSERT_EQ(testing::RunHeli("freq-fit " + SweepResponses() +
                                 " --pairs delta_lat/roll_rate,delta_lon/pitch_rate"
                                 " --range delta_lat/roll_rate=0.7:25 --range delta_lon/pitch_rate=0.7:25"
                                 " --params rotor_time_constant,lat_linkage_gain,lon_linkage_gain"
                                 " --set rotor_time_constant=0.065 --set lat_linkage_gain=0.09"
                                 " --set lon_linkage_gain=0.15 --delays delta_lat,delta_lon --json " +
                                 fit,
                             &err, &out),
            0)
      << err << out;
  const nlohmann::json j = nlohmann::json::parse(testing::ReadText(fit));
  const auto model = ident::MakeIdentModel("helicopter");
  const ident::ModelParameters truth = ident::LoadIdentModelParameters(*model, model->default_parameter_set());
  for (const char* name : {"rotor_time_constant", "lat_linkage_gain", "lon_linkage_gain"}) {
    const double estimate = j["parameters"][name]["estimate"].get<double>();
    const double std = j["parameters"][name]["std"].get<double>();
    const double value = truth.values[model->FindParameter(name)];
    std::printf("  %-20s %.6g +- %.3g (truth %.6g, %+.2f std)\n", name, estimate, std, value, (estimate - value) / std);
    EXPECT_LT(std::abs(estimate - value), 3.0 * std) << name;
    EXPECT_LT(j["parameters"][name]["cr_percent"].get<double>(), 20.0) << name;  // CIFER's acceptance
  }
  EXPECT_LT(j["cost"]["average"].get<double>(), 100.0);
  for (const char* input : {"delta_lat", "delta_lon"}) {
    const double delay = j["delays"][input]["estimate"].get<double>();
    std::printf("  delay %-10s %.2f ms (the hold's half sample: %.1f ms)\n", input, 1000 * delay, 500 * kSampleTime_s);
    EXPECT_NEAR(delay, 0.5 * kSampleTime_s, 3.0 * j["delays"][input]["std"].get<double>()) << input;
  }
}

}  // namespace
}  // namespace heli

namespace heli {
namespace {

// Validation (g): the real TREX 550 hover flight, honestly.  Its sticks explain the rates
// only up to 2.4 (roll) and 4.7 rad/s (pitch) in the first 60 s; a frequency-domain fit in
// that band determines the linkage gains, says that the rotor time constant (near 20 rad/s)
// and the delays are beyond the data, and the fitted model predicts the held-out last 26 s
// of the flight above the Theil guideline for roll: the tool reports it as not acceptable.
TEST(IdentificationSweepTest, Trex550FitInItsCoherentBandSaysWhatTheDataCannotDetermine) {
  HELI_REQUIRE_SHARED_DATA("trex550_hover.csv");
  const std::string log = testing::SharedData("trex550_hover.csv");
  const std::string mapping = testing::Mapping("trex550_hover_csv.yaml");
  const std::string fr = testing::TempPath("trex_fr.json"), fit = testing::TempPath("trex_fit.json");
  const std::string gains_fit = testing::TempPath("trex_gains_fit.json");
  const std::string params = testing::TempPath("trex_gains.yaml"), validation = testing::TempPath("trex_val.json");
  std::string err, out;
  ASSERT_EQ(testing::RunHeli("freq-response " + log + " --mapping " + mapping +
                                 " --inputs delta_lat,delta_lon --outputs roll_rate,pitch_rate --conditioning miso"
                                 " --time-range-s 0,60 --json " +
                                 fr,
                             &err),
            0)
      << err;
  const std::string pairs = " --init trex550_assumed --pairs delta_lat/roll_rate,delta_lon/pitch_rate";
  ASSERT_EQ(testing::RunHeli("freq-fit " + fr + pairs +
                                 " --params rotor_time_constant,lat_linkage_gain,lon_linkage_gain"
                                 " --bound rotor_time_constant=0.02:0.3 --delays delta_lat,delta_lon --json " +
                                 fit,
                             &err, &out),
            0)
      << err;
  const nlohmann::json j = nlohmann::json::parse(testing::ReadText(fit));
  for (const auto& pair : j["pairs"]) EXPECT_LT(pair["max_frequency_rad_s"].get<double>(), 5.0);
  bool tau_flagged = false;
  for (const auto& u : j["undetermined"]) {
    if (u["name"] != "rotor_time_constant") continue;
    for (const auto& reason : u["reasons"]) {
      tau_flagged = tau_flagged || reason.get<std::string>().find("fitted responses end at") != std::string::npos;
    }
  }
  EXPECT_TRUE(tau_flagged) << j["undetermined"].dump();
  EXPECT_NE(out.find("rotor_time_constant is not determined by the data"), std::string::npos) << out;

  // The linkage gains alone are determined (CR <= 20 %); the model fitted on the first 60 s
  // predicts the last 26 s with parameters and delays fixed.
  ASSERT_EQ(testing::RunHeli("freq-fit " + fr + pairs +
                                 " --params lat_linkage_gain,lon_linkage_gain --delays delta_lat,delta_lon --json " +
                                 gains_fit + " --params-out " + params,
                             &err),
            0)
      << err;
  const nlohmann::json g = nlohmann::json::parse(testing::ReadText(gains_fit));
  for (const char* name : {"lat_linkage_gain", "lon_linkage_gain"}) {
    EXPECT_LT(g["parameters"][name]["cr_percent"].get<double>(), 20.0) << name;
  }
  char delays[160];
  std::snprintf(delays, sizeof(delays), " --delay delta_lat=%.6f --delay delta_lon=%.6f",
                g["delays"]["delta_lat"]["estimate"].get<double>(), g["delays"]["delta_lon"]["estimate"].get<double>());
  ASSERT_EQ(testing::RunHeli("validate " + log + " --mapping " + mapping + " --params " + params + delays +
                                 " --window 60:85.8 --simulate roll_rate,pitch_rate,flap_lon,flap_lat"
                                 " --assume v_north=0,v_east=0,v_down=0,yaw=0 --lowpass 8 --json " +
                                 validation,
                             &err),
            0)
      << err;
  const nlohmann::json v = nlohmann::json::parse(testing::ReadText(validation));
  const double roll_u = v["outputs"]["roll_rate"]["theil_u"].get<double>();
  const double pitch_vaf = v["outputs"]["pitch_rate"]["vaf_percent"].get<double>();
  std::printf("  held-out 60-85.8 s: roll Theil U %.3f, pitch VAF %.1f %%\n", roll_u, pitch_vaf);
  EXPECT_GT(roll_u, ident::kTheilUGuideline);
  EXPECT_FALSE(v["acceptable"].get<bool>());
  EXPECT_GT(pitch_vaf, 50.0);
}

}  // namespace
}  // namespace heli
