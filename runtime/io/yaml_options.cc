#include "runtime/io/yaml_options.h"

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/yaml_input.h"

namespace heli {
namespace {

std::string Join(const std::string& key_path, const std::string& key) {
  return key_path.empty() ? key : key_path + "." + key;
}

// The number node of a value that may be written {value, source}.
YAML::Node NumberNode(const std::string& path, const YAML::Node& node, const std::string& key,
                      const OptionReading& reading, std::string* value_key) {
  *value_key = key;
  if (!reading.sourced_numbers || !node.IsMap()) return node;
  RequireMapWithKeys(path, node, key, {"value", "source"});
  if (node["source"]) ReadString(path, node["source"], key + ".source");
  *value_key = key + ".value";
  return RequireKey(path, node, key, "value");
}

double ReadInRange(const std::string& path, const YAML::Node& node, const std::string& key, const OptionRange& range) {
  const double value = ReadFiniteDouble(path, node, key);
  const std::string problem = range.InFiles().Violation(value, node.Scalar());
  if (!problem.empty()) ThrowYamlError(path, node, key, problem);
  return value;
}

}  // namespace

YAML::Node PresetSection(const std::string& path, const YAML::Node& root, const std::string& section_key) {
  RequireMapWithKeys(path, root, "", {"name", "description", section_key});
  ReadString(path, RequireKey(path, root, "", "name"), "name");
  if (root["description"]) ReadString(path, root["description"], "description");
  return RequireKey(path, root, "", section_key);
}

void ReadOptionField(const std::string& path, const YAML::Node& node, const std::string& key, const OptionField& f,
                     void* options, const OptionReading& reading) {
  switch (f.kind()) {
    case OptionField::Kind::kNumber: {
      std::string value_key;
      const YAML::Node n = NumberNode(path, node, key, reading, &value_key);
      f.SetNumber(options, ReadInRange(path, n, value_key, f.range()));
      break;
    }
    case OptionField::Kind::kVector: {
      const std::vector<double> v = ReadDoubleList(path, node, key, f.size());
      for (int i = 0; i < f.size(); ++i) {
        const std::string problem = f.range().InFiles().Violation(v[i], node[i].Scalar());
        if (!problem.empty()) ThrowYamlError(path, node[i], key + "[" + std::to_string(i) + "]", problem);
        f.SetNumber(options, v[i], i);
      }
      break;
    }
    case OptionField::Kind::kInteger: {
      const OptionRange& r = f.range();
      if (!f.count_noun().empty()) {
        const double v = ReadFiniteDouble(path, node, key);
        if (!(v == std::floor(v) && r.Contains(v))) {
          ThrowYamlError(path, node, key,
                         FormatNumber(v) + " is not a whole number of " + f.count_noun() + " in [" +
                             FormatNumber(r.min) + ", " + FormatNumber(r.max) + "]");
        }
        f.SetInteger(options, static_cast<long long>(v));
        break;
      }
      f.SetInteger(options, ReadBoundedInt(path, node, key, static_cast<int>(r.min), static_cast<int>(r.max)));
      break;
    }
    case OptionField::Kind::kFlag: f.SetFlag(options, ReadBool(path, node, key)); break;
    case OptionField::Kind::kText: f.SetText(options, ReadString(path, node, key)); break;
    case OptionField::Kind::kChoice: {
      const std::string value = ReadString(path, node, key);
      for (size_t i = 0; i < f.choices().size(); ++i) {
        if (f.choices()[i] == value) {
          f.SetChoice(options, static_cast<int>(i));
          return;
        }
      }
      ThrowYamlError(path, node, key, "'" + value + "' is not one of: " + JoinNames(f.choices()));
    }
    case OptionField::Kind::kCustom: break;  // the caller reads it
    case OptionField::Kind::kSection: {
      void* section = f.Section(options);
      ReadOptions(path, node, key, f.section(), section, reading);
      f.MarkPresent(section);
      break;
    }
  }
}

void ReadOptions(const std::string& path, const YAML::Node& node, const std::string& key_path, const OptionTable& table,
                 void* options, const OptionReading& reading) {
  std::vector<std::string> allowed = table.Keys();
  allowed.insert(allowed.end(), reading.extra_keys.begin(), reading.extra_keys.end());
  RequireMapWithKeys(path, node, key_path, allowed);
  for (const OptionField& f : table.fields()) {
    if (f.kind() == OptionField::Kind::kCustom) continue;
    if (f.is_inline()) {  // its keys are this map's: read them from it
      OptionReading inner = reading;
      inner.extra_keys = allowed;
      ReadOptions(path, node, key_path, f.section(), f.Section(options), inner);
      continue;
    }
    const YAML::Node child = node[f.key()];
    const std::string key = Join(key_path, f.key());
    const bool given = child.IsDefined() && !child.IsNull();
    if (!f.alternative_key().empty()) {
      // The value in the other unit: exactly one of the two keys.
      const std::string& other = f.alternative_key();
      const YAML::Node alternative = node[other];
      const bool alternative_given = alternative.IsDefined() && !alternative.IsNull();
      if (given && alternative_given) {
        ThrowYamlError(path, child, key, "give " + other + " or " + f.key() + ", not both");
      }
      if (alternative_given) {
        OptionRange range = f.range().InFiles();
        range.min /= f.alternative_scale();
        range.max /= f.alternative_scale();
        f.SetNumber(options, f.alternative_scale() * ReadInRange(path, alternative, Join(key_path, other), range));
        continue;
      }
      if (!given && f.required()) {
        ThrowYamlError(path, node, Join(key_path, other), "missing (give " + other + " or " + f.key() + ")");
      }
    }
    if (!given) {
      if (f.required()) RequireKey(path, node, key_path, f.key());  // throws "missing"
      continue;
    }
    ReadOptionField(path, child, key, f, options, reading);
  }
  if (!reading.run_checks) return;
  for (const OptionCheck& c : table.checks()) {
    const std::string problem = c.problem(options);
    if (problem.empty()) continue;
    // At the key the file gave: the check's, or its field's other-unit key.
    std::string key = c.key;
    const OptionField* f = table.Find(c.key);
    if (!node[key].IsDefined() && f != nullptr && !f->alternative_key().empty() && node[f->alternative_key()]) {
      key = f->alternative_key();
    }
    const YAML::Node at = node[key];
    ThrowYamlError(path, at.IsDefined() ? at : node, Join(key_path, key), problem);
  }
}

}  // namespace heli
