// Linearization of the closed loop about its equilibrium, from the exact (Jet) Jacobian of the
// reduced (alpha, alpha'[, A]) flow; beta and beta' are cyclic and drop out. The characteristic
// polynomial and its roots (Eigen). On flat ground under PID the coefficients equal the closed
// form lambda^3 + k2 S lambda^2 + (k1 S - zeta/2 - 1) lambda + k3 S (ERRATA rows 49-51).
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "wip/control.h"
#include "wip/model.h"

namespace wip {

struct Linearization {
  double alpha = 0.0;  // the equilibrium linearized about
  double A = 0.0;      // its integral state (PID)
  std::vector<std::vector<double>> jacobian;    // 2x2 (PD) or 3x3 (PID)
  std::vector<double> coefficients;             // monic, highest degree first: [1, a_{n-1}, ..., a0]
  std::vector<std::complex<double>> roots;      // eigenvalues, largest real part first
  double spectral_abscissa = 0.0;               // max Re(lambda): the decay rate if negative
  double damping_ratio = 1.0;                   // min over roots of -Re/|lambda| (1 for real roots)
  double beta_ddot = 0.0;                       // wheel acceleration at the equilibrium
  // Holding the wheel still on the slope (beta'' = 0) with PD + h0 (ERRATA.md 2.4):
  // h* = gamma sin eps / c_b, sin alpha* = c_a h*, h0 = h* - k1 alpha*.
  double holding_torque = 0.0;
  double holding_alpha = 0.0;
  double holding_h0 = 0.0;
  bool found = false;  // an equilibrium near upright exists
  std::string message;
};

Linearization Linearize(const Model& model, const Controller& controller);

// The closed-form PID cubic on flat ground: S = p + q, [1, k2 S, k1 S - zeta/2 - 1, k3 S].
std::vector<double> PidCharacteristicPolynomial(const Model& model, const Gains& gains);

// Roots of a polynomial (highest degree first) by the companion matrix, largest real part first.
std::vector<std::complex<double>> PolynomialRoots(const std::vector<double>& coefficients);

}  // namespace wip
