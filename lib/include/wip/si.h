// SI units of the dimensionless quantities for one physical robot under one preset (ERRATA.md
// sections 0-2): time tau = sqrt(g/l) t, motor torque mu = U h with U = PhysicalRobot::TorqueUnit of
// the preset's TorqueScale, rolling resistance in units of M g r (SOFT.md). The one conversion unit
// of the library: every SI number the CLI prints comes from here.
#pragma once

#include "wip/control.h"
#include "wip/model.h"
#include "wip/params.h"

namespace wip {

// The gains of mu = Kp alpha + Kd d alpha/dt + Ki (integral of alpha dt) + mu0, in SI.
struct SiGains {
  double kp = 0.0;   // N m/rad
  double kd = 0.0;   // N m s/rad
  double ki = 0.0;   // N m/(rad s)
  double mu0 = 0.0;  // N m
};

class SiUnits {
 public:
  // Validates the robot (wip::invalid_argument naming the field).
  SiUnits(const PhysicalRobot& robot, Preset preset);

  const PhysicalRobot& robot() const { return robot_; }
  Preset preset() const { return preset_; }
  // False for the paper's model, whose torque terms are no action-reaction pair (ERRATA.md 0.1): its
  // SI numbers are those of a torque that no motor applies.
  bool physical() const { return preset_ != Preset::kPaper; }
  double time_scale() const { return time_scale_; }    // T = sqrt(l/g), s
  double torque_unit() const { return torque_unit_; }  // U = 2 M r g or 2 M l g, N m

  double Seconds(double tau) const { return time_scale_ * tau; }         // t = T tau
  double Tau(double seconds) const { return seconds / time_scale_; }     // tau = t / T
  double Torque(double h) const { return torque_unit_ * h; }             // mu = U h
  double DimensionlessTorque(double mu) const { return mu / torque_unit_; }  // h = mu / U
  // d(.)/dt = (1/T) d(.)/d tau: an angular rate alpha' or beta' in rad/s, and back.
  double RatePerSecond(double rate_per_tau) const { return rate_per_tau / time_scale_; }
  double RatePerTau(double rate_per_second) const { return rate_per_second * time_scale_; }
  // The ground speed of the wheel, r d beta/dt = r beta' / T, m/s.
  double GroundSpeed(double beta_prime) const { return robot_.wheel_radius * beta_prime / time_scale_; }
  // The rolling resistance nu (units of M g r, SOFT.md) in N m: nu M g r.
  double RollingResistance(double nu) const {
    return nu * robot_.wheel_mass * robot_.gravity * robot_.wheel_radius;
  }
  // And back: a rolling resistance in N m as nu, nu_N_m / (M g r).
  double Nu(double rolling_resistance) const {
    return rolling_resistance / (robot_.wheel_mass * robot_.gravity * robot_.wheel_radius);
  }

  // h = k1 alpha + k2 alpha' + k3 A + h0 with alpha' = T d alpha/dt and A = (1/T) integral of alpha dt,
  // times U: Kp = U k1, Kd = U T k2, Ki = U k3 / T, mu0 = U h0.
  double Kp(double k1) const { return torque_unit_ * k1; }
  double Kd(double k2) const { return torque_unit_ * time_scale_ * k2; }
  double Ki(double k3) const { return torque_unit_ * k3 / time_scale_; }
  double K1(double kp) const { return kp / torque_unit_; }
  double K2(double kd) const { return kd / (torque_unit_ * time_scale_); }
  double K3(double ki) const { return ki * time_scale_ / torque_unit_; }
  SiGains ToSi(const Gains& g) const;
  Gains FromSi(const SiGains& g) const;

 private:
  PhysicalRobot robot_;
  Preset preset_;
  double time_scale_;
  double torque_unit_;
};

}  // namespace wip
