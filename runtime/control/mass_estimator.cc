#include "runtime/control/mass_estimator.h"

#include <string>

#include "runtime/common/errors.h"

namespace heli {
namespace {

// The normalised gain's rate, at most (RK4 at 5 ms substeps is stable below 560 1/s).
constexpr double kMaxAdaptationRate_per_s = 200.0;

}  // namespace

const OptionTable& ForceBalanceOptionTable() {
  using O = ForceBalanceOptions;
  static const OptionTable table = OptionTable::Of<O>(
      "force-balance mass estimator",
      {
          Number(&O::filter_time_constant_s, "mass_filter_time_constant_s", "s", Above(0.0).AtMost(100.0),
                 "tau of the force and velocity filters"),
          Number(&O::excitation_time_constant_s, "mass_excitation_time_constant_s", "s", Above(0.0).AtMost(1e3),
                 "window of the information matrix"),
          Number(&O::excitation_threshold, "mass_excitation_threshold", "", Above(0.0).AtMost(1.0),
                 "sine of the regressors' angle for the mass to adapt"),
          Number(&O::forgetting_per_s, "mass_forgetting_per_s", "1/s", Between(0.0, 100.0),
                 "forgetting factor beta, while adapting"),
          Number(&O::force_noise_n, "mass_force_noise_n", "N", Above(0.0).AtMost(1e4), "sigma of the force error"),
          Number(&O::adaptation_rate_per_s, "mass_adaptation_rate_per_s", "1/s",
                 Above(0.0).AtMost(kMaxAdaptationRate_per_s), "rate r of the mass update"),
          Number(&O::wind_gain_per_s, "vertical_wind_gain_per_s", "1/s", Between(0.0, 100.0),
                 "k_w of the vertical-wind estimate, while the mass is frozen"),
          Number(&O::initial_mass_std_kg, "mass_initial_std_kg", "kg", Above(0.0).AtMost(100.0),
                 "how well the take-off mass is known (P_mm(0))"),
          Number(&O::max_mass_std_kg, "mass_max_std_kg", "kg", Above(0.0).AtMost(100.0),
                 "forgetting stops when P_mm reaches its square"),
          Number(&O::initial_wind_std_mps, "vertical_wind_initial_std_mps", "m/s", Above(0.0).AtMost(100.0), "P_ww(0)"),
      },
      {Check<O>("mass_max_std_kg", "at least mass_initial_std_kg", [](const O& o) -> std::string {
        return o.max_mass_std_kg >= o.initial_mass_std_kg ? "" : "must be >= mass_initial_std_kg";
      })});
  return table;
}

void CheckForceBalanceOptions(const ForceBalanceOptions& o) {
  ValidateOptions(ForceBalanceOptionTable(), o, "mass estimator (force balance)");
}

}  // namespace heli
