// Scenario files: the shipped scenarios say what the paper's simulations are; --set
// overrides any field; bad files and bad overrides give errors naming the file, the key
// and what was expected; and `heli sim` writes no output when its input is bad.
#include "runtime/scenario/scenario.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "runtime/common/errors.h"
#include "runtime/simulation/reference_trajectory.h"
#include "runtime/simulation/simulator.h"
#include "tests/support/cli_runner.h"
#include "tests/support/source_paths.h"
#include "tests/support/test_files.h"

namespace heli {
namespace {

using testing::FileExists;
using testing::ReadText;
using testing::RunHeli;
using testing::SourcePath;

TEST(ScenarioTest, ShippedScenariosAreThePapersSimulations) {
  const Scenario s1 = LoadScenario(SourcePath("scenarios/simulation_1.yaml"));
  EXPECT_EQ(s1.reference_type, "square");
  ASSERT_EQ(s1.simulation.mass_changes.size(), 1u);
  EXPECT_EQ(s1.simulation.mass_changes[0].time_s, 25.0);
  EXPECT_EQ(s1.simulation.mass_changes[0].mass_kg, 6.0);
  EXPECT_EQ(s1.parameters.values(plant::parameter::kMass), 7.495);
  EXPECT_EQ(s1.simulation.control_period_s, 0.01);
  EXPECT_TRUE(s1.initial_state.segment<3>(plant::state::kNorth).isApprox(Eigen::Vector3d(0, 0, -10)));

  const Scenario s2 = LoadScenario(SourcePath("scenarios/simulation_2.yaml"));
  EXPECT_EQ(s2.reference_type, "spiral");
  EXPECT_TRUE(s2.wind.gust.enabled);
  EXPECT_EQ(s2.wind.gust.magnitude_mps, 9.0);
  EXPECT_EQ(s2.wind.gust.start_s, 30.0);
  EXPECT_TRUE(s2.wind.gust.axes == GustOptions::Axes::kBody);
  EXPECT_TRUE(s2.wind.gust.direction.isApprox(Eigen::Vector3d::Ones()));
  // Started trimmed on the spiral: 3.14 m/s north, descending 0.2 m/s.
  EXPECT_NEAR(s2.initial_state(plant::state::kVNorth), M_PI, 1e-12);
  EXPECT_NEAR(s2.initial_state(plant::state::kVDown), 0.2, 1e-12);
  EXPECT_NO_THROW(LoadScenario(SourcePath("scenarios/hover.yaml")));
}

std::string LoadError(const std::string& path, const std::vector<std::string>& overrides = {});

double MaxSpeed(const ReferenceTrajectory& reference, double from, double to) {
  double speed = 0.0;
  for (double t = from; t < to; t += 0.001) speed = std::max(speed, reference.Evaluate(t).velocity.norm());
  return speed;
}

TEST(ScenarioTest, ShippedFigureEights) {
  for (const double speed : {3.0, 6.0}) {
    const std::string name = speed == 3.0 ? "figure_eight_3mps" : "figure_eight_6mps";
    const Scenario s = LoadScenario(SourcePath("scenarios/" + name + ".yaml"));
    EXPECT_EQ(s.name, name);
    EXPECT_EQ(s.reference_type, "figure_eight");
    EXPECT_EQ(s.controller_name, "pid");
    // Peak speed at the crossing, after the ramp-in (5 s hover, 10 s ramp).
    EXPECT_NEAR(MaxSpeed(*s.reference, 15.0, 15.0 + FigureEightReference::PeriodForPeakSpeed(24, 12, speed)), speed,
                1e-4);
    EXPECT_EQ(s.simulation.metrics_start_s, 15.0);
    // Started trimmed in hover at the crossing point, facing along the path.
    EXPECT_TRUE(s.initial_state.segment<3>(plant::state::kNorth).isApprox(Eigen::Vector3d(0, 0, -10)));
    EXPECT_NEAR(s.initial_state(plant::state::kYaw), 0.25 * M_PI, 1e-12);
    EXPECT_NEAR(s.initial_state.segment<3>(plant::state::kVNorth).norm(), 0.0, 1e-12);
  }
  // Paced by the period instead; the width defaults to Gerono's own, half the length.
  const Scenario by_period =
      LoadScenario(SourcePath("scenarios/figure_eight_3mps.yaml"),
                   {"reference={type: figure_eight, length_m: 24, altitude_m: 10, period_s: 20}"});
  EXPECT_NEAR(MaxSpeed(*by_period.reference, 20.0, 40.0), 2 * M_PI * std::hypot(12, 12) / 20, 1e-4);
}

TEST(ScenarioTest, WaypointsFlownThroughAndCsvReferences) {
  const std::string points =
      "points: [{time_s: 0, position_m: [0, 0, -10]}, {time_s: 10, position_m: [10, 0, -10], yaw_rad: 1.0},"
      " {time_s: 20, position_m: [10, 10, -10]}]";
  const Scenario stops =
      LoadScenario(SourcePath("scenarios/simulation_1.yaml"), {"reference={type: waypoints, " + points + "}"});
  EXPECT_LT(stops.reference->Evaluate(10.0).velocity.norm(), 1e-12);
  const Scenario through = LoadScenario(SourcePath("scenarios/simulation_1.yaml"),
                                        {"reference={type: waypoints, through: true, " + points + "}"});
  EXPECT_GT(through.reference->Evaluate(10.0).velocity.norm(), 0.5);
  EXPECT_TRUE(through.reference->Evaluate(10.0).position.isApprox(Eigen::Vector3d(10, 0, -10)));

  const std::string csv = testing::WriteText("reference.csv",
                                             "time[s],north[m],east[m],down[m],yaw[rad]\n0,0,0,-10,0\n5,2,0,-10,0\n"
                                             "10,4,1,-10,0.5\n20,4,1,-10,0.5\n");
  const Scenario sampled =
      LoadScenario(SourcePath("scenarios/simulation_1.yaml"), {"reference={type: csv, file: " + csv + "}"});
  EXPECT_EQ(sampled.reference_type, "csv");
  EXPECT_TRUE(sampled.reference->Evaluate(10.0).position.isApprox(Eigen::Vector3d(4, 1, -10)));
  // A bad CSV file: the error names the scenario's key and the CSV file's line.
  const std::string bad =
      testing::WriteText("bad_reference.csv", "time[s],north[m],east[m],down[m],yaw[rad]\n0,0,0,-10,0\n0,1,0,-10,0\n");
  const std::string m =
      LoadError(SourcePath("scenarios/simulation_1.yaml"), {"reference={type: csv, file: " + bad + "}"});
  EXPECT_NE(m.find("reference.file: " + bad + ":3: time 0 s is not later"), std::string::npos) << m;
}

TEST(ScenarioTest, OverridesReplaceAnyField) {
  const Scenario s =
      LoadScenario(SourcePath("scenarios/simulation_2.yaml"),
                   {"wind.gust.magnitude=11", "wind.gust.shape=one_minus_cosine", "wind.gust.duration_s=3",
                    "controller.derivatives=analytic", "controller.gains.pid.kp_z_per_m=0.5", "reference.radius_m=7"});
  EXPECT_EQ(s.wind.gust.magnitude_mps, 11.0);
  EXPECT_TRUE(s.wind.gust.shape == GustOptions::Shape::kOneMinusCosine);
  EXPECT_EQ(s.derivatives, DerivativeSource::kAnalytic);
  EXPECT_NEAR(s.reference->Evaluate(0.0).velocity(0), 7.0 * 2 * M_PI / 10, 1e-12);
  const Scenario no_drop = LoadScenario(SourcePath("scenarios/simulation_1.yaml"), {"events=[]"});
  EXPECT_TRUE(no_drop.simulation.mass_changes.empty());
  const Scenario indexed = LoadScenario(SourcePath("scenarios/simulation_1.yaml"), {"events.0.mass_kg=5.5"});
  EXPECT_EQ(indexed.simulation.mass_changes[0].mass_kg, 5.5);
}

// Writes the shipped simulation 1 with `from` replaced by `to`.
std::string Variant(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = ReadText(SourcePath("scenarios/simulation_1.yaml"));
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test setup: '" << from << "' not found";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  // Keep relative references (gains/) working from the temporary directory.
  const std::string relative = "gains/", absolute = SourcePath("scenarios/gains/");
  for (size_t gains = text.find(relative); gains != std::string::npos;
       gains = text.find(relative, gains + absolute.size())) {
    text.replace(gains, relative.size(), absolute);
  }
  return testing::WriteText("scenario_" + name + ".yaml", text);
}

std::string LoadError(const std::string& path, const std::vector<std::string>& overrides) {
  try {
    LoadScenario(path, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

struct BadScenario {
  const char* name;
  const char* from;
  const char* to;
  const char* key;
  const char* problem;
};

void PrintTo(const BadScenario& c, std::ostream* os) { *os << c.name; }

class BadScenarioTest : public ::testing::TestWithParam<BadScenario> {};

TEST_P(BadScenarioTest, ErrorNamesFileLineKeyAndExpectation) {
  const BadScenario& c = GetParam();
  const std::string path = Variant(c.name, c.from, c.to);
  const std::string message = LoadError(path);
  ASSERT_FALSE(message.empty());
  EXPECT_NE(message.find(path + ":"), std::string::npos) << message;
  EXPECT_TRUE(std::regex_search(message, std::regex(":[0-9]+:[0-9]+: "))) << message;
  EXPECT_NE(message.find(c.key), std::string::npos) << message;
  EXPECT_NE(message.find(c.problem), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadScenarioTest,
    ::testing::Values(
        BadScenario{"unknown_key", "duration_s: 50", "duration_s: 50\nduraton_s: 40", "duraton_s", "unknown key"},
        BadScenario{"unknown_nested_key", "  side_m: 20", "  side_mm: 20", "reference.side_mm", "unknown key"},
        BadScenario{"wrong_type", "duration_s: 50", "duration_s: fifty", "duration_s",
                    "expected a number, got 'fifty'"},
        BadScenario{"list_expected", "{type: mass_change, time_s: 25, mass_kg: 6.0}",
                    "{type: mass_change, time_s: [25], mass_kg: 6.0}", "events[0].time_s", "expected a number"},
        BadScenario{"missing_field", "  leg_duration_s: 10\n", "", "reference.leg_duration_s", "missing"},
        BadScenario{"impossible_mass", "mass_kg: 6.0", "mass_kg: -6.0", "events[0].mass_kg", "must be > 0"},
        BadScenario{"impossible_period", "  control_period_s: 0.01", "  control_period_s: 0",
                    "simulation.control_period_s", "must be > 0"},
        BadScenario{"bad_choice", "type: square", "type: circle", "reference.type", "'circle' is not one of"},
        BadScenario{"bad_substeps", "plant_substeps: 2", "plant_substeps: 2.5", "simulation.plant_substeps",
                    "expected an integer"},
        BadScenario{
            "figure_eight_pace_twice",
            "type: square\n  side_m: 20\n  altitude_m: 10\n  start_s: 5\n  leg_duration_s: 10\n  heading_blend_s: 1.5",
            "type: figure_eight\n  length_m: 20\n  altitude_m: 10\n  peak_speed_mps: 3\n  period_s: 20",
            "reference.period_s", "give peak_speed_mps or period_s, not both"},
        BadScenario{
            "figure_eight_no_pace",
            "type: square\n  side_m: 20\n  altitude_m: 10\n  start_s: 5\n  leg_duration_s: 10\n  heading_blend_s: 1.5",
            "type: figure_eight\n  length_m: 20\n  altitude_m: 10", "reference.peak_speed_mps", "missing"},
        BadScenario{
            "figure_eight_zero_ramp",
            "type: square\n  side_m: 20\n  altitude_m: 10\n  start_s: 5\n  leg_duration_s: 10\n  heading_blend_s: 1.5",
            "type: figure_eight\n  length_m: 20\n  altitude_m: 10\n  period_s: 20\n  ramp_s: 0", "reference.ramp_s",
            "must be > 0"},
        BadScenario{
            "through_with_leg_profile",
            "type: square\n  side_m: 20\n  altitude_m: 10\n  start_s: 5\n  leg_duration_s: 10\n  heading_blend_s: 1.5",
            "type: waypoints\n  through: true\n  leg_profile: minimum_snap\n  points: [{time_s: 0, position_m: [0, 0, "
            "-10]}]",
            "reference.leg_profile", "applies to rest-to-rest legs"},
        BadScenario{
            "csv_missing_file",
            "type: square\n  side_m: 20\n  altitude_m: 10\n  start_s: 5\n  leg_duration_s: 10\n  heading_blend_s: 1.5",
            "type: csv\n  file: no_such_reference.csv", "reference.file", "cannot open file"},
        BadScenario{"unknown_controller_gains", "    pid: {file:", "    pidd: {file:", "controller.gains.pidd",
                    "unknown key"},
        BadScenario{"unknown_design_parameter", "  derivatives: filter",
                    "  derivatives: filter\n  design_parameter_scale: {inertia_x: 1.2}",
                    "controller.design_parameter_scale.inertia_x", "not a parameter of the helicopter model"},
        BadScenario{"negative_design_scale", "  derivatives: filter",
                    "  derivatives: filter\n  design_parameter_scale: {inertia_xx: -1}",
                    "controller.design_parameter_scale.inertia_xx", "must be > 0"},
        BadScenario{"unknown_design_set", "  derivatives: filter",
                    "  derivatives: filter\n  design_parameters: no_such_set", "controller.design_parameters",
                    "no parameter set 'no_such_set'"},
        BadScenario{"unknown_plant_set", "parameters: zhou2017_reconstructed", "parameters: zhou2017", "parameters",
                    "no parameter set 'zhou2017'"},
        // The realistic loop's keys (issue 9): actuators, sensors, estimator.
        BadScenario{"servo_damping_zero", "events:\n",
                    "actuators:\n  all: {natural_frequency_rad_s: 50, damping: 0}\nevents:\n", "actuators.all.damping",
                    "must be > 0"},
        BadScenario{"rate_limit_zero", "events:\n",
                    "actuators:\n  all: {natural_frequency_rad_s: 50, damping: 0.7, rate_limit_per_s: 0}\nevents:\n",
                    "actuators.all.rate_limit_per_s", "must be > 0"},
        BadScenario{"negative_servo_delay", "events:\n", "actuators:\n  delta_col: {delay_s: -0.01}\nevents:\n",
                    "actuators.delta_col.delay_s", "must be >= 0"},
        BadScenario{"unknown_input_name", "events:\n", "actuators:\n  delta_colective: {delay_s: 0.01}\nevents:\n",
                    "actuators.delta_colective", "unknown key"},
        BadScenario{"negative_input_delay", "  input_limit: 1.0", "  input_limit: 1.0\n  input_delay_s: -0.01",
                    "simulation.input_delay_s", "must be >= 0"},
        BadScenario{"negative_sensor_noise", "events:\n",
                    "sensors:\n  imu: {enabled: true, gyro: {noise_density_rad_s_sqrt_hz: -1}}\nevents:\n",
                    "sensors.imu.gyro.noise_density_rad_s_sqrt_hz", "must be >= 0"},
        BadScenario{"zero_sensor_rate", "events:\n", "sensors:\n  gnss: {enabled: true, rate_hz: 0}\nevents:\n",
                    "sensors.gnss.rate_hz", "must be > 0"},
        BadScenario{"unknown_sensor_preset", "events:\n", "sensors: {preset: no_such_sensors}\nevents:\n",
                    "sensors.preset", "sensor set 'no_such_sensors'"},
        BadScenario{"ekf_without_sensors", "events:\n", "estimator: {type: ekf}\nevents:\n", "estimator.type",
                    "ekf needs sensors.imu and sensors.gnss"},
        BadScenario{"unknown_estimator", "events:\n", "estimator: {type: kalman}\nevents:\n", "estimator.type",
                    "'kalman' is not one of: truth, ekf"},
        BadScenario{"initial_error_not_three", "events:\n",
                    "sensors: typical_small_helicopter\nestimator: {type: ekf, initial_error: {position_m: [1, 2]}}\n"
                    "events:\n",
                    "estimator.initial_error.position_m", "3"},
        BadScenario{"window_after_the_run", "duration_s: 50", "duration_s: 4", "metrics.window_start_s",
                    "is after the end of the run"},
        // Bounded sizes: one bad number must not exhaust memory or time.
        BadScenario{"tiny_control_period", "  control_period_s: 0.01", "  control_period_s: 1e-7",
                    "simulation.control_period_s", "1e-07 s is shorter than 0.0001 s (10 kHz)"},
        BadScenario{"gust_in_km_per_h", "events:\n",
                    "wind:\n  gust: {shape: step, axes: ned, start_s: 1, magnitude: 1e3}\nevents:\n",
                    "wind.gust.magnitude", "must be <= 100, got 1e3"},
        BadScenario{"shorter_than_one_control_step", "duration_s: 50", "duration_s: 0.001", "duration_s",
                    "shorter than one control period"},
        BadScenario{"sensor_rate_too_high", "events:\n", "sensors:\n  imu: {enabled: true, rate_hz: 1e9}\nevents:\n",
                    "sensors.imu.rate_hz", "must be <="},
        BadScenario{"gnss_latency_too_long", "events:\n",
                    "sensors:\n  gnss: {enabled: true, latency_s: 1e12}\nevents:\n", "sensors.gnss.latency_s",
                    "must be <="},
        // Physical bounds (docs/estimator.md): an absurd finite value is refused on loading.
        BadScenario{"absurd_noise_density", "events:\n",
                    "sensors:\n  imu: {enabled: true, gyro: {noise_density_rad_s_sqrt_hz: 1e300}}\nevents:\n",
                    "sensors.imu.gyro.noise_density_rad_s_sqrt_hz", "must be <= 1, got 1e300"},
        BadScenario{"absurd_initial_error", "events:\n",
                    "sensors: typical_small_helicopter\nestimator: {type: ekf, initial_error: {position_m: [1e200, 0, "
                    "0]}}\nevents:\n",
                    "estimator.initial_error.position_m[0]", "must be <= 1000, got 1e200"},
        BadScenario{"imu_slower_than_baro", "events:\n",
                    "sensors:\n  imu: {enabled: true, rate_hz: 20}\n  gnss: {enabled: true, rate_hz: 5}\n  baro: "
                    "{enabled: true, rate_hz: 50}\nestimator: {type: ekf}\nevents:\n",
                    "estimator.type", "sensors.baro.rate_hz 50 Hz > sensors.imu.rate_hz 20 Hz"},
        BadScenario{"servo_bandwidth_absurd", "events:\n",
                    "actuators:\n  all: {natural_frequency_rad_s: 1e9, damping: 0.7}\nevents:\n",
                    "actuators.all.natural_frequency_rad_s", "must be <= 10000"},
        BadScenario{"window_between_samples",
                    "window_start_s: 5           # after the first 5 s of hover (settling of the mass estimate)\n"
                    "  window_end_s: 50",
                    "window_start_s: 5.001\n  window_end_s: 5.005", "metrics.window_end_s", "holds no control sample"}),
    [](const ::testing::TestParamInfo<BadScenario>& info) { return std::string(info.param.name); });

TEST(ScenarioTest, DesignModelIsApartFromThePlant) {
  // The plant stays the scenario's set; the controllers see the design set, scaled.
  const std::string path = SourcePath("scenarios/simulation_1.yaml");
  const Scenario nominal = LoadScenario(path);
  EXPECT_EQ(nominal.design_parameters.values, nominal.parameters.values);
  const Scenario wrong =
      LoadScenario(path, {"controller.design_parameter_scale={inertia_xx: 1.2, rotor_time_constant: 0.8}"});
  EXPECT_EQ(wrong.parameters.values, nominal.parameters.values);
  namespace pp = plant::parameter;
  EXPECT_DOUBLE_EQ(wrong.design_parameters.values(pp::kInertiaXx), 1.2 * nominal.parameters.values(pp::kInertiaXx));
  EXPECT_DOUBLE_EQ(wrong.design_parameters.values(pp::kRotorTimeConstant),
                   0.8 * nominal.parameters.values(pp::kRotorTimeConstant));
  for (int i = 0; i < kNumParameters; ++i) {
    if (i == pp::kInertiaXx || i == pp::kRotorTimeConstant) continue;
    EXPECT_EQ(wrong.design_parameters.values(i), nominal.parameters.values(i)) << i;
  }
  ASSERT_EQ(wrong.design_parameter_scale.size(), 2u);
  EXPECT_EQ(wrong.design_parameter_scale[0].first, "inertia_xx");
  // Another set as the design model; the initial trim is still the plant's.
  const Scenario other = LoadScenario(path, {"controller.design_parameters=xcell60"});
  EXPECT_EQ(other.design_parameters.name, "xcell60");
  EXPECT_EQ(other.initial_state, nominal.initial_state);
  // The controller's design model follows: a backstepping controller built on a heavier
  // roll inertia flies differently from the nominal one.
  const Scenario short_nominal = LoadScenario(path, {"duration_s=15"});
  const Scenario short_wrong =
      LoadScenario(path, {"duration_s=15", "controller.design_parameter_scale.inertia_xx=1.5"});
  auto fly = [](const Scenario& s) {
    const std::unique_ptr<Controller> c = MakeScenarioController(s, "backstepping");
    return SimulateScenario(s, *c);
  };
  EXPECT_NE(fly(short_nominal).final_state, fly(short_wrong).final_state);
}

TEST(ScenarioTest, PlantParametersChangeThePlantNotTheDesignModel) {
  const std::string path = SourcePath("scenarios/simulation_1.yaml");
  const Scenario nominal = LoadScenario(path);
  const Scenario heavy = LoadScenario(path, {"plant_parameters={mass: 8.5, inertia_zz: 0.5}"});
  namespace pp = plant::parameter;
  EXPECT_EQ(heavy.parameters.values(pp::kMass), 8.5);
  EXPECT_EQ(heavy.parameters.values(pp::kInertiaZz), 0.5);
  EXPECT_EQ(heavy.design_parameters.values, nominal.parameters.values);  // the controllers still believe the set
  ASSERT_EQ(heavy.plant_parameters.size(), 2u);
  EXPECT_EQ(heavy.plant_parameters[0], (std::pair<std::string, double>{"mass", 8.5}));
  // The simulator flies the true plant: heavier than the PID's collective feedforward
  // (the set's mass), it sags further below the reference.
  auto altitude_error = [&](const std::string& mass) {
    const Scenario s =
        LoadScenario(path, {"duration_s=5", "metrics.window_start_s=0", "plant_parameters.mass=" + mass});
    return SimulateScenario(s, *MakeScenarioController(s, "pid")).metrics.max_altitude_error_m;
  };
  EXPECT_GT(altitude_error("8.5"), 2.0 * altitude_error("7.495"));
  // Unknown names and values outside the physical range are errors at the key.
  for (const auto& [override_text, message] : std::vector<std::pair<std::string, std::string>>{
           {"plant_parameters.mas=8", "plant_parameters.mas: not a parameter of the helicopter model"},
           {"plant_parameters.mass=-1", "plant_parameters.mass"},
           {"plant_parameters=3", "plant_parameters: expected a map"}}) {
    try {
      LoadScenario(path, {override_text});
      ADD_FAILURE() << override_text << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

TEST(ScenarioTest, BadOverridesAreNamed) {
  const std::string s1 = SourcePath("scenarios/simulation_2.yaml");
  std::string m = LoadError(s1, {"wind.gust.magnitud=11"});
  EXPECT_NE(m.find("--set wind.gust.magnitud=11"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown key (expected one of: shape, axes, start_s, magnitude"), std::string::npos) << m;
  m = LoadError(s1, {"wind.gust.magnitude=strong"});
  EXPECT_NE(m.find("--set wind.gust.magnitude=strong"), std::string::npos) << m;
  EXPECT_NE(m.find("expected a number, got 'strong'"), std::string::npos) << m;
  m = LoadError(s1, {"duration_s"});
  EXPECT_NE(m.find("expected KEY=VALUE"), std::string::npos) << m;
  m = LoadError(s1, {"events.3.time_s=1"});
  EXPECT_FALSE(m.empty());
  m = LoadError(s1, {"no_such_section.value=1"});
  EXPECT_NE(m.find("--set no_such_section.value=1"), std::string::npos) << m;
  // An override into a file whose top level is a scalar (found by fuzz/scenario_fuzz.cc: yaml-cpp's
  // own exception escaped).
  const std::string scalar = testing::WriteText("scenario_scalar_top_level.yaml", "just a scalar\n");
  m = LoadError(scalar, {"duration_s=5"});
  EXPECT_NE(m.find("--set duration_s=5: 'duration_s' is inside a value that is not a map"), std::string::npos) << m;
  // A section that is a scalar ("type:hover" without a space is one string; also fuzz-found).
  const std::string text = "name: s\nduration_s: 1\nparameters: zhou2017_reconstructed\nreference: type:hover\n";
  m = LoadError(testing::WriteText("scenario_scalar_reference.yaml", text));
  EXPECT_NE(m.find(":4:12: reference: expected a map of keys"), std::string::npos) << m;
  // Gains are checked when the scenario is loaded, those of every controller it lists.
  m = LoadError(s1, {"controller.gains.pid.kp_zz_per_m=1"});
  EXPECT_NE(m.find("--set controller.gains.pid.kp_zz_per_m=1: controller.gains.pid.kp_zz_per_m: unknown gain"),
            std::string::npos)
      << m;
  m = LoadError(s1, {"controller.name=pid", "controller.gains.backstepping={k1: 1}"});
  EXPECT_NE(m.find("--set controller.gains.backstepping={k1: 1}: controller.gains.backstepping."), std::string::npos)
      << m;
  EXPECT_NE(m.find("missing gain"), std::string::npos) << m;
  // A key path that ends in a dot, or an override that puts a number where a map is.
  m = LoadError(s1, {"duration_s.=1"});
  EXPECT_NE(m.find("empty component in key 'duration_s.'"), std::string::npos) << m;
  m = LoadError(s1, {"reference=5"});
  EXPECT_NE(m.find("--set reference=5: reference: expected a map of keys"), std::string::npos) << m;
  m = LoadError(s1, {"wind={? [a, b]: 1}"});
  EXPECT_NE(m.find("a key must be a name, not a list or a map"), std::string::npos) << m;
}

TEST(ScenarioTest, HeliSimWritesNoOutputOnBadInput) {
  const std::string log = testing::TempPath("bad.csv"), summary = testing::TempPath("bad.json");
  const std::string outputs = " --log " + log + " --summary " + summary;
  const std::string bad = Variant("cli_bad", "duration_s: 50", "duration_s: -1");
  for (const std::string& args :
       {"sim " + bad + outputs,
        "sim " + SourcePath("scenarios/simulation_1.yaml") + " --set wind.gust.magnitud=3" + outputs,
        "sim " + SourcePath("scenarios/simulation_1.yaml") + " --controller nope" + outputs,
        "gust-sweep " + SourcePath("scenarios/simulation_1.yaml") + " --json " + summary}) {
    std::remove(log.c_str());
    std::remove(summary.c_str());
    std::string err;
    EXPECT_EQ(RunHeli(args, &err), 2) << args;
    EXPECT_FALSE(err.empty());
    EXPECT_FALSE(FileExists(log)) << args;
    EXPECT_FALSE(FileExists(summary)) << args;
  }
}

}  // namespace
}  // namespace heli
