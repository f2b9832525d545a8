// The results directory of a campaign (format: docs/campaigns.md):
//
//   campaign.json     manifest: the campaign's name, fingerprint, canonical specification,
//                     the files it read, the shard; written before any run
//   runs.partial.csv  journal: one row per run as runs end (any order), flushed per row;
//                     what --resume continues from; removed when the campaign is complete
//   runs.csv          every run, ordered by run index: what was dispersed, every metric,
//                     diverged, divergence time, failed, cause
//   summary.json      per scenario and controller: failure and divergence fractions with
//                     Clopper-Pearson 95 % intervals, metric percentiles, input influence
//
// Every byte of runs.csv and summary.json depends only on the campaign (no times, no
// paths of this machine, no thread or process counts), so that results computed on one
// core, on many, under MPI or merged from the shards of a job array are identical.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "runtime/campaign/campaign.h"

namespace heli {

// Part `index` of `count` of a campaign: the samples with sample % count == index.
struct CampaignShard {
  int index = 0;
  int count = 1;
  bool Holds(std::int64_t sample) const { return sample % count == index; }
  bool whole() const { return count == 1; }
};

// Parses "K/N" (0 <= K < N <= 100000); throws InputError naming `option`.
CampaignShard ParseCampaignShard(const std::string& text, const std::string& option);

// The runs table's header line and one run's row (each ending in '\n').
std::string RunsCsvHeader(const Campaign& campaign);
std::string RunsCsvRow(const Campaign& campaign, const RunRecord& record);
// Reads a row back; throws InputError naming `where` unless the row is exactly what
// RunsCsvRow writes for a run of this campaign.
RunRecord ParseRunsCsvRow(const Campaign& campaign, const std::string& row, const std::string& where);

// Whether run `record` fails: it diverged, or a metric exceeds its limit.
bool RunFailed(const Campaign& campaign, const RunRecord& record);

// summary.json of every run (`records` ordered by run index).
std::string CampaignSummaryJson(const Campaign& campaign, const std::vector<RunRecord>& records);

// A campaign's results directory, opened for flying the runs of one shard.
class CampaignResults {
 public:
  // Creates `directory` (and its manifest), or with `resume` continues the results found
  // there.  Throws InputError, writing nothing, when the directory holds another
  // campaign's (or shard's) results, or this campaign's without `resume`.
  CampaignResults(const Campaign& campaign, const std::string& directory, bool resume, CampaignShard shard);

  // The runs of the shard not yet flown, ascending.
  std::vector<std::int64_t> Remaining() const;
  std::int64_t done() const { return static_cast<std::int64_t>(records_.size()); }
  const std::vector<RunRecord>& records() const { return records_; }

  // Appends a run to the journal (flushed).
  void Add(const RunRecord& record);
  // Writes runs.csv, and summary.json for a whole campaign, then removes the journal.
  void Commit();
  // After an input error in a run (a dispersion drawing an impossible value: flying again
  // would fail the same way): leaves the directory as it was found, without the manifest
  // and journal of a fresh start, or with the journal of a resumed one as it was read.
  void Abandon();

 private:
  void ReadJournal(const std::string& path);

  const Campaign& campaign_;
  std::string directory_;
  CampaignShard shard_;
  std::vector<RunRecord> records_;
  std::vector<char> have_;  // per run of the campaign
  std::ofstream journal_;
  bool resumed_ = false;            // the directory held this campaign's results
  bool created_directory_ = false;  // the constructor created the directory
  std::size_t journal_start_bytes_ = 0;
};

// Merges the results of a campaign's shards (each a directory holding one complete
// shard) into `directory`, which then holds exactly what one process would have written.
// Throws InputError if a shard is missing, repeated, incomplete or of another campaign.
void MergeCampaignResults(const Campaign& campaign, const std::vector<std::string>& shard_directories,
                          const std::string& directory);

}  // namespace heli
