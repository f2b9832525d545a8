// heli log-info LOG.ulg [--json FILE]: what a PX4 ULog log holds (identification/logs/ulog_file.h):
// its topics with instance, samples, rate and fields, the info messages, parameters, the
// logged text messages, dropouts and what the reader had to warn about.  For writing a
// mapping file (docs/identification.md, "PX4 ULog logs").
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/heli/commands.h"
#include "identification/logs/ulog_file.h"
#include "identification/report/ulog_summary.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/command_outputs.h"
#include "runtime/io/json_text.h"

namespace heli {
namespace cli {
namespace {

struct LogInfoArgs {
  std::string log;
  std::string json;
};

std::string FlagsText(const std::array<std::uint8_t, 8>& flags) {
  std::string s;
  for (const std::uint8_t f : flags) s += (s.empty() ? "" : " ") + std::to_string(f);
  return s;
}

// The fields of the topic's format as written ("float[3] gyro_rad"), padding left out.
std::string FormatFields(const ident::UlogFile& file, const std::string& name) {
  std::vector<std::string> fields;
  for (const ident::UlogFormat& f : file.formats) {
    if (f.name != name) continue;
    for (const ident::UlogFormatField& field : f.fields) {
      if (field.name.rfind("_padding", 0) == 0) continue;
      fields.push_back(field.type + (field.array_size > 0 ? "[" + std::to_string(field.array_size) + "]" : "") + " " +
                       field.name);
    }
  }
  return JoinNames(fields);
}

void PrintTopics(const ident::UlogFile& file) {
  int with_data = 0;
  std::vector<std::string> without_data;
  for (const ident::UlogTopic& t : file.topics) {
    if (t.samples > 0) {
      ++with_data;
    } else {
      without_data.push_back(t.name + (t.multi_id > 0 ? "/" + std::to_string(t.multi_id) : ""));
    }
  }
  std::printf("\ntopics: %d with data (of %zu subscribed)\n", with_data, file.topics.size());
  std::printf("  %-36s %8s %8s %9s  fields\n", "name", "multi_id", "samples", "rate [Hz]");
  for (const ident::UlogTopic& t : file.topics) {
    if (t.samples == 0) continue;
    const double rate = ident::UlogTopicRateHz(t);  // "-": the time stamps do not advance (PX4 logs some topics with 0)
    std::printf("  %-36s %8d %8zu %9s  %s\n", t.name.c_str(), t.multi_id, t.samples,
                rate > 0.0 ? FormatNumber(rate, 4).c_str() : "-", FormatFields(file, t.name).c_str());
  }
  if (!without_data.empty()) std::printf("  subscribed without data: %s\n", JoinNames(without_data).c_str());
}

void Print(const ident::UlogFile& file) {
  std::printf("ULog %s: format version %d, %llu bytes, logging started %.6f s after boot, last data at %.6f s\n",
              file.path.c_str(), file.version, static_cast<unsigned long long>(file.file_size),
              ident::UlogSeconds(file.start_timestamp_us), ident::UlogSeconds(file.last_timestamp_us));
  std::printf("flag bits: compat %s; incompat %s; appended data at: %s\n", FlagsText(file.compat_flags).c_str(),
              FlagsText(file.incompat_flags).c_str(),
              file.appended_offsets.empty() ? "none" : [&] {
                std::vector<std::string> o;
                for (const auto v : file.appended_offsets) o.push_back(std::to_string(v));
                return JoinNames(o);
              }().c_str());
  std::printf("\ninfo messages: %zu\n", file.info.size());
  for (const ident::UlogValue& v : file.info) std::printf("  %-24s %s\n", v.key.c_str(), v.text.c_str());
  for (const ident::UlogMultiInfo& m : file.multi_info) {
    size_t n = 0;
    for (const auto& list : m.values) n += list.size();
    std::printf("  %-24s (multi-info) %zu value(s) in %zu list(s)\n", m.key.c_str(), n, m.values.size());
  }
  std::printf("parameters: %zu initial, %zu changed while logging, %zu default values\n", file.parameters.size(),
              file.parameter_changes.size(), file.default_parameters.size());
  PrintTopics(file);
  std::printf("\nlogged messages: %zu\n", file.messages.size());
  for (const ident::UlogText& m : file.messages) {
    std::printf("  %12.6f s  %-9s %s%s\n", ident::UlogSeconds(m.timestamp_us), ident::UlogLevelName(m.level),
                m.tag >= 0 ? ("[tag " + std::to_string(m.tag) + "] ").c_str() : "", m.text.c_str());
  }
  std::printf("\ndropouts: %zu, %d ms in total\n", file.dropouts.size(), file.TotalDropoutMs());
  for (const ident::UlogDropout& d : file.dropouts) {
    std::printf("  %5d ms after %.6f s\n", d.duration_ms, ident::UlogSeconds(d.timestamp_us));
  }
  std::printf("sync messages: %d\n", file.sync_messages);
  for (const std::string& n : file.notes) std::printf("note: %s\n", n.c_str());
  for (const std::string& w : file.warnings) std::printf("WARNING: %s\n", w.c_str());
}

void Run(const LogInfoArgs& args) {
  // A CSV or MAT log fails here as "not a ULog file": those are read through a mapping file.
  CommandOutputs output_files({args.log});
  std::ostream* json_file = output_files.File("--json", args.json);
  const ident::UlogFile file = ident::ReadUlogFile(args.log);
  Print(file);
  if (json_file) *json_file << JsonText(ident::UlogSummaryJson(file), 2) << "\n";
  output_files.Commit();
}

}  // namespace

void AddLogInfoCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "log-info",
      "What a PX4 ULog log holds: topics (instance, samples, rate, fields), info, parameters, messages, "
      "dropouts");
  auto args = std::make_shared<LogInfoArgs>();
  command->add_option("log", args->log, "PX4 ULog log (.ulg)")->required();
  command->add_option("--json", args->json, "write the summary as JSON to this file");
  command->callback([args] { Run(*args); });
}

}  // namespace cli
}  // namespace heli
