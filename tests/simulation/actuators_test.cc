// Actuators: the servo against the exact second-order step response (integrated with RK4
// at the simulator's step), the rate limit and the stop, the transport delay exact at any
// delay on the simulator's schedule, ideal channels bit for bit, and bad input.
#include "runtime/simulation/actuators.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <regex>
#include <string>
#include <vector>

#include "flight/rk4.h"
#include "runtime/common/errors.h"
#include "runtime/io/yaml_input.h"
#include "tests/support/test_files.h"

namespace heli {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Exact response of delta'' = w^2 (u - delta) - 2 zeta w delta' (zeta < 1) from rest at
// delta0, to a constant u from t = 0.
double StepResponse(double w, double zeta, double delta0, double u, double t) {
  if (t <= 0.0) return delta0;
  const double wd = w * std::sqrt(1.0 - zeta * zeta);
  return u + (delta0 - u) * std::exp(-zeta * w * t) *
                 (std::cos(wd * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * t));
}

ActuatorOptions Servos(double w, double zeta, double rate_limit = kInfinity, double delay = 0.0) {
  ActuatorOptions o;
  for (ActuatorChannelOptions& c : o.channels) c = {w, zeta, rate_limit, delay};
  return o;
}

// The simulator's schedule (runtime/simulation/actuators.h): the command sampled at t_k = k dt and
// pushed into the delay; [t_k, t_k+1] integrated with RK4 steps of h = dt / substeps,
// each step split at the delay's switches, every piece holding Value(piece start).  The
// integrated state is the servo states and the integral of the applied inputs (a plant
// x' = applied input, which RK4 integrates exactly for piecewise-constant inputs).
struct Trace {
  std::vector<double> time;
  std::vector<InputVector> applied;   // at the samples
  std::vector<InputVector> integral;  // of the applied inputs, at the samples
  int max_in_flight = 0;
  int splits = 0;                          // RK4 steps split at a switch
  double max_position_state = -kInfinity;  // of the servos, at the samples
};

Trace RunSchedule(const ActuatorOptions& options, double limit, const std::function<InputVector(double)>& command,
                  double dt, int substeps, double duration, const InputVector& initial, bool split = true) {
  const ServoBank servos(options, limit);
  TransportDelay delay(options.delays_s());
  const int ns = servos.num_states();
  // A fixed-capacity vector, as the simulator's plant-and-controller state.
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 2 * kNumInputs + kNumInputs, 1>;
  Vector y = Vector::Zero(ns + kNumInputs);
  y.head(ns) = servos.InitialState(initial);
  InputVector held;
  auto derivative = [&](double, const Vector& state) {
    Vector dy(ns + kNumInputs);
    servos.Derivative(state.head(ns), held, dy.head(ns));
    dy.tail<kNumInputs>() = servos.Output(state.head(ns), held);
    return dy;
  };
  Trace trace;
  const double h = dt / substeps;
  const long steps = std::lround(duration / dt);
  for (long k = 0; k <= steps; ++k) {
    const double t = k * dt;
    delay.Push(t, command(t));
    trace.max_in_flight = std::max(trace.max_in_flight, delay.in_flight());
    trace.time.push_back(t);
    trace.applied.push_back(servos.Output(y.head(ns), delay.Value(t)));
    trace.integral.push_back(y.tail<kNumInputs>());
    for (int i = 0; i < ns; i += 2) trace.max_position_state = std::max(trace.max_position_state, y(i));
    if (k == steps) break;
    for (int s = 0; s < substeps; ++s) {
      double a = t + s * h;
      const double b = t + (s + 1) * h;
      while (true) {
        const double next = split ? delay.NextChange(a) : kInfinity;
        const double end = next < b - TransportDelay::kTimeTolerance_s ? next : b;
        held = delay.Value(a);
        y = Rk4Step(derivative, a, y, end - a);
        if (end == b) break;
        ++trace.splits;
        a = end;
      }
    }
  }
  return trace;
}

InputVector Constant(double v) { return InputVector::Constant(v); }

TEST(ActuatorsTest, ServoStepMatchesTheExactSecondOrderResponse) {
  const double w = 2 * M_PI * 8, zeta = 0.7;
  double previous_error = 0.0;
  for (const int substeps : {2, 4}) {  // h = 5 ms (the simulator's), then 2.5 ms
    const Trace trace = RunSchedule(
        Servos(w, zeta), 1.0, [](double t) { return Constant(t >= 0.05 ? 0.5 : -0.2); }, 0.01, substeps, 0.5,
        Constant(-0.2));
    double error = 0.0;
    for (size_t i = 0; i < trace.time.size(); ++i) {
      // The command sampled at t = 0.05 acts from then on.
      const double exact = StepResponse(w, zeta, -0.2, 0.5, trace.time[i] - 0.05);
      error = std::max(error, (trace.applied[i].array() - exact).abs().maxCoeff());
    }
    if (substeps == 2) {
      EXPECT_LT(error, 2e-4) << "RK4 at 5 ms against the exact response";
      EXPECT_GT(error, 1e-7) << "the test should see RK4's error";
    } else {
      // Fourth order: halving the step divides the error by about 16.
      EXPECT_GT(previous_error / error, 12.0) << previous_error << " " << error;
      EXPECT_LT(previous_error / error, 20.0) << previous_error << " " << error;
    }
    previous_error = error;
  }
}

TEST(ActuatorsTest, RateLimitCapsTheSlope) {
  const double rate_limit = 16.7;  // 0.08 s per 60 degrees over +-45 degrees
  const double h = 0.005;
  const Trace trace = RunSchedule(
      Servos(2 * M_PI * 8, 0.7, rate_limit), 1.0, [](double) { return Constant(0.9); }, h, 1, 0.3, Constant(-0.9));
  double max_slope = 0.0;
  for (size_t i = 1; i < trace.time.size(); ++i) {
    const double slope = (trace.applied[i](0) - trace.applied[i - 1](0)) / h;
    max_slope = std::max(max_slope, slope);
    EXPECT_LE(slope, rate_limit * (1 + 1e-12)) << "t " << trace.time[i];
  }
  EXPECT_NEAR(max_slope, rate_limit, 1e-9 * rate_limit) << "the limit is reached: a ramp at exactly R";
  // The unlimited servo is faster: the limit is what slowed this one.
  const Trace free = RunSchedule(
      Servos(2 * M_PI * 8, 0.7), 1.0, [](double) { return Constant(0.9); }, h, 1, 0.3, Constant(-0.9));
  double free_slope = 0.0;
  for (size_t i = 1; i < free.time.size(); ++i) {
    free_slope = std::max(free_slope, (free.applied[i](0) - free.applied[i - 1](0)) / h);
  }
  EXPECT_GT(free_slope, 2 * rate_limit);
  // Both settle on the command.
  EXPECT_NEAR(trace.applied.back()(0), 0.9, 1e-3);
}

TEST(ActuatorsTest, StopHoldsAndTheServoRestsAgainstIt) {
  // Lightly damped: unlimited it would overshoot 1 by 2 exp(-zeta pi / sqrt(1 - zeta^2)) = 0.74.
  const double zeta = 0.3, limit = 1.0;
  const Trace trace = RunSchedule(
      Servos(2 * M_PI * 8, zeta), limit, [](double) { return Constant(1.0); }, 0.01, 2, 0.5, Constant(-1.0));
  bool reached = false;
  for (size_t i = 0; i < trace.time.size(); ++i) {
    const double delta = trace.applied[i](0);
    EXPECT_LE(delta, limit) << "t " << trace.time[i];
    if (reached) {
      EXPECT_GT(delta, limit - 1e-6) << "no bounce off the stop at t " << trace.time[i];
    }
    reached = reached || delta == limit;
  }
  EXPECT_TRUE(reached);
  EXPECT_EQ(trace.applied.back()(0), limit);
  // The position state itself stops at the stop, up to one step's over-travel (1.0015).
  EXPECT_LT(trace.max_position_state, limit + 0.01);
  // Released, it leaves the stop and settles on the new command.
  const Trace back = RunSchedule(
      Servos(2 * M_PI * 8, zeta), limit, [](double t) { return Constant(t < 0.2 ? 1.0 : 0.5); }, 0.01, 2, 1.0,
      Constant(-1.0));
  EXPECT_NEAR(back.applied.back()(0), 0.5, 1e-4);
  // A command past the stop is clamped to it.
  const ServoBank bank(Servos(50, 0.7), 0.8);
  ActuatorStateVector state = bank.InitialState(Constant(0.8));
  ActuatorStateVector state_dot(bank.num_states());
  bank.Derivative(state, Constant(1.0), state_dot);
  EXPECT_EQ(state_dot(0), 0.0);
  EXPECT_EQ(state_dot(1), 0.0);
  EXPECT_EQ(bank.Output(bank.InitialState(Constant(3.0)), Constant(0.0))(0), 0.8);
}

// A delayed step on an ideal channel: x' = applied input switches from 0 to 1 at exactly
// t_s + delay, so x(T) = T - t_s - delay; without splitting it would switch at the next
// RK4 step.
TEST(ActuatorsTest, DelayIsExactAtAnyDelay) {
  const double step_time = 0.1, duration = 0.5;
  for (const double delay : {0.0, 0.005, 0.02, 0.0123, 0.0371}) {  // 0, h, 4 h, and off the grid
    ActuatorOptions options;
    for (ActuatorChannelOptions& c : options.channels) c.delay_s = delay;
    const Trace trace = RunSchedule(
        options, 1.0, [&](double t) { return Constant(t >= step_time - 1e-12 ? 1.0 : 0.0); }, 0.01, 2, duration,
        Constant(0.0));
    EXPECT_NEAR(trace.integral.back()(0), duration - step_time - delay, 1e-12) << "delay " << delay;
    for (size_t i = 0; i < trace.time.size(); ++i) {
      EXPECT_EQ(trace.applied[i](0), trace.time[i] >= step_time + delay - 1e-9 ? 1.0 : 0.0)
          << "delay " << delay << " t " << trace.time[i];
    }
    EXPECT_LE(trace.max_in_flight, static_cast<int>(delay / 0.01) + 3) << "bounded memory";
    const bool on_grid = std::abs(delay / 0.005 - std::round(delay / 0.005)) < 1e-6;
    // A delay of whole RK4 steps switches on step boundaries: no step is split, so the
    // schedule is that of the undelayed simulator (and of a pipeline of whole periods).
    EXPECT_EQ(trace.splits, on_grid ? 0 : 1) << "delay " << delay;
    if (!on_grid) {
      // Rounding the switch to the RK4 step would be visibly wrong.
      const Trace rounded = RunSchedule(
          options, 1.0, [&](double t) { return Constant(t >= step_time - 1e-12 ? 1.0 : 0.0); }, 0.01, 2, duration,
          Constant(0.0), false);
      EXPECT_GT(std::abs(rounded.integral.back()(0) - (duration - step_time - delay)), 1e-4) << "delay " << delay;
    }
  }
}

TEST(ActuatorsTest, DelayedServoIsTheShiftedStepResponse) {
  const double w = 2 * M_PI * 8, zeta = 0.7, delay = 0.0123;
  const Trace trace = RunSchedule(
      Servos(w, zeta, kInfinity, delay), 1.0, [](double t) { return Constant(t >= 0.05 - 1e-12 ? 0.5 : 0.0); }, 0.01, 2,
      0.4, Constant(0.0));
  for (size_t i = 0; i < trace.time.size(); ++i) {
    EXPECT_NEAR(trace.applied[i](0), StepResponse(w, zeta, 0.0, 0.5, trace.time[i] - 0.05 - delay), 2e-4)
        << "t " << trace.time[i];
  }
}

TEST(ActuatorsTest, TransportDelayValueAndNextChange) {
  TransportDelay delay(InputVector(0.0, 0.015, 0.03, 0.0123));
  delay.Push(0.0, Constant(1.0));
  // Before any switch, the first command is in force on every channel.
  EXPECT_EQ(delay.Value(0.0), Constant(1.0));
  EXPECT_EQ(delay.NextChange(0.0), kInfinity);
  delay.Push(0.01, Constant(2.0));
  EXPECT_EQ(delay.Value(0.01), InputVector(2.0, 1.0, 1.0, 1.0));
  EXPECT_DOUBLE_EQ(delay.NextChange(0.01), 0.01 + 0.0123);  // delta_ped first, then delta_lon
  EXPECT_DOUBLE_EQ(delay.NextChange(0.0223), 0.025);
  EXPECT_EQ(delay.Value(0.0224), InputVector(2.0, 1.0, 1.0, 2.0));
  delay.Push(0.02, Constant(2.0));  // no change: no switch for it
  EXPECT_DOUBLE_EQ(delay.NextChange(0.025), 0.04);
  EXPECT_EQ(delay.Value(0.04), Constant(2.0));
  EXPECT_THROW(delay.Push(0.02, Constant(3.0)), InputError);
  // Memory stays bounded over a long run.
  for (int k = 3; k < 10000; ++k) delay.Push(0.01 * k, Constant(k % 7));
  EXPECT_LE(delay.in_flight(), 5);
  EXPECT_EQ(delay.Value(99.99)(0), 9999 % 7);
  EXPECT_EQ(delay.Value(99.99)(2), 9996 % 7);
}

TEST(ActuatorsTest, IdealChannelsPassBitForBit) {
  const ActuatorOptions ideal;
  EXPECT_TRUE(ideal.ideal());
  const ServoBank none(ideal, 1.0);
  EXPECT_EQ(none.num_states(), 0);
  TransportDelay pass(ideal.delays_s());
  // Tail servo only: the other channels are ideal.
  ActuatorOptions tail;
  tail.channels[3] = {75.0, 0.7, 22.0, 0.0};
  const ServoBank bank(tail, 1.0);
  EXPECT_EQ(bank.num_states(), 2);
  const ActuatorStateVector state = bank.InitialState(Constant(0.1));
  for (int k = 0; k < 1000; ++k) {
    const InputVector command = InputVector::Random() * 0.9 + Constant(1e-17 * k);
    pass.Push(0.01 * k, command);
    const InputVector delayed = pass.Value(0.01 * k);
    EXPECT_EQ(delayed, command);
    EXPECT_EQ(none.Output(ActuatorStateVector(0), delayed), command);
    const InputVector applied = bank.Output(state, command);
    EXPECT_EQ(applied.head<3>(), command.head<3>());
    EXPECT_EQ(applied(3), 0.1);
  }
}

// --- scenario section `actuators:` ---

ActuatorOptions Load(const std::string& text, const std::string& name = "actuators.yaml") {
  const std::string path = testing::WriteText(name, text);
  const YamlDocument doc = LoadYamlFile(path);
  return LoadActuatorOptions(path, doc.root["actuators"]);
}

TEST(ActuatorsTest, LoadsAllBlocksInputBlocksAndPresets) {
  const ActuatorOptions all =
      Load("actuators:\n  all: {natural_frequency_rad_s: 50, damping: 0.7, rate_limit_per_s: 16, delay_s: 0.003}\n");
  for (const ActuatorChannelOptions& c : all.channels) {
    EXPECT_EQ(c.natural_frequency_rad_s, 50.0);
    EXPECT_EQ(c.damping, 0.7);
    EXPECT_EQ(c.rate_limit_per_s, 16.0);
    EXPECT_EQ(c.delay_s, 0.003);
  }
  const ActuatorOptions some = Load(
      "actuators:\n  delta_col: {natural_frequency_rad_s: {value: 40, source: test}, damping: 1.2}\n"
      "  delta_ped: {delay_s: 0.01}\n");
  EXPECT_TRUE(some.channels[0].ideal());
  EXPECT_EQ(some.channels[2].natural_frequency_rad_s, 40.0);
  EXPECT_EQ(some.channels[2].rate_limit_per_s, kInfinity);
  EXPECT_FALSE(some.channels[3].has_servo());
  EXPECT_EQ(some.channels[3].delay_s, 0.01);

  const ActuatorOptions preset = LoadActuatorFile("typical_digital_servo");
  EXPECT_EQ(preset.preset, "typical_digital_servo");
  for (int i = 0; i < kNumInputs; ++i) {
    const ActuatorChannelOptions& c = preset.channels[i];
    SCOPED_TRACE(plant::input::kInfo[i].name);
    ASSERT_TRUE(c.has_servo());
    EXPECT_GE(c.natural_frequency_rad_s, 2 * M_PI * 6);  // the 6-12 Hz class
    EXPECT_LE(c.natural_frequency_rad_s, 2 * M_PI * 12 * 1.001);
    EXPECT_GT(c.damping, 0.0);
    // 0.06-0.1 s per 60 degrees over +-45 degrees of travel: 10-25 units per second.
    EXPECT_GE(c.rate_limit_per_s, 10.0);
    EXPECT_LE(c.rate_limit_per_s, 25.0);
    EXPECT_GE(c.delay_s, 0.0);
    EXPECT_LT(c.delay_s, 0.01);
  }
  EXPECT_NO_THROW(ServoBank(preset, 1.0));

  // A preset overridden field by field.
  const ActuatorOptions tuned =
      Load("actuators:\n  preset: typical_digital_servo\n  delta_ped: {delay_s: 0.02}\n", "preset_override.yaml");
  EXPECT_EQ(tuned.channels[3].delay_s, 0.02);
  EXPECT_EQ(tuned.channels[3].natural_frequency_rad_s, preset.channels[3].natural_frequency_rad_s);
  EXPECT_EQ(tuned.channels[0].delay_s, preset.channels[0].delay_s);
  // A preset by file, relative to the scenario.
  testing::WriteText("my_servos.yaml", "name: mine\nactuators:\n  all: {natural_frequency_rad_s: 30, damping: 0.9}\n");
  const ActuatorOptions file =
      Load("actuators:\n  preset: " + testing::TempPath("my_servos.yaml") + "\n", "by_file.yaml");
  EXPECT_EQ(file.channels[1].natural_frequency_rad_s, 30.0);
}

struct BadActuators {
  const char* name;
  const char* text;
  const char* key;
  const char* problem;
};

void PrintTo(const BadActuators& c, std::ostream* os) { *os << c.name; }

class BadActuatorsTest : public ::testing::TestWithParam<BadActuators> {};

TEST_P(BadActuatorsTest, ErrorNamesFileLineAndKey) {
  const BadActuators& c = GetParam();
  const std::string path = testing::WriteText(std::string(c.name) + ".yaml", c.text);
  try {
    LoadActuatorOptions(path, LoadYamlFile(path).root["actuators"]);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path + ":"), std::string::npos) << message;
    EXPECT_TRUE(std::regex_search(message, std::regex(":[0-9]+:[0-9]+: "))) << message;
    EXPECT_NE(message.find(c.key), std::string::npos) << message;
    EXPECT_NE(message.find(c.problem), std::string::npos) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadActuatorsTest,
    ::testing::Values(
        BadActuators{"unknown_input", "actuators:\n  delta_yaw: {delay_s: 0.01}\n", "actuators.delta_yaw",
                     "unknown key"},
        BadActuators{"zero_damping", "actuators:\n  all: {natural_frequency_rad_s: 50, damping: 0}\n",
                     "actuators.all.damping", "must be > 0"},
        BadActuators{"negative_damping", "actuators:\n  delta_lat: {natural_frequency_rad_s: 50, damping: -0.5}\n",
                     "actuators.delta_lat.damping", "must be > 0"},
        BadActuators{"zero_rate_limit",
                     "actuators:\n  all: {natural_frequency_rad_s: 50, damping: 0.7, rate_limit_per_s: 0}\n",
                     "actuators.all.rate_limit_per_s", "must be > 0"},
        BadActuators{"negative_rate_limit",
                     "actuators:\n  delta_col: {natural_frequency_rad_s: 50, damping: 0.7, rate_limit_per_s: -3}\n",
                     "actuators.delta_col.rate_limit_per_s", "must be > 0"},
        BadActuators{"negative_delay", "actuators:\n  delta_ped: {delay_s: -0.01}\n", "actuators.delta_ped.delay_s",
                     "must be >= 0"},
        BadActuators{"zero_frequency", "actuators:\n  all: {natural_frequency_rad_s: 0, damping: 0.7}\n",
                     "actuators.all.natural_frequency_rad_s", "must be > 0"},
        BadActuators{"negative_frequency", "actuators:\n  all: {natural_frequency_rad_s: {value: -5}, damping: 0.7}\n",
                     "actuators.all.natural_frequency_rad_s.value", "must be > 0"},
        BadActuators{"damping_without_servo", "actuators:\n  delta_lon: {damping: 0.7}\n",
                     "actuators.delta_lon.natural_frequency_rad_s", "missing"},
        BadActuators{"servo_without_damping", "actuators:\n  delta_lon: {natural_frequency_rad_s: 50}\n",
                     "actuators.delta_lon.damping", "missing"},
        BadActuators{"all_and_inputs", "actuators:\n  all: {delay_s: 0.01}\n  delta_lat: {delay_s: 0.02}\n",
                     "actuators.delta_lat", "not both"},
        BadActuators{"unknown_field", "actuators:\n  all: {natural_frequency_hz: 8}\n",
                     "actuators.all.natural_frequency_hz", "unknown key"},
        BadActuators{"not_a_number", "actuators:\n  all: {delay_s: soon}\n", "actuators.all.delay_s",
                     "expected a number"},
        BadActuators{"unknown_preset", "actuators:\n  preset: no_such_servo\n", "actuators.preset", "cannot open"}),
    [](const ::testing::TestParamInfo<BadActuators>& info) { return std::string(info.param.name); });

TEST(ActuatorsTest, OptionsCheckedWhenBuiltInCode) {
  ActuatorOptions o = Servos(50, 0.7);
  o.channels[1].damping = 0.0;
  EXPECT_THROW(ServoBank(o, 1.0), InputError);
  o = Servos(50, 0.7, -1.0);
  EXPECT_THROW(ServoBank(o, 1.0), InputError);
  EXPECT_THROW(ServoBank(Servos(50, 0.7), 0.0), InputError);
  EXPECT_THROW(TransportDelay(Constant(-0.01)), InputError);
  EXPECT_NEAR(ServoBank(Servos(50, 0.7), 1.0).fastest_mode_per_s(), 50.0, 1e-12);
  EXPECT_NEAR(ServoBank(Servos(50, 2.0), 1.0).fastest_mode_per_s(), 50.0 * (2.0 + std::sqrt(3.0)), 1e-12);
}

}  // namespace
}  // namespace heli
