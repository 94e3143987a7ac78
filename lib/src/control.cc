#include "wip/control.h"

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
}

}  // namespace wip
