// One declaration per option, the way PX4 declares its parameters once (type, default,
// range, unit, text) and generates the rest.
//
// Each options struct of the runtime lists its fields once, in an OptionTable beside the
// struct: key, member, unit, range or allowed values, one line of text.  The defaults stay
// the struct's member initialisers.  That one list drives
//   - the strict YAML reader (runtime/io/yaml_options.h: unknown keys, types, ranges, errors
//     with file:line:column and key path),
//   - the validation of options built in code (ValidateOptions),
//   - the key checks of `--set` and campaign dispersions (FindOption, and the range a
//     dispersion must stay inside),
//   - the option tables of the docs (OptionTableMarkdown; `heli options --markdown`, held
//     against docs/ in CTest by tests/option_docs_test.sh).
//
//   const OptionTable& GnssOptionTable() {
//     static const OptionTable table = OptionTable::Of<GnssOptions>("GNSS receiver", {
//         Flag(&GnssOptions::enabled, "enabled", "simulate the receiver").Required(),
//         Number(&GnssOptions::rate_hz, "rate_hz", "Hz", Above(0).AtMost(1e4), "fix rate"),
//     });
//     return table;
//   }
//
// No YAML here (control and estimation declare their tables without it).  Ground-side
// code: the tables allocate; flight code uses the structs, never the tables.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <typeindex>
#include <utility>
#include <vector>

namespace heli {

// The numbers an option accepts: [min, max], each end open or closed; optionally also, in
// options built in code, exactly 0 or infinity outside it with what that value means ("0: no
// servo", the struct's default for an absent servo; files write no key instead).
struct OptionRange {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;
  std::string zero_means;      // non-empty: 0 is accepted in code and means this
  std::string infinity_means;  // non-empty: +infinity is accepted in code and means this

  OptionRange AtMost(double value) const;
  OptionRange Below(double value) const;
  OptionRange OrZero(const std::string& meaning) const;
  OptionRange OrInfinity(const std::string& meaning) const;
  // What a file may write: the range without the code-only 0 and infinity.
  OptionRange InFiles() const;

  bool Contains(double value) const;
  // "> 0", ">= 0 and <= 10", "any": the range as the docs and messages write it.
  std::string Describe() const;
  // "must be > 0, got TEXT" (the wording of runtime/io/yaml_input.h), or "" inside.
  std::string Violation(double value, const std::string& text) const;
};

OptionRange AnyFinite();                      // every finite number
OptionRange AtLeast(double min);              // >= min
OptionRange Above(double min);                // > min
OptionRange Between(double min, double max);  // [min, max]

class OptionTable;

// Throws std::logic_error if `table` is not a table of the struct `type` (a programming error).
void RequireTableType(const OptionTable& table, std::type_index type);

// One field of an options struct: its key in files, unit, range and text, and access to
// the member in an object of the table's struct (type-erased: the table checks the type).
class OptionField {
 public:
  // kCustom: a key the caller reads itself (a preset or an inline section, a polymorphic
  // reference): declared for the allowed keys and the docs, never read or checked here.
  enum class Kind { kNumber, kInteger, kFlag, kText, kChoice, kVector, kSection, kCustom };

  Kind kind() const { return kind_; }
  const std::string& key() const { return key_; }  // "" for an inline section
  bool is_inline() const { return kind_ == Kind::kSection && key_.empty(); }
  const std::string& unit() const { return unit_; }  // "" for dimensionless or none
  const std::string& text() const { return text_; }
  const OptionRange& range() const { return range_; }  // numbers, integers, each component of a vector
  const std::vector<std::string>& choices() const { return choices_; }
  int size() const { return size_; }  // components of a vector
  bool required() const { return required_; }
  // A section: the table of the member struct.
  const OptionTable& section() const { return section_(); }

  // This field must be given (files) — by default a field keeps its struct default.
  OptionField Required() const;
  // A number a file may also give in another unit under another key (exactly one of the
  // two): `key` in `unit`, value = given * scale ("start_frequency_hz", "Hz", 2 pi).
  OptionField AlsoAs(const std::string& key, const std::string& unit, double scale) const;
  // An integer that counts something: its errors say "2.5 is not a whole number of
  // `noun` in [1, 10]".
  OptionField Counting(const std::string& noun) const;
  const std::string& count_noun() const { return count_noun_; }
  const std::string& alternative_key() const { return alternative_key_; }
  const std::string& alternative_unit() const { return alternative_unit_; }
  double alternative_scale() const { return alternative_scale_; }
  // A section: a `bool` member of the section's struct set true when the section is given
  // (wind.gust present: gust.enabled).
  template <class S>
  OptionField MarksPresent(bool S::*flag) const;

