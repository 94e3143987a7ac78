#include "wip/invariants.h"

#include <cmath>

#include <boost/math/quadrature/gauss_kronrod.hpp>

#include "wip/dynamics.h"

namespace wip {

double DampingWeight(const Model& m, const double alpha) {
  const Coefficients& k = m.coefficients();
  return k.p * std::cos(alpha - k.sigma * m.eps()) + k.q;
}

double PathHeight(const Model& m, const double beta) {
  const double rho = m.rho();
  if (const Curve* curve = m.curve()) {
    if (beta == 0.0) return 0.0;
    auto integrand = [&](double b) { return rho * std::sin(curve->z(b)); };
    // Adaptive 31-point Gauss-Kronrod; the path is smooth, so this is exact to round-off.
    return boost::math::quadrature::gauss_kronrod<double, 31>::integrate(integrand, 0.0, beta, 15,
                                                                         1e-15);
  }
  return rho * std::sin(m.eps()) * beta;
}

double FullEnergy(const Model& m, const double* y) {
  const Coefficients& k = m.coefficients();
  const double zeta = m.zeta(), rho = m.rho();
  const double z = m.curve() ? m.curve()->z(y[kBeta]) : m.eps();
  const double theta = y[kAlpha] - k.sigma * z;
  const double ad = y[kAlphaDot], bd = y[kBetaDot];
  return 0.5 * zeta * (ad * ad + rho * rho * bd * bd + 2.0 * rho * ad * bd * std::cos(theta)) +
         rho * rho * bd * bd + zeta * std::cos(y[kAlpha]) + k.gamma * PathHeight(m, y[kBeta]);
}

double MotorPower(const Model& m, const double h, const double alpha_dot, const double beta_dot) {
  const Coefficients& k = m.coefficients();
  return h * (m.rho() * k.c_b * beta_dot - m.zeta() * k.c_a * alpha_dot);
}

}  // namespace wip
