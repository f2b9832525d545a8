// Writes the replay trace (firmware/trace/heli_trace.h) as C: the simulator flies a
// scenario (simulation_1_realistic at a 400 Hz control rate by default), and each control
// tick's sensor samples and reference go into arrays, with the configs of the controllers
// that replay them (the scenario's gains, its EKF and its design model).
//
//   heli_trace_generator SCENARIO OUT.c [--duration S] [--set KEY=VALUE ...]
//
// The samples are read back from the log the simulator writes (its sensor columns hold the
// latest measurement of each sensor) by the replay's rule (runtime/scenario/replay.h
// NewSamplesAt: a sensor has a new sample at a tick when its columns change); a GNSS fix is
// valid `latency_s` before its delivery, on its clock's grid.
// Deterministic: the same scenario gives the same file, byte for byte (hexadecimal floats).
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "firmware/trace/heli_trace.h"
#include "flight/c_api/heli_flight.h"
#include "flight/c_api/heli_flight_config.h"
#include "runtime/control/backstepping_controller.h"
#include "runtime/control/pid_controller.h"
#include "runtime/estimation/ins_ekf.h"
#include "runtime/scenario/replay.h"
#include "runtime/scenario/scenario.h"
#include "runtime/simulation/simulator.h"

namespace heli {
namespace {

namespace st = plant::state;

class RowRecorder final : public FlightRecorder {
 public:
  void Record(const std::vector<double>& row) override { rows.push_back(row); }
  std::vector<std::vector<double>> rows;
};

int Column(const std::vector<LogChannel>& columns, const std::string& name) {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i].name == name) return static_cast<int>(i);
  }
  throw InputError("trace generator: the log has no column " + name);
}

// The sim log's sensor columns as a replay reads them (runtime/scenario/replay.h), so that
// the trace takes a sensor's new samples by the replay's rule.
ReplayLog SensorColumns(const std::vector<LogChannel>& columns, const std::vector<std::vector<double>>& rows) {
  ReplayLog log;
  auto take = [&](const std::string& name, std::vector<double>* values) {
    const int c = Column(columns, name);
    for (const std::vector<double>& row : rows) values->push_back(row[c]);
  };
  take("time", &log.time_s);
  const char* const axes[3] = {"x", "y", "z"};
  const char* const ned[3] = {"north", "east", "down"};
  for (int i = 0; i < 3; ++i) {
    take(std::string("gyro_") + axes[i], &log.gyro_rad_s[i]);
    take(std::string("accel_") + axes[i], &log.accel_mps2[i]);
    take(std::string("gnss_") + ned[i], &log.gnss_position_ned_m[i]);
    take(std::string("gnss_v_") + ned[i], &log.gnss_velocity_ned_mps[i]);
  }
  take("gnss_time", &log.gnss_time_s);
  take("baro_altitude", &log.baro_altitude_m);
  take("heading", &log.heading_rad);
  return log;
}

std::string Hex(double value) {
  if (std::isinf(value)) return value > 0 ? "INFINITY" : "-INFINITY";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%a", value);
  return buffer;
}
std::string HexFloat(double value) { return Hex(static_cast<float>(value)) + "f"; }