  // Access to the member of `object` (an object of the table's struct).
  double Number(const void* object, int component = 0) const;
  void SetNumber(void* object, double value, int component = 0) const;
  long long Integer(const void* object) const;
  void SetInteger(void* object, long long value) const;
  bool Flag(const void* object) const;
  void SetFlag(void* object, bool value) const;
  const std::string& Text(const void* object) const;
  void SetText(void* object, const std::string& value) const;
  int Choice(const void* object) const;  // index into choices()
  void SetChoice(void* object, int index) const;
  void* Section(void* object) const;
  const void* Section(const void* object) const;
  void MarkPresent(void* section_object) const;

  // Builders (below) fill these.
  OptionField(Kind kind, std::string key, std::string unit, OptionRange range, std::string text);
  std::function<double*(void*)> numbers_;              // kNumber, kVector: the first component
  std::function<long long(const void*)> get_integer_;  // kInteger
  std::function<void(void*, long long)> set_integer_;  // kInteger
  std::function<bool*(void*)> flag_;                   // kFlag
  std::function<std::string*(void*)> text_member_;     // kText
  std::function<int(const void*)> get_choice_;         // kChoice
  std::function<void(void*, int)> set_choice_;         // kChoice
  std::function<void*(void*)> section_object_;         // kSection
  std::function<const OptionTable&()> section_;        // kSection
  std::function<void(void*)> mark_present_;            // kSection, optional
  std::vector<std::string> choices_;
  int size_ = 1;
  std::string custom_type_;  // kCustom: what the value is, for the docs

 private:
  Kind kind_;
  std::string key_, unit_, text_;
  OptionRange range_;
  bool required_ = false;
  std::string alternative_key_, alternative_unit_, count_noun_;
  double alternative_scale_ = 1.0;
};

// A rule across fields ("a servo needs a damping"): `problem` returns what is wrong, or ""
// when the object is fine; the error is reported at `key`; `text` says the rule in the docs.
struct OptionCheck {
  std::string key;
  std::string text;
  std::function<std::string(const void*)> problem;
};

class OptionTable {
 public:
  template <class O>
  static OptionTable Of(std::string title, std::vector<OptionField> fields, std::vector<OptionCheck> checks = {});
  // A table whose files start from `defaults` rather than the struct's initialisers (the
  // struct serves code with other defaults, e.g. the paper's spiral).
  template <class O>
  static OptionTable WithFileDefaults(std::string title, O defaults, std::vector<OptionField> fields,
                                      std::vector<OptionCheck> checks = {});
  // The object a file's values are read over: the file defaults.
  template <class O>
  O FileDefaults() const {
    RequireTableType(*this, std::type_index(typeid(O)));
    return *static_cast<const O*>(MakeDefault().get());
  }

  const std::string& title() const { return title_; }
  const std::vector<OptionField>& fields() const { return fields_; }
  const std::vector<OptionCheck>& checks() const { return checks_; }
  // The field of `key` at this level (inline sections' fields included); nullptr if none.
  const OptionField* Find(const std::string& key) const;
  // Every key at this level, inline sections' included, with the alternative keys.
  std::vector<std::string> Keys() const;
  std::type_index type() const { return type_; }
  // An object of the table's struct with the file defaults (the docs' defaults).
  std::shared_ptr<void> MakeDefault() const { return make_default_(); }

