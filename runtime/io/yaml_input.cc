#include "runtime/io/yaml_input.h"

#include <yaml-cpp/eventhandler.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/input_file.h"

namespace heli {
namespace {

// The largest YAML file read [bytes]: parameter sets, scenarios, gains and mappings are a
// few kilobytes; a larger file is not one of them.
constexpr std::uintmax_t kMaxYamlFileBytes = 16u << 20;

// Lists and maps may nest this deep: the toolchain's files nest a few levels (a campaign's
// controllers[2].set.KEY[0] is 4); yaml-cpp's own guard (500) comes after the stack.
constexpr int kMaxYamlDepth = 64;
// At most this many values in a document, aliases expanded: a scenario holds a few hundred,
// a campaign's list of values at most 10^6 (campaign_spec.cc); nine anchors of nine aliases
// each ("billion laughs") would repeat 9^9.
constexpr std::size_t kMaxYamlNodes = 2000000;

std::string ExpansionMessage() {
  return "the document expands to more than " + std::to_string(kMaxYamlNodes) +
         " values (aliases '*name' repeating anchors '&name'): refused, no input file of the toolchain is that large";
}

std::string DepthMessage() { return "lists and maps nested deeper than " + std::to_string(kMaxYamlDepth) + " levels"; }

// The size of a document with its aliases expanded, and its nesting, counted from the
// parser's events before any tree is built: each value counts 1 and an alias what its
// anchored value counted, so that "billion laughs" is refused after a few hundred events
// instead of a walk over 9^9 repetitions.  Errors name the line and the key.
class ExpansionLimit : public YAML::EventHandler {
 public:
  explicit ExpansionLimit(const std::string& path) : path_(path) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { Value(mark, anchor, "", false); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, const std::string& value) override {
    Value(mark, anchor, value, true);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    const auto found = sizes_.find(anchor);
    Child(mark, "", false);
    Add(mark, found == sizes_.end() ? 1 : found->second);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Open(mark, anchor, false);
  }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Open(mark, anchor, true);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapEnd() override { Close(); }

 private:
  struct Collection {
    YAML::anchor_t anchor;
    bool map;
    std::size_t size = 1;  // itself and everything in it
    std::size_t children = 0;
    std::string key;  // a map's key read last
  };

  // A value starts in the innermost collection: a map's keys and values alternate.
  void Child(const YAML::Mark&, const std::string& scalar, bool is_scalar) {
    if (open_.empty()) return;
    Collection& c = open_.back();
    if (c.map && c.children % 2 == 0) c.key = is_scalar ? scalar : "?";
    ++c.children;
  }
  void Value(const YAML::Mark& mark, YAML::anchor_t anchor, const std::string& scalar, bool is_scalar) {
    Child(mark, scalar, is_scalar);
    Add(mark, 1);
    if (anchor != YAML::NullAnchor) sizes_[anchor] = 1;
  }
  void Open(const YAML::Mark& mark, YAML::anchor_t anchor, bool map) {
    Child(mark, "", false);
    if (open_.size() >= static_cast<std::size_t>(kMaxYamlDepth)) Fail(mark, DepthMessage());
    Add(mark, 1);
    open_.push_back({anchor, map, 1, 0, ""});
  }
  void Close() {
    const Collection c = std::move(open_.back());
    open_.pop_back();
    if (c.anchor != YAML::NullAnchor) sizes_[c.anchor] = c.size;
  }
  void Add(const YAML::Mark& mark, std::size_t n) {
    total_ += n;
    if (total_ > kMaxYamlNodes) Fail(mark, ExpansionMessage());
    for (Collection& c : open_) c.size += n;
  }
  // "a.b[2].c", where the parser is.
  std::string KeyPath() const {
    std::string key_path;
    for (const Collection& c : open_) {
      if (c.map) {
        key_path += (key_path.empty() ? "" : ".") + c.key;
      } else if (c.children > 0) {
        key_path += "[" + std::to_string(c.children - 1) + "]";
      }
    }
    return key_path.empty() ? "(top level)" : key_path;
  }
  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& detail) const {
    throw InputError(path_ + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1),
                     PrintableText(KeyPath()), detail);
  }

  const std::string& path_;
  std::vector<Collection> open_;
  std::map<YAML::anchor_t, std::size_t> sizes_;
  std::size_t total_ = 0;
};

