#include "runtime/control/pid_controller.h"

namespace heli {

const OptionTable& PidGainTable() {
  using O = PidGains;
  // Gains of either sign are a choice of the designer; only the collective trim has a range.
  const OptionRange any = AnyFinite();
  static const OptionTable table = OptionTable::Of<O>(
      "PID gains",
      {
          Number(&O::collective_trim, "collective_trim", "", Between(-1.0, 1.0), "collective feedforward").Required(),
          Number(&O::kp_z, "kp_z_per_m", "1/m", any, "heave proportional").Required(),
          Number(&O::ki_z, "ki_z_per_m_s", "1/(m s)", any, "heave integral").Required(),
          Number(&O::kd_z, "kd_z_s_per_m", "s/m", any, "heave derivative").Required(),
          Number(&O::kp_x, "kp_x_per_m", "1/m", any, "longitudinal proportional").Required(),
          Number(&O::ki_x, "ki_x_per_m_s", "1/(m s)", any, "longitudinal integral").Required(),
          Number(&O::kd_x, "kd_x_s_per_m", "s/m", any, "longitudinal derivative").Required(),
          Number(&O::k_pitch, "k_pitch_per_rad", "1/rad", any, "pitch attitude damping").Required(),
          Number(&O::k_pitch_rate, "k_pitch_rate_s_per_rad", "s/rad", any, "pitch rate damping").Required(),
          Number(&O::kp_y, "kp_y_per_m", "1/m", any, "lateral proportional").Required(),
          Number(&O::ki_y, "ki_y_per_m_s", "1/(m s)", any, "lateral integral").Required(),
          Number(&O::kd_y, "kd_y_s_per_m", "s/m", any, "lateral derivative").Required(),
          Number(&O::k_roll, "k_roll_per_rad", "1/rad", any, "roll attitude damping").Required(),
          Number(&O::k_roll_rate, "k_roll_rate_s_per_rad", "s/rad", any, "roll rate damping").Required(),
          Number(&O::kp_yaw, "kp_yaw_per_rad", "1/rad", any, "heading proportional").Required(),
          Number(&O::ki_yaw, "ki_yaw_per_rad_s", "1/(rad s)", any, "heading integral").Required(),
          Number(&O::kd_yaw, "kd_yaw_s_per_rad", "s/rad", any, "heading derivative").Required(),
      });
  return table;
}

InputVector PidController::Output(double, const StateVector& x, const InternalVector& z,
                                  const ReferenceSample& reference) const {
  InputVector u;
  laws_.Output(x, z, reference, &u);  // the PID's laws cannot fail
  return u;
}

void PidController::InternalDerivative(double, const StateVector& x, const InternalVector& z,
                                       const ReferenceSample& reference, const InputVector& applied,
                                       InternalVector* z_dot) const {
  laws_.InternalDerivative(x, z, reference, applied, z_dot);
}

std::unique_ptr<flight::SampledController> PidController::MakeSampled(const flight::StepOptions& options,
                                                                      Precision precision) const {
  return MakeSampledLaws<flight::Pid>(options, precision, laws_.gains(), input_limit_);
}

void PidController::AddLogColumns(const ControllerSnapshot& snapshot, LogRow* row) const {
  auto integral = [&](int i) { return row->naming() ? 0.0 : snapshot.internal(i); };
  row->Add("pid_int_z", "m*s", integral(flight::kPidIntegralZ));
  row->Add("pid_int_x", "m*s", integral(flight::kPidIntegralX));
  row->Add("pid_int_y", "m*s", integral(flight::kPidIntegralY));
  row->Add("pid_int_yaw", "rad*s", integral(flight::kPidIntegralYaw));
}

}  // namespace heli
