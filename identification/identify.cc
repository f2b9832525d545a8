#include "identification/identify.h"

#include "runtime/errors.h"
#include "runtime/parameter_set.h"
#include "runtime/text.h"

namespace heli {
namespace ident {

std::vector<std::string> SimulationPreset(const IdentModel& model, const std::string& name) {
  const std::string m = model.name();
  std::vector<std::string> states;
  if (name == "full") {
    for (int i = 0; i < model.num_states(); ++i) states.push_back(model.state(i).name);
  } else if (name == "rates_flapping" && (m == "helicopter" || m == "mettler_r50")) {
    states = {"roll_rate", "pitch_rate", "flap_lon", "flap_lat", "flybar_lon", "flybar_lat"};
  } else if (name == "roll" && m == "helicopter") {
    states = {"roll_rate", "flap_lat", "flybar_lat"};
  } else if (name == "pitch" && m == "helicopter") {
    states = {"pitch_rate", "flap_lon", "flybar_lon"};
  } else if (name == "yaw" && m == "helicopter") {
    states = {"yaw_rate", "yaw_gyro_integral"};
  } else if (name == "yaw" && m == "mettler_r50") {
    states = {"yaw_rate", "yaw_rate_feedback"};
  } else if (name == "heave" && m == "helicopter") {
    // The thrust tilts with the flapping, so the flapping states (observable through the
    // rates) come along.
    states = {"v_down", "roll_rate", "pitch_rate", "flap_lon", "flap_lat", "flybar_lon", "flybar_lat"};
  } else if (name == "heave" && m == "mettler_r50") {
    states = {"w_body"};
  } else if (name == "attitude" && m == "kinematics") {
    states = {"roll", "pitch", "yaw"};
  }
  return states;
}

PreparedLog PrepareLog(const LogRequest& request) {
  PreparedLog out;
  out.mapping = LoadLogMapping(request.mapping_path);
  out.flight = LoadFlightLog(request.log_path, out.mapping);
  ResampleOptions resample;
  resample.sample_rate_hz = request.sample_rate_hz > 0.0 ? request.sample_rate_hz : out.mapping.sample_rate_hz;
  out.uniform = Resample(out.flight, resample);
  int invalid = 0;
  for (const char v : out.uniform.valid) invalid += !v;
  if (invalid > 0) {
    out.notes.push_back(std::to_string(invalid) +
                        " resampled points fall into gaps of the time stamps and are "
                        "not used");
  }
  out.runs = SelectRuns(out.uniform, request.windows);
  if (out.runs.empty()) {
    throw InputError(request.log_path + ": no valid samples in the selected time windows (the log spans " +
                     FormatNumber(out.uniform.time(0)) + " to " + FormatNumber(out.uniform.time(out.uniform.size - 1)) +
                     " s)");
  }
  if (request.lowpass_hz > 0.0) {
    for (std::vector<double>& values : out.uniform.values) {
      ZeroPhaseLowPass(out.uniform.dt, request.lowpass_hz, &values, out.runs);
    }
    out.notes.push_back("every signal low-pass filtered at " + FormatNumber(request.lowpass_hz) +
                        " Hz (zero phase, forward and backward second-order Butterworth)");
  }
  return out;
}

IdentifyReport RunIdentification(const IdentifyRequest& request) {
  IdentifyReport report;
  report.request = request;
  const std::unique_ptr<IdentModel> model = MakeIdentModel(request.model);
  report.init = LoadIdentModelParameters(*model, request.init.empty() ? model->default_parameter_set() : request.init);
  for (int i = 0; i < model->num_parameters(); ++i) report.parameter_units.push_back(model->parameter(i).unit);
  for (const auto& [name, value] : request.set_values) {
    const int i = model->FindParameter(name);
    if (i < 0) throw InputError("--set: '" + name + "' is not a parameter of model " + request.model);
    CheckParameterRange(model->parameter(i), value, "--set", name);
    report.init.values[i] = value;
    report.init.sources[i] = "start value set on the command line (--set " + name + "=" + FormatNumber(value, 10) + ")";
  }
  report.log = PrepareLog(request.log);
  report.notes = report.log.notes;

  if (request.check) {
    const bool checkable = report.log.uniform.Find("roll") && report.log.uniform.Find("pitch") &&
                           report.log.uniform.Find("roll_rate") && report.log.uniform.Find("pitch_rate") &&
                           report.log.uniform.Find("yaw_rate");
    if (checkable) {
      report.check = CheckCompatibility(report.log.uniform, report.log.runs, request.check_options);
    } else {
      report.notes.push_back("compatibility check skipped: the log lacks roll, pitch and the body rates");
    }
  }

  const bool remove_trim =
      request.remove_trim == TrimRemoval::kAuto ? model->perturbation_model() : request.remove_trim == TrimRemoval::kOn;
  UniformLog log = report.log.uniform;
  if (remove_trim) {
    std::vector<std::string> names;
    for (int i = 0; i < model->num_states(); ++i) names.push_back(model->state(i).name);
    for (int j = 0; j < model->num_inputs(); ++j) names.push_back(model->input(j).name);
    RemoveRunMeans(names, report.log.runs, &log);
    report.notes.push_back(
        "trims removed: the mean of every state and input signal over each selected run is "
        "subtracted (perturbation model)");
  }
  OutputErrorOptions fit = request.fit;
  fit.initial_parameters = report.init.values;
  fit.runs = report.log.runs;
  report.fit = IdentifyOutputError(*model, log, fit);
  return report;
}

}  // namespace ident
}  // namespace heli
