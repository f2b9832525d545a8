#include "runtime/simulator.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "runtime/errors.h"
#include "runtime/rk4.h"

namespace heli {
namespace {

using SimVector =
    Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kNumStates + kMaxControllerStates, 1>;

std::string Describe(const char* what, double value, const char* unit, double limit) {
  std::ostringstream s;
  s << what << " " << value << " " << unit << " exceeds the envelope limit " << limit << " " << unit;
  return s.str();
}

// Empty if x is inside the envelope, otherwise why not.
std::string EnvelopeViolation(const StateVector& x, const ReferenceSample& r, const EnvelopeLimits& e) {
  namespace st = plant::state;
  if (!x.allFinite()) return "non-finite state";
  for (const int i : {st::kRoll, st::kPitch}) {
    if (std::abs(x(i)) > e.max_tilt_rad) return Describe(plant::state::kInfo[i].name, x(i), "rad", e.max_tilt_rad);
  }
  for (const int i : {st::kRollRate, st::kPitchRate, st::kYawRate}) {
    if (std::abs(x(i)) > e.max_body_rate_rad_s) {
      return Describe(plant::state::kInfo[i].name, x(i), "rad/s", e.max_body_rate_rad_s);
    }
  }
  for (const int i : {st::kFlapLon, st::kFlapLat, st::kFlybarLon, st::kFlybarLat}) {
    if (std::abs(x(i)) > e.max_flapping_rad) {
      return Describe(plant::state::kInfo[i].name, x(i), "rad", e.max_flapping_rad);
    }
  }
  const double speed = x.segment<3>(st::kVNorth).norm();
  if (speed > e.max_speed_mps) return Describe("speed", speed, "m/s", e.max_speed_mps);
  const double error = (x.segment<3>(st::kNorth) - r.position).norm();
  if (error > e.max_position_error_m) return Describe("position error", error, "m", e.max_position_error_m);
  return "";
}

}  // namespace

std::vector<LogChannel> FlightLogColumns(const Controller& controller) {
  std::vector<LogChannel> columns = {{"time", "s"}};
  for (const auto& v : plant::state::kInfo) columns.push_back({v.name, v.unit});
  for (const char* name : {"ref_north", "ref_east", "ref_down"}) columns.push_back({name, "m"});
  for (const char* name : {"ref_v_north", "ref_v_east", "ref_v_down"}) columns.push_back({name, "m/s"});
  columns.push_back({"ref_yaw", "rad"});
  for (const auto& v : plant::input::kInfo) columns.push_back({v.name, v.unit});
  for (const auto& v : plant::input::kInfo) columns.push_back({std::string(v.name) + "_cmd", v.unit});
  columns.push_back({"mass", "kg"});
  for (const auto& v : plant::wind::kInfo) columns.push_back({v.name, v.unit});
  columns.push_back({"thrust", "N"});
  columns.push_back({"induced_velocity", "m/s"});
  columns.push_back({"position_error", "m"});
  columns.push_back({"altitude_error", "m"});
  columns.push_back({"yaw_error", "rad"});
  for (const LogChannel& c : controller.InternalChannels()) columns.push_back(c);
  return columns;
}

SimulationResult Simulate(PlantModel plant, const Controller& controller, const ReferenceTrajectory& reference,
                          WindField wind, const StateVector& initial_state, const SimulationOptions& options,
                          FlightRecorder* recorder) {
  const auto started = std::chrono::steady_clock::now();
  if (!(options.control_period_s > 0.0) || options.plant_substeps < 1 || !(options.duration_s >= 0.0) ||
      !(options.input_limit > 0.0)) {
    throw InputError("simulation: need control_period_s > 0, plant_substeps >= 1, duration_s >= 0, input_limit > 0");
  }
  const int nz = controller.num_internal_states();
  if (nz < 0 || nz > kMaxControllerStates) {
    throw InputError("controller " + controller.name() + ": " + std::to_string(nz) +
                     " internal states, at most " + std::to_string(kMaxControllerStates) + " supported");
  }
  namespace st = plant::state;
  const double dt = options.control_period_s;
  const double h = dt / options.plant_substeps;
  const long steps = std::lround(options.duration_s / dt);
  const long delay_steps = std::lround(options.input_delay_s / dt);
  if (!(options.input_delay_s >= 0.0) || std::abs(delay_steps * dt - options.input_delay_s) > 1e-9 * dt) {
    throw InputError("simulation: input_delay_s must be a non-negative multiple of control_period_s");
  }
  // Commands waiting for the actuators (the oldest first); starts at the initial output.
  std::vector<InputVector> pipeline;

  SimVector y(kNumStates + nz);
  y.head<kNumStates>() = initial_state;
  if (nz > 0) y.tail(nz) = controller.InitialInternalState(initial_state, reference.Evaluate(0.0));
  double inflow = HoverInducedVelocity(plant.parameters());
  std::vector<bool> mass_applied(options.mass_changes.size(), false);

  const std::vector<LogChannel> columns = recorder ? FlightLogColumns(controller) : std::vector<LogChannel>{};
  std::vector<double> row(columns.size());
  const int num_internal_channels = recorder ? static_cast<int>(controller.InternalChannels().size()) : 0;

  SimulationResult result;
  double sum_position = 0.0, sum_altitude = 0.0, sum_yaw = 0.0;
  long saturated_samples = 0, samples = 0;
  InputVector held = InputVector::Zero();

  // Plant and controller derivative with the inputs held.
  auto derivative = [&](double t, const SimVector& state) {
    SimVector dy(kNumStates + nz);
    const StateVector x = state.head<kNumStates>();
    dy.head<kNumStates>() = plant.Derivative(x, held, wind.At(t), &inflow);
    if (nz > 0) {
      InternalVector z_dot(nz);
      controller.InternalDerivative(t, x, InternalVector(state.tail(nz)), reference.Evaluate(t), held, &z_dot);
      dy.tail(nz) = z_dot;
    }
    return dy;
  };

  for (long k = 0; k <= steps; ++k) {
    const double t = k * dt;
    for (size_t e = 0; e < options.mass_changes.size(); ++e) {
      if (!mass_applied[e] && options.mass_changes[e].time_s <= t + 1e-9) {
        plant.set_parameter(plant::parameter::kMass, options.mass_changes[e].mass_kg);
        mass_applied[e] = true;
      }
    }
    wind.Advance(t);
    const StateVector x = y.head<kNumStates>();
    const InternalVector z = y.tail(nz);
    const ReferenceSample r = reference.Evaluate(t);
    const InputVector command = controller.Output(t, x, z, r);
    if (!command.allFinite()) {
      result.diverged = true;
      result.divergence_time_s = t;
      result.divergence_cause = "controller " + controller.name() + " output is not finite";
      break;
    }
    const InputVector saturated = command.cwiseMax(-options.input_limit).cwiseMin(options.input_limit);
    if (delay_steps == 0) {
      held = saturated;
    } else {
      if (pipeline.empty()) pipeline.assign(delay_steps, saturated);
      held = pipeline.front();
      pipeline.erase(pipeline.begin());
      pipeline.push_back(saturated);
    }
    ++samples;
    if ((held.array().abs() >= options.input_limit).any()) ++saturated_samples;

    const double position_error = (x.segment<3>(st::kNorth) - r.position).norm();
    const double altitude_error = x(st::kDown) - r.position(2);
    const double yaw_error = WrapAngle(x(st::kYaw) - r.yaw);
    if (t >= options.metrics_start_s - 1e-9 && t <= options.metrics_end_s + 1e-9) {
      TrackingMetrics& m = result.metrics;
      ++m.samples;
      sum_position += position_error * position_error;
      sum_altitude += altitude_error * altitude_error;
      sum_yaw += yaw_error * yaw_error;
      m.max_position_error_m = std::max(m.max_position_error_m, position_error);
      m.max_altitude_error_m = std::max(m.max_altitude_error_m, std::abs(altitude_error));
      m.max_yaw_error_rad = std::max(m.max_yaw_error_rad, std::abs(yaw_error));
    }

    if (recorder != nullptr) {
      const WindVector w = wind.At(t);
      ControllerSnapshot snapshot;
      snapshot.time_s = t;
      snapshot.state = x;
      try {
        snapshot.state_derivative = plant.Derivative(x, held, w, &inflow);
      } catch (const NumericalError&) {
        snapshot.state_derivative.setConstant(std::numeric_limits<double>::quiet_NaN());
      }
      snapshot.internal = z;
      snapshot.reference = r;
      snapshot.applied_input = held;
      const RotorReport rotor = plant.Rotor(x, held, w, inflow);
      size_t c = 0;
      row[c++] = t;
      for (int i = 0; i < kNumStates; ++i) row[c++] = x(i);
      for (int i = 0; i < 3; ++i) row[c++] = r.position(i);
      for (int i = 0; i < 3; ++i) row[c++] = r.velocity(i);
      row[c++] = r.yaw;
      for (int i = 0; i < kNumInputs; ++i) row[c++] = held(i);
      for (int i = 0; i < kNumInputs; ++i) row[c++] = command(i);
      row[c++] = plant.parameters()(plant::parameter::kMass);
      for (int i = 0; i < kNumWind; ++i) row[c++] = w(i);
      row[c++] = rotor.thrust_n;
      row[c++] = inflow;
      row[c++] = position_error;
      row[c++] = altitude_error;
      row[c++] = yaw_error;
      if (num_internal_channels > 0) controller.InternalValues(snapshot, &row[c]);
      recorder->Record(row);
    }
    result.simulated_s = t;
    if (k == steps) break;

    try {
      for (int s = 0; s < options.plant_substeps; ++s) y = Rk4Step(derivative, t + s * h, y, h);
    } catch (const NumericalError& e) {
      result.diverged = true;
      result.divergence_time_s = (k + 1) * dt;
      result.divergence_cause = e.what();
      break;
    }
    const std::string violation =
        EnvelopeViolation(y.head<kNumStates>(), reference.Evaluate(t + dt), options.envelope);
    if (!violation.empty() || !y.allFinite()) {
      result.diverged = true;
      result.divergence_time_s = (k + 1) * dt;
      result.divergence_cause = violation.empty() ? "non-finite controller state" : violation;
      break;
    }
  }

  TrackingMetrics& m = result.metrics;
  if (m.samples > 0) {
    m.rms_position_error_m = std::sqrt(sum_position / m.samples);
    m.rms_altitude_error_m = std::sqrt(sum_altitude / m.samples);
    m.rms_yaw_error_rad = std::sqrt(sum_yaw / m.samples);
  }
  result.saturated_fraction = samples > 0 ? static_cast<double>(saturated_samples) / samples : 0.0;
  result.final_state = y.head<kNumStates>();
  result.final_internal = y.tail(nz);
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace heli
