#include "identification/logs/ulog_file.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <utility>

#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/input_file.h"

namespace heli {
namespace ident {
namespace {

constexpr unsigned char kMagic[7] = {0x55, 0x4c, 0x6f, 0x67, 0x01, 0x12, 0x35};
constexpr unsigned char kSyncBytes[8] = {0x2f, 0x73, 0x13, 0x20, 0x25, 0x0c, 0xbb, 0x12};
constexpr std::uint64_t kFileHeaderSize = 16;
constexpr std::uint64_t kMessageHeaderSize = 3;
constexpr int kFlagBitsSize = 8 + 8 + 3 * 8;
constexpr std::uint8_t kIncompatDataAppended = 0x1;  // bit 0 of incompat_flags[0]
constexpr int kMaxRecordSize = 65535 - 2;            // a data message holds the msg_id and one record
// Elements visited while flattening one topic (arrays of nested types multiply): bounds
// the work a hostile format can ask for, beyond the size and field bounds.
constexpr long kMaxFlattenSteps = 1L << 20;

constexpr std::pair<UlogType, const char*> kTypeNames[] = {
    {UlogType::kInt8, "int8_t"},     {UlogType::kUint8, "uint8_t"},   {UlogType::kInt16, "int16_t"},
    {UlogType::kUint16, "uint16_t"}, {UlogType::kInt32, "int32_t"},   {UlogType::kUint32, "uint32_t"},
    {UlogType::kInt64, "int64_t"},   {UlogType::kUint64, "uint64_t"}, {UlogType::kFloat, "float"},
    {UlogType::kDouble, "double"},   {UlogType::kBool, "bool"},       {UlogType::kChar, "char"}};

std::uint64_t LittleEndian(const unsigned char* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

double Decode(const unsigned char* p, UlogType type) {
  const std::uint64_t bits = LittleEndian(p, UlogTypeSize(type));
  switch (type) {
    case UlogType::kInt8: return static_cast<std::int8_t>(bits);
    case UlogType::kInt16: return static_cast<std::int16_t>(bits);
    case UlogType::kInt32: return static_cast<std::int32_t>(bits);
    case UlogType::kInt64: return static_cast<double>(static_cast<std::int64_t>(bits));
    case UlogType::kFloat: {
      const std::uint32_t b = static_cast<std::uint32_t>(bits);
      float f;
      std::memcpy(&f, &b, sizeof(f));
      return f;
    }
    case UlogType::kDouble: {
      double d;
      std::memcpy(&d, &bits, sizeof(d));
      return d;
    }
    case UlogType::kBool: return bits != 0 ? 1.0 : 0.0;
    default: return static_cast<double>(bits);  // unsigned and char
  }
}

bool IsIntegerType(UlogType t) { return t != UlogType::kFloat && t != UlogType::kDouble; }

// Invalid UTF-8 becomes '?', so that every string of the file can go into JSON; strings are
// not NUL-terminated, but some are padded.
std::string SanitizedText(const unsigned char* p, size_t n) {
  while (n > 0 && p[n - 1] == 0) --n;
  return Utf8Sanitized(std::string(reinterpret_cast<const char*>(p), n));
}

bool IsIdentifier(const std::string& s) {
  if (s.empty()) return false;
  for (const char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

// "float[4]" -> ("float", 4); "uint8_t" -> ("uint8_t", 0).  False if malformed.
bool SplitArrayType(const std::string& text, std::string* base, int* array_size) {
  const size_t open = text.find('[');
  if (open == std::string::npos) {
    *base = text;
    *array_size = 0;
    return IsIdentifier(text);
  }
  *base = text.substr(0, open);
  if (text.back() != ']' || !IsIdentifier(*base)) return false;
  const std::string digits = text.substr(open + 1, text.size() - open - 2);
  if (digits.empty() || digits.size() > 5) return false;
  for (const char c : digits) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  }
  const int n = std::stoi(digits);
  if (n < 1 || n > kUlogMaxFields) return false;
  *array_size = n;
  return true;
}

std::string HexByte(int byte) {
  static const char* digits = "0123456789abcdef";
  return std::string("0x") + digits[(byte >> 4) & 0xf] + digits[byte & 0xf];
}

std::string Hex(const unsigned char* p, size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string s = "0x";
  for (size_t i = 0; i < n; ++i) {
    s += digits[p[i] >> 4];
    s += digits[p[i] & 0xf];
  }
  return s;
}

std::string ExactText(const unsigned char* p, UlogType type) {
  const std::uint64_t bits = LittleEndian(p, UlogTypeSize(type));
  switch (type) {
    case UlogType::kInt8: return std::to_string(static_cast<std::int8_t>(bits));
    case UlogType::kInt16: return std::to_string(static_cast<std::int16_t>(bits));
    case UlogType::kInt32: return std::to_string(static_cast<std::int32_t>(bits));
    case UlogType::kInt64: return std::to_string(static_cast<std::int64_t>(bits));
    case UlogType::kFloat: return FormatNumber(Decode(p, type), 9);
    case UlogType::kDouble: return FormatNumber(Decode(p, type), 17);
    default: return std::to_string(bits);
  }
}

// Reads a file message by message.  Positions are byte offsets from the start of the file.
class UlogReader {
 public:
  UlogReader(const std::string& path, const UlogReadOptions& options)
      : keep_(options.topics.begin(), options.topics.end()), topic_of_id_(65536, -1) {
    file_.path = path;
  }

  UlogFile Read();

 private:
  // `what` quotes the file's names and keys: their control bytes (a NUL would end the
  // message where it is printed) are escaped.
  [[noreturn]] void Fail(std::uint64_t offset, const std::string& what) const {
    throw InputError(file_.path + ": byte " + std::to_string(offset) + ": " + PrintableText(what));
  }
  void ReadHeader();
  // Reads `n` bytes at the current position into buffer_; false at the end of the file.
  bool ReadBytes(std::uint64_t n);
  void Seek(std::uint64_t offset);
  bool RestIsZero(std::uint64_t from, std::uint64_t end);
  void Dispatch(std::uint8_t type, std::uint64_t at, const unsigned char* p, size_t n);
  void FlagBits(std::uint64_t at, const unsigned char* p, size_t n);
  void Format(std::uint64_t at, const unsigned char* p, size_t n);
  UlogValue Value(std::uint64_t at, const unsigned char* p, size_t n, const char* what);
  void Info(std::uint64_t at, const unsigned char* p, size_t n);
  void MultiInfo(std::uint64_t at, const unsigned char* p, size_t n);
  void Parameter(std::uint64_t at, const unsigned char* p, size_t n);
  void DefaultParameter(std::uint64_t at, const unsigned char* p, size_t n);
  void Subscription(std::uint64_t at, const unsigned char* p, size_t n);
  void Flatten(std::uint64_t at, const UlogFormat& format, const std::string& prefix, int depth, UlogTopic* topic,
               int* offset, long* steps);
  void Data(std::uint64_t at, const unsigned char* p, size_t n);
  void Text(std::uint64_t at, const unsigned char* p, size_t n, bool tagged);
  void CountValue(std::uint64_t at);
  void Finish();

  UlogFile file_;
  std::set<std::string> keep_;
  std::ifstream in_;
  std::uint64_t position_ = 0;
  std::vector<unsigned char> buffer_;
  bool in_data_section_ = false;
  std::map<std::string, size_t> format_index_;
  std::map<std::pair<std::string, int>, size_t> topic_index_;
  std::vector<int> topic_of_id_;  // msg_id -> index into file_.topics, -1: none
  int subscriptions_ = 0;
  long values_ = 0;
  std::map<int, std::pair<long, std::uint64_t>> unknown_types_;  // type -> (count, first offset)
};

bool UlogReader::ReadBytes(std::uint64_t n) {
  buffer_.resize(n);
  in_.read(reinterpret_cast<char*>(buffer_.data()), static_cast<std::streamsize>(n));
  if (static_cast<std::uint64_t>(in_.gcount()) != n) return false;
  position_ += n;
  return true;
}

void UlogReader::Seek(std::uint64_t offset) {
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(offset));
  position_ = offset;
}

bool UlogReader::RestIsZero(std::uint64_t from, std::uint64_t end) {
  Seek(from);
  while (position_ < end) {
    const std::uint64_t chunk = std::min<std::uint64_t>(end - position_, 1 << 16);
    if (!ReadBytes(chunk)) return false;
    for (const unsigned char c : buffer_) {
      if (c != 0) return false;
    }
  }
  return true;
}

void UlogReader::ReadHeader() {
  RejectDirectory(file_.path, "ULog");
  in_.open(file_.path, std::ios::binary);
  if (!in_) throw InputError(file_.path + ": cannot open the ULog file");
  in_.seekg(0, std::ios::end);
  const std::streamoff end = in_.tellg();
  if (end < 0) throw InputError(file_.path + ": cannot read the ULog file (no size)");
  file_.file_size = static_cast<std::uint64_t>(end);
  Seek(0);
  if (file_.file_size < kFileHeaderSize || !ReadBytes(kFileHeaderSize)) {
    Fail(0, "the file has " + std::to_string(file_.file_size) + " bytes, fewer than the 16-byte ULog header");
  }
  if (std::memcmp(buffer_.data(), kMagic, sizeof(kMagic)) != 0) {
    throw InputError(file_.path +
                     ": not a ULog file (it does not begin with the ULog magic bytes 55 4c 6f 67 01 12 35)");
  }
  file_.version = buffer_[7];
  file_.start_timestamp_us = LittleEndian(buffer_.data() + 8, 8);
  if (file_.version > 1) {
    file_.warnings.push_back("ULog format version " + std::to_string(file_.version) +
                             " is newer than this reader knows (0 and 1); read as version 1");
  }
}

void UlogReader::CountValue(std::uint64_t at) {
  if (++values_ > kUlogMaxInfoValues) {
    Fail(at, "more than " + std::to_string(kUlogMaxInfoValues) + " info and parameter messages");
  }
}

void UlogReader::FlagBits(std::uint64_t at, const unsigned char* p, size_t n) {
  if (at != kFileHeaderSize) Fail(at, "a flag bits message ('B') must be the first message, at byte 16");
  if (n < static_cast<size_t>(kFlagBitsSize)) {
    Fail(at, "flag bits message of " + std::to_string(n) + " bytes; expected " + std::to_string(kFlagBitsSize));
  }
  std::copy(p, p + 8, file_.compat_flags.begin());
  std::copy(p + 8, p + 16, file_.incompat_flags.begin());
  for (int i = 0; i < 8; ++i) {
    const int unknown = file_.incompat_flags[i] & (i == 0 ? ~kIncompatDataAppended : 0xff);
    if (unknown != 0) {
      Fail(at + 3 + 8 + i, "incompatibility flag bits " + HexByte(file_.incompat_flags[i]) + " in incompat_flags[" +
                               std::to_string(i) +
                               "] that this reader does not know: the log has changes it cannot read "
                               "(only bit 0 of incompat_flags[0], appended data, is known)");
    }
  }
  if (file_.incompat_flags[0] & kIncompatDataAppended) {
    std::uint64_t previous = 0;
    file_.appended_offsets.clear();
    for (int i = 0; i < 3; ++i) {
      const std::uint64_t offset = LittleEndian(p + 16 + 8 * i, 8);
      if (offset == 0) break;
      if (offset <= previous || offset < at + kMessageHeaderSize + n) {
        Fail(at + 3 + 16 + 8 * i,
             "appended data offset " + std::to_string(offset) + ": offsets must lie after this message and increase");
      }
      if (offset > file_.file_size) {
        file_.warnings.push_back("appended data offset " + std::to_string(offset) +
                                 " lies beyond the end of the file (" + std::to_string(file_.file_size) +
                                 " bytes): the appended data are missing");
        break;
      }
      file_.appended_offsets.push_back(offset);
      previous = offset;
    }
  }
}

void UlogReader::Format(std::uint64_t at, const unsigned char* p, size_t n) {
  const std::string text(reinterpret_cast<const char*>(p), n);
  const size_t colon = text.find(':');
  if (colon == std::string::npos || !IsIdentifier(text.substr(0, colon))) {
    Fail(at, "format definition '" + SanitizedText(p, std::min<size_t>(n, 60)) +
                 "': expected 'name:type field;type[N] field;...'");
  }
  UlogFormat format;
  format.name = text.substr(0, colon);
  size_t start = colon + 1;
  while (start < text.size()) {
    size_t end = text.find(';', start);
    if (end == std::string::npos) end = text.size();
    const std::string item = text.substr(start, end - start);
    start = end + 1;
    if (item.empty()) continue;
    const size_t space = item.find(' ');
    UlogFormatField field;
    const bool ok = space != std::string::npos && SplitArrayType(item.substr(0, space), &field.type, &field.array_size);
    field.name = ok ? item.substr(space + 1) : "";
    if (!ok || !IsIdentifier(field.name)) {
      Fail(at,
           "format '" + format.name + "': field '" +
               SanitizedText(reinterpret_cast<const unsigned char*>(item.data()), std::min<size_t>(item.size(), 60)) +
               "': expected 'type name' or 'type[N] name' (N from 1 to 65535)");
    }
    format.fields.push_back(field);
  }
  const auto known = format_index_.find(format.name);
  if (known != format_index_.end()) {
    file_.formats[known->second] = format;  // redefined: the last definition holds
    return;
  }
  if (static_cast<int>(file_.formats.size()) >= kUlogMaxFormats) {
    Fail(at, "more than " + std::to_string(kUlogMaxFormats) + " format definitions");
  }
  format_index_[format.name] = file_.formats.size();
  file_.formats.push_back(format);
}

// [key length u8][key "type name"][value] of info, multi-info and parameter messages.
UlogValue UlogReader::Value(std::uint64_t at, const unsigned char* p, size_t n, const char* what) {
  CountValue(at);
  if (n < 1 || p[0] + 1u > n) Fail(at, std::string(what) + ": key length beyond the message");
  const std::string key(reinterpret_cast<const char*>(p + 1), p[0]);
  const size_t space = key.find(' ');
  UlogValue value;
  if (space == std::string::npos || space == 0 || space + 1 == key.size()) {
    Fail(at, std::string(what) + ": key '" + SanitizedText(p + 1, p[0]) + "' is not 'type name'");
  }
  value.type = key.substr(0, space);
  value.key = SanitizedText(p + 1 + space + 1, key.size() - space - 1);
  const unsigned char* v = p + 1 + p[0];
  const size_t size = n - 1 - p[0];
  std::string base;
  int array_size = 0;
  UlogType type = UlogType::kUint8;
  const bool parsed = SplitArrayType(value.type, &base, &array_size);
  if (parsed && base == "char" && array_size > 0) {
    value.text = SanitizedText(v, size);
  } else if (parsed && array_size == 0 && StringToUlogType(base, &type)) {
    if (size != static_cast<size_t>(UlogTypeSize(type))) {
      Fail(at, std::string(what) + " '" + value.key + "' of type " + value.type + " has " + std::to_string(size) +
                   " value bytes; expected " + std::to_string(UlogTypeSize(type)));
    }
    value.is_number = true;
    value.number = Decode(v, type);
    value.text = ExactText(v, type);
  } else {
    value.text = Hex(v, size);  // other arrays (uint8_t[16] ids, ...): their bytes
  }
  return value;
}

void UlogReader::Info(std::uint64_t at, const unsigned char* p, size_t n) {
  UlogValue value = Value(at, p, n, "info message");
  for (UlogValue& earlier : file_.info) {
    if (earlier.key == value.key) {
      earlier = value;
      return;
    }
  }
  file_.info.push_back(value);
}

void UlogReader::MultiInfo(std::uint64_t at, const unsigned char* p, size_t n) {
  if (n < 1) Fail(at, "multi-info message without its continued flag");
  const bool continued = p[0] != 0;
  UlogValue value = Value(at, p + 1, n - 1, "multi-info message");
  for (UlogMultiInfo& multi : file_.multi_info) {
    if (multi.key != value.key) continue;
    if (continued) {
      multi.values.back().push_back(value);
    } else {
      multi.values.push_back({value});
    }
    return;
  }
  UlogMultiInfo multi;
  multi.key = value.key;
  multi.type = value.type;
  multi.values.push_back({value});
  file_.multi_info.push_back(multi);
}

void UlogReader::Parameter(std::uint64_t at, const unsigned char* p, size_t n) {
  UlogValue value = Value(at, p, n, "parameter");
  if (!value.is_number)
    Fail(at, "parameter '" + value.key + "' has type " + value.type + "; expected int32_t or float");
  if (!in_data_section_) {
    for (UlogValue& earlier : file_.parameters) {
      if (earlier.key == value.key) {
        earlier = value;
        return;
      }
    }
    file_.parameters.push_back(value);
  } else {
    file_.parameter_changes.push_back({file_.last_timestamp_us, value});
  }
}

void UlogReader::DefaultParameter(std::uint64_t at, const unsigned char* p, size_t n) {
  if (n < 1) Fail(at, "default parameter message without its default types");
  UlogDefaultParameter parameter;
  parameter.default_types = p[0];
  parameter.value = Value(at, p + 1, n - 1, "default parameter");
  if (!parameter.value.is_number) {
    Fail(at, "default parameter '" + parameter.value.key + "' has type " + parameter.value.type +
                 "; expected int32_t or float");
  }
  file_.default_parameters.push_back(parameter);
}

void UlogReader::Flatten(std::uint64_t at, const UlogFormat& format, const std::string& prefix, int depth,
                         UlogTopic* topic, int* offset, long* steps) {
  if (depth > kUlogMaxNesting) {
    Fail(at, "topic '" + topic->name + "': nested types deeper than " + std::to_string(kUlogMaxNesting) +
                 " levels (a format that contains itself?)");
  }
  for (const UlogFormatField& f : format.fields) {
    UlogType type = UlogType::kUint8;
    const bool basic = StringToUlogType(f.type, &type);
    const UlogFormat* nested = nullptr;
    if (!basic) {
      const auto it = format_index_.find(f.type);
      if (it == format_index_.end()) {
        Fail(at, "topic '" + topic->name + "': field '" + prefix + f.name + "' has type '" + f.type +
                     "', which is neither a basic type nor a defined format");
      }
      nested = &file_.formats[it->second];
    }
    const bool padding = f.name.rfind("_padding", 0) == 0;
    const int count = std::max(f.array_size, 1);
    for (int i = 0; i < count; ++i) {
      if (++*steps > kMaxFlattenSteps) Fail(at, "topic '" + topic->name + "': its format has too many elements");
      const std::string name = prefix + f.name + (f.array_size > 0 ? "[" + std::to_string(i) + "]" : "");
      if (basic) {
        if (!padding) topic->fields.push_back({name, type, *offset});
        *offset += UlogTypeSize(type);
      } else {
        Flatten(at, *nested, name + ".", depth + 1, topic, offset, steps);
      }
      if (*offset > kMaxRecordSize || static_cast<int>(topic->fields.size()) > kUlogMaxFields) {
        Fail(at, "topic '" + topic->name + "': its format is larger than a data message can hold (" +
                     std::to_string(kMaxRecordSize) + " bytes)");
      }
    }
    // The logger leaves out the padding at the end of a topic's record, not inside it.
    if (depth == 0 && !padding) topic->record_size = *offset;
  }
}

void UlogReader::Subscription(std::uint64_t at, const unsigned char* p, size_t n) {
  in_data_section_ = true;
  if (n < 4) Fail(at, "subscription message of " + std::to_string(n) + " bytes; expected multi_id, msg_id and a name");
  if (++subscriptions_ > kUlogMaxSubscriptions) {
    Fail(at, "more than " + std::to_string(kUlogMaxSubscriptions) + " subscriptions");
  }
  const int multi_id = p[0];
  const int msg_id = static_cast<int>(LittleEndian(p + 1, 2));
  const std::string name(reinterpret_cast<const char*>(p + 3), n - 3);
  const auto format = format_index_.find(name);
  if (format == format_index_.end()) {
    Fail(at, "subscription of msg_id " + std::to_string(msg_id) + " to '" + SanitizedText(p + 3, n - 3) +
                 "', for which there is no format definition");
  }
  const auto known = topic_index_.find({name, multi_id});
  if (known != topic_index_.end()) {
    file_.topics[known->second].msg_ids.push_back(msg_id);
    topic_of_id_[msg_id] = static_cast<int>(known->second);
    return;
  }
  UlogTopic topic;
  topic.name = name;
  topic.multi_id = multi_id;
  topic.msg_ids.push_back(msg_id);
  topic.loaded = keep_.empty() || keep_.count(name) > 0;
  int offset = 0;
  long steps = 0;
  Flatten(at, file_.formats[format->second], "", 0, &topic, &offset, &steps);
  topic.full_size = offset;
  if (topic.record_size == 0) Fail(at, "topic '" + name + "' has no fields");
  for (size_t i = 0; i < topic.fields.size(); ++i) {
    if (topic.fields[i].name == "timestamp" && IsIntegerType(topic.fields[i].type)) {
      topic.has_timestamp = true;
      topic.timestamp_field = static_cast<int>(i);
    }
  }
  topic_index_[{name, multi_id}] = file_.topics.size();
  topic_of_id_[msg_id] = static_cast<int>(file_.topics.size());
  file_.topics.push_back(std::move(topic));
}

void UlogReader::Data(std::uint64_t at, const unsigned char* p, size_t n) {
  if (n < 2) Fail(at, "data message of " + std::to_string(n) + " bytes; expected a msg_id and a record");
  const int msg_id = static_cast<int>(LittleEndian(p, 2));
  if (topic_of_id_[msg_id] < 0) {
    Fail(at, "data message for msg_id " + std::to_string(msg_id) + ", which no subscription ('A' message) defines");
  }
  UlogTopic& topic = file_.topics[topic_of_id_[msg_id]];
  const size_t size = n - 2;
  if (size < static_cast<size_t>(topic.record_size) || size > static_cast<size_t>(topic.full_size)) {
    Fail(at,
         "data message of '" + topic.name + "' (msg_id " + std::to_string(msg_id) + ") has " + std::to_string(size) +
             " bytes; its format has " + std::to_string(topic.record_size) +
             (topic.full_size != topic.record_size ? " (" + std::to_string(topic.full_size) + " with padding)" : ""));
  }
  ++topic.samples;
  if (topic.has_timestamp) {
    const UlogField& t = topic.fields[topic.timestamp_field];
    const std::uint64_t stamp = LittleEndian(p + 2 + t.offset, UlogTypeSize(t.type));
    file_.last_timestamp_us = std::max(file_.last_timestamp_us, stamp);
    if (topic.loaded) topic.timestamps_us.push_back(stamp);
  }
  if (topic.loaded) topic.data.insert(topic.data.end(), p + 2, p + 2 + topic.record_size);
}

void UlogReader::Text(std::uint64_t at, const unsigned char* p, size_t n, bool tagged) {
  in_data_section_ = true;
  const size_t head = tagged ? 11 : 9;
  if (n < head) {
    Fail(at, std::string(tagged ? "tagged " : "") + "logged message of " + std::to_string(n) + " bytes; expected " +
                 std::to_string(head) + " or more");
  }
  UlogText text;
  const int level = p[0];
  text.level = level >= '0' && level <= '7' ? level - '0' : level <= 7 ? level : -1;
  if (tagged) text.tag = static_cast<int>(LittleEndian(p + 1, 2));
  text.timestamp_us = LittleEndian(p + head - 8, 8);
  text.text = SanitizedText(p + head, n - head);
  file_.messages.push_back(text);
}

void UlogReader::Dispatch(std::uint8_t type, std::uint64_t at, const unsigned char* p, size_t n) {
  switch (type) {
    case 'B': FlagBits(at, p, n); break;
    case 'F': Format(at, p, n); break;
    case 'I': Info(at, p, n); break;
    case 'M': MultiInfo(at, p, n); break;
    case 'P': Parameter(at, p, n); break;
    case 'Q': DefaultParameter(at, p, n); break;
    case 'A': Subscription(at, p, n); break;
    case 'R':
      if (n < 2) Fail(at, "unsubscription message of " + std::to_string(n) + " bytes; expected a msg_id");
      break;  // its id's data stop; nothing to undo
    case 'D': Data(at, p, n); break;
    case 'L': Text(at, p, n, false); break;
    case 'C': Text(at, p, n, true); break;
    case 'O':
      if (n < 2) Fail(at, "dropout message of " + std::to_string(n) + " bytes; expected 2");
      file_.dropouts.push_back({file_.last_timestamp_us, static_cast<int>(LittleEndian(p, 2))});
      break;
    case 'S':
      if (n < sizeof(kSyncBytes) || std::memcmp(p, kSyncBytes, sizeof(kSyncBytes)) != 0) {
        Fail(at, "sync message ('S') without the sync bytes 2f 73 13 20 25 0c bb 12");
      }
      ++file_.sync_messages;
      break;
    default: {
      // New message types are skipped, as the format asks of parsers.
      auto& [count, first] = unknown_types_[type];
      if (count++ == 0) first = at;
    }
  }
}

void UlogReader::Finish() {
  for (const auto& [type, seen] : unknown_types_) {
    const std::string name =
        type >= 0x20 && type < 0x7f ? "'" + std::string(1, static_cast<char>(type)) + "'" : HexByte(type);
    file_.warnings.push_back("skipped " + std::to_string(seen.first) + " message(s) of unknown type " + name +
                             " (the first at byte " + std::to_string(seen.second) + ")");
  }
  std::sort(file_.topics.begin(), file_.topics.end(), [](const UlogTopic& a, const UlogTopic& b) {
    return a.name != b.name ? a.name < b.name : a.multi_id < b.multi_id;
  });
}

UlogFile UlogReader::Read() {
  ReadHeader();
  size_t next_segment = 0;
  std::uint64_t end = file_.file_size;  // the end of the current run of messages
  long messages = 0;
  while (true) {
    if (position_ >= end) {
      if (next_segment >= file_.appended_offsets.size()) break;
      Seek(file_.appended_offsets[next_segment++]);
      end = next_segment < file_.appended_offsets.size() ? file_.appended_offsets[next_segment] : file_.file_size;
      continue;
    }
    const std::uint64_t at = position_;
    const bool cut_by_end = end == file_.file_size;
    std::uint64_t needed = kMessageHeaderSize;
    std::uint8_t type = 0;
    if (end - at >= kMessageHeaderSize && ReadBytes(kMessageHeaderSize)) {
      type = buffer_[2];
      needed += LittleEndian(buffer_.data(), 2);
      if (type == 0) {
        if (RestIsZero(at, file_.file_size)) {
          file_.warnings.push_back("the last " + std::to_string(file_.file_size - at) + " bytes (from byte " +
                                   std::to_string(at) + ") are zeros (space the logger did not write): ignored");
          break;
        }
        Fail(at, "message of type 0 (not a ULog message type): the file is corrupt here");
      }
    }
    if (end - at < needed || !ReadBytes(needed - kMessageHeaderSize)) {
      const std::string what = "a message at byte " + std::to_string(at) + " needs " + std::to_string(needed) +
                               " bytes, " + std::to_string(end - at) + " remain";
      if (cut_by_end) {
        file_.warnings.push_back("the file ends inside a message (a log cut short, as by a power loss): " + what +
                                 "; that message is discarded, the " + std::to_string(messages) +
                                 " messages before it are kept");
        break;
      }
      file_.notes.push_back("the data before the appended data at byte " + std::to_string(end) +
                            " ends inside a message (the logger cut it there): " + what + "; discarded");
      position_ = end;
      continue;
    }
    Dispatch(type, at, buffer_.data(), buffer_.size());
    ++messages;
    if (type == 'B' && !file_.appended_offsets.empty()) end = file_.appended_offsets[0];
  }
  Finish();
  return std::move(file_);
}

}  // namespace

const char* UlogTypeToString(UlogType type) {
  for (const auto& [t, name] : kTypeNames) {
    if (t == type) return name;
  }
  return "unknown";
}

bool StringToUlogType(const std::string& name, UlogType* type) {
  for (const auto& [t, n] : kTypeNames) {
    if (name == n) {
      *type = t;
      return true;
    }
  }
  return false;
}

int UlogTypeSize(UlogType type) {
  switch (type) {
    case UlogType::kInt16:
    case UlogType::kUint16: return 2;
    case UlogType::kInt32:
    case UlogType::kUint32:
    case UlogType::kFloat: return 4;
    case UlogType::kInt64:
    case UlogType::kUint64:
    case UlogType::kDouble: return 8;
    default: return 1;
  }
}

const char* UlogLevelName(int level) {
  static const char* names[] = {"EMERGENCY", "ALERT", "CRITICAL", "ERROR", "WARNING", "NOTICE", "INFO", "DEBUG"};
  return level >= 0 && level <= 7 ? names[level] : "UNKNOWN";
}

const UlogField* UlogTopic::Find(const std::string& field_name) const {
  for (const UlogField& f : fields) {
    if (f.name == field_name) return &f;
  }
  return nullptr;
}

double UlogTopic::Value(size_t sample, const UlogField& field) const {
  return Decode(data.data() + sample * record_size + field.offset, field.type);
}

std::vector<double> UlogTopic::Values(const UlogField& field) const {
  const size_t n = record_size > 0 ? data.size() / record_size : 0;
  std::vector<double> values(n);
  for (size_t i = 0; i < n; ++i) values[i] = Value(i, field);
  return values;
}

const UlogTopic* UlogFile::FindTopic(const std::string& topic_name, int multi_id) const {
  for (const UlogTopic& t : topics) {
    if (t.name == topic_name && t.multi_id == multi_id) return &t;
  }
  return nullptr;
}

const UlogValue* UlogFile::FindInfo(const std::string& key) const {
  for (const UlogValue& v : info) {
    if (v.key == key) return &v;
  }
  return nullptr;
}

int UlogFile::TotalDropoutMs() const {
  int total = 0;
  for (const UlogDropout& d : dropouts) total += d.duration_ms;
  return total;
}

UlogFile ReadUlogFile(const std::string& path, const UlogReadOptions& options) {
  return UlogReader(path, options).Read();
}

}  // namespace ident
}  // namespace heli
