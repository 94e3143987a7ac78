#include "wip/control.h"

#include <fmt/format.h>

#include "wip/error.h"
#include "wip/limits.h"

namespace wip {

std::string_view ToString(DerivativeSource source) { return NameIn(kDerivativeSourceNames, source); }
std::string_view ToString(AntiWindup anti_windup) { return NameIn(kAntiWindupNames, anti_windup); }

void Gains::Validate() const {
  RequireMagnitude("k1", k1, limits::kMaxGain);
  RequireMagnitude("k2", k2, limits::kMaxGain);
  RequireMagnitude("k3", k3, limits::kMaxGain);
  RequireMagnitude("h0", h0, limits::kMaxGain);
}

void Controller::Validate() const {
  gains.Validate();
  if (torque_limit) RequirePositive("torque_limit", *torque_limit);
  if (wheel_speed_limit) RequirePositive("wheel_speed_limit", *wheel_speed_limit);
  if (motor) {
    motor->Validate();
    // A torque limit above the stall torque is one the motor never delivers (its most, at rest and
    // full voltage, is h_s): the two descriptions of the actuator contradict each other.
    if (torque_limit && *torque_limit > motor->stall_torque) {
      throw invalid_argument(
          "torque_limit",
          fmt::format("torque_limit = {:g} exceeds the motor's stall torque h_s = {:g}: allowed "
                      "(0, {:g}] with a motor (the most it delivers, at rest and full voltage)",
                      *torque_limit, motor->stall_torque, motor->stall_torque));
    }
  }
}

}  // namespace wip
