#include "runtime/io/yaml_overrides.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdlib>

#include "runtime/io/yaml_input.h"

namespace heli {

// Applies "a.b.c=value" to the document.
void ApplyOverride(YAML::Node root, const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--set " + text + ": expected KEY=VALUE with a dotted key, e.g. wind.gust.magnitude=11");
  }
  const std::string key = text.substr(0, eq);
  // Parsed and checked once per campaign (which applies the same overrides to many runs).
  YAML::Node value = YamlFileCache::Parsed("--set " + text, [&] {
    YAML::Node parsed;
    try {
      parsed = YAML::Load(text.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw InputError("--set " + text + ": value is not valid YAML: " + e.msg);
    }
    try {
      RejectBadKeys("--set " + text, parsed);
    } catch (const InputError& e) {
      if (e.detail().empty()) throw;
      // The value's own position (1:1 of a one-line text) says nothing; its key does.
      const std::string inner = e.key_path() == "(top level)" ? "" : e.key_path();
      throw InputError("--set " + text, inner.empty() ? key : key + "." + inner, e.detail());
    }
    return parsed;
  });
  if (key.back() == '.') throw InputError("--set " + text + ": empty component in key '" + key + "'");
  std::vector<std::string> parts;
  for (size_t start = 0; start < key.size();) {
    const size_t dot = std::min(key.find('.', start), key.size());
    if (dot == start) throw InputError("--set " + text + ": empty component in key '" + key + "'");
    parts.push_back(key.substr(start, dot - start));
    start = dot + 1;
  }
  YAML::Node node;
  node.reset(root);
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    if (node.IsSequence()) {
      char* end = nullptr;
      const long index = std::strtol(parts[i].c_str(), &end, 10);
      if (*end != '\0' || index < 0 || index >= static_cast<long>(node.size())) {
        throw InputError("--set " + text + ": '" + parts[i] + "' is not an index of the list at '" +
                         key.substr(0, key.find(parts[i])) + "'");
      }
      node.reset(node[index]);  // rebind; `node = ...` would assign through the alias
      continue;
    }
    if (!node.IsMap() && !node.IsNull()) {
      throw InputError("--set " + text + ": '" + parts[i] + "' is inside a value that is not a map");
    }
    if (!node[parts[i]].IsDefined() || node[parts[i]].IsNull()) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
    node.reset(node[parts[i]]);  // rebind; `node = ...` would assign through the alias
  }
  if (node.IsSequence()) {
    char* end = nullptr;
    const long index = std::strtol(parts.back().c_str(), &end, 10);
    if (*end != '\0' || index < 0 || index >= static_cast<long>(node.size())) {
      throw InputError("--set " + text + ": '" + parts.back() + "' is not an index of the list");
    }
    node[index] = value;
  } else {
    // A scalar here (the file's top level, or a value) would make yaml-cpp throw its own error.
    if (!node.IsMap() && !node.IsNull()) {
      throw InputError("--set " + text + ": '" + parts.back() + "' is inside a value that is not a map");
    }
    node[parts.back()] = value;
  }
}

namespace {

// The override whose key the error is about: the overridden key itself, something inside
// it ("wind.gust=..." for an error at wind.gust.magnitude), or a map the override created
// on its way ("windd.gust.x=1" for an unknown key windd).  nullptr if none.
const std::string* OverrideThatCaused(const InputError& e, const std::vector<std::string>& overrides) {
  const std::string& error_key = e.key_path();
  if (error_key.empty()) return nullptr;
  auto inside = [](const std::string& key, const std::string& prefix) {
    return key == prefix || (key.size() > prefix.size() && key.compare(0, prefix.size(), prefix) == 0 &&
                             (key[prefix.size()] == '.' || key[prefix.size()] == '['));
  };
  for (const std::string& o : overrides) {
    const std::string key = o.substr(0, o.find('='));
    if (inside(error_key, key) || inside(key, error_key)) return &o;
  }
  return nullptr;
}

}  // namespace

void RethrowNamingOverride(const InputError& e, const std::vector<std::string>& overrides) {
  const std::string* cause = OverrideThatCaused(e, overrides);
  if (cause == nullptr) throw e;
  // The node came from the command line, not from the file: no file position.
  throw InputError("--set " + *cause, e.key_path(), e.detail());
}

}  // namespace heli
