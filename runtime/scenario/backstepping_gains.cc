#include "runtime/scenario/backstepping_gains.h"

#include <cmath>
#include <string>
#include <vector>

#include "generated/backstepping/design_model_from_plant.h"
#include "runtime/common/errors.h"
#include "runtime/common/text.h"
#include "runtime/control/backstepping_gain_table.h"
#include "runtime/io/yaml_input.h"

namespace heli {

namespace {

namespace kp = gen::backstepping::parameter;

// The gains file's keys through the gains table, then what the context gives: the design
// model (what the controller believes, never the true mass), mapped from the helicopter
// model by the generated DesignModelFromPlant, and the loop's input limit.
BacksteppingSettings LoadSettings(const ControllerGains& g, const ControllerContext& context, NetworkKind networks) {
  // In a campaign, gains of the same values are read once (reading them was a fifth of a
  // run's start-up: every run builds each controller its scenario lists); what the context
  // gives, and the settings' check, are done for every build.
  const std::string key = std::string(networks == NetworkKind::kLeastParameter ? "backstepping" : "full weights") +
                          " gains read: " + g.ValuesText();
  BacksteppingSettings s = YamlFileCache::Derived<BacksteppingSettings>(key, [&] {
    BacksteppingSettings read = BacksteppingGainDefaults(networks);
    g.Read(BacksteppingGainTable(networks), &read);
    return read;
  });
  s.derivatives = context.derivatives;
  Eigen::Matrix<double, bs::kNumDesignModelParameters, 1> design;
  Eigen::Matrix<double, bs::design_model_from_plant::collective::kSize, 1> collective;
  bs::DesignModelFromPlant<double>(context.design_parameters, &design, &collective);
  s.parameters.segment<bs::kNumDesignModelParameters>(bs::kDesignModelOffset) = design;
  namespace inversion = bs::design_model_from_plant::collective;
  s.air_density = collective(inversion::kAirDensity);
  s.rotor_radius = collective(inversion::kRotorRadius);
  s.rotor_speed = collective(inversion::kRotorSpeed);
  s.thrust_gain_k1 = collective(inversion::kThrustGainK1);
  s.collective_gain = collective(inversion::kCollectiveGain);
  s.collective_offset = collective(inversion::kCollectiveOffset);
  s.input_limit = context.input_limit;
  s.design_parameters = context.design_parameters;
  s.force_balance.gravity_mps2 = s.parameters(kp::kGravity);
  return s;
}

}  // namespace

std::unique_ptr<Controller> MakeBackstepping(const ControllerGains& gains, const ControllerContext& context) {
  return std::make_unique<BacksteppingController>(LoadSettings(gains, context, NetworkKind::kLeastParameter));
}

std::unique_ptr<Controller> MakeBacksteppingFullWeights(const ControllerGains& gains,
                                                        const ControllerContext& context) {
  return std::make_unique<BacksteppingController>(LoadSettings(gains, context, NetworkKind::kFullWeights));
}

}  // namespace heli