// Throws naming `key_path` if `text` (a scalar or a key) holds a control byte: yaml-cpp turns
// the escapes "\0" or "\x01" into the byte itself, and a NUL would cut a number short
// ("1.5\0e-5" read as 1.5) or a file name.
void RejectControlBytes(const std::string& path, const YAML::Node& node, const std::string& key_path,
                        const std::string& text) {
  const size_t control = FirstControlByte(text);
  if (control == std::string::npos) return;
  throw InputError(YamlLocation(path, node), key_path,
                   "a control character (byte " + std::to_string(static_cast<unsigned char>(text[control])) + ") in '" +
                       PrintableText(text) + "': a value is text without control characters");
}

// The text of a file; throws InputError if it cannot be read.
std::string ReadYamlText(const std::string& path) {
  RejectDirectory(path, "YAML");
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (!error && size > kMaxYamlFileBytes) {
    throw InputError(path + ": " + std::to_string(size) + " bytes; a YAML input file may have at most " +
                     std::to_string(kMaxYamlFileBytes) + " bytes");
  }
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read file");
  return text.str();
}

// "line:column" (1-based) of byte `offset` of `text`.
std::string TextPosition(const std::string& text, size_t offset) {
  size_t line = 1, column = 1;
  for (size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return std::to_string(line) + ":" + std::to_string(column);
}

YAML::Node ParseYaml(const std::string& path, const std::string& text) {
  const size_t nul = text.find('\0');
  if (nul != std::string::npos) {
    throw InputError(path + ":" + TextPosition(text, nul) +
                     ": a NUL byte: not a text file, or a value cut short (\"1.5\\0e-5\" would read as 1.5)");
  }
  const size_t invalid = FirstInvalidUtf8(text);
  if (invalid != std::string::npos) {
    throw InputError(path + ":" + TextPosition(text, invalid) + ": byte " + std::to_string(invalid) +
                     " is not UTF-8 text (YAML files are UTF-8)");
  }
  try {
    std::istringstream events(text);
    YAML::Parser parser(events);
    ExpansionLimit limit(path);
    parser.HandleNextDocument(limit);
    YAML::Node root = YAML::Load(text);
    RejectBadKeys(path, root);
    return root;
  } catch (const YAML::Exception& e) {
    std::ostringstream message;
    message << path;
    if (!e.mark.is_null()) message << ":" << e.mark.line + 1 << ":" << e.mark.column + 1;
    message << ": invalid YAML: " << e.msg;
    throw InputError(message.str());
  }
}

// The cache this thread's loads go through (nullptr: none).
thread_local YamlFileCache* thread_cache = nullptr;

}  // namespace

void RejectBadKeys(const std::string& path, const YAML::Node& root) {
  // Depth first, each list or map left once its children are done, so that its size (with
  // the aliases in it expanded) is known: an alias (the same node again, at the same place
  // of the file) is not walked twice but counted as the size it had.
  struct Frame {
    YAML::Node node;
    std::string key_path;
    int depth;           // lists and maps around the node
    std::size_t parent;  // index of the enclosing frame
    bool entered = false;
    std::size_t size = 1;  // the node and everything in it, aliases expanded
  };
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  // Collections checked, by where they start in the file, their kind and their length.
  using Place = std::tuple<int, bool, std::size_t>;
  std::map<Place, std::size_t> checked;
  const auto place_of = [](const YAML::Node& node) { return Place{node.Mark().pos, node.IsMap(), node.size()}; };
  std::vector<Frame> stack;
  stack.push_back({root, "", 0, kNone});
  std::size_t expanded = 0;
  while (!stack.empty()) {
    const std::size_t index = stack.size() - 1;
    if (stack[index].entered) {  // its children are done
      const Frame done = std::move(stack[index]);
      stack.pop_back();
      if ((done.node.IsMap() || done.node.IsSequence()) && !done.node.Mark().is_null()) {
        checked[place_of(done.node)] = done.size;
      }
      if (done.parent != kNone) stack[done.parent].size += done.size;
      continue;
    }
    stack[index].entered = true;
    const YAML::Node node = stack[index].node;
    const std::string key_path = stack[index].key_path;
    const int depth = stack[index].depth;
    const std::string where = key_path.empty() ? "(top level)" : key_path;
    const bool collection = node.IsSequence() || node.IsMap();
    const auto known = collection && !node.Mark().is_null() ? checked.find(place_of(node)) : checked.end();
    const std::size_t size = known != checked.end() ? known->second : 1;
    expanded += size;
    if (expanded > kMaxYamlNodes) throw InputError(YamlLocation(path, node), where, ExpansionMessage());
    if (known != checked.end()) {
      stack[index].size = size;
      continue;
    }
    if (node.IsScalar()) RejectControlBytes(path, node, where, node.Scalar());
    if (!collection) continue;
    if (depth >= kMaxYamlDepth) throw InputError(YamlLocation(path, node), where, DepthMessage());
    if (node.IsSequence()) {
      for (size_t i = node.size(); i-- > 0;) {
        stack.push_back({node[i], key_path + "[" + std::to_string(i) + "]", depth + 1, index});
      }
      continue;
    }
    std::map<std::string, YAML::Mark> seen;
    for (const auto& entry : node) {
      // A list or a map as a key ("? [a, b]: 1") would make every reader's key conversion
      // throw yaml-cpp's own error (found by fuzz/log_mapping_fuzz.cc).
      if (!entry.first.IsScalar()) {
        throw InputError(YamlLocation(path, entry.first), where, "a key must be a name, not a list or a map");
      }
      const std::string key = entry.first.Scalar();
      RejectControlBytes(path, entry.first, where, key);
      const std::string child = key_path.empty() ? key : key_path + "." + key;
      const auto [first, inserted] = seen.emplace(key, entry.first.Mark());
      if (!inserted) {
        throw InputError(YamlLocation(path, entry.first), child,
                         "duplicate key '" + key + "' (first at line " + std::to_string(first->second.line + 1) +
                             "): a value given twice, one of them would be ignored");
      }
      stack.push_back({entry.second, child, depth + 1, index});
    }
  }
}

