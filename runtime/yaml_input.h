// Reading YAML input with errors that name the file, the line and the key.
//
// Every user-facing YAML file (parameter sets, scenarios) is read through these
// helpers so that a mistake is reported as
//   params/foo.yaml:12:9: parameters.mass.value: expected a number, got 'heavy'
#pragma once

#include <yaml-cpp/yaml.h>

#include <limits>
#include <string>
#include <vector>

namespace heli {

// A YAML file loaded for reading; `path` is kept for error messages.
struct YamlDocument {
  std::string path;
  YAML::Node root;
};

// Loads a YAML file; throws InputError if it cannot be read or parsed.
YamlDocument LoadYamlFile(const std::string& path);

// "path:line:column" of a node (just "path" when the node has no position).
std::string YamlLocation(const std::string& path, const YAML::Node& node);

// Throws InputError "path:line:col: key: message" (with the key path kept in the error).
[[noreturn]] void ThrowYamlError(const std::string& path, const YAML::Node& node, const std::string& key,
                                 const std::string& message);

// Child `name` of map `node`; throws (naming `key_path`.name) if missing or null.
YAML::Node RequireKey(const std::string& path, const YAML::Node& node, const std::string& key_path,
                      const std::string& name);

// Throws if `node` is not a map, or has a key that is not in `allowed`.
void RequireMapWithKeys(const std::string& path, const YAML::Node& node, const std::string& key_path,
                        const std::vector<std::string>& allowed);

// A finite number; throws naming the key and quoting the offending text otherwise.
double ReadFiniteDouble(const std::string& path, const YAML::Node& node, const std::string& key_path);

// A finite number >= min (> min when `strict`), and optionally <= max.
double ReadBoundedDouble(const std::string& path, const YAML::Node& node, const std::string& key_path, double min,
                         bool strict, double max = std::numeric_limits<double>::infinity());

// An integer in [min, max].
int ReadBoundedInt(const std::string& path, const YAML::Node& node, const std::string& key_path, int min, int max);

// true/false.
bool ReadBool(const std::string& path, const YAML::Node& node, const std::string& key_path);

// A list of exactly `size` finite numbers.
std::vector<double> ReadDoubleList(const std::string& path, const YAML::Node& node, const std::string& key_path,
                                   int size);

// `path` as written in `file` (a scenario, a gains file): as is when absolute, else
// relative to the directory of `file`.
std::string ResolveRelativeTo(const std::string& file, const std::string& path);

// A scalar string.
std::string ReadString(const std::string& path, const YAML::Node& node, const std::string& key_path);

}  // namespace heli
