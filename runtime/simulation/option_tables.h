// The option tables of the simulated world's structs (runtime/common/option_table.h): each
// field of the simulation, envelope, metrics, events, wind, actuator, reference and
// excitation sections declared once — key, unit, range, text.  The loaders (scenario
// files, presets) read through them, ValidateOptions checks options built in code with
// them, and `heli options --markdown` writes the docs' tables from them.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "runtime/common/option_table.h"
#include "runtime/simulation/actuators.h"
#include "runtime/simulation/excitation.h"
#include "runtime/simulation/reference_trajectory.h"
#include "runtime/simulation/simulator.h"
#include "runtime/simulation/wind_field.h"

namespace heli {

// Longest run a scenario may ask for: one day of flight [s].
inline constexpr double kMaxDuration_s = 86400.0;
// Shortest control period [s]: no flight controller, servo or sensor of a small helicopter
// runs faster than 10 kHz; a shorter period is a typing error.
inline constexpr double kMinControlPeriod_s = 1e-4;
// Control samples in one run, at most (a day at 100 Hz fits): a tiny control period must be
// an error, not a run that never ends.
inline constexpr double kMaxControlSteps = 1.0e7;
// Fastest wind a scenario may ask for [m/s]: above a hurricane's 70 m/s no small
// helicopter flies; a larger number is a typing error (or another unit).
inline constexpr double kMaxWind_mps = 100.0;

// simulation.* and envelope.* (SimulationOptions; duration_s is the scenario's top level).
const OptionTable& SimulationOptionTable();
// simulation.flight.*: the flight library's build the loop flies.
const OptionTable& FlightOptionTable();
const OptionTable& EnvelopeOptionTable();
// metrics.*: the window of the tracking metrics (SimulationOptions::metrics_*).
const OptionTable& MetricsOptionTable();
// One entry of events: a mass change.
const OptionTable& MassChangeOptionTable();

// wind.*: steady wind, gust, turbulence.
const OptionTable& WindOptionTable();
const OptionTable& GustOptionTable();
const OptionTable& TurbulenceOptionTable();

// One actuator block (actuators.all or actuators.<input>): servo, rate limit, delay.
const OptionTable& ActuatorChannelOptionTable();
// actuators.*: a preset, then one block for all inputs or blocks per input.
const OptionTable& ActuatorSectionTable();

// The references by type (docs/scenarios.md#references); `type` is read by the loader.
struct HoverReferenceOptions {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
};
const OptionTable& HoverReferenceTable();
const OptionTable& SquareReferenceTable();
const OptionTable& SpiralReferenceTable();
const OptionTable& FigureEightReferenceTable();
const OptionTable& WaypointsReferenceTable();  // the reference's own keys; each point below
const OptionTable& WaypointTable();
const OptionTable& CsvReferenceTable();
struct CsvReferenceOptions {
  std::string file;
};
struct WaypointsReferenceOptions {
  LegProfile profile = LegProfile::kMinimumJerk;
  bool through = false;
};

// excitation.*: the section, each signal by its type, and a multisine design.
const OptionTable& ExcitationOptionTable();
const OptionTable& SweepTable();
const OptionTable& PulsesTable();  // 3211 and doublet
const OptionTable& MultisineTable();
const OptionTable& MultisineAmplitudeTable();  // multisine amplitude per input

// Throws InputError naming the key for a value outside its declared range.
void ValidateSimulationOptions(const SimulationOptions& options);

}  // namespace heli
