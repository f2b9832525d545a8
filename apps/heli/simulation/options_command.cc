// heli options [SECTION] [--docs ROOT (--check | --update)]: the keys of every options
// section of scenario files, presets and gains files, as their option tables declare them
// (runtime/common/option_table.h): key, unit, default, allowed values, meaning.
//
// The docs' option tables are this output: each sits between the markers
//   <!-- options: SECTION -->  ...  <!-- /options -->
// in its docs/*.md file; `--docs ROOT --check` fails (exit 1) naming every table that
// differs from its declaration (CTest option_docs_up_to_date), `--update` rewrites them.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "apps/heli/commands.h"
#include "runtime/campaign/campaign_spec.h"
#include "runtime/common/errors.h"
#include "runtime/common/option_table.h"
#include "runtime/io/atomic_file.h"
#include "runtime/scenario/scenario_options.h"

namespace heli {
namespace cli {
namespace {

constexpr const char* kEndMarker = "<!-- /options -->";

// Every documented section: the scenario's, then the campaign's.
const std::vector<OptionDocSection>& Sections() {
  static const std::vector<OptionDocSection> sections = [] {
    std::vector<OptionDocSection> all = OptionDocSections();
    for (const OptionDocSection& s : CampaignOptionDocSections()) all.push_back(s);
    return all;
  }();
  return sections;
}

std::string Begin(const std::string& name) { return "<!-- options: " + name + " -->"; }

std::string Table(const OptionDocSection& s) { return OptionTableMarkdown(*s.table, s.key_path, s.flatten); }

std::string ReadWhole(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The doc `text` with every section's table replaced by its declaration; `stale` receives
// the sections that differed, `missing` those without markers.
std::string Regenerate(const std::string& doc, std::string text, std::vector<std::string>* stale,
                       std::vector<std::string>* missing) {
  for (const OptionDocSection& s : Sections()) {
    if (s.doc != doc) continue;
    const size_t begin = text.find(Begin(s.name));
    const size_t body = begin == std::string::npos ? begin : text.find('\n', begin);
    const size_t end = body == std::string::npos ? body : text.find(kEndMarker, body);
    if (end == std::string::npos) {
      missing->push_back(s.name);
      continue;
    }
    const std::string table = Table(s);
    if (text.compare(body + 1, end - body - 1, table) != 0) stale->push_back(s.name);
    text.replace(body + 1, end - body - 1, table);
  }
  return text;
}

void Docs(const std::string& root, bool update) {
  std::map<std::string, bool> docs;
  for (const OptionDocSection& s : Sections()) docs[s.doc] = true;
  std::vector<std::string> problems;
  for (const auto& [doc, unused] : docs) {
    const std::string path = root + "/" + doc;
    const std::string text = ReadWhole(path);
    std::vector<std::string> stale, missing;
    const std::string regenerated = Regenerate(doc, text, &stale, &missing);
    for (const std::string& name : missing)
      problems.push_back(doc + ": no markers " + Begin(name) + " ... " + kEndMarker);
    if (update && regenerated != text) {
      AtomicFileWriter writer(path);
      writer.stream() << regenerated;
      writer.Commit();
      std::printf("%s: %zu option tables rewritten\n", doc.c_str(), stale.size());
    } else if (!update) {
      for (const std::string& name : stale)
        problems.push_back(doc + ": table '" + name + "' differs from its declaration");
    }
  }
  if (!problems.empty()) {
    for (const std::string& p : problems) std::fprintf(stderr, "heli options: %s\n", p.c_str());
    if (!update)
      std::fprintf(stderr, "heli options: rewrite them with: heli options --docs %s --update\n", root.c_str());
    std::exit(1);
  }
  if (!update) std::printf("every option table of the docs matches its declaration\n");
}

void Run(const std::string& section, const std::string& docs_root, bool check, bool update) {
  if (!docs_root.empty()) {
    if (check == update) throw InputError("--docs: give --check or --update");
    Docs(docs_root, update);
    return;
  }
  if (section.empty()) {
    std::printf("Options sections (heli options SECTION prints one; docs in the file named):\n");
    for (const OptionDocSection& s : Sections()) {
      std::printf("  %-24s %-28s %s\n", s.name.c_str(), s.key_path.empty() ? "(top level)" : s.key_path.c_str(),
                  s.doc.c_str());
    }
    return;
  }
  std::vector<std::string> names;
  for (const OptionDocSection& s : Sections()) {
    if (s.name == section) {
      std::printf("%s (%s)\n\n%s", s.table->title().c_str(), s.doc.c_str(), Table(s).c_str());
      return;
    }
    names.push_back(s.name);
  }
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  throw InputError("options: no section '" + section + "' (sections: " + list + ")");
}

}  // namespace

void AddOptionsCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "options", "The keys of scenario, preset and gains files: unit, default, allowed values, meaning");
  auto section = std::make_shared<std::string>();
  auto docs = std::make_shared<std::string>();
  auto check = std::make_shared<bool>(false);
  auto update = std::make_shared<bool>(false);
  command->add_option("section", *section, "a section (no section: the list of sections)");
  command->add_option("--docs", *docs, "the source tree whose docs/*.md option tables to --check or --update");
  command->add_flag("--check", *check, "with --docs: exit 1 if a table differs from its declaration");
  command->add_flag("--update", *update, "with --docs: rewrite the tables from their declarations");
  command->callback([=] { Run(*section, *docs, *check, *update); });
}

}  // namespace cli
}  // namespace heli