YamlDocument LoadYamlFile(const std::string& path) {
  if (thread_cache != nullptr) return thread_cache->Load(path);
  return YamlDocument{path, ParseYaml(path, ReadYamlText(path))};
}

YamlFileCache* YamlFileCache::Current() { return thread_cache; }

std::shared_ptr<const void> YamlFileCache::FindDerived(const std::string& key) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto found = derived_.find(key);
  return found == derived_.end() ? nullptr : found->second;
}

void YamlFileCache::StoreDerived(const std::string& key, std::shared_ptr<const void> value) {
  const std::lock_guard<std::mutex> lock(mutex_);
  derived_.emplace(key, std::move(value));  // two threads may build it: the first stays
}

bool YamlFileCache::FindParsed(const std::string& key, YAML::Node* copy) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto found = parsed_.find(key);
  if (found == parsed_.end()) return false;
  *copy = YAML::Clone(found->second);
  return true;
}

void YamlFileCache::StoreParsed(const std::string& key, const YAML::Node& tree) {
  YAML::Node copy = YAML::Clone(tree);
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!parsed_.emplace(key, std::move(copy)).second) return;  // two threads may parse it: the first stays
  parsed_order_.push_back(key);
  if (parsed_order_.size() > kMaxParsedTrees) {
    parsed_.erase(parsed_order_.front());
    parsed_order_.pop_front();
  }
}

YamlFileCache::Scope::Scope(YamlFileCache* cache) : previous_(thread_cache) { thread_cache = cache; }
YamlFileCache::Scope::~Scope() { thread_cache = previous_; }

std::vector<std::pair<std::string, std::uint64_t>> YamlFileCache::Files() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::pair<std::string, std::uint64_t>> files;
  for (const std::string& path : order_) files.emplace_back(path, entries_.at(path).hash);
  return files;
}

// The first load of a file returns the parse itself (with its line numbers) and keeps a
// copy; later loads get copies of the copy.
YamlDocument YamlFileCache::Load(const std::string& path) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto found = entries_.find(path);
  if (found != entries_.end()) return YamlDocument{path, YAML::Clone(found->second.tree)};
  const std::string text = ReadYamlText(path);
  YAML::Node tree = ParseYaml(path, text);
  entries_[path] = Entry{YAML::Clone(tree), Fnv1a64(text)};
  order_.push_back(path);
  return YamlDocument{path, tree};
}

