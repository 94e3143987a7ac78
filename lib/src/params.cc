#include "wip/params.h"

#include <cmath>

#include "wip/error.h"

namespace wip {

Params::Params(double zeta, double rho) : zeta_(zeta), rho_(rho) {
  RequirePositive("zeta", zeta);
  RequirePositive("rho", rho);
}

void PhysicalRobot::Validate() const {
  RequirePositive("pendulum_mass", pendulum_mass);
  RequirePositive("wheel_mass", wheel_mass);
  RequirePositive("wheel_radius", wheel_radius);
  RequirePositive("pendulum_length", pendulum_length);
  RequirePositive("gravity", gravity);
  if (torque_limit) RequirePositive("torque_limit", *torque_limit);
  if (wheel_speed_limit) RequirePositive("wheel_speed_limit", *wheel_speed_limit);
}

Params PhysicalRobot::ToParams() const {
  Validate();
  return Params(pendulum_mass / wheel_mass, wheel_radius / pendulum_length);
}

double PhysicalRobot::TimeScale() const { return std::sqrt(pendulum_length / gravity); }

double PhysicalRobot::TorqueUnit(TorqueScale scale) const {
  const double length = scale == TorqueScale::kWheelRadius ? wheel_radius : pendulum_length;
  return 2.0 * wheel_mass * length * gravity;
}

std::optional<double> PhysicalRobot::DimensionlessTorqueLimit(TorqueScale scale) const {
  if (!torque_limit) return std::nullopt;
  return *torque_limit / TorqueUnit(scale);
}

std::optional<double> PhysicalRobot::DimensionlessWheelSpeedLimit() const {
  if (!wheel_speed_limit) return std::nullopt;
  return *wheel_speed_limit * TimeScale();  // d beta/d tau = (d beta/dt) sqrt(l/g)
}

PhysicalRobot RobotFromParams(const Params& params, double pendulum_length, double wheel_mass,
                              double gravity) {
  RequirePositive("pendulum_length", pendulum_length);
  RequirePositive("wheel_mass", wheel_mass);
  RequirePositive("gravity", gravity);
  PhysicalRobot robot{params.zeta() * wheel_mass, wheel_mass, params.rho() * pendulum_length,
                      pendulum_length, gravity, std::nullopt, std::nullopt};
  return robot;
}

}  // namespace wip
