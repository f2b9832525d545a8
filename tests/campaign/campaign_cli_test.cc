// `heli campaign` and `heli campaign-merge` end to end: the results are the same bytes on
// one thread and on two, resumed after an interruption, and merged from shards; each run
// is exactly what `heli sim` flies with the run's values; a diverging run is data; bad
// input exits with status 2, names the file and key, and overwrites nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "runtime/campaign/campaign_metrics.h"
#include "tests/support/cli_runner.h"
#include "tests/support/source_paths.h"
#include "tests/support/test_files.h"

namespace heli {
namespace {

using testing::ReadText;
using testing::RunHeli;
using testing::SourcePath;
using testing::TempPath;
using testing::WriteText;

// Simulation 1 shortened to 8 s with a gust and turbulence, two controllers, 6 samples.
std::string SmallCampaign(const std::string& name, const std::string& extra_dispersion = "") {
  return WriteText(name,
                   "name: small\n"
                   "scenario: " +
                       SourcePath("scenarios/simulation_1.yaml") +
                       "\n"
                       "controllers: [pid, backstepping]\n"
                       "samples: 6\n"
                       "seed: 11\n"
                       "set:\n"
                       "  duration_s: 8\n"
                       "  wind.gust: {shape: one_minus_cosine, axes: ned, start_s: 5, magnitude: 0, "
                       "direction: [1, 0, 0], duration_s: 2}\n"
                       "  wind.turbulence: {seed: 1, intensity_mps: 0.5, scale_length_m: 30, airspeed_mps: 3}\n"
                       "dispersions:\n"
                       "  - {key: plant_parameters.mass, distribution: uniform, min: 6, max: 9}\n"
                       "  - {key: wind.gust.magnitude, distribution: uniform, min: 0, max: 10}\n"
                       "  - {key: wind.gust.direction, distribution: direction, plane: horizontal}\n"
                       "  - {key: controller.design_parameter_scale.inertia_xx, distribution: normal, mean: 1, "
                       "standard_deviation: 0.1, min: 0.8, max: 1.2}\n"
                       "  - {key: simulation.input_delay_s, distribution: uniform, min: 0, max: 0.04}\n"
                       "  - {key: wind.turbulence.seed, distribution: seed}\n" +
                       extra_dispersion +
                       "failure:\n"
                       "  max_position_error_m: 0.2\n");
}

std::string Fresh(const std::string& name) {
  const std::string dir = TempPath(name);
  std::filesystem::remove_all(dir);
  return dir;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

void ExpectSameResults(const std::string& a, const std::string& b) {
  for (const char* file : {"campaign.json", "runs.csv", "summary.json"}) {
    const std::string left = ReadText(a + "/" + file), right = ReadText(b + "/" + file);
    EXPECT_FALSE(left.empty()) << a << "/" << file;
    EXPECT_EQ(left, right) << file << " differs between " << a << " and " << b;
  }
  EXPECT_FALSE(testing::FileExists(b + "/runs.partial.csv"));
}

TEST(CampaignCliTest, SameBytesOnOneThreadAndOnTwo) {
  const std::string campaign = SmallCampaign("same.yaml");
  const std::string one = Fresh("one"), two = Fresh("two");
  ASSERT_EQ(RunHeli("campaign " + campaign + " --no-figures --jobs 1 --out " + one), 0);
  ASSERT_EQ(RunHeli("campaign " + campaign + " --no-figures --jobs 2 --out " + two), 0);
  ExpectSameResults(one, two);
  const std::vector<std::string> rows = Lines(ReadText(one + "/runs.csv"));
  ASSERT_EQ(rows.size(), 1u + 12u);  // header, 6 samples x 2 controllers
  EXPECT_EQ(rows[0].substr(0, 62), "run,sample,scenario,controller,plant_parameters.mass,wind.gust");
  const nlohmann::json summary = nlohmann::json::parse(ReadText(one + "/summary.json"));
  ASSERT_EQ(summary["groups"].size(), 2u);
  for (const auto& g : summary["groups"]) {
    EXPECT_EQ(g["runs"], 6);
    const auto& ci = g["failed"]["ci95"];
    EXPECT_LE(ci[0].get<double>(), g["failed"]["fraction"].get<double>());
    EXPECT_GE(ci[1].get<double>(), g["failed"]["fraction"].get<double>());
    const auto& m = g["metrics"]["max_position_error_m"];
    EXPECT_LE(m["p5"].get<double>(), m["p50"].get<double>());
    EXPECT_LE(m["p50"].get<double>(), m["p95"].get<double>());
    EXPECT_LE(m["p95"].get<double>(), m["p99"].get<double>());
    EXPECT_FALSE(m["influence"].empty());
  }
}

TEST(CampaignCliTest, ResumedCampaignEqualsUninterruptedOne) {
  const std::string campaign = SmallCampaign("resume.yaml");
  const std::string whole = Fresh("whole"), resumed = Fresh("resumed");
  ASSERT_EQ(RunHeli("campaign " + campaign + " --no-figures --out " + whole), 0);
  // An interrupted campaign: its manifest, and a journal holding a few runs in the order
  // they ended, the last one cut short by the interruption.
  std::filesystem::create_directories(resumed);
  std::filesystem::copy_file(whole + "/campaign.json", resumed + "/campaign.json");
  const std::vector<std::string> rows = Lines(ReadText(whole + "/runs.csv"));
  std::string journal = rows[0] + "\n" + rows[4] + "\n" + rows[1] + "\n" + rows[8] + "\n";
  journal += rows[6].substr(0, rows[6].size() / 2);
  WriteText("resumed/runs.partial.csv", journal);
  std::string out;
  ASSERT_EQ(RunHeli("campaign " + campaign + " --no-figures --resume --out " + resumed, nullptr, &out), 0);
  EXPECT_NE(out.find("3 done before, 9 to fly"), std::string::npos) << out;
  ExpectSameResults(whole, resumed);
  // Resuming a complete campaign flies nothing and changes nothing.
  ASSERT_EQ(RunHeli("campaign " + campaign + " --no-figures --resume --out " + resumed, nullptr, &out), 0);
  EXPECT_NE(out.find("12 done before, 0 to fly"), std::string::npos) << out;
  ExpectSameResults(whole, resumed);
}

TEST(CampaignCliTest, ShardsMergeIntoTheWholeCampaign) {
  const std::string campaign = SmallCampaign("shards.yaml");
  const std::string whole = Fresh("whole"), s0 = Fresh("s0"), s1 = Fresh("s1"), merged = Fresh("merged");
  ASSERT_EQ(RunHeli("campaign " + campaign + " --no-figures --out " + whole), 0);
  ASSERT_EQ(RunHeli("campaign " + campaign + " --shard 1/2 --jobs 1 --out " + s1), 0);
  ASSERT_EQ(RunHeli("campaign " + campaign + " --shard 0/2 --out " + s0), 0);
  EXPECT_FALSE(testing::FileExists(s0 + "/summary.json"));  // a shard alone has no statistics
  std::string err;
  EXPECT_EQ(RunHeli("campaign-merge " + campaign + " --no-figures --out " + merged + " " + s0, &err), 2);
  EXPECT_NE(err.find("shard 1/2 is missing"), std::string::npos) << err;
  EXPECT_FALSE(testing::FileExists(merged + "/runs.csv"));
  ASSERT_EQ(RunHeli("campaign-merge " + campaign + " --no-figures --out " + merged + " " + s1 + " " + s0), 0);
  ExpectSameResults(whole, merged);
}

// The flattened summary key of `heli sim` ("a.b": j[a][b], or j[a][input index]).
double SummaryValue(const nlohmann::json& j, const std::string& name) {
  const size_t dot = name.find('.');
  if (dot == std::string::npos) {
    const nlohmann::json& value = j.at(name);
    return value.is_boolean() ? (value.get<bool>() ? 1.0 : 0.0) : value.get<double>();
  }
  const nlohmann::json& parent = j.at(name.substr(0, dot));
  const std::string child = name.substr(dot + 1);
  if (parent.is_array()) {
    const std::vector<std::string> inputs = j.at("inputs").get<std::vector<std::string>>();
    for (size_t i = 0; i < inputs.size(); ++i) {
      if (inputs[i] == child) return parent.at(i).get<double>();
    }
    ADD_FAILURE() << name << ": no input " << child;
    return NAN;
  }
  return parent.is_null() ? NAN : parent.at(child).get<double>();
}

TEST(CampaignCliTest, EveryRunIsWhatHeliSimFliesWithItsValues) {
  const std::string campaign = SmallCampaign("as_sim.yaml");
  const std::string dir = Fresh("as_sim");
  ASSERT_EQ(RunHeli("campaign " + campaign + " --no-figures --out " + dir), 0);
  const std::vector<std::string> rows = Lines(ReadText(dir + "/runs.csv"));
  const std::vector<std::string> header = Fields(rows[0]);
  for (const size_t row : {3u, 10u}) {
    const std::vector<std::string> f = Fields(rows[row]);
    ASSERT_EQ(f.size(), header.size());
    auto column = [&](const std::string& name) {
      for (size_t i = 0; i < header.size(); ++i) {
        if (header[i] == name) return f[i];
      }
      ADD_FAILURE() << "no column " << name;
      return std::string();
    };
    const std::string summary = TempPath("as_sim.json");
    const std::string sets =
        " --set duration_s=8"
        " --set 'wind.gust={shape: one_minus_cosine, axes: ned, start_s: 5, magnitude: 0, direction: [1, 0, 0], "
        "duration_s: 2}'"
        " --set 'wind.turbulence={seed: 1, intensity_mps: 0.5, scale_length_m: 30, airspeed_mps: 3}'"
        " --set plant_parameters.mass=" +
        column("plant_parameters.mass") + " --set wind.gust.magnitude=" + column("wind.gust.magnitude") +
        " --set 'wind.gust.direction=[" + column("wind.gust.direction.0") + ", " + column("wind.gust.direction.1") +
        ", " + column("wind.gust.direction.2") + "]'" + " --set controller.design_parameter_scale.inertia_xx=" +
        column("controller.design_parameter_scale.inertia_xx") +
        " --set simulation.input_delay_s=" + column("simulation.input_delay_s") +
        " --set wind.turbulence.seed=" + column("wind.turbulence.seed");
    const int status = RunHeli("sim " + SourcePath("scenarios/simulation_1.yaml") + " --controller " +
                               column("controller") + " --summary " + summary + sets);
    ASSERT_EQ(status, column("diverged") == "1" ? 3 : 0);
    const nlohmann::json j = nlohmann::json::parse(ReadText(summary));
    // Every metric column is the summary's value, to the last bit.
    size_t first = 0;
    while (first < header.size() && header[first] != "simulated_s") ++first;
    ASSERT_EQ(header.size() - first,
              CampaignMetricNames().size() + 4u);  // the metrics, then diverged, time, failed, cause
    for (size_t i = first; i + 4 < header.size(); ++i) {
      const double sim = SummaryValue(j, header[i]);
      if (f[i].empty()) {
        EXPECT_TRUE(std::isnan(sim)) << header[i];
      } else {
        EXPECT_EQ(std::stod(f[i]), sim) << header[i] << " of row " << row;
      }
    }
  }
}

TEST(CampaignCliTest, ADivergingRunIsDataNotAnError) {
  // No heave loop and the collective below trim by a dispersed amount: some runs fall out
  // of the envelope.
  const std::string campaign = WriteText("falls.yaml", "name: falls\nscenario: " + SourcePath("scenarios/hover.yaml") +
                                                           "\nsamples: 8\nseed: 2\n"
                                                           "set:\n  duration_s: 6\n"
                                                           "  controller.gains.pid.kp_z_per_m: 0\n"
                                                           "  controller.gains.pid.ki_z_per_m_s: 0\n"
                                                           "  controller.gains.pid.kd_z_s_per_m: 0\n"
                                                           "  envelope.max_position_error_m: 2\n"
                                                           "dispersions:\n"
                                                           "  - {key: controller.gains.pid.collective_trim, "
                                                           "distribution: uniform, min: 0.3, max: 0.5}\n");
  const std::string dir = Fresh("falls");
  ASSERT_EQ(RunHeli("campaign " + campaign + " --no-figures --out " + dir), 0);
  const nlohmann::json g = nlohmann::json::parse(ReadText(dir + "/summary.json"))["groups"][0];
  const int diverged = g["diverged"]["count"].get<int>();
  EXPECT_GT(diverged, 0);
  EXPECT_LT(diverged, 8);
  EXPECT_EQ(g["failed"]["count"].get<int>(), diverged);
  EXPECT_EQ(g["metrics"]["max_position_error_m"]["runs"].get<int>(), 8 - diverged);  // over the runs that flew
  // Failure is driven by the trim offset.
  EXPECT_EQ(g["failure_influence"][0]["input"], "controller.gains.pid.collective_trim");
  int rows_diverged = 0;
  for (const std::string& row : Lines(ReadText(dir + "/runs.csv"))) {
    rows_diverged += row.find("position error") != std::string::npos;  // the cause, in the row
  }
  EXPECT_EQ(rows_diverged, diverged);
}

TEST(CampaignCliTest, BadInputExitsTwoNamingFileAndKeyAndWritesNothing) {
  const std::string good = ReadText(SmallCampaign("good.yaml"));
  auto variant = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string text = good;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return WriteText(name, text.replace(at, from.size(), to));
  };
  struct Case {
    std::string file, args, message;
  };
  const std::string unknown = variant("unknown.yaml", "wind.gust.magnitude,", "wind.gust.magnitud,");
  const std::string impossible = variant("impossible.yaml", "min: 6, max: 9", "min: 9, max: 6");
  const std::string zero = variant("zero.yaml", "samples: 6", "samples: 0");
  const std::string range = variant("range.yaml", "max: 0.04}", "max: 20}");
  for (const Case& c : std::vector<Case>{
           {unknown, "", unknown + ":12:5: dispersions[1]: scenario "},
           {unknown, "", "wind.gust.magnitud: unknown key"},
           {impossible, "", impossible + ":11:5: dispersions[0]: uniform needs finite min < max"},
           {zero, "", zero + ":4:10: samples: expected an integer in [1, 10000000], got 0"},
           {SmallCampaign("cmdline.yaml"), "--samples 0", "--samples 0: expected 1 .. 10000000 samples"},
           {range, "", "simulation.input_delay_s: must be <= 10, got 20"},
       }) {
    const std::string dir = Fresh("bad");
    std::string err;
    EXPECT_EQ(RunHeli("campaign " + c.file + " " + c.args + " --no-figures --out " + dir, &err), 2) << c.message;
    EXPECT_NE(err.find(c.message), std::string::npos) << err;
    EXPECT_FALSE(std::filesystem::exists(dir)) << c.message;
  }
  // A results directory of another campaign (another seed), with or without --resume; and
  // this campaign's without --resume: refused, every file unchanged.
  const std::string campaign = SmallCampaign("mine.yaml");
  const std::string other = variant("other.yaml", "seed: 11", "seed: 12");
  const std::string dir = Fresh("taken");
  ASSERT_EQ(RunHeli("campaign " + campaign + " --no-figures --out " + dir), 0);
  const std::string manifest = ReadText(dir + "/campaign.json"), runs = ReadText(dir + "/runs.csv"),
                    summary = ReadText(dir + "/summary.json");
  for (const std::string& args :
       {"campaign " + other + " --out " + dir, "campaign " + other + " --resume --out " + dir,
        "campaign " + campaign + " --out " + dir, "campaign " + campaign + " --samples 7 --resume --out " + dir}) {
    std::string err;
    EXPECT_EQ(RunHeli(args + " --no-figures", &err), 2) << args;
    EXPECT_NE(err.find(dir), std::string::npos) << err;
    EXPECT_NE(err.find("nothing was written"), std::string::npos) << err;
    EXPECT_EQ(ReadText(dir + "/campaign.json"), manifest);
    EXPECT_EQ(ReadText(dir + "/runs.csv"), runs);
    EXPECT_EQ(ReadText(dir + "/summary.json"), summary);
  }
}

// A run whose scenario is invalid (an unbounded normal draws a negative mass at some run N,
// after runs were flown) ends the campaign with exit 2 and leaves the results directory as
// it was: no manifest, no journal (docs/campaigns.md; --resume would fail the same way).
TEST(CampaignCliTest, AnInputErrorInARunLeavesNoResults) {
  const std::string campaign =
      WriteText("unphysical.yaml", "name: unphysical\nscenario: " + SourcePath("scenarios/hover.yaml") +
                                       "\ncontrollers: [pid]\nsamples: 40\nseed: 3\nset: {duration_s: 0.5}\n"
                                       "dispersions:\n  - {key: plant_parameters.mass, distribution: normal, mean: 1, "
                                       "standard_deviation: 2}\n");
  testing::TestDirectory parent;
  const std::string fresh = parent / "fresh";
  std::string err;
  EXPECT_EQ(RunHeli("campaign " + campaign + " --no-figures --jobs 1 --out " + fresh, &err), 2);
  EXPECT_NE(err.find("plant_parameters.mass"), std::string::npos) << err;
  EXPECT_FALSE(std::filesystem::exists(fresh)) << "left behind: " << fresh;
  // Into an existing directory: it stays, empty.
  const std::string existing = parent / "existing";
  std::filesystem::create_directories(existing);
  EXPECT_EQ(RunHeli("campaign " + campaign + " --no-figures --jobs 2 --out " + existing, &err), 2);
  EXPECT_TRUE(std::filesystem::is_empty(existing));
}

// What --resume reads is checked as a file of its kind: a directory, a key given twice.
TEST(CampaignCliTest, ResumeRefusesADirectoryOrADuplicatedKeyAsTheManifest) {
  const std::string campaign = SmallCampaign("resume_checks.yaml");
  testing::TestDirectory parent;
  const std::string dir = parent / "results";
  std::filesystem::create_directories(dir + "/campaign.json");
  std::string err;
  EXPECT_EQ(RunHeli("campaign " + campaign + " --no-figures --resume --out " + dir, &err), 2);
  EXPECT_NE(err.find(dir + "/campaign.json: is a directory, not a JSON file"), std::string::npos) << err;
  std::filesystem::remove(dir + "/campaign.json");
  std::ofstream(dir + "/campaign.json") << "{\"format\": \"heli campaign results 1\", \"format\": \"x\"}";
  EXPECT_EQ(RunHeli("campaign " + campaign + " --no-figures --resume --out " + dir, &err), 2);
  EXPECT_NE(err.find(dir + "/campaign.json: format: not a campaign manifest file: duplicate key 'format'"),
            std::string::npos)
      << err;
}

}  // namespace
}  // namespace heli
