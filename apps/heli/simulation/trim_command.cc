// heli trim [--params SET] [--velocity VN VE VD] [--yaw RAD] [--json]: trim in steady
// straight flight (hover by default) and the modes of the plant linearised about it.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apps/heli/commands.h"
#include "apps/heli/identification/cli_support.h"
#include "runtime/common/text.h"
#include "runtime/io/json_text.h"
#include "runtime/model/model_report.h"

namespace heli {
namespace cli {
namespace {

struct TrimArgs {
  std::string params = kDefaultParameterSet;
  std::vector<double> velocity{0.0, 0.0, 0.0};
  double yaw = 0.0;
  bool json = false;
};

void Run(const TrimArgs& args) {
  const ParameterSet set = LoadParameterSet(args.params);
  TrimCondition condition;
  condition.velocity_ned_mps = Eigen::Vector3d(args.velocity[0], args.velocity[1], args.velocity[2]);
  condition.yaw_rad = args.yaw;
  const TrimReport report = ReportTrim(set, condition);
  const TrimResult& trim = report.trim;
  const std::vector<LinearMode>& modes = report.modes;
  const double heave_damping = report.heave_damping_per_s;

  if (args.json) {
    std::cout << JsonText(TrimReportJson(set, report), 2) << "\n";
    return;
  }

  std::printf("Trim of parameter set %s (%s)\n", set.name.c_str(), set.path.c_str());
  std::printf(
      "Condition: velocity NED [%g, %g, %g] m/s, yaw %g rad; converged in %d Newton "
      "iterations, max |x_dot| = %.2e\n",
      args.velocity[0], args.velocity[1], args.velocity[2], args.yaw, trim.iterations, trim.residual);
  std::printf("\nInputs (normalised)%s\n", trim.inputs_within_limits ? "" : "  WARNING: outside [-1, 1]");
  for (int i = 0; i < kNumInputs; ++i) {
    std::printf("  %-10s %+.6f\n", plant::input::kInfo[i].name, trim.input(i));
  }
  std::printf("\nAttitude and rotor\n");
  const int shown[] = {plant::state::kRoll,           plant::state::kPitch,     plant::state::kFlapLon,
                       plant::state::kFlapLat,        plant::state::kFlybarLon, plant::state::kFlybarLat,
                       plant::state::kYawGyroIntegral};
  for (const int i : shown) {
    std::printf("  %-18s %+.6e %s\n", plant::state::kInfo[i].name, trim.state(i), plant::state::kInfo[i].unit);
  }
  std::printf("  %-18s %.4f N\n", "thrust", trim.rotor.thrust_n);
  std::printf("  %-18s %.4f m/s\n", "induced velocity", trim.rotor.induced_velocity_mps);
  std::printf("  %-18s %.4f m/s\n", "blade velocity w_b", trim.rotor.blade_velocity_mps);
  std::printf("  %-18s %.4f 1/s\n", "heave damping Z_w", heave_damping);

  std::printf("\nLinearised modes (eigenvalues of the total df/dx through the inflow)\n");
  std::printf("  %12s %12s %10s %8s  %s\n", "real [1/s]", "imag [rad/s]", "wn [rad/s]", "zeta", "states taking part");
  for (const LinearMode& m : modes) {
    const std::string zeta = HasNaturalFrequency(m) ? std::to_string(m.damping_ratio).substr(0, 6) : std::string("-");
    std::printf("  %12.4f %12.4f %10.4f %8s  %s\n", m.eigenvalue.real(), m.complex_pair ? m.eigenvalue.imag() : 0.0,
                m.natural_frequency_rad_s, zeta.c_str(), JoinNames(m.DominantStates()).c_str());
  }
}

}  // namespace

void AddTrimCommand(CLI::App& app) {
  auto* command =
      app.add_subcommand("trim", "Trim in hover or steady straight flight, and the linearised modes about it");
  auto args = std::make_shared<TrimArgs>();
  command->add_option("--params", args->params, "parameter set: a YAML file, or the name of a set in params/")
      ->capture_default_str();
  command->add_option("--velocity", args->velocity, "velocity north, east, down [m/s]")
      ->expected(3)
      ->capture_default_str();
  command->add_option("--yaw", args->yaw, "heading [rad]")->check(InRange(-100.0, 100.0))->capture_default_str();
  command->add_flag("--json", args->json, "print JSON instead of text");
  command->callback([args] { Run(*args); });
}

}  // namespace cli
}  // namespace heli
