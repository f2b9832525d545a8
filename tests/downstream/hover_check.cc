// Uses the installed heli libraries as a user's project would: trims the shipped default
// helicopter; builds a controller from its gains table and flies the shipped hover
// scenario with it; runs the INS/GNSS EKF on a few IMU samples of the shipped sensor set;
// flies a small campaign over the hover; and looks up a model of the identification
// library.  Prints what it found; exits non-zero if anything is off.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "generated/helicopter/model_info.h"
#include "identification/time_domain/ident_model.h"
#include "runtime/campaign/campaign.h"
#include "runtime/campaign/campaign_spec.h"
#include "runtime/control/pid_controller.h"
#include "runtime/estimation/ins_ekf.h"
#include "runtime/io/data_directory.h"
#include "runtime/model/trim.h"
#include "runtime/scenario/scenario.h"
#include "runtime/scenario/sensor_files.h"
#include "runtime/simulation/simulator.h"

int main(int argc, char** argv) {
  const std::string work = argc > 1 ? argv[1] : ".";
  const heli::ParameterSet set = heli::LoadParameterSet(heli::kDefaultParameterSet);
  const heli::TrimResult trim = heli::SolveTrim(heli::PlantModel(set.values), heli::TrimCondition{});
  std::printf("model %s, %d states; hover collective %.4f\n", heli::gen::helicopter::kModelName, heli::kNumStates,
              trim.input(heli::plant::input::kDeltaCol));

  // A controller from its gains (the gains table says what each gain is), flown on the hover.
  heli::Scenario scenario = heli::LoadScenario(heli::DataPath("scenarios/hover.yaml"), {"duration_s=3"});
  heli::PidGains gains;
  heli::ScenarioControllerGains(scenario, "pid").Read(heli::PidGainTable(), &gains);
  const heli::PidController controller(gains, scenario.simulation.input_limit);
  const heli::SimulationResult result =
      heli::Simulate(heli::PlantModel(scenario.parameters.values), controller, *scenario.reference,
                     heli::WindField(scenario.wind, scenario.simulation.control_period_s), scenario.initial_state,
                     scenario.simulation);
  std::printf("hover with %s: diverged %d, rms position error %.3g m\n", controller.name().c_str(),
              result.diverged ? 1 : 0, result.metrics.rms_position_error_m);

  // The EKF at rest on the shipped sensors' options: level, still, its covariance finite.
  const heli::SensorOptions sensors = heli::LoadSensorOptionsFile(heli::TypicalSensorSetPath());
  const heli::InsEkfOptions ekf_options = heli::EstimatorOptionsFor(sensors, 9.81);
  heli::InsEkf ekf(ekf_options);
  heli::InsEkfInitialState initial;
  initial.covariance =
      heli::InitialCovariance(ekf_options, Eigen::Vector3d::Constant(1.0), Eigen::Vector3d::Constant(0.1), 0.02, 0.05);
  ekf.Initialize(initial);
  for (int k = 1; k <= 100; ++k) {
    heli::ImuMeasurement imu;
    imu.time_s = k / sensors.imu.rate_hz;
    imu.accel_mps2 = Eigen::Vector3d(0.0, 0.0, -9.81);
    ekf.Process(imu);
  }
  const heli::InsEkfEstimate estimate = ekf.Estimate();
  const bool ekf_ok = estimate.position_ned_m.norm() < 0.01 && ekf.covariance().allFinite();
  std::printf("EKF after 1 s at rest: position %.3g m, covariance finite %d\n", estimate.position_ned_m.norm(),
              ekf.covariance().allFinite() ? 1 : 0);

  // A campaign of 4 runs over the hover, on one thread.
  const std::string campaign_file = work + "/hover_campaign.yaml";
  std::ofstream(campaign_file) << "name: downstream\nscenario: " << heli::DataPath("scenarios/hover.yaml")
                               << "\ncontrollers: [pid]\nsamples: 4\nseed: 7\nset: {duration_s: 2}\n"
                                  "dispersions:\n  - {key: plant_parameters.mass, distribution: uniform, min: 7, "
                                  "max: 8}\n";
  const heli::Campaign campaign(heli::LoadCampaignSpec(campaign_file));
  int flown = 0, diverged = 0;
  heli::FlyRuns(campaign, {0, 1, 2, 3}, 1, [&](const heli::RunOutcome& outcome) {
    ++flown;
    diverged += outcome.record.diverged ? 1 : 0;
  });
  std::printf("campaign: %d runs flown, %d diverged\n", flown, diverged);

  const std::unique_ptr<heli::ident::IdentModel> model = heli::ident::MakeIdentModel("mettler_r50");
  std::printf("identification model %s: %d parameters\n", model->name(), model->num_parameters());

  const bool ok = !result.diverged && result.metrics.rms_position_error_m < 0.1 &&
                  std::abs(trim.input(heli::plant::input::kDeltaCol) - 0.4136) < 1e-3 && ekf_ok && flown == 4 &&
                  diverged == 0 && model->num_parameters() > 0;
  return ok ? 0 : 1;
}
