// The DC motor (motor.h): its validation, its SI form in the dimensionless units, and the refusal
// of the analyses that cannot carry it.
#include "wip/motor.h"

#include <cmath>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "wip/control.h"
#include "wip/error.h"

namespace wip {

void SiMotor::Validate() const {
  RequirePositive("torque_constant_N_m_per_A", torque_constant);
  RequirePositive("resistance_ohm", resistance);
  RequirePositive("back_emf_V_s_per_rad", back_emf);
  RequireInRange("gear_ratio", gear_ratio, kMinGearRatio, kMaxGearRatio, true, true);
  RequirePositive("supply_voltage_V", supply_voltage);
  // Each key finite and positive, the derived stall torque and line slope must be too (1e300 V
  // over 1e-300 ohm is no motor).
  if (!std::isfinite(StallTorque()) || !std::isfinite(Damping()) || Damping() <= 0.0) {
    throw invalid_argument(
        "motor", fmt::format("motor: the stall torque G kt V_s / R = {:g} N m and the slope G^2 kt "
                             "ke / R = {:g} N m s/rad must be positive finite numbers",
                             StallTorque(), Damping()));
  }
}

void Motor::Validate() const {
  RequireNonNegative("motor_damping", damping);
  RequirePositive("stall_torque", stall_torque);
}

double Motor::NoLoadSpeed() const {
  return damping > 0.0 ? stall_torque / damping : std::numeric_limits<double>::infinity();
}

Motor MotorOf(const SiMotor& si, double torque_unit, double time_scale) {
  si.Validate();
  if (!(torque_unit > 0.0) || !(time_scale > 0.0) || !std::isfinite(torque_unit) ||
      !std::isfinite(time_scale)) {
    throw invalid_argument("motor", fmt::format("motor: the units U = {:g} N m and T = {:g} s "
                                                "must be positive finite numbers",
                                                torque_unit, time_scale));
  }
  Motor m;
  m.damping = si.Damping() / (torque_unit * time_scale);  // c_m = G^2 kt ke / (R U T_s)
  m.stall_torque = si.StallTorque() / torque_unit;         // h_s = G kt V_s / (R U)
  m.compensated = si.compensation;
  m.si = si;
  m.Validate();
  return m;
}

void RequireIdealTorque(const Controller& c, std::string_view analysis) {
  if (!c.motor.has_value()) return;
  throw invalid_argument(
      "motor", fmt::format("motor: {} does not carry the motor (it reads the reduced equations, "
                           "beta' eliminated, or an ideal torque source): allowed a [motor] only "
                           "with wip simulate on the full equations; drop [motor] for {}",
                           analysis, analysis));
}

}  // namespace wip
