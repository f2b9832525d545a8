// A campaign ready to fly: its specification checked against its scenarios, its runs
// enumerated, and the flying of runs on threads (docs/campaigns.md).
//
// Run r is (sample, scenario, controller) with r = (sample * scenarios + scenario) *
// controllers + controller; every controller and scenario flies the same samples.  A run
// is loaded from the scenario file with the campaign's overrides, then the controller's,
// then the sample's dispersed values ("KEY=VALUE", as `heli sim --set`), through a cache
// of the parsed files (runtime/io/yaml_input.h): the files are parsed once per campaign.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "runtime/campaign/campaign_spec.h"
#include "runtime/scenario/scenario.h"
#include "runtime/simulation/simulator.h"

namespace heli {

class YamlFileCache;  // runtime/io/yaml_input.h, private to the libraries

// One column of dispersed values in the runs table: dispersion `dispersion`'s component
// `component` (directions have 3).  `influence`: ranked by influence (seeds are not).
struct ValueColumn {
  std::string name;
  int dispersion = 0;
  int component = 0;
  bool influence = true;
};

// The outcome of one run.  A run that diverged, or whose simulation failed numerically, is
// a result like any other (diverged, with the cause).
struct RunRecord {
  std::int64_t run = -1;
  std::vector<double> metrics;  // CampaignMetricNames() order; NaN: not applicable
  bool diverged = false;
  double divergence_time_s = 0.0;  // NaN when not diverged or failed numerically
  std::string cause;               // divergence cause or "numerical failure: ..."
};

class Campaign {
 public:
  // Checks the specification against its scenarios by loading each with sample 0, and
  // with every dispersion at its extremes (each choice and grid value, up to 50); builds
  // every controller.  Throws InputError naming the campaign file's entry, the scenario
  // file and the key.
  explicit Campaign(CampaignSpec spec);
  ~Campaign();
  Campaign(const Campaign&) = delete;  // the sampler refers to the spec it holds
  Campaign& operator=(const Campaign&) = delete;

  struct RunKey {
    std::int64_t sample = 0;
    int scenario = 0;
    int controller = 0;
  };

  const CampaignSpec& spec() const { return spec_; }
  const CampaignSampler& sampler() const { return *sampler_; }
  std::int64_t runs() const { return sampler_->total_samples() * scenarios() * controllers(); }
  int scenarios() const { return static_cast<int>(scenario_names_.size()); }
  int controllers() const { return static_cast<int>(spec_.controllers.size()); }
  RunKey Key(std::int64_t run) const;
  const std::string& scenario_name(int i) const { return scenario_names_[i]; }
  const CampaignController& controller(int i) const { return spec_.controllers[i]; }
  const std::vector<ValueColumn>& value_columns() const { return value_columns_; }

  // The overrides of run `run`, in the order applied.
  std::vector<std::string> Overrides(std::int64_t run) const;
  // The scenario of run `run`; an InputError names the run, its values and the key.
  Scenario LoadRunScenario(std::int64_t run) const;
  // "run 12 (sample 4: KEY=VALUE, ...; scenario NAME, controller LABEL)".
  std::string Describe(std::int64_t run) const;

  // A hash of everything the results depend on: the specification (with the command
  // line's samples and overrides) and the text of every file the scenarios read.
  std::uint64_t fingerprint() const { return fingerprint_; }
  // The canonical specification (JSON text) that the fingerprint covers, and the files.
  const std::string& canonical_spec() const { return canonical_spec_; }
  std::vector<std::pair<std::string, std::uint64_t>> files() const;

  // The cache of parsed files every load goes through (a YamlFileCache::Scope per thread).
  YamlFileCache* cache() const { return cache_.get(); }

 private:
  void CheckAgainstScenarios();

  CampaignSpec spec_;
  std::unique_ptr<CampaignSampler> sampler_;
  std::unique_ptr<YamlFileCache> cache_;
  std::vector<std::string> scenario_names_;
  std::vector<ValueColumn> value_columns_;
  std::string canonical_spec_;
  std::uint64_t fingerprint_ = 0;
};

// One flown run as the threads hand it over: the record, and the run's scenario and
// simulation result (both null when the run failed numerically).
struct RunOutcome {
  RunRecord record;
  const Scenario* scenario = nullptr;
  const SimulationResult* result = nullptr;
};

// Flies run `run` (numerical failures become a diverged record; InputError propagates).
RunRecord FlyRun(const Campaign& campaign, std::int64_t run,
                 const std::function<void(const RunOutcome&)>& observe = nullptr);

// Flies `runs` on JobThreads(jobs, runs) threads (runtime/common/parallel_for.h; 0: one per
// core), handing the indices out in order as threads free up; `on_done` is called for
// each run, under one lock, in the order they end.  The first exception (a run's
// InputError, or one from `on_done`) stops the handing out and is rethrown when the
// threads have finished their runs.
void FlyRuns(const Campaign& campaign, const std::vector<std::int64_t>& runs, int jobs,
             const std::function<void(const RunOutcome&)>& on_done);

}  // namespace heli
