// Reading an options struct from YAML through its OptionTable (runtime/common/option_table.h):
// the one strict reader of every options section.  An unknown key, a wrong type, a value
// outside its range or choices, a missing required key, or a failed check across fields is
// an InputError "file:line:column: key.path: what was expected, got what".
#pragma once

#include <string>
#include <typeindex>
#include <vector>

#include "runtime/common/option_table.h"

namespace YAML {
class Node;  // yaml-cpp stays an implementation detail of the io library's users
}  // namespace YAML

namespace heli {

struct OptionReading {
  // Keys of the map that the caller reads itself (a preset name, a polymorphic `type`):
  // allowed beside the table's.
  std::vector<std::string> extra_keys;
  // A number may be written {value: number, source: text} (shipped presets give each
  // value's source).
  bool sourced_numbers = false;
  // Run the table's checks across fields after reading (off: the caller checks the merged
  // result of several blocks, as the actuator presets and their overrides).
  bool run_checks = true;
};

// Reads the fields given in map `node` (at `key_path` in file `path`) into `options`; the
// fields not given keep their values.  Then runs the table's checks.
void ReadOptions(const std::string& path, const YAML::Node& node, const std::string& key_path, const OptionTable& table,
                 void* options, const OptionReading& reading = {});

template <class O>
void ReadOptions(const std::string& path, const YAML::Node& node, const std::string& key_path, const OptionTable& table,
                 O* options, const OptionReading& reading = {}) {
  RequireTableType(table, std::type_index(typeid(O)));
  ReadOptions(path, node, key_path, table, static_cast<void*>(options), reading);
}

// The section `section_key` of a preset file (a shipped sensor set or actuator preset:
// `name`, required, `description`, and that section), after checking its keys.
YAML::Node PresetSection(const std::string& path, const YAML::Node& root, const std::string& section_key);

// One field's value from `node` into `options` (the reader of ReadOptions, for callers
// that walk a section themselves).
void ReadOptionField(const std::string& path, const YAML::Node& node, const std::string& key, const OptionField& field,
                     void* options, const OptionReading& reading = {});

}  // namespace heli
