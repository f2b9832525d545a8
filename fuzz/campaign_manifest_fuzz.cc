// Fuzz target: a campaign's results directory as `heli campaign --resume` reads it
// (runtime/campaign/campaign_results.h): the input is the manifest campaign.json, then
// optionally a line "#@journal" and the journal runs.partial.csv.  The campaign is a fixed
// one of two samples of the shipped hover scenario (named relative to the campaign file, through
// a link, so that its fingerprint is the same on every machine and the seeds' manifests
// match it); a directory that loads is abandoned
// (CampaignResults::Abandon) so that the next input starts from the same state.
#include <filesystem>
#include <memory>
#include <system_error>

#include "fuzz/fuzz_input.h"
#include "runtime/campaign/campaign.h"
#include "runtime/campaign/campaign_results.h"
#include "runtime/campaign/campaign_spec.h"

namespace {

const heli::Campaign& FixedCampaign() {
  static const heli::Campaign* campaign = [] {
    std::error_code ignored;
    std::filesystem::create_directory_symlink(heli::fuzz::SourceFile("scenarios"),
                                              heli::fuzz::ScratchDirectory() + "/scenarios", ignored);
    const std::string path = heli::fuzz::WriteScratchFile(
        "fixed_campaign.yaml",
        "name: fuzz_resume\nscenarios: [scenarios/hover.yaml]\ncontrollers: [{name: pid}]\n"
        "samples: 2\nseed: 1\n"
        "dispersions:\n  - {key: plant_parameters.mass, distribution: uniform, min: 7, max: 8}\n");
    return new heli::Campaign(heli::LoadCampaignSpec(path));
  }();
  return *campaign;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const heli::Campaign& campaign = FixedCampaign();
  const heli::fuzz::SplitInput input = heli::fuzz::SplitAtLine(data, size, "#@journal");
  const std::string directory = heli::fuzz::ScratchDirectory() + "/results";
  std::error_code ignored;
  std::filesystem::remove_all(directory, ignored);
  std::filesystem::create_directory(directory, ignored);
  heli::fuzz::WriteScratchFile("results/campaign.json", input.head);
  if (!input.lines.empty()) {
    std::string journal;
    for (const std::string& line : input.lines) journal += line + "\n";
    heli::fuzz::WriteScratchFile("results/runs.partial.csv", journal);
  }
  heli::fuzz::ExpectInputErrorAtMost("CampaignResults --resume", [&] {
    heli::CampaignResults results(campaign, directory, true, heli::CampaignShard{});
    results.Remaining();
    results.Abandon();
  });
  return 0;
}
