// heli replay LOG --mapping MAP --config SCENARIO --out OUT.csv [--summary S.json]
// [--estimator-only] [--set KEY=VALUE ...]: a logged flight's sensor samples through the
// flight library offline (runtime/scenario/replay.h), as PX4's ekf2 replay; writes the
// estimates, commands and health flags per sample.  docs/flight.md, "Replay".
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/heli/commands.h"
#include "identification/logs/flight_log_reader.h"
#include "identification/logs/log_mapping.h"
#include "runtime/io/command_outputs.h"
#include "runtime/io/json_text.h"
#include "runtime/scenario/replay.h"
#include "runtime/simulation/flight_log_writer.h"

namespace heli {
namespace cli {
namespace {

struct ReplayArgs {
  std::string log;
  std::string mapping;
  std::string scenario;
  std::string out;
  std::string summary;
  ReplayOptions options;
  bool estimator_only = false;
  std::vector<std::string> overrides;
};

// The mapped signals of `log` into the replay's columns (a signal not mapped stays empty).
ReplayLog ReplayLogOf(const ident::FlightLog& log) {
  ReplayLog r;
  r.time_s = log.time;
  auto take = [&](const char* name, std::vector<double>* column) {
    if (const ident::LogSignal* s = log.Find(name)) *column = s->values;
  };
  const char* const gyro[3] = {"roll_rate", "pitch_rate", "yaw_rate"};
  const char* const accel[3] = {"accel_x", "accel_y", "accel_z"};
  const char* const position[3] = {"gnss_north", "gnss_east", "gnss_down"};
  const char* const velocity[3] = {"gnss_v_north", "gnss_v_east", "gnss_v_down"};
  for (int i = 0; i < 3; ++i) {
    take(gyro[i], &r.gyro_rad_s[i]);
    take(accel[i], &r.accel_mps2[i]);
    take(position[i], &r.gnss_position_ned_m[i]);
    take(velocity[i], &r.gnss_velocity_ned_mps[i]);
  }
  take("gnss_time", &r.gnss_time_s);
  take("baro_altitude", &r.baro_altitude_m);
  take("heading", &r.heading_rad);
  const char* const euler[3] = {"roll", "pitch", "yaw"};
  for (int i = 0; i < 3; ++i) take(euler[i], &r.log_euler_rad[i]);
  return r;
}

void Run(const ReplayArgs& args) {
  // Every input is read and checked before any output is opened.
  const ident::LogMapping mapping = ident::LoadLogMapping(args.mapping);
  const ident::FlightLog log = ident::LoadFlightLog(args.log, mapping);
  const Scenario scenario = LoadScenario(args.scenario, args.overrides);
  ReplayOptions options = args.options;
  options.controller = !args.estimator_only;
  const ReplayLog replay_log = ReplayLogOf(log);
  const bool log_attitude = !replay_log.log_euler_rad[0].empty();
  CommandOutputs output_files({args.log, args.mapping, args.scenario});
  std::ostream* out_file = output_files.File("--out", args.out);
  std::ostream* summary_file = output_files.File("--summary", args.summary);
  CsvFlightRecorder recorder(out_file, ReplayColumns(options, log_attitude),
                             {{"replay of", args.log}, {"mapping", args.mapping}, {"scenario", args.scenario}});
  const ReplayResult result = Replay(scenario, replay_log, options, &recorder);
  const AttitudeDifference& d = result.attitude_difference;
  if (summary_file) {
    nlohmann::ordered_json json;
    json["log"] = args.log;
    json["scenario"] = scenario.name;
    json["controller"] = result.controller;
    json["rows"] = result.rows;
    json["imu_samples"] = result.imu_samples;
    json["gnss_fixes"] = result.gnss_fixes;
    json["baro_samples"] = result.baro_samples;
    json["heading_samples"] = result.heading_samples;
    json["rows_saturated"] = result.rows_saturated;
    json["estimator_health"] = result.estimator_health;
    json["controller_health"] = result.controller_health;
    if (log_attitude) {
      nlohmann::ordered_json a;
      a["from_s"] = options.compare_after_s;
      a["rows"] = d.rows;
      const char* const names[3] = {"roll", "pitch", "yaw"};
      for (int i = 0; i < 3; ++i) a[std::string("rms_") + names[i] + "_rad"] = d.rms_rad[i];
      for (int i = 0; i < 3; ++i) a[std::string("max_") + names[i] + "_rad"] = d.max_rad[i];
      json["attitude_minus_log"] = a;
    }
    *summary_file << JsonText(json, 2) << "\n";
  }
  output_files.Commit();
  std::printf("replay: %ld rows (%ld IMU, %ld GNSS, %ld baro, %ld heading samples)%s%s -> %s\n", result.rows,
              result.imu_samples, result.gnss_fixes, result.baro_samples, result.heading_samples,
              result.controller.empty() ? "" : ", controller ", result.controller.c_str(), args.out.c_str());
  if (log_attitude) {
    const double deg = 180.0 / M_PI;
    std::printf(
        "replay: attitude - the log's from %g s: roll RMS %.2f max %.2f, pitch RMS %.2f max %.2f, yaw RMS %.2f max "
        "%.2f deg\n",
        options.compare_after_s, d.rms_rad[0] * deg, d.max_rad[0] * deg, d.rms_rad[1] * deg, d.max_rad[1] * deg,
        d.rms_rad[2] * deg, d.max_rad[2] * deg);
  }
  if (result.rows_saturated > 0) {
    std::printf("replay: SATURATED: the commands hit the input limit on %ld of %ld rows\n", result.rows_saturated,
                result.rows);
  }
  if (result.estimator_health != 0 || result.controller_health != 0) {
    std::printf("replay: UNHEALTHY: health flags estimator 0x%x, controller 0x%x (flight/status.h)\n",
                static_cast<unsigned>(result.estimator_health), static_cast<unsigned>(result.controller_health));
  }
}

}  // namespace

void AddReplayCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "replay", "Feed a log's sensor samples through the flight library's estimator and controller offline");
  auto args = std::make_shared<ReplayArgs>();
  command->add_option("log", args->log, "flight log (CSV, MAT or ULog)")->required();
  command->add_option("--mapping", args->mapping, "log mapping (identification/mappings/*.yaml)")->required();
  command->add_option("--config", args->scenario, "scenario: the estimator, controller, gains and reference")
      ->required();
  command->add_option("--out", args->out, "write the replayed estimates, commands and health flags (CSV)")->required();
  command->add_option("--summary", args->summary, "write the summary (JSON)");
  command->add_flag("--estimator-only", args->estimator_only,
                    "run the estimator alone (the log's commands are not this controller's)");
  command
      ->add_option("--hold-position-hz", args->options.hold_position_hz,
                   "a log without GNSS: fuse a zero position and velocity fix at this rate (the vehicle held "
                   "about its start, with the scenario's GNSS accuracies; 0: off)")
      ->capture_default_str();
  command
      ->add_option("--align-s", args->options.align_s,
                   "start level with the log's mean accelerometer over these first seconds, yaw the log's own "
                   "(0: the scenario's initial estimate)")
      ->capture_default_str();
  command
      ->add_option("--compare-after-s", args->options.compare_after_s,
                   "compare the attitude with the log's own (mapped roll, pitch, yaw) from this time on")
      ->capture_default_str();
  command->add_option("--set", args->overrides, "override a scenario field: KEY=VALUE (dotted key), repeatable");
  command->callback([args] { Run(*args); });
}

}  // namespace cli
}  // namespace heli
