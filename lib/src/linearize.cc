#include "wip/linearize.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "wip/dynamics.h"
#include "wip/equilibria.h"
#include "wip/error.h"
#include "wip/field_mention.h"

namespace wip {

std::vector<std::complex<double>> PolynomialRoots(const std::vector<double>& c) {
  if (c.empty() || c[0] == 0.0) {
    throw invalid_argument("coefficients", "the leading coefficient must be non-zero");
  }
  const int n = static_cast<int>(c.size()) - 1;
  std::vector<std::complex<double>> roots;
  if (n == 0) return roots;
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) companion(0, j) = -c[j + 1] / c[0];
  for (int i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
  Eigen::EigenSolver<Eigen::MatrixXd> es(companion, false);
  for (int i = 0; i < n; ++i) roots.push_back(es.eigenvalues()[i]);
  std::sort(roots.begin(), roots.end(), [](const auto& a, const auto& b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  return roots;
}

std::vector<double> PidCharacteristicPolynomial(const Model& model, const Gains& g) {
  const Coefficients& k = model.coefficients();
  const double s = k.p + k.q;
  return {1.0, g.k2 * s, g.k1 * s - model.zeta() / 2 - 1, g.k3 * s};
}

Linearization Linearize(const Model& model, const Controller& controller) {
  controller.Validate();
  RequireIdealTorque(controller, "the linearisation at an equilibrium");  // the reduced flow: no motor
  if (!model.is_straight()) {
    throw invalid_choice("surface", "the linearisation needs a straight path: allowed " +
                                    FieldMention("surface", {"flat", "incline"}));
  }
  Linearization l;
  const Coefficients& k = model.coefficients();
  const Gains& g = controller.gains;
  // The wheel can be held still only by the torque that balances the slope along the path.
  l.holding_torque = k.gamma * model.sin_eps() / k.c_b;
  const double s_alpha = k.c_a * l.holding_torque;
  l.holding_alpha = std::fabs(s_alpha) <= 1.0 ? std::asin(s_alpha) : NAN;
  l.holding_h0 = l.holding_torque - g.k1 * l.holding_alpha;

  const EquilibriaSummary eq = FindEquilibria(model, controller);
  const Equilibrium* nearest = nullptr;
  for (const Equilibrium& e : eq.equilibria) {
    if (nearest == nullptr || std::fabs(e.alpha) < std::fabs(nearest->alpha)) nearest = &e;
  }
  if (nearest == nullptr) {
    l.message = "no equilibrium in (-pi, pi)";
    return l;
  }
  l.found = true;
  l.alpha = nearest->alpha;
  l.A = nearest->A;
  l.beta_ddot = nearest->beta_ddot;
  l.jacobian = ReducedJacobian(model, controller, l.alpha, 0.0, l.A);
  const int n = static_cast<int>(l.jacobian.size());
  Eigen::MatrixXd J(n, n);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) J(r, c) = l.jacobian[r][c];
  }
  // det(lambda I - J): monic, from the traces of the principal minors.
  if (n == 2) {
    l.coefficients = {1.0, -J.trace(), J.determinant()};
  } else {
    const double m2 = J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0) + J(0, 0) * J(2, 2) -
                      J(0, 2) * J(2, 0) + J(1, 1) * J(2, 2) - J(1, 2) * J(2, 1);
    l.coefficients = {1.0, -J.trace(), m2, -J.determinant()};
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(J, false);
  for (int i = 0; i < n; ++i) l.roots.push_back(es.eigenvalues()[i]);
  std::sort(l.roots.begin(), l.roots.end(), [](const auto& a, const auto& b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  l.spectral_abscissa = l.roots.front().real();
  for (const auto& r : l.roots) {
    if (std::abs(r) > 0) l.damping_ratio = std::min(l.damping_ratio, -r.real() / std::abs(r));
  }
  l.message = fmt::format("equilibrium alpha = {:.10g}, spectral abscissa {:.10g}", l.alpha,
                          l.spectral_abscissa);
  return l;
}

}  // namespace wip
