#include "runtime/simulation/actuators.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/yaml_input.h"
#include "runtime/io/yaml_options.h"
#include "runtime/model/parameter_set.h"
#include "runtime/simulation/option_tables.h"

namespace heli {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

const char* InputName(int i) { return plant::input::kInfo[i].name; }

// Where a channel's values were last set, for messages about the merged result.
struct ChannelOrigin {
  std::string path;
  YAML::Node node;
  std::string key;
};

// Applies one block to a channel, field by field (the merged channel is checked after).
void ApplyBlock(const std::string& path, const YAML::Node& block, const std::string& key,
                ActuatorChannelOptions* channel, ChannelOrigin* origin) {
  OptionReading reading;
  reading.sourced_numbers = true;
  reading.run_checks = false;
  ReadOptions(path, block, key, ActuatorChannelOptionTable(), channel, reading);
  *origin = {path, block, key};
}

// The section without its preset, applied over `options`.
void ApplySection(const std::string& path, const YAML::Node& node, const std::string& key, bool allow_preset,
                  ActuatorOptions* options, std::array<ChannelOrigin, kNumInputs>* origins) {
  std::vector<std::string> allowed;
  for (const std::string& k : ActuatorSectionTable().Keys()) {
    if (k != "preset" || allow_preset) allowed.push_back(k);
  }
  RequireMapWithKeys(path, node, key, allowed);
  if (node["all"]) {
    for (int i = 0; i < kNumInputs; ++i) {
      if (node[InputName(i)]) {
        ThrowYamlError(path, node[InputName(i)], key + "." + InputName(i),
                       "give either one 'all' block or blocks per input, not both");
      }
    }
    for (int i = 0; i < kNumInputs; ++i) {
      ApplyBlock(path, node["all"], key + ".all", &options->channels[i], &(*origins)[i]);
    }
    return;
  }
  for (int i = 0; i < kNumInputs; ++i) {
    if (node[InputName(i)]) {
      ApplyBlock(path, node[InputName(i)], key + "." + InputName(i), &options->channels[i], &(*origins)[i]);
    }
  }
}

// The merged channels must each be a whole servo or none.
void CheckMerged(const ActuatorOptions& options, const std::array<ChannelOrigin, kNumInputs>& origins) {
  for (int i = 0; i < kNumInputs; ++i) {
    const ActuatorChannelOptions& c = options.channels[i];
    const ChannelOrigin& o = origins[i];
    if (o.path.empty()) continue;
    if (c.has_servo() && c.damping <= 0.0) {
      ThrowYamlError(o.path, o.node, o.key + ".damping", "missing (a servo needs natural_frequency_rad_s and damping)");
    }
    if (!c.has_servo() && (c.damping > 0.0 || std::isfinite(c.rate_limit_per_s))) {
      ThrowYamlError(o.path, o.node, o.key + ".natural_frequency_rad_s",
                     "missing (damping and rate_limit_per_s belong to a servo)");
    }
  }
}

ActuatorOptions LoadFile(const std::string& file, const std::string& preset_name) {
  const YamlDocument doc = LoadYamlFile(file);
  const YAML::Node section = PresetSection(file, doc.root, "actuators");
  ActuatorOptions options;
  options.preset = preset_name;
  std::array<ChannelOrigin, kNumInputs> origins;
  ApplySection(file, section, "actuators", false, &options, &origins);
  CheckMerged(options, origins);
  return options;
}

}  // namespace

bool ActuatorOptions::ideal() const {
  for (const ActuatorChannelOptions& c : channels) {
    if (!c.ideal()) return false;
  }
  return true;
}

InputVector ActuatorOptions::delays_s() const {
  InputVector d;
  for (int i = 0; i < kNumInputs; ++i) d(i) = channels[i].delay_s;
  return d;
}

std::string ActuatorOptions::Describe() const {
  std::ostringstream s;
  if (!preset.empty()) s << "preset " << preset << "\n";
  for (int i = 0; i < kNumInputs; ++i) {
    const ActuatorChannelOptions& c = channels[i];
    s << InputName(i) << ": ";
    if (c.has_servo()) {
      s << "servo " << FormatNumber(c.natural_frequency_rad_s) << " rad/s, damping " << FormatNumber(c.damping)
        << ", rate limit " << (std::isfinite(c.rate_limit_per_s) ? FormatNumber(c.rate_limit_per_s) + " 1/s" : "none");
    } else {
      s << "no servo";
    }
    s << ", delay " << FormatNumber(c.delay_s) << " s\n";
  }
  return s.str();
}

void CheckActuatorOptions(const ActuatorOptions& options) {
  for (int i = 0; i < kNumInputs; ++i) {
    ValidateOptions(ActuatorChannelOptionTable(), options.channels[i], std::string("actuators.") + InputName(i));
  }
}

ActuatorOptions LoadActuatorOptions(const std::string& path, const YAML::Node& node, const std::string& key) {
  if (!node.IsMap()) ThrowYamlError(path, node, key, "expected a map of keys");
  ActuatorOptions options;
  if (node["preset"]) {
    const std::string preset = ReadString(path, node["preset"], key + ".preset");
    try {
      options = LoadFile(ResolvePresetFile("actuators", preset, path), preset);
    } catch (const InputError& e) {
      ThrowYamlError(path, node["preset"], key + ".preset", e.what());
    }
  }
  std::array<ChannelOrigin, kNumInputs> origins;
  ApplySection(path, node, key, true, &options, &origins);
  CheckMerged(options, origins);
  return options;
}

