// heli campaign CAMPAIGN.yaml [--samples N] [--jobs N] [--out DIR] [--resume] [--set KEY=VALUE ...]
//                [--shard K/N] [--no-figures]
// heli campaign-merge CAMPAIGN.yaml SHARD_DIR ... --out DIR [--samples N] [--set ...] [--no-figures]
// Flies a Monte Carlo campaign or parameter sweep (docs/campaigns.md) on every core, or
// over the processes of an MPI job when started by mpirun or srun, into DIR: runs.csv,
// summary.json and figures; prints the failure fractions and percentiles per scenario and
// controller.  A progress line on a terminal; quiet otherwise.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/heli/commands.h"
#include "apps/heli/plots.h"
#include "runtime/campaign/campaign.h"
#include "runtime/campaign/campaign_mpi.h"
#include "runtime/campaign/campaign_results.h"
#include "runtime/common/errors.h"
#include "runtime/common/parallel_for.h"
#include "runtime/io/json_input.h"

namespace heli {
namespace cli {
namespace {

struct CampaignArgs {
  std::string campaign;
  long long samples = 0;  // 0: the file's
  bool samples_given = false;
  int jobs = 0;
  std::string out;
  bool resume = false;
  std::vector<std::string> overrides;
  std::string shard;
  bool figures = true;
  std::vector<std::string> shard_directories;  // campaign-merge
};

// Runs done, failures so far, rate and time left, redrawn in place on a terminal (at most
// four times a second); nothing when stderr is not a terminal (a log, a batch job).
class ProgressLine {
 public:
  explicit ProgressLine(std::int64_t total)
      : total_(total), on_terminal_(isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()) {}

