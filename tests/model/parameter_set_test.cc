// Parameter files: the shipped sets load with a unit and a source for every value; bad
// files give an error that names the file, the line and the key, and `heli` exits
// non-zero on them.
#include "runtime/model/parameter_set.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "runtime/common/errors.h"
#include "tests/support/cli_runner.h"
#include "tests/support/test_files.h"

namespace heli {
namespace {

using testing::ReadText;
using testing::RunHeli;

// Writes the default set with `from` replaced by `to` and returns the file's path.
std::string WriteVariant(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = ReadText(ResolveParameterFile(kDefaultParameterSet));
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test setup: '" << from << "' not in the default set";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return testing::WriteText("params_" + name + ".yaml", text);
}

// Loads `path` and returns the InputError message (empty if none was thrown).
std::string LoadError(const std::string& path) {
  try {
    LoadParameterSet(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ParameterSetTest, ShippedSetsCarryUnitsAndSources) {
  for (const char* name : {kDefaultParameterSet, "xcell60"}) {
    const ParameterSet set = LoadParameterSet(name);
    EXPECT_EQ(set.name, name);
    EXPECT_FALSE(set.description.empty());
    for (int i = 0; i < kNumParameters; ++i) {
      EXPECT_FALSE(set.sources[i].empty()) << plant::parameter::kInfo[i].name;
      // Every source carries a provenance tag of the reference's legend.
      EXPECT_TRUE(std::regex_search(set.sources[i], std::regex(R"(\[(Z|V|V-XCell|R|S|M|U)\])")))
          << name << ": " << plant::parameter::kInfo[i].name << ": " << set.sources[i];
    }
  }
  const ParameterSet def = LoadParameterSet(kDefaultParameterSet);
  EXPECT_DOUBLE_EQ(def.values(plant::parameter::kMass), 7.495);
  EXPECT_DOUBLE_EQ(def.values(plant::parameter::kRotorRadius), 0.80);
}

struct BadFileCase {
  const char* name;
  const char* from;
  const char* to;
  const char* key;      // key path the message must name
  const char* problem;  // phrase the message must contain
};

void PrintTo(const BadFileCase& c, std::ostream* os) { *os << c.name; }

class BadParameterFileTest : public ::testing::TestWithParam<BadFileCase> {};

TEST_P(BadParameterFileTest, ErrorNamesFileLineAndKey) {
  const BadFileCase& c = GetParam();
  const std::string path = WriteVariant(c.name, c.from, c.to);
  const std::string message = LoadError(path);
  ASSERT_FALSE(message.empty()) << "no error for " << c.name;
  EXPECT_NE(message.find(path + ":"), std::string::npos) << message;
  EXPECT_TRUE(std::regex_search(message, std::regex(":[0-9]+:[0-9]+: "))) << message;
  EXPECT_NE(message.find(c.key), std::string::npos) << message;
  EXPECT_NE(message.find(c.problem), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadParameterFileTest,
    ::testing::Values(
        BadFileCase{"missing_key", "  blade_chord:", "  # blade_chord:", "parameters.blade_chord", "missing"},
        BadFileCase{"wrong_unit", "{value: 7.495, unit: kg,", "{value: 7495, unit: g,", "parameters.mass.unit",
                    "expected 'kg'"},
        BadFileCase{"not_a_number", "{value: 0.80, unit: m,", "{value: eighty, unit: m,",
                    "parameters.rotor_radius.value", "expected a number, got 'eighty'"},
        BadFileCase{"negative_mass", "{value: 7.495, unit: kg,", "{value: -7.495, unit: kg,", "parameters.mass.value",
                    "must be >= 0.1 kg"},
        BadFileCase{"micro_mass", "{value: 7.495, unit: kg,", "{value: 0.01, unit: kg,", "parameters.mass.value",
                    "0.01 kg is not physical: must be >= 0.1 kg"},
        BadFileCase{"air_density_typed_in_grams", "{value: 1.225, unit: kg/m^3,", "{value: 1225, unit: kg/m^3,",
                    "parameters.air_density.value", "1225 kg/m^3 is out of range: must be <= 1.6 kg/m^3"},
        BadFileCase{"zero_radius", "{value: 0.80, unit: m,", "{value: 0, unit: m,", "parameters.rotor_radius.value",
                    "must be > 0 m"},
        BadFileCase{"not_finite", "{value: 0.05, unit: s,", "{value: .nan, unit: s,",
                    "parameters.rotor_time_constant.value", "finite"},
        BadFileCase{"unknown_parameter", "  fin_area:", "  fin_areaa: {value: 1, unit: m^2, source: x}\n  fin_area:",
                    "parameters.fin_areaa", "unknown key"},
        BadFileCase{"missing_source", "unit: 1/rad, source: \"[S] reference sec. 9\"}", "unit: 1/rad}", "source",
                    "missing"}),
    [](const ::testing::TestParamInfo<BadFileCase>& info) { return std::string(info.param.name); });

TEST(ParameterSetTest, UnreadableAndMalformedFilesAreReported) {
  EXPECT_NE(LoadError("/nonexistent/params.yaml").find("/nonexistent/params.yaml: cannot open"), std::string::npos);
  const std::string path = testing::WriteText("params_malformed.yaml", "name: x\nparameters: {mass: [1, 2\n");
  const std::string message = LoadError(path);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("invalid YAML"), std::string::npos) << message;
}

TEST(ParameterSetTest, HeliExitsNonZeroNamingFileAndKey) {
  const std::string path = WriteVariant("cli_negative_mass", "{value: 7.495, unit: kg,", "{value: -1, unit: kg,");
  for (const char* command : {"trim", "model-info"}) {
    std::string err;
    EXPECT_EQ(RunHeli(std::string(command) + " --params " + path, &err), 2) << command;
    EXPECT_NE(err.find(path), std::string::npos) << err;
    EXPECT_NE(err.find("parameters.mass.value"), std::string::npos) << err;
  }
  std::string err;
  EXPECT_EQ(RunHeli("trim --params default_does_not_exist", &err), 2);
  EXPECT_NE(err.find("default_does_not_exist.yaml: cannot open"), std::string::npos) << err;
  EXPECT_EQ(RunHeli("trim --velocity 1 2", &err), 1);  // usage error
  EXPECT_EQ(RunHeli("trim --help", &err), 0);
  EXPECT_EQ(RunHeli("model-info --help", &err), 0);
}

}  // namespace
}  // namespace heli
