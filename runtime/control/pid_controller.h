// The four-loop PID baseline of Zhou et al. on the ground side: the laws are the flight
// library's (flight/control/pid.h, which documents them); here the gains' table, the log columns
// and the Controller interface the simulator and the tuner use.
#pragma once

#include <memory>
#include <string>

#include "flight/control/pid.h"
#include "runtime/common/option_table.h"
#include "runtime/control/controller.h"

namespace heli {

using flight::PidGains;

// The gains by their gains-file key (the key ends in the unit), in file order; every gain
// is required.
const OptionTable& PidGainTable();

class PidController : public Controller {
 public:
  // `input_limit`: the simulator's saturation, for the anti-windup.
  PidController(const PidGains& gains, double input_limit) : laws_(gains, input_limit), input_limit_(input_limit) {}

  std::string name() const override { return laws_.name(); }
  int num_internal_states() const override { return laws_.num_internal_states(); }
  InputVector Output(double t, const StateVector& x, const InternalVector& z,
                     const ReferenceSample& reference) const override;
  void InternalDerivative(double t, const StateVector& x, const InternalVector& z, const ReferenceSample& reference,
                          const InputVector& applied, InternalVector* z_dot) const override;
  std::unique_ptr<flight::SampledController> MakeSampled(const flight::StepOptions& options,
                                                         Precision precision) const override;
  void AddLogColumns(const ControllerSnapshot& snapshot, LogRow* row) const override;

  const PidGains& gains() const { return laws_.gains(); }

 private:
  flight::Pid<double> laws_;
  double input_limit_;
};

}  // namespace heli
