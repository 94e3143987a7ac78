#include "wip/invariants.h"

#include <cmath>

#include <boost/math/quadrature/gauss_kronrod.hpp>

#include "wip/dynamics.h"

namespace wip {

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
  return FullEnergy(Flow::Of(m, Controller{}), y, PathHeight(m, y[kBeta]));
}

double MotorPower(const Model& m, const double h, const double alpha_dot, const double beta_dot) {
  return MotorPower(Flow::Of(m, Controller{}), h, alpha_dot, beta_dot);
}

}  // namespace wip