// Every field of the config as C assignments (the fields heli_flight.h declares).
void WriteConfig(std::FILE* out, const heli_flight_config& c) {
  auto field = [&](const char* name, double value) { std::fprintf(out, "  c->%s = %s;\n", name, Hex(value).c_str()); };
  auto integer = [&](const char* name, const char* type, int value) {
    std::fprintf(out, "  c->%s = (%s)%d;\n", name, type, value);
  };
  auto array = [&](const char* name, const double* values, int n) {
    for (int i = 0; i < n; ++i) std::fprintf(out, "  c->%s[%d] = %s;\n", name, i, Hex(values[i]).c_str());
  };
#define HELI_FIELD(path) field(#path, c.path)
  integer("controller", "heli_flight_controller_kind", c.controller);
  integer("precision", "heli_flight_precision", c.precision);
  HELI_FIELD(control_period_s);
  integer("controller_substeps", "int", c.controller_substeps);
  HELI_FIELD(input_limit);
  HELI_FIELD(pid.collective_trim);
  HELI_FIELD(pid.kp_z), HELI_FIELD(pid.ki_z), HELI_FIELD(pid.kd_z);
  HELI_FIELD(pid.kp_x), HELI_FIELD(pid.ki_x), HELI_FIELD(pid.kd_x);
  HELI_FIELD(pid.k_pitch), HELI_FIELD(pid.k_pitch_rate);
  HELI_FIELD(pid.kp_y), HELI_FIELD(pid.ki_y), HELI_FIELD(pid.kd_y);
  HELI_FIELD(pid.k_roll), HELI_FIELD(pid.k_roll_rate);
  HELI_FIELD(pid.kp_yaw), HELI_FIELD(pid.ki_yaw), HELI_FIELD(pid.kd_yaw);
  const heli_flight_backstepping_gains& b = c.backstepping;
  integer("backstepping.networks", "heli_flight_networks", b.networks);
  integer("backstepping.derivatives", "heli_flight_derivative_source", b.derivatives);
  integer("backstepping.mass_estimator", "heli_flight_mass_estimator", b.mass_estimator);
  array("backstepping.parameters", b.parameters, HELI_FLIGHT_NUM_BACKSTEPPING_PARAMETERS);
  HELI_FIELD(backstepping.initial_mass_estimate_kg);
  HELI_FIELD(backstepping.min_mass_estimate_kg);
  HELI_FIELD(backstepping.max_mass_estimate_kg);
  array("backstepping.initial_gamma_hat", b.initial_gamma_hat, 4);
  array("backstepping.max_gamma_hat", b.max_gamma_hat, 4);
  array("backstepping.weight_rate", b.weight_rate, 4);
  array("backstepping.weight_leakage", b.weight_leakage, 4);
#define HELI_FILTER(f)                                                                    \
  HELI_FIELD(backstepping.f.natural_frequency_rad_s), HELI_FIELD(backstepping.f.damping), \
      HELI_FIELD(backstepping.f.magnitude_limit), HELI_FIELD(backstepping.f.rate_limit)
  HELI_FILTER(filter_v);
  HELI_FILTER(filter_r);
  HELI_FILTER(filter_psi);
#undef HELI_FILTER
  HELI_FIELD(backstepping.air_density), HELI_FIELD(backstepping.rotor_radius), HELI_FIELD(backstepping.rotor_speed);
  HELI_FIELD(backstepping.thrust_gain_k1), HELI_FIELD(backstepping.collective_gain);
  HELI_FIELD(backstepping.collective_offset);
  HELI_FIELD(backstepping.force_balance.filter_time_constant_s);
  HELI_FIELD(backstepping.force_balance.excitation_time_constant_s);
  HELI_FIELD(backstepping.force_balance.excitation_threshold);
  HELI_FIELD(backstepping.force_balance.forgetting_per_s);
  HELI_FIELD(backstepping.force_balance.force_noise_n);
  HELI_FIELD(backstepping.force_balance.adaptation_rate_per_s);
  HELI_FIELD(backstepping.force_balance.wind_gain_per_s);
  HELI_FIELD(backstepping.force_balance.initial_mass_std_kg);
  HELI_FIELD(backstepping.force_balance.initial_wind_std_mps);
  HELI_FIELD(backstepping.force_balance.max_mass_std_kg);
  HELI_FIELD(backstepping.force_balance.gravity_mps2);
  integer("backstepping.disturbance_compensation", "int", b.disturbance_compensation);
  HELI_FIELD(backstepping.disturbance_observer_bandwidth_rad_s);
  HELI_FIELD(backstepping.disturbance_compensation_limit_mps2);
  array("design_parameters", c.design_parameters, HELI_FLIGHT_NUM_PLANT_PARAMETERS);
  HELI_FIELD(ekf.gravity_mps2);
  HELI_FIELD(ekf.gyro_noise_density_rad_s_sqrt_hz), HELI_FIELD(ekf.accel_noise_density_mps2_sqrt_hz);
  HELI_FIELD(ekf.gyro_bias_random_walk_rad_s2_sqrt_hz), HELI_FIELD(ekf.accel_bias_random_walk_mps3_sqrt_hz);
  HELI_FIELD(ekf.baro_bias_random_walk_m_sqrt_s);
  HELI_FIELD(ekf.gnss_position_std_horizontal_m), HELI_FIELD(ekf.gnss_position_std_vertical_m);
  HELI_FIELD(ekf.gnss_velocity_std_horizontal_mps), HELI_FIELD(ekf.gnss_velocity_std_vertical_mps);
  HELI_FIELD(ekf.baro_std_m), HELI_FIELD(ekf.heading_std_rad);
  HELI_FIELD(ekf.initial_gyro_bias_std_rad_s), HELI_FIELD(ekf.initial_accel_bias_std_mps2);
  HELI_FIELD(ekf.initial_baro_bias_std_m);
  HELI_FIELD(ekf.gate_gnss_position), HELI_FIELD(ekf.gate_gnss_velocity);
  HELI_FIELD(ekf.gate_baro), HELI_FIELD(ekf.gate_heading);
  integer("ekf.history_length", "int", c.ekf.history_length);
  HELI_FIELD(ekf.max_imu_interval_s);
  HELI_FIELD(ekf.output_time_constant_s);
  integer("ekf.observer_substeps", "int", c.ekf.observer_substeps);
  HELI_FIELD(initial.time_s);
  array("initial.position_ned_m", c.initial.position_ned_m, 3);
  array("initial.velocity_ned_mps", c.initial.velocity_ned_mps, 3);
  array("initial.euler_rad", c.initial.euler_rad, 3);
  array("initial.position_std_m", c.initial.position_std_m, 3);
  array("initial.velocity_std_mps", c.initial.velocity_std_mps, 3);
  HELI_FIELD(initial.tilt_std_rad), HELI_FIELD(initial.yaw_std_rad);
  array("initial.rotor_states", c.initial.rotor_states, HELI_FLIGHT_NUM_ROTOR_STATES);
#undef HELI_FIELD
}

