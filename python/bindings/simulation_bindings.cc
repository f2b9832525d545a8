// heli.Scenario and the flights of heli.fly, the derivative study, the controllers and the
// option tables: runtime/scenario and runtime/campaign/derivative_study.h.  A flight is
// SimulateScenario with a recorder that keeps the log's rows in memory (the columns and
// metadata of `heli sim --log`), and the summary of `heli sim --summary`.
#include <memory>
#include <string>
#include <vector>

#include "python/bindings/bindings.h"
#include "runtime/campaign/campaign_spec.h"
#include "runtime/campaign/derivative_study.h"
#include "runtime/common/errors.h"
#include "runtime/common/option_table.h"
#include "runtime/io/command_outputs.h"
#include "runtime/io/data_directory.h"
#include "runtime/io/input_file.h"
#include "runtime/io/json_text.h"
#include "runtime/scenario/controller_registry.h"
#include "runtime/scenario/scenario.h"
#include "runtime/scenario/scenario_options.h"
#include "runtime/scenario/simulation_summary.h"
#include "runtime/simulation/flight_log_writer.h"

namespace heli {
namespace python {
namespace {

// The rows of a flight, in memory.
class RowRecorder : public FlightRecorder {
 public:
  explicit RowRecorder(std::size_t columns) : columns_(columns) {}
  void Record(const std::vector<double>& row) override { rows_.insert(rows_.end(), row.begin(), row.end()); }
  const std::vector<double>& rows() const { return rows_; }

 private:
  std::size_t columns_;
  std::vector<double> rows_;
};

// The overrides of a scenario: `set`, after `parameters=` of `params` (a shipped set's
// name, a file, or a heli.ParameterSet read from one) as `heli sim --params` puts it.
std::vector<std::string> ScenarioOverrides(const py::object& set, const py::object& params) {
  const std::vector<std::string> overrides = Overrides(set);
  if (params.is_none()) return overrides;
  std::string name = py::str(params).cast<std::string>();
  if (py::isinstance<ParameterSet>(params)) {
    const ParameterSet& s = params.cast<const ParameterSet&>();
    for (const std::string& source : s.sources) {
      if (source == "set in Python") {
        throw InputError("params: parameter set " + s.name +
                         " was changed in Python and has no file; give the changed values as set={'plant_parameters."
                         "NAME': VALUE} or write a parameter file");
      }
    }
    name = s.path;
  }
  return WithParameterSet(name, overrides);
}

Scenario Load(const std::string& path, const py::object& set, const py::object& params) {
  const std::vector<std::string> overrides = ScenarioOverrides(set, params);
  py::gil_scoped_release release;
  return LoadScenario(path, overrides);
}

// Both recorders of a flight: the rows in memory and the CSV log file.
class TeeRecorder : public FlightRecorder {
 public:
  TeeRecorder(FlightRecorder* a, FlightRecorder* b) : a_(a), b_(b) {}
  void Record(const std::vector<double>& row) override {
    if (a_) a_->Record(row);
    if (b_) b_->Record(row);
  }