std::string YamlLocation(const std::string& path, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return path;
  return path + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

void ThrowYamlError(const std::string& path, const YAML::Node& node, const std::string& key,
                    const std::string& message) {
  throw InputError(YamlLocation(path, node), key, message);
}

YAML::Node RequireKey(const std::string& path, const YAML::Node& node, const std::string& key_path,
                      const std::string& name) {
  const std::string key = key_path.empty() ? name : key_path + "." + name;
  // yaml-cpp throws its own error for a key looked up in a scalar or a list (found by
  // fuzz/scenario_fuzz.cc: "reference: type:hover" is the scalar "type:hover").
  if (node.IsScalar() || node.IsSequence()) {
    ThrowYamlError(path, node, key_path.empty() ? "(top level)" : key_path, "expected a map of keys");
  }
  const YAML::Node child = node[name];
  if (!child.IsDefined() || child.IsNull()) ThrowYamlError(path, node, key, "missing");
  return child;
}

std::string KeyName(const std::string& path, const YAML::Node& key_node, const std::string& key_path) {
  if (!key_node.IsScalar()) {
    ThrowYamlError(path, key_node, key_path.empty() ? "(top level)" : key_path,
                   "a key must be a name, not a list or a map");
  }
  RejectControlBytes(path, key_node, key_path.empty() ? "(top level)" : key_path, key_node.Scalar());
  return key_node.Scalar();
}

void RequireMapWithKeys(const std::string& path, const YAML::Node& node, const std::string& key_path,
                        const std::vector<std::string>& allowed) {
  const std::string key = key_path.empty() ? "(top level)" : key_path;
  if (!node.IsMap()) ThrowYamlError(path, node, key, "expected a map of keys");
  for (const auto& item : node) {
    const std::string name = KeyName(path, item.first, key_path);
    bool known = false;
    for (const auto& a : allowed) known = known || a == name;
    if (!known) {
      ThrowYamlError(path, item.first, key_path.empty() ? name : key_path + "." + name,
                     "unknown key (expected one of: " + JoinNames(allowed) + ")");
    }
  }
}

double ReadFiniteDouble(const std::string& path, const YAML::Node& node, const std::string& key_path) {
  if (!node.IsScalar()) ThrowYamlError(path, node, key_path, "expected a number");
  const std::string text = node.Scalar();
  RejectControlBytes(path, node, key_path, text);
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0') {
    ThrowYamlError(path, node, key_path, "expected a number, got '" + PrintableText(text) + "'");
  }
  if (!std::isfinite(value)) {
    ThrowYamlError(path, node, key_path, "expected a finite number, got '" + PrintableText(text) + "'");
  }
  return value;
}

double ReadBoundedDouble(const std::string& path, const YAML::Node& node, const std::string& key_path, double min,
                         bool strict, double max) {
  const double value = ReadFiniteDouble(path, node, key_path);
  if (strict ? !(value > min) : !(value >= min)) {
    std::ostringstream s;
    s << "must be " << (strict ? "> " : ">= ") << min << ", got " << node.Scalar();
    ThrowYamlError(path, node, key_path, s.str());
  }
  if (!(value <= max)) {
    std::ostringstream s;
    s << "must be <= " << max << ", got " << node.Scalar();
    ThrowYamlError(path, node, key_path, s.str());
  }
  return value;
}

int ReadBoundedInt(const std::string& path, const YAML::Node& node, const std::string& key_path, int min, int max) {
  const double value = ReadFiniteDouble(path, node, key_path);
  if (value != std::floor(value) || value < min || value > max) {
    ThrowYamlError(
        path, node, key_path,
        "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " + node.Scalar());
  }
  return static_cast<int>(value);
}

bool ReadBool(const std::string& path, const YAML::Node& node, const std::string& key_path) {
  if (node.IsScalar()) {
    const std::string text = node.Scalar();
    if (text == "true") return true;
    if (text == "false") return false;
  }
  ThrowYamlError(path, node, key_path, "expected true or false");
}

std::vector<double> ReadDoubleList(const std::string& path, const YAML::Node& node, const std::string& key_path,
                                   int size) {
  if (!node.IsSequence() || static_cast<int>(node.size()) != size) {
    ThrowYamlError(path, node, key_path, "expected a list of " + std::to_string(size) + " numbers");
  }
  std::vector<double> values;
  for (int i = 0; i < size; ++i) {
    values.push_back(ReadFiniteDouble(path, node[i], key_path + "[" + std::to_string(i) + "]"));
  }
  return values;
}

std::string ResolveRelativeTo(const std::string& file, const std::string& path) {
  if (path.empty() || path[0] == '/') return path;
  const size_t slash = file.find_last_of('/');
  return (slash == std::string::npos ? std::string(".") : file.substr(0, slash)) + "/" + path;
}

std::string ReadString(const std::string& path, const YAML::Node& node, const std::string& key_path) {
  if (!node.IsScalar()) ThrowYamlError(path, node, key_path, "expected a string");
  RejectControlBytes(path, node, key_path, node.Scalar());
  return node.Scalar();
}

}  // namespace heli