// The part of a config every controller shares: the loop, the EKF, the design model and the
// initial estimate (as StateEstimation starts the filter: truth + error, standard
// deviations the error's magnitude above floors).
heli_flight_config SharedConfig(const Scenario& s) {
  heli_flight_config c;
  heli_flight_default_config(&c);
  const SimulationOptions& o = s.simulation;
  flight::StepOptions step;
  step.period_s = o.control_period_s;
  step.substeps = o.plant_substeps;
  step.input_limit = o.input_limit;
  flight::FillConfig(step, &c);
  flight::StateEstimatorOptions e;
  e.ekf = EstimatorOptionsFor(o.estimation.sensors, s.parameters.values(plant::parameter::kGravity));
  e.output_time_constant_s = o.estimation.output_time_constant_s;
  e.control_period_s = o.control_period_s;
  e.observer_substeps = o.plant_substeps;
  flight::FillConfig(e, &c);
  for (int i = 0; i < kNumParameters; ++i) c.design_parameters[i] = s.design_parameters.values(i);
  const InitialEstimateError& error = o.estimation.initial_error;
  const StateVector& x0 = s.initial_state;
  for (int i = 0; i < 3; ++i) {
    c.initial.position_ned_m[i] = x0(st::kNorth + i) + error.position_m(i);
    c.initial.velocity_ned_mps[i] = x0(st::kVNorth + i) + error.velocity_mps(i);
    c.initial.euler_rad[i] = x0(st::kRoll + i) + error.attitude_rad(i);
    c.initial.position_std_m[i] = std::max(std::abs(error.position_m(i)), 0.1);
    c.initial.velocity_std_mps[i] = std::max(std::abs(error.velocity_mps(i)), 0.05);
  }
  c.initial.tilt_std_rad = std::max(0.01, std::max(std::abs(error.attitude_rad(0)), std::abs(error.attitude_rad(1))));
  c.initial.yaw_std_rad = std::max(0.02, std::abs(error.attitude_rad(2)));
  for (int i = 0; i < flight::kRotorObserverStates; ++i) {
    c.initial.rotor_states[i] = x0(flight::kRotorObserverPlantIndex[i]);
  }
  return c;
}