 private:
  OptionTable(std::string title, std::vector<OptionField> fields, std::vector<OptionCheck> checks, std::type_index type,
              std::function<std::shared_ptr<void>()> make_default);
  std::string title_;
  std::vector<OptionField> fields_;
  std::vector<OptionCheck> checks_;
  std::type_index type_;
  std::function<std::shared_ptr<void>()> make_default_;
};

// --- builders ------------------------------------------------------------------------------

template <class O>
OptionField Number(double O::*member, const char* key, const char* unit, OptionRange range, const char* text);
// A number reached through `access` (an element of a vector member, say).
template <class O>
OptionField NumberAt(std::function<double&(O&)> access, std::string key, std::string unit, OptionRange range,
                     std::string text);
template <class O, class I>
OptionField Integer(I O::*member, const char* key, OptionRange range, const char* text);
template <class O>
OptionField Flag(bool O::*member, const char* key, const char* text);
template <class O>
OptionField Text(std::string O::*member, const char* key, const char* text);
// An enum member and its names in files, in the enum's order of `values`.
template <class O, class E>
OptionField Choice(E O::*member, const char* key, std::vector<std::pair<std::string, E>> values, const char* text);
// The (name, value) pairs of an enum from its names and its StringToX conversion (the
// enum's one list of names, runtime/control/controller_types.h style).
template <class E>
std::vector<std::pair<std::string, E>> EnumChoices(const std::vector<std::string>& names,
                                                   bool (*from_string)(const std::string&, E*)) {
  std::vector<std::pair<std::string, E>> values;
  for (const std::string& name : names) {
    E value{};
    from_string(name, &value);
    values.emplace_back(name, value);
  }
  return values;
}
// A fixed-size Eigen vector member: a list of its size in files, each component in `range`.
template <class O, int N>
OptionField Vector(Eigen::Matrix<double, N, 1> O::*member, const char* key, const char* unit, OptionRange range,
                   const char* text);
// A key read by the caller's code (kCustom), with the kind of value it takes as the docs
// write it ("a preset name, a file or a map").
OptionField Custom(const char* key, const char* unit, const char* type, const char* text);
// A member struct with its own table.
template <class O, class S>
OptionField Section(S O::*member, const char* key, const OptionTable& (*table)(), const char* text);
// A section reached through `access` (a member of a member).
template <class O>
OptionField SectionAt(std::function<void*(O&)> access, const char* key, const OptionTable& (*table)(),
                      const char* text);
// A member struct whose fields sit at this level in files (a gains file's mass-estimator
// keys beside the controller's): a section without a key of its own.
template <class O, class S>
OptionField Inline(S O::*member, const OptionTable& (*table)());
// `size` numbers reached through `access` (consecutive elements of a vector member).
template <class O>
OptionField VectorAt(std::function<double*(O&)> access, int size, std::string key, std::string unit, OptionRange range,
                     std::string text);
// Fields of the struct itself grouped under a key in files (imu.gyro.* of a flat
// ImuOptions): `table` is a table of O.
template <class O>
OptionField Group(const char* key, const OptionTable& (*table)(), const char* text);

// --- using a table ---------------------------------------------------------------------------

// Throws InputError "KEY_PATH.key: must be > 0, got -1" (key_path "" at the top) for the
// first value outside its range or choices (sections included), or the first failed check.
void ValidateOptions(const OptionTable& table, const void* options, const std::string& key_path);
template <class O>
void ValidateOptions(const OptionTable& table, const O& options, const std::string& key_path);

// The value of `field` in `options` as a file would write it ("0.25", "[0, 0, 1]", "ekf",
// "true", "inf").
std::string FormatOptionValue(const OptionField& field, const void* options);

// The field at dotted `key` below `table` ("gnss.rate_hz" in the sensors table), walking
// sections; nullptr if none.  `owner` (optional) receives the table that holds it.
const OptionField* FindOption(const OptionTable& table, const std::string& key, const OptionTable** owner = nullptr);

// The rows of a Markdown table of every field (keys prefixed with `key_path`; sections
// flattened into their fields, or one row each with `flatten` false), with the header
// | key | unit | default | allowed | meaning |, then the table's rules (its checks).
std::string OptionTableMarkdown(const OptionTable& table, const std::string& key_path, bool flatten = true);

// The kind of value a field takes, as the docs write it ("number", "true/false", "[3]",
// "`a`, `b`").
std::string DescribeOptionType(const OptionField& field);

// One row of a table as the docs list it: the dotted key (prefixed with the key path) and
// its alternative ("" for none), the field, its default as a file would write it ("" for
// none) and what it allows (the type, then the range of a number: "number, > 0").
struct OptionRow {
  std::string key;
  std::string alternative_key;
  const OptionField* field = nullptr;
  std::string default_value;
  std::string allowed;
};

// The rows of OptionTableMarkdown, in its order: sections flattened into their fields (or
// one row each with `flatten` false; inline sections always flattened).
std::vector<OptionRow> OptionRows(const OptionTable& table, const std::string& key_path, bool flatten = true);

// ===== implementation of the templates =====================================================

template <class O>
OptionTable OptionTable::Of(std::string title, std::vector<OptionField> fields, std::vector<OptionCheck> checks) {
  return OptionTable(std::move(title), std::move(fields), std::move(checks), std::type_index(typeid(O)),
                     [] { return std::shared_ptr<void>(std::make_shared<O>()); });
}

template <class O>
OptionTable OptionTable::WithFileDefaults(std::string title, O defaults, std::vector<OptionField> fields,
                                          std::vector<OptionCheck> checks) {
  return OptionTable(std::move(title), std::move(fields), std::move(checks), std::type_index(typeid(O)),
                     [defaults] { return std::shared_ptr<void>(std::make_shared<O>(defaults)); });
}

template <class O>
OptionField Number(double O::*member, const char* key, const char* unit, OptionRange range, const char* text) {
  OptionField f(OptionField::Kind::kNumber, key, unit, std::move(range), text);
  f.numbers_ = [member](void* o) { return &(static_cast<O*>(o)->*member); };
  return f;
}

template <class O>
OptionField NumberAt(std::function<double&(O&)> access, std::string key, std::string unit, OptionRange range,
                     std::string text) {
  OptionField f(OptionField::Kind::kNumber, std::move(key), std::move(unit), std::move(range), std::move(text));
  f.numbers_ = [access](void* o) { return &access(*static_cast<O*>(o)); };
  return f;
}

template <class O, class I>
OptionField Integer(I O::*member, const char* key, OptionRange range, const char* text) {
  OptionField f(OptionField::Kind::kInteger, key, "", std::move(range), text);
  f.get_integer_ = [member](const void* o) { return static_cast<long long>(static_cast<const O*>(o)->*member); };
  f.set_integer_ = [member](void* o, long long v) { static_cast<O*>(o)->*member = static_cast<I>(v); };
  return f;
}

template <class O>
OptionField Flag(bool O::*member, const char* key, const char* text) {
  OptionField f(OptionField::Kind::kFlag, key, "", OptionRange{}, text);
  f.flag_ = [member](void* o) { return &(static_cast<O*>(o)->*member); };
  return f;
}

template <class O>
OptionField Text(std::string O::*member, const char* key, const char* text) {
  OptionField f(OptionField::Kind::kText, key, "", OptionRange{}, text);
  f.text_member_ = [member](void* o) { return &(static_cast<O*>(o)->*member); };
  return f;
}

template <class O, class E>
OptionField Choice(E O::*member, const char* key, std::vector<std::pair<std::string, E>> values, const char* text) {
  OptionField f(OptionField::Kind::kChoice, key, "", OptionRange{}, text);
  std::vector<E> enums;
  for (const auto& [name, value] : values) {
    f.choices_.push_back(name);
    enums.push_back(value);
  }
  f.get_choice_ = [member, enums](const void* o) {
    const E value = static_cast<const O*>(o)->*member;
    for (size_t i = 0; i < enums.size(); ++i) {
      if (enums[i] == value) return static_cast<int>(i);
    }
    return -1;
  };
  f.set_choice_ = [member, enums](void* o, int i) { static_cast<O*>(o)->*member = enums[i]; };
  return f;
}

template <class O, int N>
OptionField Vector(Eigen::Matrix<double, N, 1> O::*member, const char* key, const char* unit, OptionRange range,
                   const char* text) {
  OptionField f(OptionField::Kind::kVector, key, unit, std::move(range), text);
  f.size_ = N;
  f.numbers_ = [member](void* o) { return (static_cast<O*>(o)->*member).data(); };
  return f;
}

template <class O, class S>
OptionField Section(S O::*member, const char* key, const OptionTable& (*table)(), const char* text) {
  OptionField f(OptionField::Kind::kSection, key, "", OptionRange{}, text);
  f.section_object_ = [member](void* o) -> void* { return &(static_cast<O*>(o)->*member); };
  f.section_ = [table]() -> const OptionTable& { return table(); };
  return f;
}

template <class O>
OptionField SectionAt(std::function<void*(O&)> access, const char* key, const OptionTable& (*table)(),
                      const char* text) {
  OptionField f(OptionField::Kind::kSection, key, "", OptionRange{}, text);
  f.section_object_ = [access](void* o) -> void* { return access(*static_cast<O*>(o)); };
  f.section_ = [table]() -> const OptionTable& { return table(); };
  return f;
}

template <class O, class S>
OptionField Inline(S O::*member, const OptionTable& (*table)()) {
  OptionField f = Section(member, "", table, "");
  return f;
}

template <class O>
OptionField VectorAt(std::function<double*(O&)> access, int size, std::string key, std::string unit, OptionRange range,
                     std::string text) {
  OptionField f(OptionField::Kind::kVector, std::move(key), std::move(unit), std::move(range), std::move(text));
  f.size_ = size;
  f.numbers_ = [access](void* o) { return access(*static_cast<O*>(o)); };
  return f;
}

template <class O>
OptionField Group(const char* key, const OptionTable& (*table)(), const char* text) {
  OptionField f(OptionField::Kind::kSection, key, "", OptionRange{}, text);
  f.section_object_ = [](void* o) -> void* { return static_cast<O*>(o); };
  f.section_ = [table]() -> const OptionTable& { return table(); };
  return f;
}

template <class S>
OptionField OptionField::MarksPresent(bool S::*flag) const {
  OptionField f = *this;
  f.mark_present_ = [flag](void* s) { static_cast<S*>(s)->*flag = true; };
  return f;
}

template <class O>
void ValidateOptions(const OptionTable& table, const O& options, const std::string& key_path) {
  RequireTableType(table, std::type_index(typeid(O)));
  ValidateOptions(table, static_cast<const void*>(&options), key_path);
}

template <class O>
OptionCheck Check(const char* key, const char* text, std::function<std::string(const O&)> problem) {
  return {key, text, [problem](const void* o) { return problem(*static_cast<const O*>(o)); }};
}

}  // namespace heli