 private:
  FlightRecorder* a_;
  FlightRecorder* b_;
};

// (summary, (names, units, values) or None, metadata [(key, value)], controller name).
// `log_file` and `summary_file` ("" for none) are written as `heli sim --log --summary`
// writes them: checked before the flight, committed after it (also when it diverged).
py::tuple Fly(const Scenario& scenario, const std::string& controller_name, bool log, const std::string& log_file,
              const std::string& summary_file) {
  std::unique_ptr<Controller> controller;
  std::vector<LogChannel> columns;
  std::unique_ptr<RowRecorder> recorder;
  SimulationResult result;
  nlohmann::ordered_json summary;
  {
    py::gil_scoped_release release;
    CommandOutputs output_files({scenario.path});
    std::ostream* log_stream = output_files.File("--log", log_file);
    std::ostream* summary_stream = output_files.File("--summary", summary_file);
    controller = MakeScenarioController(scenario, controller_name);
    columns = FlightLogColumns(*controller, scenario.simulation);
    if (log) recorder = std::make_unique<RowRecorder>(columns.size());
    std::unique_ptr<CsvFlightRecorder> csv;
    if (log_stream) {
      csv = std::make_unique<CsvFlightRecorder>(log_stream, columns, FlightLogMetadata(scenario, *controller));
    }
    TeeRecorder both(recorder.get(), csv.get());
    result = SimulateScenario(scenario, *controller, recorder || csv ? &both : nullptr);
    summary = SimulationSummaryJson(scenario, controller->name(), result);
    if (summary_stream) *summary_stream << JsonText(summary, 2) << "\n";
    output_files.Commit();
  }
  py::object table = py::none();
  if (recorder) table = ColumnTable(columns, recorder->rows());
  return py::make_tuple(JsonToPython(summary), table, FlightLogMetadata(scenario, *controller), controller->name());
}

// The study's summary, and with `series` its time series: time, then per run flown with
// each source and per derivative the exact derivative and every estimate (the columns of
// `heli derivatives --series`), with the units of the controller's log.
py::tuple StudyDerivatives(const Scenario& scenario, const std::string& controller,
                           const std::vector<double>& frequency_scales, bool series) {
  DerivativeStudy study;
  nlohmann::ordered_json json;
  std::vector<LogChannel> columns;
  std::vector<double> rows;
  {
    py::gil_scoped_release release;
    study = heli::StudyDerivatives(scenario, controller, frequency_scales, series);
    json = DerivativeStudyJson(scenario, controller, study);
    if (series) {
      const std::vector<LogChannel> log = MakeScenarioController(scenario, controller)->LogColumns();
      auto unit = [&](const std::string& name) {
        for (const LogChannel& c : log) {
          if (c.name == name) return c.unit;
        }
        return std::string();
      };
      columns.push_back({"time", "s"});
      for (const DerivativeRun& run : study.runs) {
        const std::string prefix = std::string(DerivativeSourceToString(run.derivatives)) + "_run_";
        for (int d = 0; d < kNumVirtualControlDerivatives; ++d) {
          const std::string derivative = kVirtualControlDerivativeNames[d];
          const std::string u = unit(derivative + "_dot_exact");
          columns.push_back({prefix + derivative + "_exact", u});
          for (const DerivativeSource source : kDerivativeSourcesStudied) {
            columns.push_back({prefix + derivative + "_" + DerivativeSourceToString(source), u});
          }
        }
      }
      std::size_t n = study.runs[0].time.size();
      for (const DerivativeRun& run : study.runs) n = std::min(n, run.time.size());
      for (std::size_t k = 0; k < n; ++k) {
        rows.push_back(study.runs[0].time[k]);
        for (const DerivativeRun& run : study.runs) {
          for (int d = 0; d < kNumVirtualControlDerivatives; ++d) {
            rows.push_back(run.exact[d][k]);
            for (int e = 0; e < kNumDerivativeSources; ++e) rows.push_back(run.series[e][d][k]);
          }
        }
      }
    }
  }
  return py::make_tuple(JsonToPython(json), series ? py::object(ColumnTable(columns, rows)) : py::object(py::none()));
}

// Every documented options section (the scenario's, then the campaign's).
std::vector<OptionDocSection> Sections() {
  std::vector<OptionDocSection> all = OptionDocSections();
  for (const OptionDocSection& s : CampaignOptionDocSections()) all.push_back(s);
  return all;
}

py::object Options(const std::string& section) {
  if (section.empty()) {
    py::dict sections;
    for (const OptionDocSection& s : Sections()) {
      sections[py::str(s.name)] =
          py::dict(py::arg("title") = s.table->title(), py::arg("key_path") = s.key_path, py::arg("doc") = s.doc);
    }
    return std::move(sections);
  }
  std::vector<std::string> names;
  for (const OptionDocSection& s : Sections()) {
    names.push_back(s.name);
    if (s.name != section) continue;
    py::dict keys;
    for (const OptionRow& row : OptionRows(*s.table, s.key_path, s.flatten)) {
      const OptionField& f = *row.field;
      py::dict entry(py::arg("unit") = f.unit(), py::arg("default") = row.default_value,
                     py::arg("required") = f.required(), py::arg("allowed") = row.allowed, py::arg("text") = f.text());
      if (!row.alternative_key.empty()) {
        entry["alternative_key"] = row.alternative_key;
        entry["alternative_unit"] = f.alternative_unit();
      }
      keys[py::str(row.key)] = entry;
    }
    return std::move(keys);
  }
  throw InputError("options: no section '" + section + "' (known: " + [&] {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    return list;
  }() + ")");
}

py::list Controllers() {
  py::list list;
  for (const ControllerEntry& e : ControllerCatalog()) {
    list.append(py::dict(py::arg("name") = e.name, py::arg("description") = e.description,
                         py::arg("uses_derivative_source") = e.uses_derivative_source,
                         py::arg("tunable") = !e.tunable_gains.empty()));
  }
  return list;
}

}  // namespace

void AddSimulationBindings(py::module_& m) {
  py::class_<Scenario>(m, "Scenario",
                       "A scenario file (docs/scenarios.md) loaded and checked, with `--set`-style overrides "
                       "(set: ['KEY=VALUE', ...] or {'KEY': value}) and optionally the plant's parameter set "
                       "(params, as `heli sim --params`).")
      .def(py::init(&Load), py::arg("path"), py::arg("set") = py::none(), py::arg("params") = py::none())
      .def_readonly("path", &Scenario::path)
      .def_readonly("name", &Scenario::name)
      .def_readonly("description", &Scenario::description)
      .def_readonly("overrides", &Scenario::overrides)
      .def_readonly("controller", &Scenario::controller_name, "the scenario's controller")
      .def_readonly("parameters", &Scenario::parameters, "the plant's parameter set")
      .def_readonly("design_parameters", &Scenario::design_parameters, "what the controllers believe")
      .def_readonly("reference_type", &Scenario::reference_type)
      .def_property_readonly("derivatives",
                             [](const Scenario& s) { return std::string(DerivativeSourceToString(s.derivatives)); })
      .def_property_readonly("duration_s", [](const Scenario& s) { return s.simulation.duration_s; })
      .def_property_readonly("control_period_s", [](const Scenario& s) { return s.simulation.control_period_s; })
      .def_property_readonly(
          "metrics_window_s",
          [](const Scenario& s) { return py::make_tuple(s.simulation.metrics_start_s, s.simulation.metrics_end_s); })
      .def_property_readonly("initial_state",
                             [](const Scenario& s) { return Array(s.initial_state.data(), {kNumStates}); })
      .def("_fly", &Fly, py::arg("controller"), py::arg("log"), py::arg("log_file"), py::arg("summary_file"))
      .def("_derivative_study", &StudyDerivatives, py::arg("controller"), py::arg("frequency_scales"),
           py::arg("series"))
      .def("__repr__", [](const Scenario& s) {
        return "<heli.Scenario " + s.name + " (" + s.path + "), " + std::to_string(s.simulation.duration_s) +
               " s, controller " + s.controller_name + ">";
      });

  m.def("controllers", &Controllers, "the shipped controllers: name, description, and whether heli tune takes them");
  m.def("options", &Options, py::arg("section") = "",
        "the keys of an options section (heli options SECTION) as {key: {unit, default, required, allowed, text}}; "
        "without a section, the sections");
  m.def("data_path", &DataPath, py::arg("relative") = "",
        "a shipped file (scenarios/, params/, campaigns/, identification/mappings/): $HELI_DATA_DIR, else the "
        "source tree the module was built from, else the installed share/heli");
  m.def("_forget_files_read", &ForgetInputFilesRead);
}

}  // namespace python
}  // namespace heli
