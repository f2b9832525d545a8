// Campaign files: a Monte Carlo campaign or parameter sweep over scenarios and controllers
// (format: docs/campaigns.md).
//
//   name, description, scenarios (files, relative to the campaign), controllers, samples,
//   seed, sampling (random | latin_hypercube), set (fixed overrides), dispersions (a law
//   per scenario key, by its `--set` path), failure (metric limits).
//
// Loading is strict (unknown keys, wrong types, impossible laws: an InputError naming the
// file, the line and the key).  Whether the dispersed keys exist in the scenarios is
// checked when the campaign is prepared (runtime/campaign/campaign.h), by loading them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "runtime/campaign/campaign_sampling.h"
#include "runtime/common/option_table.h"
#include "runtime/scenario/scenario_options.h"

namespace YAML {
class Node;
}  // namespace YAML

namespace heli {

// Runs of one campaign, at most: the results are held in memory until written.
constexpr std::int64_t kMaxCampaignRuns = 10000000;

struct CampaignDispersion {
  std::string key;       // the scenario key, as for --set
  std::string location;  // "file:line:column" of the entry, for messages
  Distribution distribution;
};

// A controller of the campaign: registry name, the label its rows carry, and overrides
// applied to its runs only (after the campaign's `set`).
struct CampaignController {
  std::string name;
  std::string label;
  std::vector<std::string> overrides;
};

// A run fails when it diverges or when `metric` exceeds `limit`.
struct FailureCriterion {
  std::string metric;
  double limit = 0.0;
};

struct CampaignSpec {
  std::string path;
  std::string name;
  std::string description;
  std::vector<std::string> scenarios;  // paths, resolved against the campaign file
  std::vector<std::string> scenarios_as_written;
  std::vector<CampaignController> controllers;  // empty: the first scenario's controller
  std::int64_t samples = 0;                     // random draws per grid point
  std::uint64_t seed = 0;
  bool latin_hypercube = false;
  std::vector<std::string> overrides;  // "KEY=VALUE", before the dispersions
  std::vector<CampaignDispersion> dispersions;
  std::vector<FailureCriterion> failure;
};

// The keys of a campaign file (docs/campaigns.md), declared once: the top level, a
// controller entry, and each dispersion law's fields.
const OptionTable& CampaignOptionTable();
const OptionTable& CampaignControllerTable();
const OptionTable& DispersionTable(Distribution::Kind kind);

// Throws InputError (naming the dispersion's entry and the key) if a dispersion of `spec`
// can draw values outside the range the scenario key declares (runtime/common/option_table.h):
// an unbounded normal on plant_parameters.mass, say, whose draws below 0.1 kg would fail
// runs mid-campaign.  `root` is the scenario's document with the campaign's overrides; keys
// the scenario does not have are left to the scenario loader's check.
void CheckDispersionRanges(const CampaignSpec& spec, const std::string& scenario_path, const YAML::Node& root);

// The docs' tables of campaign files (docs/campaigns.md), as OptionDocSections.
std::vector<OptionDocSection> CampaignOptionDocSections();

// Loads and validates a campaign file (not yet against its scenarios).
CampaignSpec LoadCampaignSpec(const std::string& path);

// The campaign file as `heli campaign --samples N --set KEY=VALUE ...` runs it: `samples`
// (when given, 1 .. kMaxCampaignRuns) instead of the file's, `overrides` after the file's
// own `set`.  Throws InputError naming --samples.
CampaignSpec LoadCampaignSpec(const std::string& path, std::optional<std::int64_t> samples,
                              const std::vector<std::string>& overrides);

// Throws InputError naming `where` if the campaign has more runs than kMaxCampaignRuns
// (samples x grid points x scenarios x controllers) or more Latin hypercube strata than
// it may hold; after the command line changed `samples`.
void CheckCampaignSize(const CampaignSpec& spec, const std::string& where);

// The grid from, from + step, ... up to `to` (within 1e-9 steps); throws InputError
// naming `where` unless 0 < step, from <= to and the grid has at most 1e6 values.
Distribution MakeGrid(double from, double to, double step, const std::string& where);

// The value of one dispersion for one sample: its YAML text (for the override) and its
// components (a number; a choice's number or index; a direction's 3 components).
struct DispersedValue {
  std::string text;
  std::vector<double> components;
};

// Where sample values come from: the spec, the grid's shape, and the Latin hypercube
// strata (computed once).  Sample i is grid point i / samples, replicate i % samples;
// replicates draw the same random numbers at every grid point (common random numbers).
class CampaignSampler {
 public:
  explicit CampaignSampler(const CampaignSpec& spec);

  std::int64_t grid_points() const { return grid_points_; }
  std::int64_t total_samples() const { return grid_points_ * spec_.samples; }
  // The values of every dispersion for sample `sample`, in the spec's order.
  std::vector<DispersedValue> Values(std::int64_t sample) const;

 private:
  const CampaignSpec& spec_;
  std::int64_t grid_points_ = 1;
  std::vector<std::vector<std::uint32_t>> strata_;  // per dispersion and uniform, when Latin hypercube
};

// The overrides of one dispersed value ("KEY=TEXT").
inline std::string DispersionOverride(const CampaignDispersion& d, const DispersedValue& v) {
  return d.key + "=" + v.text;
}

}  // namespace heli
