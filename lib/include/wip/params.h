// Dimensionless parameters of the wheeled inverted pendulum (paper section 2) and the physical robot
// they come from. A point mass m on a massless rod of length l, on a wheel rim of mass M and radius r.
#pragma once

#include <optional>
#include <string>

namespace wip {

// zeta = m/M and rho = r/l, validated once at construction (STYLE.md practice 3).
class Params {
 public:
  // zeta: pendulum mass over wheel-rim mass, domain (0, +inf).
  // rho: wheel radius over pendulum length, domain (0, +inf).
  Params(double zeta, double rho);
  double zeta() const { return zeta_; }
  double rho() const { return rho_; }
  bool operator==(const Params& o) const { return zeta_ == o.zeta_ && rho_ == o.rho_; }

 private:
  double zeta_;
  double rho_;
};

// Which length normalises the motor torque: mu = 2 M r g h (paper, physical) or mu = 2 M l g h
// (physical-l), ERRATA.md section 2.1.
enum class TorqueScale { kWheelRadius, kPendulumLength };

// A physical robot in SI units. Converts to Params and to the dimensionless time and torque scales.
struct PhysicalRobot {
  double pendulum_mass = 0.0;    // m, kg, (0, inf)
  double wheel_mass = 0.0;       // M, kg (rim), (0, inf)
  double wheel_radius = 0.0;     // r, m, (0, inf)
  double pendulum_length = 0.0;  // l, m, (0, inf)
  double gravity = 9.81;    // g, m/s^2, (0, inf)
  std::optional<double> torque_limit;       // |mu| max, N m, (0, inf)
  std::optional<double> wheel_speed_limit;  // |d beta/dt| max, rad/s, (0, inf)

  void Validate() const;  // throws wip::invalid_argument naming the field
  Params ToParams() const;
  // Seconds per unit of tau: t = tau * sqrt(l/g).
  double TimeScale() const;
  // Newton-metres per unit of h: 2 M r g (kWheelRadius) or 2 M l g (kPendulumLength).
  double TorqueUnit(TorqueScale scale) const;
  // Dimensionless limits (h and d beta/d tau), when the SI limits are set.
  std::optional<double> DimensionlessTorqueLimit(TorqueScale scale) const;
  std::optional<double> DimensionlessWheelSpeedLimit() const;
};

// The inverse map: a robot with the given zeta, rho, pendulum length and wheel mass.
PhysicalRobot RobotFromParams(const Params& params, double pendulum_length, double wheel_mass,
                              double gravity = 9.81);

}  // namespace wip
