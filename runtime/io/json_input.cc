#include "runtime/io/json_input.h"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>
#include <vector>

#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/input_file.h"

namespace heli {
namespace {

using Json = nlohmann::ordered_json;

// The checks nlohmann's parser leaves out, made in its callback as the document is read.
class StrictJsonCallback {
 public:
  StrictJsonCallback(const std::string& path, const std::string& kind) : path_(path), kind_(kind) {}

  bool operator()(int depth, nlohmann::json::parse_event_t event, Json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        if (depth >= kMaxJsonDepth) Fail("arrays and objects nested deeper than " + std::to_string(kMaxJsonDepth));
        scopes_.push_back({event == Event::object_start, {}, ""});
        break;
      case Event::object_end:
      case Event::array_end: scopes_.pop_back(); break;
      case Event::key: {
        const std::string key = parsed.get<std::string>();
        RejectControlBytes(key, "key '" + PrintableText(key) + "'");
        Scope& object = scopes_.back();
        object.key = key;
        if (!object.keys.insert(key).second) {
          Fail("duplicate key '" + PrintableText(key) + "': a value given twice, one of them would be ignored");
        }
        break;
      }
      case Event::value:
        // (A number beyond a double, 1e400, is nlohmann's own parse error.)
        if (parsed.is_string()) RejectControlBytes(parsed.get<std::string>(), "string");
        break;
    }
    return true;
  }

 private:
  struct Scope {
    bool object;
    std::set<std::string> keys;
    std::string key;  // the key read last (objects)
  };

  // "a.b[].c": where the parser is, for messages.
  std::string KeyPath() const {
    std::string path;
    for (const Scope& s : scopes_) {
      if (!s.object) {
        path += "[]";
      } else if (!s.key.empty()) {
        path += (path.empty() ? "" : ".") + PrintableText(s.key);
      }
    }
    return path.empty() ? "(top level)" : path;
  }

  void RejectControlBytes(const std::string& text, const std::string& what) const {
    if (FirstControlByte(text) != std::string::npos) {
      Fail("a control character in the " + what + " '" + PrintableText(text) + "'");
    }
  }

  [[noreturn]] void Fail(const std::string& detail) const {
    throw InputError(path_, KeyPath(), "not a " + kind_ + " file: " + detail);
  }

  const std::string& path_;
  const std::string& kind_;
  std::vector<Scope> scopes_;
};

Json ParseJsonText(const std::string& path, const std::string& kind, const std::string& text) {
  try {
    return Json::parse(text, StrictJsonCallback(path, kind));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not a " + kind + " file (invalid JSON: " + PrintableText(e.what()) + ")");
  }
}

}  // namespace

Json LoadJsonFile(const std::string& path, const std::string& kind) {
  RejectDirectory(path, "JSON");
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (!error && size > kMaxJsonFileBytes) {
    throw InputError(path + ": " + std::to_string(size) + " bytes; a " + kind + " file may have at most " +
                     std::to_string(kMaxJsonFileBytes) + " bytes");
  }
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read file");
  return ParseJsonText(path, kind, text.str());
}

}  // namespace heli
