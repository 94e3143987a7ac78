// Conservation laws and their rates (ERRATA.md section 2.4; paper's E, E_0, E_eps, calE_0, calE_eps
// in their corrected forms), and the energy H of the full 2-DOF model (ERRATA.md section 2.2).
#pragma once

#include <cmath>

#include "wip/control.h"
#include "wip/model.h"

namespace wip {

// Potential V(alpha) of the PD flow on a straight path, with the constant rolling-resistance torque
// phi of a soft slip branch (SOFT.md D6):
//   V = (zeta+2) cos a - gamma sin eps sin th + k1 (2p (a sin th + cos th) + q a^2)
//       + 2 h0 (p sin th + q a) + phi sin th.
template <typename T>
T Potential(const Model& m, const Gains& g, const T& alpha, double phi = 0.0) {
  using std::cos;
  using std::sin;
  const Coefficients& k = m.coefficients();
  const double zeta = m.zeta(), eps = m.eps();
  const T theta = alpha - k.sigma * eps;
  const T s = sin(theta);
  return (zeta + 2.0) * cos(alpha) - k.gamma * std::sin(eps) * s +
         g.k1 * (2.0 * k.p * (alpha * s + cos(theta)) + k.q * alpha * alpha) +
         2.0 * g.h0 * (k.p * s + k.q * alpha) + phi * s;
}

// Conservation law E = (1 + (zeta/2) sin^2 th) alpha'^2 + V(alpha). k2 is ignored: with k2 = 0 it is
// conserved; otherwise its rate is ConservationLawRate. k1 = h0 = 0 gives the uncontrolled E_0
// (flat) and E_eps (incline); the paper's calE_0 and calE_eps (factor-2 typo fixed, ERRATA rows 23,
// 32) are the paper preset with k1 > 0.
template <typename T>
T ConservationLaw(const Model& m, const Gains& g, const T& alpha, const T& alpha_dot,
                  double phi = 0.0) {
  using std::sin;
  const T s = sin(alpha - m.coefficients().sigma * m.eps());
  return (1.0 + 0.5 * m.zeta() * s * s) * alpha_dot * alpha_dot + Potential(m, g, alpha, phi);
}

// dE/dtau = -2 k2 f(alpha) alpha'^2, f = p cos th + q (ERRATA rows 28, 39).
template <typename T>
T ConservationLawRate(const Model& m, const Gains& g, const T& alpha, const T& alpha_dot) {
  using std::cos;
  const Coefficients& k = m.coefficients();
  const T f = k.p * cos(alpha - k.sigma * m.eps()) + k.q;
  return -2.0 * g.k2 * f * alpha_dot * alpha_dot;
}

// f(alpha) = p cos th + q, the damping weight of the rate.
double DampingWeight(const Model& m, double alpha);

// The pendulum energy E = alpha'^2/2 + cos alpha of the zeta -> 0 limit (ERRATA row 8, 11).
inline double PendulumEnergy(double alpha, double alpha_dot) {
  return 0.5 * alpha_dot * alpha_dot + std::cos(alpha);
}

// Height of the wheel-centre path in units of l: Y(beta) = int_0^beta rho sin z(b) db
// (closed form on straight paths, Gauss-Kronrod quadrature on a curve).
double PathHeight(const Model& m, double beta);

// Energy of the full 2-DOF model in units of M g l (ERRATA.md 2.2):
//   H = (zeta/2)(alpha'^2 + rho^2 beta'^2 + 2 rho alpha' beta' cos th) + rho^2 beta'^2
//       + zeta cos alpha + gamma Y(beta).
// y is the full state (alpha, alpha', beta, beta', A).
double FullEnergy(const Model& m, const double* y);

// Power of the generalised forces Q_alpha = -zeta c_a h, Q_beta = rho c_b h:
//   dH/dtau = h (rho c_b beta' - zeta c_a alpha'); 2 rho h (beta' - alpha') in the physical preset.
double MotorPower(const Model& m, double h, double alpha_dot, double beta_dot);

}  // namespace wip
