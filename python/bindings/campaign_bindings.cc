// heli.Campaign: a campaign file checked against its scenarios (runtime/campaign/campaign.h)
// and flown on every core with the GIL released, as `heli campaign` flies it: the same runs,
// the same records, the same runs.csv and summary.json text (CampaignResults when a
// results directory is given, else in memory), returned as arrays.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "python/bindings/bindings.h"
#include "runtime/campaign/campaign.h"
#include "runtime/campaign/campaign_metrics.h"
#include "runtime/campaign/campaign_results.h"
#include "runtime/common/errors.h"
#include "runtime/common/parallel_for.h"
#include "runtime/io/input_file.h"

namespace heli {
namespace python {
namespace {

std::unique_ptr<Campaign> LoadCampaign(const std::string& path, const py::object& samples, const py::object& set) {
  const std::optional<std::int64_t> n =
      samples.is_none() ? std::nullopt : std::optional<std::int64_t>(samples.cast<std::int64_t>());
  const std::vector<std::string> overrides = Overrides(set);
  py::gil_scoped_release release;
  return std::make_unique<Campaign>(LoadCampaignSpec(path, n, overrides));
}

// Every run's record, ordered by run: flown on `jobs` threads (0: one per core), through the
// results directory `out` when one is given (`resume`: continuing the results there).
std::vector<RunRecord> FlyAll(const Campaign& campaign, int jobs, const std::string& out, bool resume) {
  std::vector<RunRecord> records;
  if (!out.empty()) {
    CampaignResults results(campaign, out, resume, CampaignShard{});
    try {
      FlyRuns(campaign, results.Remaining(), jobs, [&](const RunOutcome& outcome) { results.Add(outcome.record); });
    } catch (const InputError&) {
      results.Abandon();  // a run's scenario is invalid: resuming would fail the same way
      throw;
    }
    results.Commit();
    records = results.records();
  } else {
    std::vector<std::int64_t> runs(campaign.runs());
    for (std::int64_t i = 0; i < campaign.runs(); ++i) runs[i] = i;
    FlyRuns(campaign, runs, jobs, [&](const RunOutcome& outcome) { records.push_back(outcome.record); });
  }
  std::sort(records.begin(), records.end(), [](const RunRecord& a, const RunRecord& b) { return a.run < b.run; });
  return records;
}

// {"columns": [(name, array)], "runs_csv": text, "summary_json": text}: the runs table as
// columns (run, sample, scenario, controller, the dispersed values, every metric, diverged,
// divergence_time_s, failed, cause), and the two files as `heli campaign` writes them.
py::dict Fly(const Campaign& campaign, int jobs, const std::string& out, bool resume) {
  if (jobs < 0 || jobs > kMaxJobs)
    throw InputError("--jobs " + std::to_string(jobs) + ": expected 0 .. " + std::to_string(kMaxJobs));
  std::vector<RunRecord> records;
  std::string runs_csv, summary;
  {
    py::gil_scoped_release release;
    if (!out.empty()) ForgetInputFilesRead();  // the outputs are checked against this campaign's inputs
    records = FlyAll(campaign, jobs, out, resume);
    runs_csv = RunsCsvHeader(campaign);
    for (const RunRecord& r : records) runs_csv += RunsCsvRow(campaign, r);
    summary = CampaignSummaryJson(campaign, records);
  }
  const py::ssize_t n = static_cast<py::ssize_t>(records.size());
  py::list columns;
  auto add = [&](const std::string& name, const py::object& values) { columns.append(py::make_tuple(name, values)); };
  py::array_t<std::int64_t> run(n), sample(n);
  py::list scenario, controller, cause;
  py::array_t<bool> diverged(n), failed(n);
  py::array_t<double> divergence_time(n);
  const std::vector<ValueColumn>& value_columns = campaign.value_columns();
  const std::vector<std::string>& metric_names = CampaignMetricNames();
  std::vector<py::array_t<double>> values, metrics;
  for (std::size_t c = 0; c < value_columns.size(); ++c) values.emplace_back(n);
  for (std::size_t c = 0; c < metric_names.size(); ++c) metrics.emplace_back(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    const RunRecord& r = records[i];
    const Campaign::RunKey key = campaign.Key(r.run);
    run.mutable_at(i) = r.run;
    sample.mutable_at(i) = key.sample;
    scenario.append(campaign.scenario_name(key.scenario));
    controller.append(campaign.controller(key.controller).label);
    const std::vector<DispersedValue> dispersed = campaign.sampler().Values(key.sample);
    for (std::size_t c = 0; c < value_columns.size(); ++c) {
      const DispersedValue& v = dispersed[value_columns[c].dispersion];
      values[c].mutable_at(i) = v.components.empty() ? std::nan("") : v.components[value_columns[c].component];
    }
    for (std::size_t c = 0; c < metric_names.size(); ++c) metrics[c].mutable_at(i) = r.metrics[c];
    diverged.mutable_at(i) = r.diverged;
    divergence_time.mutable_at(i) = r.divergence_time_s;
    failed.mutable_at(i) = RunFailed(campaign, r);
    cause.append(r.cause);
  }
  add("run", run);
  add("sample", sample);
  add("scenario", scenario);
  add("controller", controller);
  for (std::size_t c = 0; c < value_columns.size(); ++c) add(value_columns[c].name, values[c]);
  for (std::size_t c = 0; c < metric_names.size(); ++c) add(metric_names[c], metrics[c]);
  add("diverged", diverged);
  add("divergence_time_s", divergence_time);
  add("failed", failed);
  add("cause", cause);
  py::dict result;
  result["columns"] = columns;
  result["runs_csv"] = runs_csv;
  result["summary_json"] = summary;
  return result;
}

}  // namespace

void AddCampaignBindings(py::module_& m) {
  py::class_<Campaign>(m, "_Campaign")
      .def(py::init(&LoadCampaign), py::arg("path"), py::arg("samples") = py::none(), py::arg("set") = py::none())
      .def_property_readonly("path", [](const Campaign& c) { return c.spec().path; })
      .def_property_readonly("name", [](const Campaign& c) { return c.spec().name; })
      .def_property_readonly("description", [](const Campaign& c) { return c.spec().description; })
      .def_property_readonly("runs", &Campaign::runs)
      .def_property_readonly("samples", [](const Campaign& c) { return c.sampler().total_samples(); })
      .def_property_readonly("scenarios",
                             [](const Campaign& c) {
                               std::vector<std::string> names;
                               for (int i = 0; i < c.scenarios(); ++i) names.push_back(c.scenario_name(i));
                               return names;
                             })
      .def_property_readonly("controllers",
                             [](const Campaign& c) {
                               std::vector<std::string> labels;
                               for (int i = 0; i < c.controllers(); ++i) labels.push_back(c.controller(i).label);
                               return labels;
                             })
      .def_property_readonly("value_columns",
                             [](const Campaign& c) {
                               std::vector<std::string> names;
                               for (const ValueColumn& v : c.value_columns()) names.push_back(v.name);
                               return names;
                             })
      .def_property_readonly("fingerprint",
                             [](const Campaign& c) {
                               char text[17];
                               std::snprintf(text, sizeof(text), "%016llx",
                                             static_cast<unsigned long long>(c.fingerprint()));
                               return std::string(text);
                             })
      .def("overrides", &Campaign::Overrides, py::arg("run"), "the overrides of run `run`, in the order applied")
      .def("describe", &Campaign::Describe, py::arg("run"))
      .def("_fly", &Fly, py::arg("jobs"), py::arg("out"), py::arg("resume"));
  m.attr("CAMPAIGN_METRICS") = CampaignMetricNames();
}

}  // namespace python
}  // namespace heli
