#include "wip/params.h"

#include <cmath>

#include <fmt/format.h>

#include "wip/error.h"
#include "wip/limits.h"

namespace wip {

Params::Params(double zeta, double rho) : zeta_(zeta), rho_(rho) {
  RequireInRange("zeta", zeta, limits::kMinRatio, limits::kMaxRatio, true, true);
  RequireInRange("rho", rho, limits::kMinRatio, limits::kMaxRatio, true, true);
}

namespace {
// A ratio of two robot fields must give a zeta or rho in the model's domain; the message names the
// field that is given, not the derived one.
void RequireRatio(const char* field, double value, const char* over, double denominator,
                  const char* derived) {
  const double ratio = value / denominator;
  if (!(ratio >= limits::kMinRatio && ratio <= limits::kMaxRatio)) {
    throw invalid_argument(field, fmt::format("{} = {:g} gives {} = {} / {} = {:g}, out of range: "
                                              "allowed {} in [{:g}, {:g}], so {} in [{:g}, {:g}]",
                                              field, value, derived, field, over, ratio, derived,
                                              limits::kMinRatio, limits::kMaxRatio, field,
                                              limits::kMinRatio * denominator,
                                              limits::kMaxRatio * denominator));
  }
}
}  // namespace

void PhysicalRobot::Validate() const {
  // Lower bounds too: the torque unit 2 M r g and the time unit sqrt(l/g) stay normal numbers, so
  // the dimensionless limits derived from them are finite.
  RequireInRange("pendulum_mass", pendulum_mass, 1e-6, 1e9, true, true);     // kg
  RequireInRange("wheel_mass", wheel_mass, 1e-6, 1e9, true, true);           // kg
  RequireInRange("wheel_radius", wheel_radius, 1e-6, 1e6, true, true);       // m
  RequireInRange("pendulum_length", pendulum_length, 1e-6, 1e6, true, true);  // m
  RequireInRange("gravity", gravity, 1e-2, 1e3, true, true);                // m/s^2
  RequireRatio("pendulum_mass", pendulum_mass, "wheel_mass", wheel_mass, "zeta");
  RequireRatio("wheel_radius", wheel_radius, "pendulum_length", pendulum_length, "rho");
  if (torque_limit) RequireInRange("torque_limit", *torque_limit, 0.0, 1e12, false, true);  // N m
  if (wheel_speed_limit) {
    RequireInRange("wheel_speed_limit", *wheel_speed_limit, 0.0, 1e12, false, true);  // rad/s
  }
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
