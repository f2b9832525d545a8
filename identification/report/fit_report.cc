#include "identification/report/fit_report.h"

#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>

#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/io/atomic_file.h"
#include "runtime/io/csv_table.h"
#include "runtime/io/json_text.h"

namespace heli {
namespace ident {
namespace {

// JSON has no NaN: a quantity that could not be computed is null.
Json Number(double value) { return std::isfinite(value) ? Json(value) : Json(nullptr); }

// A table cell: "-" for a quantity that could not be computed.
std::string Format(double value, int precision = 4) {
  return std::isfinite(value) ? FormatNumber(value, precision) : "-";
}

Json OutputsJson(const std::vector<OutputFit>& outputs) {
  Json j = Json::object();
  for (const OutputFit& o : outputs) {
    j[o.name] = {{"unit", o.unit},
                 {"rms", Number(o.rms)},
                 {"vaf_percent", Number(o.vaf_percent)},
                 {"theil_u", Number(o.theil_u)},
                 {"noise_std", Number(o.noise_std)},
                 {"samples", o.samples},
                 {"whiteness", o.whiteness.lags == 0 ? Json(nullptr) :  // not tested (a validation)
                                   Json{{"white", o.whiteness.white},
                                        {"ljung_box_q", Number(o.whiteness.ljung_box_q)},
                                        {"p_value", Number(o.whiteness.p_value)},
                                        {"lags", o.whiteness.lags},
                                        {"lag1_autocorrelation", Number(o.whiteness.lag1_autocorrelation)}}}};
  }
  return j;
}

// The logs of a fit: path, where they sit in the combined time, samples.
Json LogPartsJson(const PreparedLog& log) {
  Json parts = Json::array();
  for (const LogPart& p : log.parts) {
    parts.push_back({{"path", p.path}, {"samples", p.samples}, {"time_offset_s", p.time_offset_s}});
  }
  return parts;
}

Json RunsJson(const UniformLog& log, const std::vector<std::pair<int, int>>& runs) {
  Json out = Json::array();
  for (const auto& [first, count] : runs) out.push_back({log.time(first), log.time(first + count - 1)});
  return out;
}

Json SolverJson(const SolverReport& solver) {
  return {{"fits", solver.fits},
          {"iterations", solver.iterations},
          {"iterations_per_fit", solver.iterations_per_fit},
          {"termination", ceres::TerminationTypeToString(solver.termination)},
          {"initial_cost", Number(solver.initial_cost)},
          {"final_cost", Number(solver.final_cost)},
          {"residuals", solver.num_residuals},
          {"unknowns", solver.num_unknowns},
          {"linear_solver", ceres::LinearSolverTypeToString(solver.linear_solver)}};
}

}  // namespace

void MakeDirectory(const std::string& directory) {
  std::string partial;
  std::istringstream parts(directory);
  std::string part;
  if (!directory.empty() && directory[0] == '/') partial = "/";
  while (std::getline(parts, part, '/')) {
    if (part.empty()) continue;
    partial += part + "/";
    if (mkdir(partial.c_str(), 0777) != 0 && errno != EEXIST) {
      throw InputError(directory + ": cannot create the report directory (" + std::strerror(errno) + ")");
    }
  }
  struct stat info;
  if (stat(directory.c_str(), &info) != 0 || !S_ISDIR(info.st_mode)) {
    throw InputError(directory + ": is not a directory");
  }
}

Json EstimateJson(const Estimate& e) {
  Json j;
  j["estimate"] = e.estimate;
  j["std"] = Number(e.std);
  j["cr_percent"] = Number(e.cr_percent);
  j["at_bound"] = e.at_bound;
  j["unit"] = e.unit;
  j["initial"] = e.initial;
  j["std_crb"] = Number(e.std_crb);
  j["std_corrected"] = Number(e.std_corrected);
  j["insensitivity_percent"] = Number(e.insensitivity_percent);
  j["lower"] = Number(e.lower);
  j["upper"] = Number(e.upper);
  j["prior"] = e.prior ? Json{{"mean", e.prior->first}, {"std", e.prior->second}} : Json(nullptr);
  return j;
}

Json UncertaintyJson(const UncertaintyResult& u) {
  Json combos = Json::array();
  for (const Combination& c : u.unidentifiable) {
    Json components = Json::object();
    for (const auto& [name, coefficient] : c.components) components[name] = coefficient;
    combos.push_back({{"relative_std", Number(c.relative_std)}, {"components", components}});
  }
  Json eigen = Json::array();
  for (const double v : u.information_eigenvalues) eigen.push_back(Number(v));
  return {{"available", u.available},
          {"method", CovarianceMethodToString(u.method)},
          {"corrected_for_coloured_residuals", u.corrected},
          {"pseudo_inverse", u.pseudo_inverse},
          {"residual_variance_factor", Number(u.residual_variance_factor)},
          {"condition_number", Number(u.condition_number)},
          {"information_eigenvalues", eigen},
          {"unidentifiable", combos}};
}

Json CompatibilityJson(const CompatibilityResult& check, const PreparedLog& log) {
  Json channels = Json::object();
  for (const ChannelCheck& ch : check.channels) {
    Json c;
    c["checked"] = ch.checked;
    c["unit"] = ch.unit;
    if (ch.checked) {
      c["scale"] = ch.scale;
      c["scale_std"] = Number(ch.scale_std);
      c["bias"] = ch.bias;
      c["bias_std"] = Number(ch.bias_std);
      c["time_shift_s"] = ch.time_shift_s;
      c["time_shift_s_std"] = Number(ch.time_shift_s_std);
      c["scale_std_fit"] = Number(ch.scale_std_fit);
      c["time_shift_s_std_fit"] = Number(ch.time_shift_s_std_fit);
      c["subwindow_scales"] = ch.subwindow_scales;
      c["subwindow_time_shifts_s"] = ch.subwindow_time_shifts_s;
      Json scale_stds = Json::array(), shift_stds = Json::array();
      for (const double v : ch.subwindow_scale_stds) scale_stds.push_back(Number(v));
      for (const double v : ch.subwindow_time_shift_stds_s) shift_stds.push_back(Number(v));
      c["subwindow_scale_stds"] = scale_stds;
      c["subwindow_time_shift_stds_s"] = shift_stds;
    } else {
      c["reason"] = ch.reason;
    }
    channels[ch.name] = c;
  }
  Json j;
  j["log"] = log.flight.path;
  j["mapping"] = log.mapping.path;
  j["samples"] = log.uniform.size;
  j["sample_interval_s"] = log.uniform.dt;
  j["consistent"] = check.consistent;
  j["channels"] = channels;
  std::vector<OutputFit> outputs = check.fit.outputs;
  if (check.velocity_fit)
    outputs.insert(outputs.end(), check.velocity_fit->outputs.begin(), check.velocity_fit->outputs.end());
  j["reconstruction"] = OutputsJson(outputs);
  j["segments"] = check.fit.segments.size();
  j["uncertainty"] = {
      {"attitude", UncertaintyJson(check.fit.uncertainty)},
      {"velocity", check.velocity_fit ? UncertaintyJson(check.velocity_fit->uncertainty) : Json(nullptr)}};
  j["warnings"] = check.warnings;
  std::vector<std::string> notes = check.notes;
  notes.insert(notes.end(), check.fit.warnings.begin(), check.fit.warnings.end());
  if (check.velocity_fit)
    notes.insert(notes.end(), check.velocity_fit->warnings.begin(), check.velocity_fit->warnings.end());
  j["notes"] = notes;
  return j;
}

Json ValidationResultJson(const OutputErrorResult& result, const PreparedLog& log) {
  Json j;
  std::vector<std::pair<int, int>> runs;
  for (const SegmentInfo& s : result.segments) runs.push_back({s.first, s.samples});
  j["time_ranges_s"] = RunsJson(log.uniform, runs);
  j["outputs"] = OutputsJson(result.outputs);
  j["theil_u_guideline"] = kTheilUGuideline;
  j["acceptable"] = PredictionAcceptable(result.outputs);
  j["segments"] = result.segments.size();
  j["solver"] = SolverJson(result.solver);
  j["warnings"] = result.warnings;
  return j;
}

Json ValidationJson(const ValidationReport& report) {
  Json j;
  j["model"] = report.result.model;
  j["log"] = report.log.flight.path;
  j["logs"] = LogPartsJson(report.log);
  j["mapping"] = report.log.mapping.path;
  j["parameters"] = report.parameters.path;
  Json delays = Json::object();
  for (const auto& [input, delay] : report.request.delays_s) delays[input] = delay;
  j["delays_s"] = delays;
  j["simulated_states"] = report.result.simulated_states;
  j["logged_states_used_as_inputs"] = report.result.logged_states;
  j["input_interpolation"] = report.request.fit.hold_inputs ? "zero_order_hold" : "cubic_hermite";
  j.update(ValidationResultJson(report.result, report.log));
  j["notes"] = report.notes;
  return j;
}

Json FitJson(const IdentifyReport& report) {
  const OutputErrorResult& fit = report.fit;
  const IdentifyRequest& request = report.request;
  Json j;
  j["model"] = fit.model;
  j["log"] = report.log.flight.path;
  j["logs"] = LogPartsJson(report.log);
  j["mapping"] = report.log.mapping.path;
  j["init"] = report.init.path;
  std::vector<std::string> outputs;
  for (const OutputFit& o : fit.outputs) outputs.push_back(o.name);
  Json windows = Json::array();
  for (const TimeWindow& w : request.log.windows) windows.push_back({w.begin_s, w.end_s});
  j["settings"] = {{"simulated_states", fit.simulated_states},
                   {"outputs", outputs},
                   {"logged_states_used_as_inputs", fit.logged_states},
                   {"constant_states", fit.constant_states},
                   {"sample_interval_s", report.log.uniform.dt},
                   {"windows_s", windows},
                   {"lowpass_hz", request.log.lowpass_hz > 0 ? Json(request.log.lowpass_hz) : Json(nullptr)},
                   {"segment_s", request.fit.segment_s},
                   {"segments", fit.segments.size()},
                   {"substeps", request.fit.substeps},
                   {"input_interpolation", request.fit.hold_inputs ? "zero_order_hold" : "cubic_hermite"},
                   {"derivatives", DerivativeMethodToString(request.fit.derivatives)},
                   {"loss", LossKindToString(request.fit.loss)},
                   {"loss_scale", request.fit.loss_scale},
                   {"continuity_weight", request.fit.continuity_weight},
                   {"segment_input_biases", request.fit.segment_bias_inputs}};
  Json parameters = Json::object(), delays = Json::object(), biases = Json::object();
  std::vector<std::string> names;
  for (const Estimate& e : fit.estimates) {
    Json& group = e.kind == EstimateKind::kParameter ? parameters : e.kind == EstimateKind::kDelay ? delays : biases;
    group[e.name] = EstimateJson(e);
    names.push_back(EstimateLabel(e));
  }
  j["parameters"] = parameters;
  j["delays"] = delays;
  j["output_biases"] = biases;
  Json matrix = Json::array();
  const Eigen::MatrixXd& c = fit.uncertainty.correlation;
  for (int r = 0; r < c.rows(); ++r) {
    Json row = Json::array();
    for (int k = 0; k < c.cols(); ++k) row.push_back(Number(c(r, k)));
    matrix.push_back(row);
  }
  j["correlation"] = {{"names", names}, {"matrix", matrix}};
  j["outputs"] = OutputsJson(fit.outputs);
  j["uncertainty"] = UncertaintyJson(fit.uncertainty);
  j["solver"] = SolverJson(fit.solver);
  j["compatibility"] = report.check ? CompatibilityJson(*report.check, report.log) : Json(nullptr);
  j["validation"] = report.validation ? ValidationResultJson(*report.validation, report.log) : Json(nullptr);
  std::vector<std::string> warnings;
  if (report.check) {
    for (const std::string& w : report.check->warnings) warnings.push_back("check-log: " + w);
  }
  warnings.insert(warnings.end(), fit.warnings.begin(), fit.warnings.end());
  j["warnings"] = warnings;
  std::vector<std::string> notes = report.notes;
  notes.insert(notes.end(), fit.notes.begin(), fit.notes.end());
  j["notes"] = notes;
  return j;
}

std::string ParameterFileYaml(const IdentifiedParameters& fit, const std::string& name) {
  const std::unique_ptr<IdentModel> model = MakeIdentModel(fit.model);
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Comment("Written by " + fit.tool + "; every identified value records its fit in `source`.");
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << name;
  out << YAML::Key << "model" << YAML::Value << fit.model;
  out << YAML::Key << "description" << YAML::Value
      << "Parameters identified from " + fit.data_path + " (model " + fit.model + "), starting from " + fit.init->path;
  out << YAML::Key << "parameters" << YAML::Value << YAML::BeginMap;
  for (int i = 0; i < model->num_parameters(); ++i) {
    const std::string pname = model->parameter(i).name;
    std::string source = fit.init->sources[i];
    for (const Estimate& e : *fit.estimates) {
      if (e.kind != EstimateKind::kParameter || e.name != pname) continue;
      std::ostringstream s;
      s.precision(4);
      s << "identified by " << fit.tool << " from " << fit.data_path << ": " << e.estimate << " +- "
        << (std::isfinite(e.std) ? Format(e.std) : std::string("n/a")) << " " << e.unit;
      if (std::isfinite(e.cr_percent)) s << " (CR " << Format(e.cr_percent, 3) << " %)";
      if (e.at_bound) s << " (at a bound)";
      s << "; start value " << e.initial << " from " << fit.init->path;
      source = s.str();
    }
    out << YAML::Key << pname << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "value" << YAML::Value << (*fit.parameters)[i];
    out << YAML::Key << "unit" << YAML::Value << YAML::DoubleQuoted << model->parameter(i).unit;
    out << YAML::Key << "source" << YAML::Value << YAML::DoubleQuoted << source;
    out << YAML::EndMap;
  }
  out << YAML::EndMap << YAML::EndMap;
  if (!out.good()) throw InputError("cannot write the parameter file: " + out.GetLastError());
  return std::string(out.c_str()) + "\n";
}

std::string ParameterFileYaml(const IdentifyReport& report, const std::string& name) {
  return ParameterFileYaml(IdentifiedParameters{"heli identify", report.fit.model, report.log.flight.path, &report.init,
                                                &report.fit.parameters, &report.fit.estimates},
                           name);
}

void WriteReport(const std::string& directory, const OutputErrorResult& fit, const Json& json,
                 const std::string& title) {
  MakeDirectory(directory);
  {
    AtomicFileWriter csv(directory + "/fit.csv");
    csv.stream().precision(12);
    csv.stream() << CsvHeaderField("time", "s") << "," << CsvHeaderField("segment", "1");
    for (const OutputFit& o : fit.outputs) {
      csv.stream() << "," << CsvHeaderField(o.name + "_measured", o.unit) << ","
                   << CsvHeaderField(o.name + "_simulated", o.unit) << ","
                   << CsvHeaderField(o.name + "_residual", o.unit);
    }
    csv.stream() << "\n";
    for (size_t k = 0; k < fit.trace.time.size(); ++k) {
      csv.stream() << fit.trace.time[k] << "," << fit.trace.segment[k];
      for (size_t o = 0; o < fit.outputs.size(); ++o) {
        const double y = fit.trace.measured[o][k], yhat = fit.trace.simulated[o][k];
        csv.stream() << "," << y << "," << yhat << "," << y - yhat;
      }
      csv.stream() << "\n";
    }
    csv.Commit();
  }
  WriteFileAtomically(directory + "/fit.json", JsonText(json, 2) + "\n");

  std::ostringstream md;
  md << "# " << title << "\n\n";
  md << "Model `" << fit.model << "`; simulated states: ";
  for (size_t i = 0; i < fit.simulated_states.size(); ++i)
    md << (i ? ", " : "") << "`" << fit.simulated_states[i] << "`";
  md << "; " << fit.segments.size() << " segments; " << fit.solver.fits << " fit(s), " << fit.solver.iterations
     << " iterations, termination " << ceres::TerminationTypeToString(fit.solver.termination) << ".\n\n";
  md << "| unknown | estimate | std | CR % | insensitivity % | at bound | unit | initial |\n";
  md << "|---|---|---|---|---|---|---|---|\n";
  for (const Estimate& e : fit.estimates) {
    md << "| " << EstimateLabel(e) << " | " << Format(e.estimate, 6) << " | " << Format(e.std, 3) << " | "
       << Format(e.cr_percent, 3) << " | " << Format(e.insensitivity_percent, 3) << " | " << (e.at_bound ? "yes" : "no")
       << " | " << e.unit << " | " << Format(e.initial, 6) << " |\n";
  }
  md << "\nStandard deviations are "
     << (fit.uncertainty.corrected ? "corrected for coloured residuals" : "Cramer-Rao bounds")
     << (fit.uncertainty.available ? "" : " (not available: see warnings)") << ".\n\n";
  md << "| output | RMS | VAF % | Theil U | noise std | white | Ljung-Box p | lag-1 autocorrelation "
        "|\n|---|---|---|---|---|---|---|---|\n";
  for (const OutputFit& o : fit.outputs) {
    md << "| " << o.name << " | " << Format(o.rms, 4) << " " << o.unit << " | " << Format(o.vaf_percent, 4) << " | "
       << Format(o.theil_u, 3) << " | " << Format(o.noise_std, 3) << " | " << (o.whiteness.white ? "yes" : "no")
       << " | " << Format(o.whiteness.p_value, 3) << " | " << Format(o.whiteness.lag1_autocorrelation, 3) << " |\n";
  }
  md << "\nPlots: `outputs.png` (measured and simulated, segment starts marked), `residuals.png` "
        "(residuals and their autocorrelation), `correlation.png` (parameter correlations).  Data: "
        "`fit.csv`, `fit.json`.\n";
  if (json.contains("warnings") && !json["warnings"].empty()) {
    md << "\n## Warnings\n\n";
    for (const auto& w : json["warnings"]) md << "* " << w.get<std::string>() << "\n";
  }
  WriteFileAtomically(directory + "/summary.md", md.str());
}

std::string ParameterSetNameOf(const std::string& path) {
  std::string name = path.substr(path.find_last_of('/') + 1);
  if (name.size() > 5 && name.substr(name.size() - 5) == ".yaml") name.resize(name.size() - 5);
  return name;
}

}  // namespace ident
}  // namespace heli