  void Add(bool failed) {
    ++done_;
    failed_ += failed;
    if (!on_terminal_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done_ < total_ && now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0.0 ? static_cast<double>(done_) / elapsed : 0.0;
    const double left = rate > 0.0 ? static_cast<double>(total_ - done_) / rate : 0.0;
    std::fprintf(stderr, "\r  %lld/%lld runs, %lld failed, %.2f runs/s, %s left   ", static_cast<long long>(done_),
                 static_cast<long long>(total_), static_cast<long long>(failed_), rate, Duration(left).c_str());
    if (done_ == total_) std::fprintf(stderr, "\n");
  }

 private:
  static std::string Duration(double s) {
    char text[32];
    if (s >= 3600.0) {
      std::snprintf(text, sizeof(text), "%d h %02d min", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
    } else if (s >= 60.0) {
      std::snprintf(text, sizeof(text), "%d min %02d s", static_cast<int>(s / 60), static_cast<int>(s) % 60);
    } else {
      std::snprintf(text, sizeof(text), "%d s", static_cast<int>(std::ceil(s)));
    }
    return text;
  }

  std::int64_t total_, done_ = 0, failed_ = 0;
  bool on_terminal_;
  std::chrono::steady_clock::time_point start_, last_;
};

// The campaign file with the command line's samples and overrides.
CampaignSpec LoadSpec(const CampaignArgs& args) {
  return LoadCampaignSpec(args.campaign, args.samples_given ? std::optional<std::int64_t>(args.samples) : std::nullopt,
                          args.overrides);
}

std::string OutputDirectory(const CampaignArgs& args, const CampaignSpec& spec) {
  return args.out.empty() ? "out/" + spec.name : args.out;
}

std::string Percent(const nlohmann::ordered_json& proportion) {
  char text[64];
  std::snprintf(text, sizeof(text), "%5.1f [%4.1f, %5.1f]", 100.0 * proportion["fraction"].get<double>(),
                100.0 * proportion["ci95"][0].get<double>(), 100.0 * proportion["ci95"][1].get<double>());
  return text;
}

// The table of summary.json: failure and divergence with their intervals, percentiles of
// the position and yaw errors, per scenario and controller.
void PrintSummaryTable(const std::string& summary_path) {
  const nlohmann::ordered_json summary = LoadJsonFile(summary_path, "campaign summary");
  std::printf("%-24s %-26s %5s  %-22s %-22s %-24s %-24s\n", "scenario", "controller", "runs", "failed % [95 % CI]",
              "diverged % [95 % CI]", "max pos err m p50/p95", "max yaw err rad p50/p95");
  for (const auto& g : summary["groups"]) {
    auto percentiles = [&](const char* metric) {
      if (!g["metrics"].contains(metric)) return std::string("-");
      const auto& m = g["metrics"][metric];
      char text[48];
      std::snprintf(text, sizeof(text), "%.3g / %.3g", m["p50"].get<double>(), m["p95"].get<double>());
      return std::string(text);
    };
    std::printf("%-24s %-26s %5lld  %-22s %-22s %-24s %-24s\n", g["scenario"].get<std::string>().c_str(),
                g["controller"].get<std::string>().c_str(), g["runs"].get<long long>(), Percent(g["failed"]).c_str(),
                Percent(g["diverged"]).c_str(), percentiles("max_position_error_m").c_str(),
                percentiles("max_yaw_error_rad").c_str());
  }
}

void Finish(const CampaignArgs& args, const std::string& directory, bool whole) {
  if (!whole) {
    std::printf("shard %s complete in %s/runs.csv; merge the shards with heli campaign-merge\n", args.shard.c_str(),
                directory.c_str());
    return;
  }
  std::printf("results: %s/runs.csv, %s/summary.json\n", directory.c_str(), directory.c_str());
  PrintSummaryTable(directory + "/summary.json");
  if (args.figures) DrawCampaignPlots(directory);
}

void Announce(const Campaign& campaign, const CampaignResults& results, std::int64_t to_fly, const std::string& how) {
  std::printf(
      "campaign %s: %lld runs (%lld samples x %d scenarios x %d controllers); %lld done before, %lld to fly %s\n",
      campaign.spec().name.c_str(), static_cast<long long>(campaign.runs()),
      static_cast<long long>(campaign.sampler().total_samples()), campaign.scenarios(), campaign.controllers(),
      static_cast<long long>(results.done()), static_cast<long long>(to_fly), how.c_str());
  std::fflush(stdout);
}

void RunOnThreads(const CampaignArgs& args) {
  const Campaign campaign(LoadSpec(args));
  const CampaignShard shard = args.shard.empty() ? CampaignShard{} : ParseCampaignShard(args.shard, "--shard");
  const std::string directory = OutputDirectory(args, campaign.spec());
  CampaignResults results(campaign, directory, args.resume, shard);
  const std::vector<std::int64_t> runs = results.Remaining();
  Announce(campaign, results, static_cast<std::int64_t>(runs.size()),
           "on " + std::to_string(JobThreads(args.jobs, static_cast<int>(runs.size()))) + " threads");
  ProgressLine progress(static_cast<std::int64_t>(runs.size()));
  try {
    FlyRuns(campaign, runs, args.jobs, [&](const RunOutcome& outcome) {
      results.Add(outcome.record);
      progress.Add(RunFailed(campaign, outcome.record));
    });
  } catch (const InputError&) {
    results.Abandon();  // a run's scenario is invalid: --resume would fail the same way
    throw;
  }
  results.Commit();
  Finish(args, directory, shard.whole());
}

#ifdef HELI_HAVE_MPI
// Every process loads and checks the campaign; rank 0 alone opens the results directory,
// flies with the others and writes.  A failure on any process stops them all.
void RunUnderMpi(const CampaignArgs& args) {
  const MpiSession session;
  std::unique_ptr<Campaign> campaign;
  std::unique_ptr<CampaignResults> results;
  std::string error;
  int code = 0;
  const CampaignShard shard = args.shard.empty() ? CampaignShard{} : ParseCampaignShard(args.shard, "--shard");
  try {
    campaign = std::make_unique<Campaign>(LoadSpec(args));
    if (session.rank() == 0) {
      results =
          std::make_unique<CampaignResults>(*campaign, OutputDirectory(args, campaign->spec()), args.resume, shard);
    }
  } catch (const InputError& e) {
    error = e.what(), code = 2;
  } catch (const std::exception& e) {
    error = e.what(), code = 4;
  }
  if (session.WorstCode(code) != 0) {
    if (code == 2) throw InputError(error);
    if (code != 0) throw std::runtime_error(error);
    throw InputError("rank " + std::to_string(session.rank()) + ": stopped: another process of the MPI job failed");
  }
  const bool same = session.Broadcast(campaign->fingerprint()) == campaign->fingerprint();
  if (session.WorstCode(same ? 0 : 2) != 0) {
    throw InputError("rank " + std::to_string(session.rank()) +
                     ": the processes read different campaign or scenario files (fingerprints differ)");
  }
  std::vector<std::int64_t> runs;
  std::unique_ptr<ProgressLine> progress;
  const int jobs = args.jobs > 0 ? args.jobs : 1;  // one process per core is MPI's way
  if (session.rank() == 0) {
    runs = results->Remaining();
    Announce(
        *campaign, *results, static_cast<std::int64_t>(runs.size()),
        "on " + std::to_string(session.size()) + " MPI processes (rank 0 with " + std::to_string(jobs) + " threads)");
    progress = std::make_unique<ProgressLine>(static_cast<std::int64_t>(runs.size()));
  }
  try {
    FlyRunsMpi(session, *campaign, runs, jobs, [&](const RunRecord& record) {
      results->Add(record);
      progress->Add(RunFailed(*campaign, record));
    });
  } catch (const InputError&) {
    if (results) results->Abandon();
    throw;
  }
  if (session.rank() != 0) return;
  results->Commit();
  Finish(args, OutputDirectory(args, campaign->spec()), shard.whole());
}
#endif

void RunCampaign(const CampaignArgs& args) {
  const int launched = MpiLaunchSize();
#ifdef HELI_HAVE_MPI
  if (launched > 0) return RunUnderMpi(args);
#else
  if (launched > 1) {
    throw InputError("started as " + std::to_string(launched) +
                     " MPI processes, but this heli was built without MPI (install libopenmpi-dev and rebuild): "
                     "each process would fly the whole campaign into the same directory");
  }
#endif
  RunOnThreads(args);
}

void MergeCampaign(const CampaignArgs& args) {
  const Campaign campaign(LoadSpec(args));
  const std::string directory = OutputDirectory(args, campaign.spec());
  MergeCampaignResults(campaign, args.shard_directories, directory);
  Finish(args, directory, true);
}

void AddCommonOptions(CLI::App* command, const std::shared_ptr<CampaignArgs>& args) {
  command->add_option("campaign", args->campaign, "campaign file (YAML, docs/campaigns.md)")->required();
  command->add_option_function<long long>(
      "--samples",
      [args](long long n) {
        args->samples = n;
        args->samples_given = true;
      },
      "samples (random draws per grid point), instead of the file's");
  command->add_option("--set", args->overrides, "override a field of every scenario: KEY=VALUE, repeatable");
  command->add_option("--out", args->out, "results directory (default: out/<campaign name>)");
  command->add_flag("!--no-figures", args->figures, "do not draw the figures (scripts/plot_campaign.py)");
}

}  // namespace

void AddCampaignCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "campaign", "Fly a Monte Carlo campaign or parameter sweep on every core (or under mpirun / srun)");
  auto args = std::make_shared<CampaignArgs>();
  AddCommonOptions(command, args);
  command->add_option("--jobs", args->jobs, "threads (default: every core; under MPI: 1 per process)")
      ->check(CLI::Range(0, kMaxJobs));
  command->add_flag("--resume", args->resume, "continue the results in --out (after an interruption)");
  command->add_option("--shard", args->shard, "fly part K of N (samples with index % N == K), e.g. of a job array");
  command->callback([args] { RunCampaign(*args); });

  auto* merge = app.add_subcommand("campaign-merge", "Merge the results of a campaign's shards (job array tasks)");
  auto merge_args = std::make_shared<CampaignArgs>();
  AddCommonOptions(merge, merge_args);
  merge->add_option("shards", merge_args->shard_directories, "the shards' results directories")->required();
  merge->callback([merge_args] { MergeCampaign(*merge_args); });
}

}  // namespace cli
}  // namespace heli
