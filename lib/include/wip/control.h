// Feedback laws on the dimensionless torque h (mu = 2 M r g h or 2 M l g h, ERRATA.md 2.1):
// PD h = k1 alpha + k2 alpha', PD with constant torque h0 (incline compensation), and PID with the
// integral state A = int alpha (paper section 6). Optional saturation |h| <= torque_limit.
#pragma once

#include <cmath>
#include <optional>

namespace wip {

struct Gains {
  double k1 = 1.5;   // proportional gain, finite
  double k2 = 0.05;  // derivative gain, finite
  double k3 = 0.0;   // integral gain, finite (0 = PD)
  double h0 = 0.0;   // constant torque, finite
  void Validate() const;  // throws wip::invalid_argument naming k1, k2, k3 or h0
  bool operator==(const Gains& o) const {
    return k1 == o.k1 && k2 == o.k2 && k3 == o.k3 && h0 == o.h0;
  }
};

struct Controller {
  Gains gains;
  std::optional<double> torque_limit;       // |h| max, (0, inf); saturates the control
  std::optional<double> wheel_speed_limit;  // |beta'| max, (0, inf); a run ends with motor_limit
  void Validate() const;
  bool is_pid() const { return gains.k3 != 0.0; }
};

// h = h0 + k1 alpha + k2 alpha' + k3 A, saturated to the torque limit (control law of the paper's
// sections 4-6, ERRATA row 46 for the integral term).
template <typename T>
T Torque(const Controller& c, const T& alpha, const T& alpha_dot, const T& A) {
  const Gains& g = c.gains;
  T h = g.h0 + g.k1 * alpha + g.k2 * alpha_dot + g.k3 * A;
  if (c.torque_limit) {
    const double lim = *c.torque_limit;
    if (h > lim) return T(lim);
    if (h < -lim) return T(-lim);
  }
  return h;
}

}  // namespace wip
