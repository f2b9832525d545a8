#include "runtime/control/backstepping_gain_table.h"

#include <string>
#include <vector>

#include "runtime/model/parameter_set.h"

namespace heli {
namespace {

namespace kp = bs::parameter;
using S = BacksteppingSettings;

bool IsDesignModelParameter(int i) {
  return i >= bs::kDesignModelOffset;  // the design-model block closes the parameter list
}
bool IsCentre(const std::string& name) { return name.find("_centre_") != std::string::npos; }
// The full-weight laws do not use the least-parameter constants.
bool IsLeastParameterOnly(const std::string& name) {
  return name.rfind("epsilon_", 0) == 0 || name.rfind("zeta_", 0) == 0 || name.rfind("xi_", 0) == 0;
}

// One command filter's four gains, `prefix` filter_v, filter_r or filter_psi.
void AddFilter(std::vector<OptionField>* fields, const std::string& prefix, CommandFilterOptions S::*filter,
               const std::string& magnitude_suffix, const std::string& magnitude_unit, const std::string& rate_suffix,
               const std::string& rate_unit) {
  auto at = [filter](double CommandFilterOptions::*member) {
    return [filter, member](S& s) -> double& { return (s.*filter).*member; };
  };
  fields->push_back(NumberAt<S>(at(&CommandFilterOptions::natural_frequency_rad_s), prefix + "_natural_frequency_rad_s",
                                "rad/s", Above(0.0).AtMost(1e4), "second-order command filter: natural frequency")
                        .Required());
  fields->push_back(
      NumberAt<S>(at(&CommandFilterOptions::damping), prefix + "_damping", "", Above(0.0).AtMost(100.0), "damping")
          .Required());
  fields->push_back(NumberAt<S>(at(&CommandFilterOptions::magnitude_limit),
                                prefix + "_magnitude_limit" + magnitude_suffix, magnitude_unit, Above(0.0),
                                "magnitude limit of the filtered command")
                        .Required());
  fields->push_back(NumberAt<S>(at(&CommandFilterOptions::rate_limit), prefix + "_rate_limit" + rate_suffix, rate_unit,
                                Above(0.0), "rate limit of the filtered command")
                        .Required());
}

std::vector<OptionField> Fields(NetworkKind networks) {
  std::vector<OptionField> fields;
  for (int i = 0; i < bs::parameter::kSize; ++i) {
    const gen::ParameterInfo& info = bs::parameter::kInfo[i];
    const std::string name = info.name;
    if (IsDesignModelParameter(i) || IsCentre(name)) continue;
    OptionField f = NumberAt<S>([i](S& s) -> double& { return s.parameters(i); }, name, info.unit, ParameterRange(info),
                                info.description);
    const bool optional = networks == NetworkKind::kFullWeights && IsLeastParameterOnly(name);
    fields.push_back(optional ? f : f.Required());
  }
  int centre = kp::kRbf1Centre1;
  for (int n = 1; n <= bs::kNumNetworks; ++n) {
    fields.push_back(VectorAt<S>([centre](S& s) { return s.parameters.data() + centre; }, bs::kNumNodes[n - 1],
                                 "rbf_" + std::to_string(n) + "_centres", bs::parameter::kInfo[centre].unit,
                                 AnyFinite(), "network " + std::to_string(n) + " RBF centres (on every input axis)")
                         .Required());
    centre += bs::kNumNodes[n - 1];
  }
  fields.push_back(Number(&S::disturbance_observer_bandwidth_rad_s, "disturbance_observer_bandwidth_rad_s", "rad/s",
                          Above(0.0).AtMost(1e3),
                          "bandwidth of the velocity disturbance observer (model source, disturbance_compensation)"));
  fields.push_back(Flag(&S::disturbance_compensation, "disturbance_compensation",
                        "feed the observer's horizontal disturbance forward into the velocity law (not the paper's)"));
  fields.push_back(Number(&S::disturbance_compensation_limit_mps2, "disturbance_compensation_limit_mps2", "m/s^2",
                          AtLeast(0.0).AtMost(100.0),
                          "disturbance_compensation: the largest acceleration fed forward"));
  fields.push_back(Integer(&S::model_source_passes, "model_source_passes", Between(1, kMaxModelSourcePasses),
                           "model source: passes of input -> derivatives -> laws at a sample")
                       .Counting("passes"));
  fields.push_back(Choice(&S::mass_estimator, "mass_estimator",
                          EnumChoices(MassEstimatorNames(), StringToMassEstimator),
                          "the paper's Lyapunov law, or the force-balance least squares"));
  fields.push_back(Inline(&S::force_balance, ForceBalanceOptionTable));
  fields.push_back(
      Number(&S::initial_mass_estimate_kg, "initial_mass_estimate_kg", "kg", Above(0.0).AtMost(1e3), "m_hat(0)")
          .Required());
  fields.push_back(Number(&S::min_mass_estimate_kg, "min_mass_estimate_kg", "kg", Above(0.0).AtMost(1e3),
                          "projection: lowest m_hat the laws use")
                       .Required());
  fields.push_back(Number(&S::max_mass_estimate_kg, "max_mass_estimate_kg", "kg", Above(0.0).AtMost(1e3),
                          "projection: highest m_hat the laws use")
                       .Required());
  AddFilter(&fields, "filter_v", &S::filter_v, "", "m/s^2", "_per_s", "m/s^3");
  AddFilter(&fields, "filter_r", &S::filter_r, "_rad_s", "rad/s", "_rad_s2", "rad/s^2");
  AddFilter(&fields, "filter_psi", &S::filter_psi, "_rad_s", "rad/s", "_rad_s2", "rad/s^2");
  // The full weights ignore the least-parameter bounds that a shared gains file may hold.
  const bool least = networks == NetworkKind::kLeastParameter;
  OptionField initial = Vector(&S::initial_gamma_hat, "initial_gamma_hat", "", AtLeast(0.0),
                               "least-parameter networks: Gamma_hat_1..4 at t = 0");
  OptionField bound =
      Vector(&S::max_gamma_hat, "max_gamma_hat", "", Above(0.0), "projection: the bound of each Gamma_hat_i");
  fields.push_back(least ? initial.Required() : initial);
  fields.push_back(least ? bound.Required() : bound);
  if (!least) {
    fields.push_back(
        Vector(&S::weight_rate, "weight_rate", "", AtLeast(0.0), "full weights: W_dot = rate (H e^T - leakage W)")
            .Required());
    fields.push_back(
        Vector(&S::weight_leakage, "weight_leakage", "", AtLeast(0.0), "full weights: sigma-modification leakage")
            .Required());
  }
  return fields;
}

}  // namespace

const OptionTable& BacksteppingGainTable(NetworkKind networks) {
  static const OptionTable least = OptionTable::WithFileDefaults<S>(
      "backstepping gains (least-parameter networks)", BacksteppingGainDefaults(NetworkKind::kLeastParameter),
      Fields(NetworkKind::kLeastParameter));
  static const OptionTable full = OptionTable::WithFileDefaults<S>("backstepping gains (full weights)",
                                                                   BacksteppingGainDefaults(NetworkKind::kFullWeights),
                                                                   Fields(NetworkKind::kFullWeights));
  return networks == NetworkKind::kLeastParameter ? least : full;
}

BacksteppingSettings BacksteppingGainDefaults(NetworkKind networks) {
  S s;
  s.networks = networks;
  if (networks == NetworkKind::kFullWeights) {
    for (int i = 0; i < bs::parameter::kSize; ++i) {
      if (IsLeastParameterOnly(bs::parameter::kInfo[i].name)) s.parameters(i) = 1.0;
    }
  }
  return s;
}

}  // namespace heli
