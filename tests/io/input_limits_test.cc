// The shared readers' limits (issue 26): YAML aliases expanded beyond a bound, nesting,
// control characters in values; the JSON reader's duplicate keys, nesting, numbers beyond a
// double and directories; the record of the files read that keeps outputs off inputs.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>

#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/command_outputs.h"
#include "runtime/io/input_file.h"
#include "runtime/io/json_input.h"
#include "runtime/io/yaml_input.h"
#include "tests/support/test_files.h"

namespace heli {
namespace {

using testing::TestDirectory;

// The message of the InputError that `load` throws ("" if none).
template <typename Load>
std::string ErrorOf(Load load) {
  try {
    load();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Nine anchors of nine aliases each: 9^9 values once expanded.
std::string BillionLaughs() {
  std::string text = "a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
  for (int k = 1; k < 10; ++k) {
    const std::string previous = "*a" + std::to_string(k - 1);
    text += "a" + std::to_string(k) + ": &a" + std::to_string(k) + " [";
    for (int i = 0; i < 9; ++i) text += (i ? ", " : "") + previous;
    text += "]\n";
  }
  return text;
}

TEST(YamlLimitsTest, BillionLaughsFailsFastNamingFileAndLine) {
  TestDirectory dir;
  const std::string path = dir.Write("laughs.yaml", BillionLaughs());
  const auto start = std::chrono::steady_clock::now();
  const std::string error = ErrorOf([&] { LoadYamlFile(path); });
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  EXPECT_EQ(error.rfind(path + ":", 0), 0u) << error;
  EXPECT_NE(error.find("expands to more than 2000000 values"), std::string::npos) << error;
}

// A --set value is parsed by the scenario loader and checked by RejectBadKeys, which walks
// the aliases as what they repeat, up to the same bound.
TEST(YamlLimitsTest, BillionLaughsInASetValueIsRefused) {
  std::string flow = "{a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]";
  for (int k = 1; k < 10; ++k) {
    flow += ", a" + std::to_string(k) + ": &a" + std::to_string(k) + " [";
    for (int i = 0; i < 9; ++i) flow += std::string(i ? ", " : "") + "*a" + std::to_string(k - 1);
    flow += "]";
  }
  const YAML::Node value = YAML::Load(flow + "}");
  EXPECT_NE(ErrorOf([&] { RejectBadKeys("--set wind=...", value); }).find("expands to more than 2000000 values"),
            std::string::npos);
}

TEST(YamlLimitsTest, AliasesWithinTheBoundAreKept) {
  TestDirectory dir;
  const std::string path = dir.Write("alias.yaml", "a: &x {k: 1}\nb: *x\n");
  const YamlDocument doc = LoadYamlFile(path);
  EXPECT_EQ(doc.root["b"]["k"].Scalar(), "1");
}

TEST(YamlLimitsTest, NestingDeeperThanTheLimitIsAnError) {
  TestDirectory dir;
  const std::string deep = "a: " + std::string(100, '[') + "1" + std::string(100, ']') + "\n";
  const std::string path = dir.Write("deep.yaml", deep);
  const std::string error = ErrorOf([&] { LoadYamlFile(path); });
  EXPECT_EQ(error.rfind(path + ":1:", 0), 0u) << error;
  EXPECT_NE(error.find("nested deeper than 64 levels"), std::string::npos) << error;
  const std::string ok = dir.Write("ok.yaml", "a: " + std::string(20, '[') + "1" + std::string(20, ']') + "\n");
  EXPECT_NO_THROW(LoadYamlFile(ok));
}

TEST(YamlLimitsTest, ControlCharactersInValuesAreErrorsNamingTheKey) {
  TestDirectory dir;
  // "\0" is yaml-cpp's escape for a NUL inside the value: strtod would read 1.5.
  const std::string path = dir.Write("nul.yaml", "mass: \"1.5\\0e-5\"\n");
  const std::string error = ErrorOf([&] { LoadYamlFile(path); });
  EXPECT_EQ(error.rfind(path + ":1:7: mass: a control character (byte 0)", 0), 0u) << error;
  EXPECT_NE(error.find("'1.5\\x00e-5'"), std::string::npos) << error;
  const std::string key = dir.Write("key.yaml", "\"ma\\x01ss\": 1\n");
  EXPECT_NE(ErrorOf([&] { LoadYamlFile(key); }).find("a control character (byte 1)"), std::string::npos);
  // A --set value parsed elsewhere goes through RejectBadKeys, and every reader checks.
  const YAML::Node value = YAML::Load("\"1.5\\0e-5\"");
  EXPECT_EQ(ErrorOf([&] { RejectBadKeys("--set mass=\"1.5\\0e-5\"", value); }),
            "--set mass=\"1.5\\0e-5\":1:1: (top level): a control character (byte 0) in '1.5\\x00e-5': a value is text "
            "without control characters");
  EXPECT_NE(ErrorOf([&] { ReadFiniteDouble("f.yaml", value, "mass"); }).find("mass: a control character"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ReadString("f.yaml", value, "name"); }).find("name: a control character"), std::string::npos);
  // Tabs and line breaks are text.
  EXPECT_NO_THROW(RejectBadKeys("f.yaml", YAML::Load("a: \"x\\ty\\nz\"")));
}

TEST(JsonInputTest, DuplicateKeysAreErrorsNamingFileAndKey) {
  TestDirectory dir;
  const std::string path = dir.Write("dup.json", R"({"pairs": [{"input": "a", "input": "b"}]})");
  const std::string error = ErrorOf([&] { LoadJsonFile(path, "frequency-response"); });
  EXPECT_EQ(error, path + ": pairs[].input: not a frequency-response file: duplicate key 'input': a value given " +
                       "twice, one of them would be ignored");
  // The same key in two objects is not a duplicate.
  const std::string ok = dir.Write("ok.json", R"({"a": {"k": 1}, "b": {"k": 2}, "c": [{"k": 1}, {"k": 2}]})");
  EXPECT_EQ(LoadJsonFile(ok, "test")["b"]["k"], 2);
}

TEST(JsonInputTest, DepthNumbersControlCharactersAndDirectoriesAreErrors) {
  TestDirectory dir;
  const std::string deep = dir.Write("deep.json", std::string(100000, '[') + std::string(100000, ']'));
  EXPECT_NE(ErrorOf([&] { LoadJsonFile(deep, "test"); }).find("nested deeper than 64"), std::string::npos);
  const std::string huge = dir.Write("huge.json", R"({"magnitude_db": [1, 1e400]})");
  EXPECT_NE(ErrorOf([&] { LoadJsonFile(huge, "test"); }).find(huge + ": not a test file (invalid JSON: "),
            std::string::npos);
  const std::string nul = dir.Write("nul.json", R"({"input": "delta\u0000lat"})");
  EXPECT_NE(ErrorOf([&] { LoadJsonFile(nul, "test"); }).find("input: not a test file: a control character"),
            std::string::npos);
  EXPECT_EQ(ErrorOf([&] { LoadJsonFile(dir.path(), "campaign manifest"); }),
            dir.path() + ": is a directory, not a JSON file");
  const std::string bad = dir.Write("bad.json", "{\"a\": ");
  EXPECT_NE(ErrorOf([&] { LoadJsonFile(bad, "test"); }).find(bad + ": not a test file (invalid JSON: "),
            std::string::npos);
}

TEST(InputFileTest, FilesReadAreRecordedAndKeptFromOutputs) {
  TestDirectory dir;
  const std::string input = dir.Write("gains.yaml", "k: 1\n");
  LoadYamlFile(input);
  const std::vector<std::string> read = InputFilesRead();
  EXPECT_NE(std::find(read.begin(), read.end(), std::filesystem::absolute(input).string()), read.end());
  // Not named as an input of the command, yet refused: as written, through "./", through a link.
  const std::string link = dir / "link.yaml";
  std::filesystem::create_symlink(input, link);
  const std::string dotted = dir.path() + "/./gains.yaml";
  for (const std::string& output : {input, dotted, link}) {
    CommandOutputs outputs({});
    EXPECT_EQ(ErrorOf([&] { outputs.File("--out", output); }),
              "--out " + output + ": is an input of this command; an output must not overwrite an input");
  }
  EXPECT_EQ(testing::ReadText(input), "k: 1\n");
}

TEST(InputFileTest, AnInputReadAfterTheOutputsWereDeclaredIsCheckedOnCommit) {
  TestDirectory dir;
  const std::string later = dir.Write("mapping.yaml", "k: 1\n");
  CommandOutputs outputs({});
  *outputs.File("--json", later) << "{}";
  LoadYamlFile(later);  // read during the work
  EXPECT_NE(ErrorOf([&] { outputs.Commit(); }).find("is an input of this command"), std::string::npos);
  EXPECT_EQ(testing::ReadText(later), "k: 1\n");
}

TEST(PrintableTextTest, EscapesControlBytesAndInvalidUtf8) {
  EXPECT_EQ(PrintableText(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(PrintableText("t\x1b[31m"), "t\\x1b[31m");
  EXPECT_EQ(PrintableText("caf\xc3\xa9 \xff"), "caf\xc3\xa9 \\xff");
  EXPECT_EQ(FirstControlByte("a\tb\r\n"), std::string::npos);
  EXPECT_EQ(FirstControlByte(std::string("ab\0", 3)), 2u);
}

}  // namespace
}  // namespace heli