// `lyapunov`: the paper's mass law instead of the scenario's estimator; `substeps`: the
// controller's RK4 steps per period (0: the scenario's).
heli_flight_config BacksteppingConfig(const Scenario& s, const std::string& name, bool lyapunov = false,
                                      int substeps = 0) {
  heli_flight_config c = SharedConfig(s);
  const std::unique_ptr<Controller> controller = MakeScenarioController(s, name);
  const auto* backstepping = dynamic_cast<const BacksteppingController*>(controller.get());
  if (backstepping == nullptr) throw InputError("trace generator: " + name + " is not a backstepping controller");
  c.controller = HELI_FLIGHT_CONTROLLER_BACKSTEPPING;
  flight::BacksteppingSettings settings = backstepping->settings();
  if (lyapunov) settings.mass_estimator = flight::MassEstimator::kLyapunov;
  flight::FillConfig(settings, &c);
  if (substeps > 0) c.controller_substeps = substeps;
  return c;
}

heli_flight_config PidConfig(const Scenario& s) {
  heli_flight_config c = SharedConfig(s);
  const std::unique_ptr<Controller> controller = MakeScenarioController(s, "pid");
  const auto* pid = dynamic_cast<const PidController*>(controller.get());
  if (pid == nullptr) throw InputError("trace generator: pid is not the PID controller");
  c.controller = HELI_FLIGHT_CONTROLLER_PID;
  flight::FillConfig(pid->gains(), &c);
  return c;
}

