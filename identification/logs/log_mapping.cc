#include "identification/logs/log_mapping.h"

#include <cmath>

#include "identification/logs/signals.h"
#include "identification/logs/units.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/yaml_input.h"

namespace heli {
namespace ident {
namespace {

// The ULog keys of a source: `topic`, `instance`, and `field` or (roll, pitch, yaw)
// `quaternion`.
void ReadTopicSource(const std::string& path, const YAML::Node& node, const std::string& key, SignalSource* source) {
  if (node["column"] || node["variable"]) {
    ThrowYamlError(path, node, key, "`topic` (ULog) cannot be combined with `column` or `variable`");
  }
  source->topic = ReadString(path, node["topic"], key + ".topic");
  if (source->topic.empty()) ThrowYamlError(path, node["topic"], key + ".topic", "must not be empty");
  if (node["instance"]) source->instance = ReadBoundedInt(path, node["instance"], key + ".instance", 0, 255);
  if (node["field"]) source->field = ReadString(path, node["field"], key + ".field");
  if (node["quaternion"]) {
    source->quaternion = ReadString(path, node["quaternion"], key + ".quaternion");
    const std::string& s = source->signal;
    if (s != "roll" && s != "pitch" && s != "yaw") {
      ThrowYamlError(path, node["quaternion"], key + ".quaternion", "gives Euler angles: only for roll, pitch and yaw");
    }
    if (node["field"]) ThrowYamlError(path, node, key, "has both `field` and `quaternion`; give one");
    for (const char* angle_key : {"unit", "frame"}) {
      if (node[angle_key]) {
        ThrowYamlError(path, node[angle_key], key + "." + angle_key,
                       "does not apply to `quaternion` (PX4's q is body FRD to NED; its angles are in rad)");
      }
    }
  }
  if (source->field.empty() && source->quaternion.empty() && source->signal != "time") {
    ThrowYamlError(path, node, key, "needs `field` (or `quaternion` for roll, pitch and yaw) with `topic`");
  }
}

SignalSource ReadSource(const std::string& path, const YAML::Node& node, const std::string& key,
                        const std::string& signal) {
  RequireMapWithKeys(path, node, key,
                     {"column", "variable", "topic", "instance", "field", "quaternion", "unit", "frame", "sign",
                      "scale", "offset", "optional", "held"});
  SignalSource source;
  source.signal = signal;
  source.where = YamlLocation(path, node);
  if (node["column"]) source.column = ReadString(path, node["column"], key + ".column");
  if (node["variable"]) source.variable = ReadString(path, node["variable"], key + ".variable");
  if (node["topic"]) {
    ReadTopicSource(path, node, key, &source);
  } else {
    for (const char* ulog_key : {"instance", "field", "quaternion"}) {
      if (node[ulog_key]) ThrowYamlError(path, node[ulog_key], key + "." + ulog_key, "applies to ULog `topic:` only");
    }
  }
  if (source.column.empty() && source.variable.empty() && source.topic.empty()) {
    ThrowYamlError(path, node, key, "needs `column` (CSV), `variable` (MAT) or `topic` (ULog)");
  }
  if (node["unit"]) {
    source.unit = ReadString(path, node["unit"], key + ".unit");
    UnitConversion conversion;
    if (!LookupUnit(source.unit, &conversion)) {
      ThrowYamlError(path, node["unit"], key + ".unit",
                     "unknown unit '" + source.unit + "' (known: " + KnownUnitList() + ")");
    }
  }
  if (node["sign"]) {
    source.sign = ReadFiniteDouble(path, node["sign"], key + ".sign");
    if (source.sign != 1.0 && source.sign != -1.0) {
      ThrowYamlError(path, node["sign"], key + ".sign", "expected 1 or -1");
    }
  }
  if (node["scale"]) {
    source.scale = ReadFiniteDouble(path, node["scale"], key + ".scale");
    if (source.scale == 0.0) ThrowYamlError(path, node["scale"], key + ".scale", "must not be 0");
  }
  if (node["offset"]) source.offset = ReadFiniteDouble(path, node["offset"], key + ".offset");
  if (node["optional"]) source.optional = ReadBool(path, node["optional"], key + ".optional");
  if (node["held"]) source.held = ReadBool(path, node["held"], key + ".held");
  return source;
}

// The text of a `frame:` key ("" when absent).
std::string FrameText(const std::string& path, const YAML::Node& node, const std::string& key) {
  return node["frame"] ? ReadString(path, node["frame"], key + ".frame") : std::string();
}

// The error for a `frame:` that is unknown or does not apply to the signal's axis.
[[noreturn]] void ThrowFrameMismatch(const std::string& signal, const std::string& frame, const std::string& where) {
  const SignalInfo* info = FindSignal(signal);
  const SignalAxis axis = info != nullptr ? info->axis : SignalAxis::kScalar;
  const char* expected = IsBodyAxis(axis)     ? "frd or flu (body axes)"
                         : IsEarthAxis(axis)  ? "ned or enu (earth axes)"
                         : IsEulerAngle(axis) ? "frd_ned or flu_enu (Euler angles)"
                                              : "no frame (this signal has no axis)";
  throw InputError(where + ": signals." + signal + ".frame: '" + frame + "' does not apply to this signal; expected " +
                   expected);
}

// One entry `name: {column: ..., unit: ..., frame: ...}` of `signals:`, checked against
// the known signals, the entries before it, the signal's unit and its axis.
SignalSource ReadSignal(const std::string& path, const YAML::Node& name_node, const YAML::Node& node,
                        const LogMapping& mapping) {
  const std::string name = KeyName(path, name_node, "signals");
  const std::string key = "signals." + name;
  const SignalInfo* info = FindSignal(name);
  if (info == nullptr) {
    ThrowYamlError(path, name_node, key, "unknown signal (known signals: " + KnownSignalList() + ")");
  }
  for (const SignalSource& earlier : mapping.signals) {
    if (earlier.signal == name) {
      ThrowYamlError(path, name_node, key, "mapped twice (first at " + earlier.where + ")");
    }
  }
  SignalSource source = ReadSource(path, node, key, name);
  if (!source.unit.empty()) {
    UnitConversion conversion;
    LookupUnit(source.unit, &conversion);
    if (conversion.si_unit != info->unit) {
      ThrowYamlError(path, node["unit"], key + ".unit",
                     "'" + source.unit + "' cannot be converted to " + info->unit + " (" + info->description + ")");
    }
  }
  const std::string frame = FrameText(path, node, key);
  if (!frame.empty()) {
    AxisFrame value;
    if (!StringToAxisFrame(frame, &value)) ThrowFrameMismatch(name, frame, source.where);
    source.frame = value;
  }
  double sign = 1.0, constant = 0.0;
  FrameConversion(name, source.frame, source.where, &sign, &constant);  // throws if it does not apply
  return source;
}

}  // namespace

void FrameConversion(const std::string& signal, std::optional<AxisFrame> frame, const std::string& where, double* sign,
                     double* constant) {
  *sign = 1.0;
  *constant = 0.0;
  if (!frame) return;
  const SignalInfo* info = FindSignal(signal);
  const SignalAxis axis = info != nullptr ? info->axis : SignalAxis::kScalar;
  if (IsBodyAxis(axis) && (*frame == AxisFrame::kFrd || *frame == AxisFrame::kFlu)) {
    // FLU: y left and z up, so the y and z components (and rates about them) flip.
    if (*frame == AxisFrame::kFlu && axis != SignalAxis::kBodyX) *sign = -1.0;
    return;
  }
  if (IsEarthAxis(axis) && (*frame == AxisFrame::kNed || *frame == AxisFrame::kEnu)) {
    // ENU: the column holds the component along the same geographic axis; up = -down.
    if (*frame == AxisFrame::kEnu && axis == SignalAxis::kDown) *sign = -1.0;
    return;
  }
  if (IsEulerAngle(axis) && (*frame == AxisFrame::kFrdNed || *frame == AxisFrame::kFluEnu)) {
    // FLU body in ENU: roll is the same, pitch is positive nose down, and yaw is measured
    // from east, counter-clockwise seen from above: psi_NED = pi/2 - psi_ENU.
    if (*frame == AxisFrame::kFluEnu && axis == SignalAxis::kPitchAngle) *sign = -1.0;
    if (*frame == AxisFrame::kFluEnu && axis == SignalAxis::kYawAngle) {
      *sign = -1.0;
      *constant = M_PI / 2.0;
    }
    return;
  }
  ThrowFrameMismatch(signal, AxisFrameToString(*frame), where);
}

SiConversion SourceToSi(const SignalSource& source, const std::string& unit) {
  SiConversion c;
  UnitConversion conversion;
  LookupUnit(unit, &conversion);
  c.factor = conversion.factor;
  c.sign = source.sign;
  c.scale = source.scale;
  c.offset = source.offset;
  if (source.signal != "time")
    FrameConversion(source.signal, source.frame, source.where, &c.frame_sign, &c.frame_constant);
  return c;
}

LogMapping LoadLogMapping(const std::string& path) {
  const YamlDocument doc = LoadYamlFile(path);
  RequireMapWithKeys(
      path, doc.root, "",
      {"name", "description", "format", "time", "sample_rate_hz", "input_interpolation", "signals", "ignore"});
  LogMapping mapping;
  mapping.path = path;
  mapping.name = ReadString(path, RequireKey(path, doc.root, "", "name"), "name");
  if (doc.root["description"]) {
    mapping.description = ReadString(path, doc.root["description"], "description");
  }
  if (doc.root["format"]) {
    const std::string format = ReadString(path, doc.root["format"], "format");
    LogFormat value;
    if (!StringToLogFormat(format, &value)) {
      ThrowYamlError(path, doc.root["format"], "format",
                     "expected " + JoinNames(AllNames(LogFormatToString)) + ", got '" + format + "'");
    }
    mapping.format = value;
  }
  mapping.time = ReadSource(path, RequireKey(path, doc.root, "", "time"), "time", "time");
  if (!FrameText(path, doc.root["time"], "time").empty()) {
    ThrowYamlError(path, doc.root["time"], "time.frame", "time has no frame");
  }
  if (!mapping.time.unit.empty()) {
    UnitConversion conversion;
    LookupUnit(mapping.time.unit, &conversion);
    if (conversion.si_unit != "s") {
      ThrowYamlError(path, doc.root["time"]["unit"], "time.unit",
                     "'" + mapping.time.unit + "' is not a unit of time (s, ms, us)");
    }
  }
  if (doc.root["sample_rate_hz"]) {
    mapping.sample_rate_hz = ReadFiniteDouble(path, doc.root["sample_rate_hz"], "sample_rate_hz");
    if (!(mapping.sample_rate_hz > 0.0)) {
      ThrowYamlError(path, doc.root["sample_rate_hz"], "sample_rate_hz", "must be > 0");
    }
  }
  if (doc.root["input_interpolation"]) {
    const std::string text = ReadString(path, doc.root["input_interpolation"], "input_interpolation");
    InputInterpolation value;
    if (!StringToInputInterpolation(text, &value) || value == InputInterpolation::kAuto) {
      ThrowYamlError(
          path, doc.root["input_interpolation"], "input_interpolation",
          "expected hold (inputs applied by zero-order hold) or cubic (sampled smooth inputs), got '" + text + "'");
    }
    mapping.input_interpolation = value;
  }

  const YAML::Node signals = RequireKey(path, doc.root, "", "signals");
  if (!signals.IsMap() || signals.size() == 0) {
    ThrowYamlError(path, signals, "signals", "expected a map of signal: {column: ..., unit: ...}");
  }
  for (const auto& item : signals) mapping.signals.push_back(ReadSignal(path, item.first, item.second, mapping));
  if (doc.root["ignore"]) {
    const YAML::Node ignore = doc.root["ignore"];
    if (!ignore.IsSequence()) ThrowYamlError(path, ignore, "ignore", "expected a list of column names");
    for (size_t i = 0; i < ignore.size(); ++i) {
      mapping.ignored_columns.push_back(ReadString(path, ignore[i], "ignore[" + std::to_string(i) + "]"));
    }
  }
  return mapping;
}

}  // namespace ident
}  // namespace heli
