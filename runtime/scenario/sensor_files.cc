#include "runtime/scenario/sensor_files.h"

#include <yaml-cpp/yaml.h>

#include "runtime/common/errors.h"
#include "runtime/io/data_directory.h"
#include "runtime/io/yaml_input.h"
#include "runtime/io/yaml_options.h"
#include "runtime/model/parameter_set.h"

namespace heli {

SensorOptions LoadSensorOptions(const std::string& path, const YAML::Node& node, const std::string& key_path) {
  SensorOptions o;
  ReadOptions(path, node, key_path, SensorOptionTable(), &o);
  return o;
}

SensorOptions LoadSensorOptionsFile(const std::string& path) {
  const YamlDocument doc = LoadYamlFile(path);
  return LoadSensorOptions(path, PresetSection(path, doc.root, "sensors"), "sensors");
}

std::string TypicalSensorSetPath() { return DataPath("params/sensors/typical_small_helicopter.yaml"); }

SensorOptions LoadScenarioSensors(const std::string& path, const YAML::Node& node) {
  const std::string key = "sensors";
  auto load_set = [&](const YAML::Node& name_node, const std::string& name_key) {
    const std::string name = ReadString(path, name_node, name_key);
    try {
      return LoadSensorOptionsFile(ResolvePresetFile("sensors", name, path));
    } catch (const InputError& e) {
      throw InputError(YamlLocation(path, name_node), name_key, "sensor set '" + name + "': " + e.what());
    }
  };
  if (node.IsScalar()) return load_set(node, key);
  if (node.IsMap() && (node["preset"] || node["file"])) {
    RequireMapWithKeys(path, node, key, {"preset", "file", "seed", "faults"});
    if (node["preset"] && node["file"]) ThrowYamlError(path, node, key, "give either preset or file, not both");
    const std::string which = node["preset"] ? "preset" : "file";
    SensorOptions o = load_set(node[which], key + "." + which);
    if (node["seed"]) ReadOptionField(path, node["seed"], key + ".seed", *SensorOptionTable().Find("seed"), &o);
    // Faults are the scenario's, never a sensor set's: a preset flies with them.
    if (node["faults"]) ReadOptions(path, node["faults"], key + ".faults", SensorFaultOptionTable(), &o.faults);
    return o;
  }
  return LoadSensorOptions(path, node, key);
}

}  // namespace heli