int Run(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: heli_trace_generator SCENARIO OUT.c [--duration S] [--set KEY=VALUE ...]\n");
    return 2;
  }
  const std::string scenario_path = argv[1], out_path = argv[2];
  double duration_s = 3.0;
  std::vector<std::string> overrides;
  for (int i = 3; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--duration" && i + 1 < argc) {
      duration_s = std::stod(argv[++i]);
    } else if (arg == "--set" && i + 1 < argc) {
      overrides.push_back(argv[++i]);
    } else {
      std::fprintf(stderr, "heli_trace_generator: unknown argument %s\n", arg.c_str());
      return 2;
    }
  }
  overrides.push_back("duration_s=" + std::to_string(duration_s));
  const Scenario scenario = LoadScenario(scenario_path, overrides);
  std::vector<std::string> analytic_overrides = overrides;
  analytic_overrides.push_back("controller.derivatives=analytic");
  const Scenario analytic = LoadScenario(scenario_path, analytic_overrides);

  // The flight the trace records: the scenario's controller.
  const std::unique_ptr<Controller> flown = MakeScenarioController(scenario);
  RowRecorder recorder;
  const SimulationResult result = SimulateScenario(scenario, *flown, &recorder);
  if (result.diverged) throw NumericalError("trace generator: the flight diverged: " + result.divergence_cause);
  const std::vector<LogChannel> columns = FlightLogColumns(*flown, scenario.simulation);
  const ReplayLog log = SensorColumns(columns, recorder.rows);
  const double period = scenario.simulation.control_period_s;
  const GnssOptions& gnss_options = scenario.simulation.estimation.sensors.gnss;
  const int ticks = static_cast<int>(std::lround(duration_s / period));
  if (static_cast<int>(recorder.rows.size()) < ticks) throw NumericalError("trace generator: short log");

  std::FILE* out = std::fopen(out_path.c_str(), "w");
  if (out == nullptr) throw InputError("trace generator: cannot write " + out_path);
  std::fprintf(out,
               "/* Generated by heli_trace_generator from %s (duration %g s) - do not edit.\n"
               " * firmware/trace/trace_generator.cc; docs/flight.md. */\n"
               "#include <math.h>\n\n#include \"firmware/trace/heli_trace.h\"\n\n",
               scenario.name.c_str(), duration_s);
  std::fprintf(out, "const double kHeliTracePeriod_s = %s;\nconst int kHeliTraceTicks = %d;\n\n", Hex(period).c_str(),
               ticks);
  std::string valid = "HELI_TRACE_DATA const uint8_t kHeliTraceValid[] = {";
  std::string imu_text, gnss_text, baro_text, heading_text, reference_text;
  int counts[4] = {0, 0, 0, 0};
  for (int k = 0; k < ticks; ++k) {
    const double t = k * period;
    if (std::abs(log.time_s[k] - t) > 1e-9) throw NumericalError("trace generator: log rows off the tick grid");
    const RowSamples samples = NewSamplesAt(log, k);
    unsigned bits = 0;
    char buffer[512];
    if (samples.imu) {
      bits |= HELI_FLIGHT_SAMPLE_IMU;
      std::snprintf(buffer, sizeof(buffer), "    {{%s, %s, %s}, {%s, %s, %s}},\n",
                    HexFloat(log.gyro_rad_s[0][k]).c_str(), HexFloat(log.gyro_rad_s[1][k]).c_str(),
                    HexFloat(log.gyro_rad_s[2][k]).c_str(), HexFloat(log.accel_mps2[0][k]).c_str(),
                    HexFloat(log.accel_mps2[1][k]).c_str(), HexFloat(log.accel_mps2[2][k]).c_str());
      imu_text += buffer;
      ++counts[0];
    }
    if (samples.gnss) {
      bits |= HELI_FLIGHT_SAMPLE_GNSS;
      const double valid_s =
          std::floor((t - gnss_options.latency_s + 1e-9) * gnss_options.rate_hz) / gnss_options.rate_hz;
      const auto& p = log.gnss_position_ned_m;
      const auto& v = log.gnss_velocity_ned_mps;
      std::snprintf(buffer, sizeof(buffer), "    {%s, {%s, %s, %s}, {%s, %s, %s}},\n", Hex(valid_s).c_str(),
                    HexFloat(p[0][k]).c_str(), HexFloat(p[1][k]).c_str(), HexFloat(p[2][k]).c_str(),
                    HexFloat(v[0][k]).c_str(), HexFloat(v[1][k]).c_str(), HexFloat(v[2][k]).c_str());
      gnss_text += buffer;
      ++counts[1];
    }
    if (samples.baro) {
      bits |= HELI_FLIGHT_SAMPLE_BARO;
      baro_text += "    " + HexFloat(log.baro_altitude_m[k]) + ",\n";
      ++counts[2];
    }
    if (samples.heading) {
      bits |= HELI_FLIGHT_SAMPLE_HEADING;
      heading_text += "    " + HexFloat(log.heading_rad[k]) + ",\n";
      ++counts[3];
    }
    valid += (k % 32 == 0 ? "\n    " : " ") + std::to_string(bits) + ",";
    const ReferenceSample r = scenario.reference->Evaluate(t);
    float values[19];
    for (int i = 0; i < 3; ++i) {
      values[i] = static_cast<float>(r.position(i));
      values[3 + i] = static_cast<float>(r.velocity(i));
      values[6 + i] = static_cast<float>(r.acceleration(i));
      values[9 + i] = static_cast<float>(r.jerk(i));
      values[12 + i] = static_cast<float>(r.snap(i));
    }
    values[15] = static_cast<float>(r.yaw), values[16] = static_cast<float>(r.yaw_rate);
    values[17] = static_cast<float>(r.yaw_acceleration), values[18] = static_cast<float>(r.yaw_jerk);
    reference_text += "    {" + Hex(t) + ", {";
    for (int g = 0; g < 5; ++g) {
      std::string group;
      for (int i = 0; i < 3; ++i) group += (i > 0 ? ", " : "") + HexFloat(values[3 * g + i]);
      reference_text += group + (g < 4 ? "}, {" : "}, ");
    }
    for (int i = 15; i < 19; ++i) reference_text += HexFloat(values[i]) + (i < 18 ? ", " : "},\n");
  }
  // C has no empty arrays: a sensor without samples gets one unused entry.
  if (counts[0] == 0) imu_text = "    {{0}, {0}},\n";
  if (counts[1] == 0) gnss_text = "    {0},\n";
  if (counts[2] == 0) baro_text = "    0,\n";
  if (counts[3] == 0) heading_text = "    0,\n";
  std::fprintf(out, "%s\n};\n\n", valid.c_str());
  std::fprintf(out, "HELI_TRACE_DATA const heli_trace_imu kHeliTraceImu[] = {\n%s};\n\n", imu_text.c_str());
  std::fprintf(out, "HELI_TRACE_DATA const heli_trace_gnss kHeliTraceGnss[] = {\n%s};\n\n", gnss_text.c_str());
  std::fprintf(out, "HELI_TRACE_DATA const float kHeliTraceBaro[] = {\n%s};\n\n", baro_text.c_str());
  std::fprintf(out, "HELI_TRACE_DATA const float kHeliTraceHeading[] = {\n%s};\n\n", heading_text.c_str());
  std::fprintf(out, "HELI_TRACE_DATA const heli_flight_reference kHeliTraceReference[] = {\n%s};\n\n",
               reference_text.c_str());

  // The scenario's controllers (the force-balance mass estimator), then the paper's laws
  // (Lyapunov mass estimate) with the scenario's 2 RK4 substeps and with 1.
  const char* const names[] = {"backstepping",
                               "backstepping_full_weights",
                               "backstepping_analytic",
                               "pid",
                               "backstepping_lyapunov",
                               "backstepping_full_weights_lyapunov",
                               "backstepping_lyapunov_1_substep",
                               "backstepping_full_weights_lyapunov_1_substep"};
  const heli_flight_config configs[] = {BacksteppingConfig(scenario, "backstepping"),
                                        BacksteppingConfig(scenario, "backstepping_full_weights"),
                                        BacksteppingConfig(analytic, "backstepping"),
                                        PidConfig(scenario),
                                        BacksteppingConfig(scenario, "backstepping", true),
                                        BacksteppingConfig(scenario, "backstepping_full_weights", true),
                                        BacksteppingConfig(scenario, "backstepping", true, 1),
                                        BacksteppingConfig(scenario, "backstepping_full_weights", true, 1)};
  static_assert(sizeof(names) / sizeof(names[0]) == HELI_TRACE_NUM_CONFIGS, "heli_trace.h: configs");
  static_assert(sizeof(configs) / sizeof(configs[0]) == HELI_TRACE_NUM_CONFIGS, "heli_trace.h: configs");
  std::fprintf(out, "const char* const kHeliTraceConfigNames[HELI_TRACE_NUM_CONFIGS] = {");
  for (int i = 0; i < HELI_TRACE_NUM_CONFIGS; ++i) std::fprintf(out, "%s\"%s\"", i > 0 ? ", " : "", names[i]);
  std::fprintf(out, "};\n\n");
  for (int i = 0; i < HELI_TRACE_NUM_CONFIGS; ++i) {
    std::fprintf(out, "static void Config%d(heli_flight_config* c) {  /* %s */\n", i, names[i]);
    WriteConfig(out, configs[i]);
    std::fprintf(out, "}\n\n");
  }
  std::fprintf(out, "void heli_trace_config(int index, heli_flight_config* config) {\n");
  std::fprintf(out, "  heli_flight_default_config(config);\n  switch (index) {\n");
  for (int i = 0; i < HELI_TRACE_NUM_CONFIGS; ++i) std::fprintf(out, "    case %d: Config%d(config); break;\n", i, i);
  std::fprintf(out, "    default: break;\n  }\n}\n");
  const bool ok = std::fclose(out) == 0;
  if (!ok) throw InputError("trace generator: cannot write " + out_path);
  std::printf("heli_trace_generator: %d ticks of %g s: %d IMU, %d GNSS, %d baro, %d heading samples -> %s\n", ticks,
              period, counts[0], counts[1], counts[2], counts[3], out_path.c_str());
  return 0;
}

}  // namespace
}  // namespace heli

int main(int argc, char** argv) {
  try {
    return heli::Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
