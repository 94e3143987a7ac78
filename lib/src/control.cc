#include "wip/control.h"

#include "wip/error.h"

namespace wip {

void Gains::Validate() const {
  RequireFinite("k1", k1);
  RequireFinite("k2", k2);
  RequireFinite("k3", k3);
  RequireFinite("h0", h0);
}

void Controller::Validate() const {
  gains.Validate();
  if (torque_limit) RequirePositive("torque_limit", *torque_limit);
  if (wheel_speed_limit) RequirePositive("wheel_speed_limit", *wheel_speed_limit);
}

}  // namespace wip