ActuatorOptions LoadActuatorFile(const std::string& name_or_path) {
  return LoadFile(ResolvePresetFile("actuators", name_or_path, ""),
                  IsParameterSetName(name_or_path) ? name_or_path : "");
}

TransportDelay::TransportDelay(const InputVector& delays_s) : delays_(delays_s) {
  if (!delays_s.allFinite() || (delays_s.array() < 0.0).any()) {
    throw InputError("transport delay: delays must be finite and >= 0");
  }
  max_delay_ = delays_s.maxCoeff();
  ring_.resize(4);
}

void TransportDelay::Push(double t, const InputVector& command) {
  if (size_ > 0 && !(t > At(size_ - 1).time_s)) {
    throw InputError("transport delay: commands must be pushed at increasing times");
  }
  // The oldest command is no longer needed once the next one is in force on every channel.
  while (size_ >= 2 && At(1).time_s + max_delay_ <= t + kTimeTolerance_s) {
    head_ = (head_ + 1) % static_cast<int>(ring_.size());
    --size_;
  }
  if (size_ == static_cast<int>(ring_.size())) {
    std::vector<Entry> grown;
    grown.reserve(2 * ring_.size());
    for (int i = 0; i < size_; ++i) grown.push_back(At(i));
    grown.resize(2 * ring_.size());
    ring_ = std::move(grown);
    head_ = 0;
  }
  ring_[(head_ + size_) % ring_.size()] = {t, command};
  ++size_;
}

InputVector TransportDelay::Value(double t) const {
  if (size_ == 0) throw InputError("transport delay: no command pushed yet");
  InputVector value;
  for (int c = 0; c < kNumInputs; ++c) {
    int j = size_ - 1;
    while (j > 0 && !(At(j).time_s + delays_(c) <= t + kTimeTolerance_s)) --j;
    value(c) = At(j).command(c);
  }
  return value;
}

double TransportDelay::NextChange(double t) const {
  double next = kInfinity;
  for (int c = 0; c < kNumInputs; ++c) {
    for (int j = 1; j < size_; ++j) {
      const double switch_time = At(j).time_s + delays_(c);
      if (switch_time > next) break;
      if (switch_time > t + kTimeTolerance_s && At(j).command(c) != At(j - 1).command(c)) {
        next = switch_time;
        break;
      }
    }
  }
  return next;
}

ServoBank::ServoBank(const ActuatorOptions& options, double input_limit) : limit_(input_limit) {
  CheckActuatorOptions(options);
  if (!(input_limit > 0.0)) throw InputError("servo bank: the input limit must be > 0");
  for (int i = 0; i < kNumInputs; ++i) {
    const ActuatorChannelOptions& c = options.channels[i];
    if (c.has_servo()) servos_.push_back({i, c.natural_frequency_rad_s, c.damping, c.rate_limit_per_s});
  }
}

ActuatorStateVector ServoBank::InitialState(const InputVector& inputs) const {
  ActuatorStateVector state(num_states());
  for (size_t s = 0; s < servos_.size(); ++s) {
    state(2 * s) = std::clamp(inputs(servos_[s].channel), -limit_, limit_);
    state(2 * s + 1) = 0.0;
  }
  return state;
}

void ServoBank::Derivative(const Eigen::Ref<const Eigen::VectorXd>& state, const InputVector& command,
                           Eigen::Ref<Eigen::VectorXd> state_dot) const {
  for (size_t s = 0; s < servos_.size(); ++s) {
    const Servo& servo = servos_[s];
    const double position = state(2 * s), rate = state(2 * s + 1);
    const double w = servo.w, R = servo.rate_limit;
    const double allowed = std::clamp(position, -limit_, limit_);  // the position the stop allows
    const double target = std::clamp(command(servo.channel), -limit_, limit_);
    const double moving = std::clamp(rate, -R, R);  // the rate the position moves at
    double acceleration = w * w * (target - allowed) - 2.0 * servo.zeta * w * moving;
    if ((rate >= R && acceleration > 0.0) || (rate <= -R && acceleration < 0.0)) acceleration = 0.0;
    state_dot(2 * s + 1) = acceleration - 2.0 * servo.zeta * w * (rate - moving);
    const bool against_stop = (position >= limit_ && moving > 0.0) || (position <= -limit_ && moving < 0.0);
    state_dot(2 * s) = (against_stop ? 0.0 : moving) - w * (position - allowed);
  }
}

InputVector ServoBank::Output(const Eigen::Ref<const Eigen::VectorXd>& state, const InputVector& command) const {
  InputVector applied = command;
  for (size_t s = 0; s < servos_.size(); ++s) {
    applied(servos_[s].channel) = std::clamp(state(2 * s), -limit_, limit_);
  }
  return applied;
}

double ServoBank::fastest_mode_per_s() const {
  double fastest = 0.0;
  for (const Servo& s : servos_) {
    fastest = std::max(fastest, s.w * (s.zeta > 1.0 ? s.zeta + std::sqrt(s.zeta * s.zeta - 1.0) : 1.0));
  }
  return fastest;
}

}  // namespace heli
