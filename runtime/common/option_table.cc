#include "runtime/common/option_table.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "runtime/common/errors.h"
#include "runtime/common/text.h"

namespace heli {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A bound as the messages write it (the stream's 6 significant digits, as
// runtime/io/yaml_input.h's ReadBoundedDouble).
std::string Bound(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

std::string Join(const std::string& key_path, const std::string& key) {
  return key_path.empty() ? key : key.empty() ? key_path : key_path + "." + key;
}

std::string Code(const std::string& text) { return "`" + text + "`"; }

}  // namespace

OptionRange AnyFinite() { return OptionRange{}; }

OptionRange AtLeast(double min) {
  OptionRange r;
  r.min = min;
  return r;
}

OptionRange Above(double min) {
  OptionRange r = AtLeast(min);
  r.min_open = true;
  return r;
}

OptionRange Between(double min, double max) { return AtLeast(min).AtMost(max); }

OptionRange OptionRange::AtMost(double value) const {
  OptionRange r = *this;
  r.max = value;
  r.max_open = false;
  return r;
}

OptionRange OptionRange::Below(double value) const {
  OptionRange r = AtMost(value);
  r.max_open = true;
  return r;
}

OptionRange OptionRange::OrZero(const std::string& meaning) const {
  OptionRange r = *this;
  r.zero_means = meaning;
  return r;
}

OptionRange OptionRange::OrInfinity(const std::string& meaning) const {
  OptionRange r = *this;
  r.infinity_means = meaning;
  return r;
}

OptionRange OptionRange::InFiles() const {
  OptionRange r = *this;
  r.zero_means.clear();
  r.infinity_means.clear();
  return r;
}

bool OptionRange::Contains(double value) const {
  if (!zero_means.empty() && value == 0.0) return true;
  if (!infinity_means.empty() && value == kInf) return true;
  if (!std::isfinite(value)) return false;
  const bool above = min_open ? value > min : value >= min;
  const bool below = max_open ? value < max : value <= max;
  return above && below;
}

std::string OptionRange::Describe() const {
  // Bounds exact to 10 digits (the docs'); an interval when both ends are finite.
  auto bound = [](double v) { return FormatNumber(v, 10); };
  std::string text;
  if (min > -kInf && max < kInf) {
    text = std::string(min_open ? "(" : "[") + bound(min) + ", " + bound(max) + (max_open ? ")" : "]");
  } else if (min > -kInf) {
    text = std::string(min_open ? "> " : ">= ") + bound(min);
  } else if (max < kInf) {
    text = std::string(max_open ? "< " : "<= ") + bound(max);
  } else {
    text = "any";
  }
  if (!zero_means.empty()) text += "; 0: " + zero_means;
  if (!infinity_means.empty()) text += "; inf: " + infinity_means;
  return text;
}

std::string OptionRange::Violation(double value, const std::string& text) const {
  if (Contains(value)) return "";
  if (!std::isfinite(value)) return "expected a finite number, got '" + text + "'";
  if (min_open ? !(value > min) : !(value >= min)) {
    return std::string("must be ") + (min_open ? "> " : ">= ") + Bound(min) + ", got " + text;
  }
  return std::string("must be ") + (max_open ? "< " : "<= ") + Bound(max) + ", got " + text;
}

OptionField::OptionField(Kind kind, std::string key, std::string unit, OptionRange range, std::string text)
    : kind_(kind), key_(std::move(key)), unit_(std::move(unit)), text_(std::move(text)), range_(std::move(range)) {}

OptionField Custom(const char* key, const char* unit, const char* type, const char* text) {
  OptionField f(OptionField::Kind::kCustom, key, unit, OptionRange{}, text);
  f.custom_type_ = type;
  return f;
}

OptionField OptionField::AlsoAs(const std::string& key, const std::string& unit, double scale) const {
  OptionField f = *this;
  f.alternative_key_ = key;
  f.alternative_unit_ = unit;
  f.alternative_scale_ = scale;
  return f;
}

OptionField OptionField::Counting(const std::string& noun) const {
  OptionField f = *this;
  f.count_noun_ = noun;
  return f;
}

OptionField OptionField::Required() const {
  OptionField f = *this;
  f.required_ = true;
  return f;
}

double OptionField::Number(const void* object, int component) const {
  return numbers_(const_cast<void*>(object))[component];
}
void OptionField::SetNumber(void* object, double value, int component) const { numbers_(object)[component] = value; }
long long OptionField::Integer(const void* object) const { return get_integer_(object); }
void OptionField::SetInteger(void* object, long long value) const { set_integer_(object, value); }
bool OptionField::Flag(const void* object) const { return *flag_(const_cast<void*>(object)); }
void OptionField::SetFlag(void* object, bool value) const { *flag_(object) = value; }
const std::string& OptionField::Text(const void* object) const { return *text_member_(const_cast<void*>(object)); }
void OptionField::SetText(void* object, const std::string& value) const { *text_member_(object) = value; }
int OptionField::Choice(const void* object) const { return get_choice_(object); }
void OptionField::SetChoice(void* object, int index) const { set_choice_(object, index); }
void* OptionField::Section(void* object) const { return section_object_(object); }
const void* OptionField::Section(const void* object) const { return section_object_(const_cast<void*>(object)); }
void OptionField::MarkPresent(void* section_object) const {
  if (mark_present_) mark_present_(section_object);
}

OptionTable::OptionTable(std::string title, std::vector<OptionField> fields, std::vector<OptionCheck> checks,
                         std::type_index type, std::function<std::shared_ptr<void>()> make_default)
    : title_(std::move(title)),
      fields_(std::move(fields)),
      checks_(std::move(checks)),
      type_(type),
      make_default_(std::move(make_default)) {
  for (size_t i = 0; i < fields_.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (fields_[i].key() == fields_[j].key())
        throw std::logic_error("option table '" + title_ + "': key '" + fields_[i].key() + "' declared twice");
    }
  }
}

const OptionField* OptionTable::Find(const std::string& key) const {
  for (const OptionField& f : fields_) {
    if (f.is_inline()) {
      if (const OptionField* inner = f.section().Find(key)) return inner;
    } else if (f.key() == key) {
      return &f;
    }
  }
  return nullptr;
}

std::vector<std::string> OptionTable::Keys() const {
  std::vector<std::string> keys;
  for (const OptionField& f : fields_) {
    if (f.is_inline()) {
      for (const std::string& k : f.section().Keys()) keys.push_back(k);
      continue;
    }
    keys.push_back(f.key());
    if (!f.alternative_key().empty()) keys.push_back(f.alternative_key());
  }
  return keys;
}

void RequireTableType(const OptionTable& table, std::type_index type) {
  if (table.type() != type) throw std::logic_error("option table '" + table.title() + "' used with another struct");
}

void ValidateOptions(const OptionTable& table, const void* options, const std::string& key_path) {
  for (const OptionField& f : table.fields()) {
    const std::string key = Join(key_path, f.key());
    switch (f.kind()) {
      case OptionField::Kind::kNumber:
      case OptionField::Kind::kVector:
        for (int i = 0; i < f.size(); ++i) {
          const double v = f.Number(options, i);
          const std::string problem = f.range().Violation(v, FormatDouble(v));
          if (!problem.empty()) {
            throw InputError(f.kind() == OptionField::Kind::kVector ? key + "[" + std::to_string(i) + "]: " + problem
                                                                    : key + ": " + problem);
          }
        }
        break;
      case OptionField::Kind::kInteger: {
        const long long v = f.Integer(options);
        if (!f.range().Contains(static_cast<double>(v))) {
          throw InputError(key + ": expected an integer in [" + Bound(f.range().min) + ", " + Bound(f.range().max) +
                           "], got " + std::to_string(v));
        }
        break;
      }
      case OptionField::Kind::kChoice:
        if (f.Choice(options) < 0) throw InputError(key + ": not one of: " + JoinNames(f.choices()));
        break;
      case OptionField::Kind::kSection: ValidateOptions(f.section(), f.Section(options), key); break;
      case OptionField::Kind::kFlag:
      case OptionField::Kind::kText:
      case OptionField::Kind::kCustom: break;
    }
  }
  for (const OptionCheck& c : table.checks()) {
    const std::string problem = c.problem(options);
    if (!problem.empty()) throw InputError(Join(key_path, c.key) + ": " + problem);
  }
}

std::string FormatOptionValue(const OptionField& field, const void* options) {
  switch (field.kind()) {
    case OptionField::Kind::kNumber: {
      const double v = field.Number(options);
      return std::isinf(v) ? (v > 0 ? "inf" : "-inf") : FormatDouble(v);
    }
    case OptionField::Kind::kVector: {
      std::string s = "[";
      for (int i = 0; i < field.size(); ++i) s += (i ? ", " : "") + FormatDouble(field.Number(options, i));
      return s + "]";
    }
    case OptionField::Kind::kInteger: return std::to_string(field.Integer(options));
    case OptionField::Kind::kFlag: return field.Flag(options) ? "true" : "false";
    case OptionField::Kind::kText: return field.Text(options);
    case OptionField::Kind::kChoice: {
      const int i = field.Choice(options);
      return i < 0 ? "?" : field.choices()[i];
    }
    case OptionField::Kind::kSection:
    case OptionField::Kind::kCustom: return "";
  }
  return "";
}

const OptionField* FindOption(const OptionTable& table, const std::string& key, const OptionTable** owner) {
  const size_t dot = key.find('.');
  const std::string first = key.substr(0, dot);
  const OptionField* f = nullptr;
  for (const OptionField& field : table.fields()) {
    if (field.is_inline()) {
      if (const OptionField* inner = FindOption(field.section(), key, owner)) return inner;
    } else if (field.key() == first || (dot == std::string::npos && field.alternative_key() == first)) {
      f = &field;
      break;
    }
  }
  if (f == nullptr) return nullptr;
  if (dot == std::string::npos) {
    if (owner) *owner = &table;
    return f;
  }
  if (f->kind() != OptionField::Kind::kSection) return nullptr;
  return FindOption(f->section(), key.substr(dot + 1), owner);
}

std::string DescribeOptionType(const OptionField& f) {
  switch (f.kind()) {
    case OptionField::Kind::kNumber: return "number";
    case OptionField::Kind::kVector: return "[" + std::to_string(f.size()) + "] numbers";
    case OptionField::Kind::kInteger: return "integer";
    case OptionField::Kind::kFlag: return "true/false";
    case OptionField::Kind::kText: return "text";
    case OptionField::Kind::kChoice: {
      std::string s;
      for (const std::string& c : f.choices()) s += (s.empty() ? "" : ", ") + Code(c);
      return s;
    }
    case OptionField::Kind::kSection: return "map";
    case OptionField::Kind::kCustom: return f.custom_type_;
  }
  return "";
}

namespace {

void AppendRows(const OptionTable& table, const void* defaults, const std::string& key_path, bool flatten,
                std::vector<OptionRow>* rows) {
  for (const OptionField& f : table.fields()) {
    const std::string key = Join(key_path, f.key());
    if (f.kind() == OptionField::Kind::kSection && (flatten || f.is_inline())) {
      AppendRows(f.section(), f.Section(defaults), key, flatten, rows);
      continue;
    }
    std::string allowed = DescribeOptionType(f);
    if (f.kind() == OptionField::Kind::kNumber || f.kind() == OptionField::Kind::kVector ||
        f.kind() == OptionField::Kind::kInteger) {
      const std::string range = f.range().Describe();
      if (range != "any") allowed += ", " + range;
    }
    const bool no_default = f.kind() == OptionField::Kind::kCustom || f.kind() == OptionField::Kind::kSection;
    const std::string alternative = f.alternative_key().empty() ? "" : Join(key_path, f.alternative_key());
    rows->push_back({key, alternative, &f, no_default ? "" : FormatOptionValue(f, defaults), allowed});
  }
}

// The rules of the checks, as a list under the table.
void AppendRules(const OptionTable& table, const std::string& key_path, bool flatten, std::string* out) {
  for (const OptionCheck& c : table.checks()) *out += "- " + Code(Join(key_path, c.key)) + ": " + c.text + "\n";
  for (const OptionField& f : table.fields()) {
    if (f.kind() == OptionField::Kind::kSection && (flatten || f.is_inline())) {
      AppendRules(f.section(), Join(key_path, f.key()), flatten, out);
    }
  }
}

}  // namespace

std::vector<OptionRow> OptionRows(const OptionTable& table, const std::string& key_path, bool flatten) {
  const std::shared_ptr<void> defaults = table.MakeDefault();
  std::vector<OptionRow> rows;
  AppendRows(table, defaults.get(), key_path, flatten, &rows);
  return rows;
}

std::string OptionTableMarkdown(const OptionTable& table, const std::string& key_path, bool flatten) {
  std::string out = "| key | unit | default | allowed | meaning |\n|---|---|---|---|---|\n";
  for (const OptionRow& row : OptionRows(table, key_path, flatten)) {
    const OptionField& f = *row.field;
    const std::string value = f.required() ? "required" : row.default_value.empty() ? "" : Code(row.default_value);
    std::string keys = Code(row.key), unit = f.unit();
    if (!row.alternative_key.empty()) {
      keys += " or " + Code(row.alternative_key);
      unit += " or " + f.alternative_unit();
    }
    out += "| " + keys + " | " + unit + " | " + value + " | " + row.allowed + " | " + f.text() + " |\n";
  }
  std::string rules;
  AppendRules(table, key_path, flatten, &rules);
  if (!rules.empty()) out += "\n" + rules;
  return out;
}

}  // namespace heli
