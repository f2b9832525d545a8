// Fuzz target: campaign files (runtime/campaign/campaign_spec.h, campaign.h): the input is
// the campaign's YAML, then optionally a line "#@set" and one KEY=VALUE override a line (as
// `heli campaign --set`).  The file sits in campaigns/ of the scratch directory beside links
// to the shipped scenarios/ and params/, so that the shipped campaign (a seed) finds its
// scenarios; the Campaign is built: it loads each scenario at the dispersions' extremes.
#include <filesystem>
#include <system_error>

#include "fuzz/fuzz_input.h"
#include "runtime/campaign/campaign.h"
#include "runtime/campaign/campaign_spec.h"

namespace {

void LinkShippedFiles() {
  static const bool linked = [] {
    std::error_code ignored;
    const std::string scratch = heli::fuzz::ScratchDirectory();
    std::filesystem::create_directory(scratch + "/campaigns", ignored);
    for (const char* dir : {"scenarios", "params"}) {
      std::filesystem::create_directory_symlink(heli::fuzz::SourceFile(dir), scratch + "/" + dir, ignored);
    }
    return true;
  }();
  (void)linked;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  LinkShippedFiles();
  const heli::fuzz::SplitInput input = heli::fuzz::SplitAtLine(data, size, "#@set");
  const std::string path = heli::fuzz::WriteScratchFile("campaigns/campaign.yaml", input.head);
  heli::fuzz::ExpectInputErrorAtMost("Campaign", [&] {
    heli::CampaignSpec spec = heli::LoadCampaignSpec(path);
    spec.overrides.insert(spec.overrides.end(), input.lines.begin(), input.lines.end());
    const heli::Campaign campaign(std::move(spec));
  });
  return 0;
}
