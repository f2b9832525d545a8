// The one declaration per option (runtime/common/option_table.h) and the YAML reader it
// drives (runtime/io/yaml_options.h): every way a value can be wrong is an error naming the
// file, line and key; options built in code are held to the same ranges; and the shipped
// tables declare units that agree with their keys.
#include "runtime/common/option_table.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "runtime/campaign/campaign_spec.h"
#include "runtime/common/errors.h"
#include "runtime/io/yaml_options.h"
#include "runtime/scenario/controller_registry.h"
#include "runtime/scenario/scenario_options.h"
#include "tests/support/test_files.h"

namespace heli {
namespace {

struct Inner {
  double gain = 2.0;
};

struct Example {
  bool enabled = false;
  double rate_hz = 10.0;
  double frequency_rad_s = 1.0;
  int passes = 2;
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  std::string name;
  enum class Mode { kA, kB } mode = Mode::kA;
  Inner inner;
  double flat = 0.5;  // grouped under "group" in files
};

const OptionTable& InnerTable() {
  static const OptionTable table =
      OptionTable::Of<Inner>("inner", {Number(&Inner::gain, "gain", "1/s", Above(0.0), "a gain")});
  return table;
}

const OptionTable& GroupTable() {
  static const OptionTable table =
      OptionTable::Of<Example>("group", {Number(&Example::flat, "flat", "", Between(0.0, 1.0), "grouped")});
  return table;
}

const OptionTable& ExampleTable() {
  using O = Example;
  static const OptionTable table = OptionTable::Of<O>(
      "example",
      {
          Flag(&O::enabled, "enabled", "on").Required(),
          Number(&O::rate_hz, "rate_hz", "Hz", Above(0.0).AtMost(100.0), "rate"),
          Number(&O::frequency_rad_s, "frequency_rad_s", "rad/s", Above(0.0).AtMost(10.0), "frequency")
              .AlsoAs("frequency_hz", "Hz", 2.0 * M_PI),
          Integer(&O::passes, "passes", Between(1, 10), "passes").Counting("passes"),
          Vector(&O::bias, "bias", "m", Between(-1.0, 1.0), "bias"),
          Text(&O::name, "name", "name"),
          Choice(&O::mode, "mode", {{"a", O::Mode::kA}, {"b", O::Mode::kB}}, "mode"),
          Section(&O::inner, "inner", InnerTable, "inner"),
          Group<O>("group", GroupTable, "grouped"),
      },
      {Check<O>("rate_hz", "at least the frequency", [](const O& o) -> std::string {
        return o.rate_hz >= o.frequency_rad_s / (2.0 * M_PI) ? "" : "must be at least the frequency";
      })});
  return table;
}

// The error of reading `yaml` (its map at key "example"), or "" if it reads.
std::string ReadError(const std::string& yaml, Example* out = nullptr) {
  const std::string path = testing::WriteText("example.yaml", yaml);
  Example o;
  try {
    ReadOptions(path, YAML::LoadFile(path)["example"], "example", ExampleTable(), &o);
  } catch (const InputError& e) {
    return e.what();
  }
  if (out) *out = o;
  return "";
}

TEST(OptionTableTest, ReadsEveryKindAndKeepsTheDefaultsOfAbsentKeys) {
  Example o;
  ASSERT_EQ(ReadError("example:\n  enabled: true\n  frequency_hz: 1\n  passes: 3\n  bias: [0.1, 0, -0.5]\n"
                      "  name: x\n  mode: b\n  inner: {gain: 4}\n  group: {flat: 0.25}\n",
                      &o),
            "");
  EXPECT_TRUE(o.enabled);
  EXPECT_EQ(o.rate_hz, 10.0);                    // absent: the default
  EXPECT_EQ(o.frequency_rad_s, 2.0 * M_PI * 1);  // given in Hz
  EXPECT_EQ(o.passes, 3);
  EXPECT_EQ(o.bias, Eigen::Vector3d(0.1, 0.0, -0.5));
  EXPECT_EQ(o.name, "x");
  EXPECT_EQ(o.mode, Example::Mode::kB);
  EXPECT_EQ(o.inner.gain, 4.0);
  EXPECT_EQ(o.flat, 0.25);
}

TEST(OptionTableTest, EveryWrongValueNamesTheFileLineAndKey) {
  const struct {
    const char* yaml;
    const char* message;
  } cases[] = {
      {"example: {enabled: true, rat_hz: 1}", ":1:26: example.rat_hz: unknown key (expected one of: enabled, rate_hz"},
      {"example: {rate_hz: 1}", "example.enabled: missing"},
      {"example: {enabled: yes please}", "example.enabled: expected true or false"},
      {"example: {enabled: true, rate_hz: 0}", "example.rate_hz: must be > 0, got 0"},
      {"example: {enabled: true, rate_hz: 1e300}", "example.rate_hz: must be <= 100, got 1e300"},
      {"example: {enabled: true, rate_hz: fast}", "example.rate_hz: expected a number, got 'fast'"},
      {"example: {enabled: true, frequency_hz: 1, frequency_rad_s: 1}",
       "give frequency_hz or frequency_rad_s, not both"},
      {"example: {enabled: true, frequency_hz: 2}", "example.frequency_hz: must be <= 1.59155, got 2"},
      {"example: {enabled: true, passes: 2.5}", "example.passes: 2.5 is not a whole number of passes in [1, 10]"},
      {"example: {enabled: true, bias: [0, 2, 0]}", "example.bias[1]: must be <= 1, got 2"},
      {"example: {enabled: true, bias: [0, 0]}", "example.bias: expected a list of 3 numbers"},
      {"example: {enabled: true, mode: c}", "example.mode: 'c' is not one of: a, b"},
      {"example: {enabled: true, inner: {gain: -1}}", "example.inner.gain: must be > 0, got -1"},
      {"example: {enabled: true, group: {flat: 2}}", "example.group.flat: must be <= 1, got 2"},
      {"example: {enabled: true, rate_hz: 0.1, frequency_rad_s: 6}", "example.rate_hz: must be at least the frequency"},
  };
  for (const auto& c : cases) {
    const std::string error = ReadError(c.yaml);
    EXPECT_NE(error.find(c.message), std::string::npos) << c.yaml << "\n" << error;
    EXPECT_NE(error.find("example.yaml:"), std::string::npos) << error;
  }
}

TEST(OptionTableTest, OptionsBuiltInCodeAreHeldToTheSameRanges) {
  Example o;
  EXPECT_NO_THROW(ValidateOptions(ExampleTable(), o, "example"));
  o.rate_hz = std::numeric_limits<double>::quiet_NaN();
  try {
    ValidateOptions(ExampleTable(), o, "example");
    ADD_FAILURE() << "NaN accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("example.rate_hz: expected a finite number"), std::string::npos) << e.what();
  }
  o = Example{};
  o.inner.gain = 0.0;
  EXPECT_THROW(ValidateOptions(ExampleTable(), o, "example"), InputError);
  // A table used with another struct is a programming error, not an input error.
  EXPECT_THROW(ValidateOptions(ExampleTable(), Inner{}, "x"), std::logic_error);
}

TEST(OptionTableTest, CodeOnlyValuesAreNotAcceptedFromFiles) {
  const OptionRange servo = Above(0.0).OrZero("no servo").OrInfinity("none");
  EXPECT_TRUE(servo.Contains(0.0));
  EXPECT_TRUE(servo.Contains(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(servo.InFiles().Contains(0.0));
  EXPECT_EQ(servo.InFiles().Violation(0.0, "0"), "must be > 0, got 0");
  EXPECT_EQ(Between(0.0, 10.0).Describe(), "[0, 10]");
  EXPECT_EQ(Above(0.0).AtMost(1.0).Describe(), "(0, 1]");
  EXPECT_EQ(AtLeast(-1.0).Describe(), ">= -1");
}

TEST(OptionTableTest, FindsDottedKeysThroughSectionsAndGroups) {
  EXPECT_EQ(FindOption(ExampleTable(), "inner.gain")->unit(), "1/s");
  EXPECT_EQ(FindOption(ExampleTable(), "group.flat")->key(), "flat");
  EXPECT_EQ(FindOption(ExampleTable(), "frequency_hz")->key(), "frequency_rad_s");
  EXPECT_EQ(FindOption(ExampleTable(), "inner.nope"), nullptr);
  EXPECT_EQ(FindOption(ExampleTable(), "rate_hz.x"), nullptr);
}

TEST(OptionTableTest, MarkdownHasARowPerFieldWithItsDefaultAndRange) {
  const std::string md = OptionTableMarkdown(ExampleTable(), "example");
  EXPECT_NE(md.find("| `example.rate_hz` | Hz | `10` | number, (0, 100] | rate |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `example.enabled` |  | required | true/false | on |"), std::string::npos) << md;
  EXPECT_NE(md.find("`example.frequency_rad_s` or `example.frequency_hz` | rad/s or Hz"), std::string::npos) << md;
  EXPECT_NE(md.find("| `example.inner.gain` | 1/s | `2` |"), std::string::npos) << md;
  EXPECT_NE(md.find("- `example.rate_hz`: at least the frequency"), std::string::npos) << md;
}

// Units in keys (docs/architecture.md): a key that ends in a unit declares that unit.
TEST(OptionTableTest, ShippedKeysEndingInAUnitDeclareIt) {
  // The longest suffix decides; "*" means the unit ends with the rest.
  const std::pair<const char*, const char*> suffixes[] = {
      {"_s", "s"},
      {"_hz", "Hz"},
      {"_m", "m"},
      {"_mps", "m/s"},
      {"_rad", "rad"},
      {"_rad_s", "rad/s"},
      {"_kg", "kg"},
      {"_mps2", "m/s^2"},
      {"_per_s", "1/s"},
      {"_n", "N"},
      {"_per_m", "1/m"},
      {"_per_m_s", "1/(m s)"},
      {"_s_per_m", "s/m"},
      {"_per_rad", "1/rad"},
      {"_s_per_rad", "s/rad"},
      {"_per_rad_s", "1/(rad s)"},
      {"_sqrt_hz", "*/sqrt(Hz)"},
      {"_rad_s2", "rad/s^2"},
  };
  // Rate limits of a filtered quantity per second, in that quantity's unit per second.
  const std::string exempt = "filter_v_rate_limit_per_s";
  std::vector<OptionDocSection> sections = OptionDocSections();
  for (const OptionDocSection& s : CampaignOptionDocSections()) sections.push_back(s);
  int checked = 0;
  std::function<void(const OptionTable&, const std::string&)> walk = [&](const OptionTable& table,
                                                                         const std::string& where) {
    for (const OptionField& f : table.fields()) {
      if (f.kind() == OptionField::Kind::kSection) {
        walk(f.section(), where + "." + f.key());
        continue;
      }
      if (f.kind() != OptionField::Kind::kNumber && f.kind() != OptionField::Kind::kVector) continue;
      std::string best;
      const char* unit = nullptr;
      for (const auto& [suffix, u] : suffixes) {
        const std::string sfx = suffix;
        if (f.key().size() > sfx.size() && f.key().compare(f.key().size() - sfx.size(), sfx.size(), sfx) == 0 &&
            sfx.size() > best.size()) {
          best = sfx;
          unit = u;
        }
      }
      if (unit == nullptr || f.key() == exempt) continue;
      const std::string expected = unit;
      if (expected[0] == '*') {
        const std::string tail = expected.substr(1);
        EXPECT_TRUE(f.unit().size() >= tail.size() &&
                    f.unit().compare(f.unit().size() - tail.size(), tail.size(), tail) == 0)
            << where << "." << f.key() << ": " << f.unit();
      } else {
        EXPECT_EQ(f.unit(), expected) << where << "." << f.key();
      }
      ++checked;
    }
  };
  for (const OptionDocSection& s : sections) walk(*s.table, s.name);
  EXPECT_GT(checked, 80);
}

// Every tunable gain of the registry is a key of its controller's gains table.
TEST(OptionTableTest, TunableGainsAreDeclaredGains) {
  for (const ControllerEntry& entry : ControllerCatalog()) {
    ASSERT_NE(entry.gain_table, nullptr) << entry.name;
    for (const TunableGain& g : entry.tunable_gains) {
      for (const std::string& key : g.keys) {
        EXPECT_NE(entry.gain_table().Find(key), nullptr) << entry.name << ": " << key;
      }
    }
  }
}

// Campaign dispersions and --set keys resolve through the same declarations.
TEST(OptionTableTest, ScenarioKeysResolveToTheirDeclarations) {
  const YAML::Node root =
      YAML::Load("reference: {type: spiral}\nexcitation: {delta_lat: [{type: sweep}], multisines: [{start_s: 0}]}\n");
  EXPECT_EQ(FindScenarioOption(root, "plant_parameters.mass")->unit(), "kg");
  EXPECT_EQ(FindScenarioOption(root, "sensors.gnss.rate_hz")->unit(), "Hz");
  EXPECT_EQ(FindScenarioOption(root, "wind.gust.magnitude")->unit(), "m/s");
  EXPECT_EQ(FindScenarioOption(root, "reference.radius_m")->unit(), "m");
  EXPECT_EQ(FindScenarioOption(root, "reference.side_m"), nullptr);  // a square's, not a spiral's
  EXPECT_EQ(FindScenarioOption(root, "controller.gains.pid.kp_z_per_m")->unit(), "1/m");
  EXPECT_NE(FindScenarioOption(root, "controller.gains.backstepping.mass_initial_std_kg"), nullptr);
  EXPECT_NE(FindScenarioOption(root, "controller.design_parameter_scale.inertia_xx"), nullptr);
  EXPECT_EQ(FindScenarioOption(root, "events.0.mass_kg")->unit(), "kg");
  EXPECT_EQ(FindScenarioOption(root, "excitation.delta_lat.0.amplitude")->range().max, 1.0);
  EXPECT_NE(FindScenarioOption(root, "excitation.multisines.0.amplitude.delta_lon"), nullptr);
  EXPECT_EQ(FindScenarioOption(root, "actuators.all.delay_s")->unit(), "s");
  EXPECT_EQ(FindScenarioOption(root, "initial_state.yaw")->unit(), "rad");
  EXPECT_EQ(FindScenarioOption(root, "wind.gust.magnitud"), nullptr);
}

}  // namespace
}  // namespace heli
