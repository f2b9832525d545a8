// CSV tables and atomic output files.
#include <dirent.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "runtime/common/errors.h"
#include "runtime/io/atomic_file.h"
#include "runtime/io/csv_table.h"
#include "runtime/model/parameter_set.h"
#include "tests/support/test_files.h"

namespace heli {
namespace {

std::string Write(const std::string& name, const std::string& text) { return testing::WriteText(name, text); }

std::string ReadError(const std::string& path, const CsvReadOptions& options = {}) {
  try {
    ReadCsvTable(path, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CsvTableTest, ReadsHeaderWithUnitsCommentsAndBareNames) {
  const std::string path = Write("ok.csv", "# heli flight log\ntime[s],north[m],t_s\n0,1.5,2\n0.01,-1e-3,3\n");
  const CsvTable table = ReadCsvTable(path);
  ASSERT_EQ(table.columns.size(), 3u);
  EXPECT_EQ(table.rows(), 2u);
  EXPECT_EQ(table.columns[1].name, "north");
  EXPECT_EQ(table.columns[1].unit, "m");
  EXPECT_EQ(table.columns[2].unit, "");
  EXPECT_DOUBLE_EQ(table.columns[1].values[1], -1e-3);
  EXPECT_EQ(table.Find("t_s"), 2);
  EXPECT_EQ(table.Find("missing"), -1);
}

TEST(CsvTableTest, ErrorsNameFileLineAndColumn) {
  const std::string bad_number = Write("bad_number.csv", "time[s],x[m]\n0,1\n0.01,abc\n");
  EXPECT_NE(ReadError(bad_number).find(bad_number + ":3: column 'x': expected a number, got 'abc'"), std::string::npos);
  const std::string short_row = Write("short.csv", "time[s],x[m]\n0\n");
  EXPECT_NE(ReadError(short_row).find(":2: 1 fields, expected 2"), std::string::npos);
  const std::string duplicate = Write("dup.csv", "time[s],x[m],x[m]\n");
  EXPECT_NE(ReadError(duplicate).find("column 'x' appears twice"), std::string::npos);
  const std::string nan = Write("nan.csv", "time[s],x[m]\n0,nan\n");
  EXPECT_NE(ReadError(nan).find(":2: column 'x': value is NaN"), std::string::npos);
  CsvReadOptions allow;
  allow.allow_nan = true;
  EXPECT_EQ(ReadError(nan, allow), "");
  EXPECT_NE(ReadError(Write("empty.csv", "# only a comment\n")).find("no header"), std::string::npos);
  EXPECT_NE(ReadError("/nonexistent.csv").find("cannot open"), std::string::npos);
}

// A NUL byte would cut a number short ("1.5\0e-5" read as 1.5): refused where it is.
TEST(CsvTableTest, NulBytesAreRefusedWithTheirPosition) {
  const std::string nul = Write("nul.csv", std::string("time[s],x[m]\n0,1.5\0e-5\n", 23));
  EXPECT_NE(ReadError(nul).find(nul + ":2:6: a NUL byte"), std::string::npos) << ReadError(nul);
}

// Every YAML input goes through one loader: a key given twice in a map (yaml-cpp would keep
// one silently) and a NUL byte are errors naming the line.
TEST(YamlInputTest, DuplicateKeysAndNulBytesAreErrors) {
  const std::string shipped = ResolveParameterFile(kDefaultParameterSet);
  std::ifstream in(shipped);
  std::stringstream text;
  text << in.rdbuf();
  const std::string original = text.str();
  const size_t parameters = original.find("parameters:\n");
  ASSERT_NE(parameters, std::string::npos);
  std::string duplicated = original;
  duplicated.insert(parameters + 12, "  mass: {value: 9.0, unit: kg, source: \"twice\"}\n");
  const auto expect_error = [](const std::string& path, const std::string& fragment) {
    try {
      LoadParameterSet(path);
      ADD_FAILURE() << path << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_error(Write("dup_params.yaml", duplicated), "parameters.mass: duplicate key 'mass' (first at line");
  std::string with_nul = original;
  with_nul.insert(parameters, std::string("\0", 1));
  expect_error(Write("nul_params.yaml", with_nul), ": a NUL byte");
  // A list or a map as a key (found by fuzz/log_mapping_fuzz.cc: yaml-cpp's conversion error escaped).
  std::string list_key = original;
  list_key.insert(parameters + 12, "  ? [mass, g]\n  : {value: 9.0, unit: kg, source: \"a list\"}\n");
  const std::string list_key_path = Write("list_key_params.yaml", list_key);
  expect_error(list_key_path, ": parameters: a key must be a name, not a list or a map");
  expect_error(list_key_path, list_key_path + ":");
}

int CountTemporaryFiles(const std::string& dir, const std::string& base) {
  int count = 0;
  DIR* d = opendir(dir.c_str());
  for (dirent* e = readdir(d); e != nullptr; e = readdir(d)) {
    if (std::string(e->d_name).find("." + base + ".tmp-") == 0) ++count;
  }
  closedir(d);
  return count;
}

TEST(AtomicFileTest, TargetAppearsOnlyOnCommit) {
  const testing::TestDirectory dir;
  const std::string path = dir / "target.txt";
  {
    AtomicFileWriter writer(path);
    writer.stream() << "half written";
    // Destroyed without Commit(): as when an error interrupts a run.
  }
  EXPECT_FALSE(std::ifstream(path).good());
  EXPECT_EQ(CountTemporaryFiles(dir.path(), "target.txt"), 0);
  WriteFileAtomically(path, "complete\n");
  std::ifstream in(path);
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text, "complete");
  EXPECT_THROW(AtomicFileWriter("/nonexistent_dir/file.txt"), InputError);
}

}  // namespace
}  // namespace heli
