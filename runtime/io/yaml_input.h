// Reading YAML input with errors that name the file, the line and the key.
//
// Every user-facing YAML file (parameter sets, scenarios) is read through these
// helpers so that a mistake is reported as
//   params/foo.yaml:12:9: parameters.mass.value: expected a number, got 'heavy'
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace heli {

// A YAML file loaded for reading; `path` is kept for error messages.
struct YamlDocument {
  std::string path;
  YAML::Node root;
};

// Loads a YAML file; throws InputError if it cannot be read or parsed, or if it is larger
// than 16 MiB, holds a NUL byte or bytes that are not UTF-8, nests lists and maps deeper
// than 64 levels or expands to more than 2 x 10^6 values with its aliases (anchors and
// aliases are allowed; the expansion is counted from the parser's events, before a tree is
// built), or fails RejectBadKeys.
YamlDocument LoadYamlFile(const std::string& path);

// Throws InputError naming the key path if a map of `root` has a key given twice (yaml-cpp
// keeps the first silently) or a key that is a list or a map (every reader's key conversion
// would throw yaml-cpp's own error), if a value or a key holds a control character, or if
// the tree nests deeper than 64 levels or holds more than 2 x 10^6 values (aliases walked
// as what they repeat).  Every file LoadYamlFile reads is checked; call it on YAML parsed
// elsewhere (a --set value).  Iterative: no recursion depth.
void RejectBadKeys(const std::string& path, const YAML::Node& root);

// A cache of parsed YAML files.  While a Scope for it lives on a thread, that thread's
// LoadYamlFile reads and parses each file once and hands out deep copies of that tree
// afterwards: a campaign loads one scenario per run from the same few files, where parsing
// costs ten times the copy, and every run sees the files as they were when first read.
// The copies carry no line numbers (yaml-cpp's Clone drops them), so a caller that catches
// an error from a cached load loads again under Scope(nullptr) for the message with the
// file's line.  Thread-safe.
class YamlFileCache {
 public:
  YamlFileCache() = default;
  YamlFileCache(const YamlFileCache&) = delete;
  YamlFileCache& operator=(const YamlFileCache&) = delete;

  // This thread's loads go through `cache` (nullptr: read the files) until destroyed.
  class Scope {
   public:
    explicit Scope(YamlFileCache* cache);
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    YamlFileCache* previous_;
  };

  // The files read through the cache, in the order first read, with Fnv1a64 of their text.
  std::vector<std::pair<std::string, std::uint64_t>> Files() const;

  // A tree parsed from text under `key` (a --set value): with a cache in scope on this
  // thread, `parse()` runs once per cache and key and later calls get a deep copy of its
  // tree (without positions, as the files' copies); without one, `parse()` runs every time.
  // A campaign applies its `set:` and its controllers' overrides to every run, and each
  // sample's values to every scenario and controller: the last kMaxParsedTrees keys are
  // kept.  A `parse()` that throws keeps nothing.
  template <typename Parse>
  static YAML::Node Parsed(const std::string& key, const Parse& parse) {
    YamlFileCache* cache = Current();
    if (cache == nullptr) return parse();
    YAML::Node copy;
    if (cache->FindParsed(key, &copy)) return copy;
    YAML::Node tree = parse();
    cache->StoreParsed(key, tree);
    return tree;
  }
  static constexpr std::size_t kMaxParsedTrees = 4096;

  // A value built from cached files alone (a parameter set from its file), under `key`:
  // with a cache in scope on this thread, `make()` runs once per cache and key and later
  // calls get a copy of its value (a run of a campaign then neither copies nor reads the
  // file's tree again); without one, `make()` runs every time.  A `make()` that throws
  // keeps nothing.
  template <typename T, typename Make>
  static T Derived(const std::string& key, const Make& make) {
    YamlFileCache* cache = Current();
    if (cache == nullptr) return make();
    if (const std::shared_ptr<const void> found = cache->FindDerived(key)) return *static_cast<const T*>(found.get());
    auto value = std::make_shared<const T>(make());
    cache->StoreDerived(key, value);
    return *value;
  }

 private:
  static YamlFileCache* Current();
  std::shared_ptr<const void> FindDerived(const std::string& key) const;
  void StoreDerived(const std::string& key, std::shared_ptr<const void> value);
  bool FindParsed(const std::string& key, YAML::Node* copy) const;
  void StoreParsed(const std::string& key, const YAML::Node& tree);

  friend YamlDocument LoadYamlFile(const std::string& path);
  YamlDocument Load(const std::string& path);

  struct Entry {
    YAML::Node tree;
    std::uint64_t hash = 0;
  };
  mutable std::mutex mutex_;  // guards the entries and every tree they hold
  std::map<std::string, Entry> entries_;
  std::map<std::string, std::shared_ptr<const void>> derived_;
  std::vector<std::string> order_;
  std::map<std::string, YAML::Node> parsed_;  // the trees Parsed keeps, first in first out:
  std::deque<std::string> parsed_order_;      // ... their keys in the order stored
};

// "path:line:column" of a node (just "path" when the node has no position).
std::string YamlLocation(const std::string& path, const YAML::Node& node);

// Throws InputError "path:line:col: key: message" (with the key path kept in the error).
[[noreturn]] void ThrowYamlError(const std::string& path, const YAML::Node& node, const std::string& key,
                                 const std::string& message);

// Child `name` of map `node`; throws (naming `key_path`.name) if missing or null.
YAML::Node RequireKey(const std::string& path, const YAML::Node& node, const std::string& key_path,
                      const std::string& name);

// The name a map key gives (`key_node`, a map's item.first); throws, naming the map at
// `key_path`, if the key is a list or a map.
std::string KeyName(const std::string& path, const YAML::Node& key_node, const std::string& key_path);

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
