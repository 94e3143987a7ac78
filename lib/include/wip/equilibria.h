// Equilibria of the reduced flow on a straight path (flat ground, incline), with a guarantee that
// none is missed in the interval, their types, energy levels and wheel accelerations, the
// analytic pitchfork threshold, and folds (saddle-node points) located by solving G = G' = 0.
// The only file that uses Ceres (least squares for the folds, Jets for exact Jacobians).
#pragma once

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "wip/classify.h"
#include "wip/control.h"
#include "wip/model.h"

namespace wip {

struct Equilibrium {
  double alpha = 0.0;
  double A = 0.0;  // integral state at the equilibrium (PID), 0 for PD
  EquilibriumType type = EquilibriumType::kNonHyperbolic;
  std::vector<std::complex<double>> eigenvalues;  // of the exact (Jet) Jacobian
  double energy = 0.0;     // conservation law at (alpha, 0) (ERRATA.md 2.4)
  double beta_ddot = 0.0;  // wheel acceleration there; zero only if the wheel can be held
  double stationary_slope = 0.0;  // G'(alpha); zero at a tangent root
  bool tangent = false;    // a double root (fold): flagged, never lost
};

struct EquilibriaOptions {
  double lo = -M_PI;  // search interval for alpha, lo < hi
  double hi = M_PI;
  int initial_grid = 64;          // cells of the first scan; refined until proved
  double min_cell = 1e-10;        // cells narrower than this are resolved as tangent candidates
  double tangent_tolerance = 1e-9;  // |G| at a local extremum of G that counts as a double root
  // Rolling-resistance torque phi of a soft slip branch (SOFT.md), 0 elsewhere.
  double phi = 0.0;
  void Validate() const;
};

struct EquilibriaSummary {
  std::vector<Equilibrium> equilibria;  // sorted by alpha
  long function_evaluations = 0;
  int cells = 0;          // grid cells examined, refinements included
  bool certified = true;  // every cell was proved root-free, single-root, or resolved tangent
  std::string message;
};

// All zeros of G(alpha) = N - 2 f (h0 + k1 alpha) - phi cos(theta) in [lo, hi] (PD, ERRATA.md 2.4).
// Proof of completeness: a cell [a, b] has no root when |G(a)| + |G(b)| > L1 (b - a), L1 a bound on
// |G'|; it has exactly one when G' cannot vanish (|G'(a)| + |G'(b)| > L2 (b - a), L2 a bound on
// |G''|) and G changes sign; otherwise it is bisected. Roots are polished to full precision.
// With k3 != 0 (PID) the equilibrium is alpha = 0 with the integral state A* that balances it.
EquilibriaSummary FindEquilibria(const Model& model, const Controller& controller,
                                 const EquilibriaOptions& options = {});

// Exact Jacobian of the reduced flow at (alpha, 0[, A]): 2x2 for PD, 3x3 (alpha, alpha', A) for
// PID, by Ceres Jets on the templated right-hand side.
std::vector<std::vector<double>> ReducedJacobian(const Model& model, const Controller& controller,
                                                 double alpha, double alpha_dot, double A,
                                                 double phi = 0.0);

// Horizontal pitchfork threshold k1* = (zeta + 2) / (2 (p + q)) (ERRATA row 25).
double K1Threshold(const Model& model);

// A fold (saddle-node) of the stationary equation: G = G' = 0 in (alpha, parameter).
struct Fold {
  double parameter = 0.0;  // the value of the free parameter at the fold
  double alpha = 0.0;
  bool converged = false;
  int iterations = 0;
  std::string message;
};
enum class FoldParameter { kK1, kEps, kH0, kZeta, kRho };

// Solves G(alpha; p) = 0, dG/dalpha = 0 with Ceres (Jet autodiff) from the initial guess, p one
// of k1, eps, h0, zeta, rho; the others keep the model's and the gains' values.
Fold SolveFold(const Model& model, const Gains& gains, FoldParameter parameter,
               double parameter_guess, double alpha_guess);

// Scans the parameter over [lo, hi] for a change in the number of equilibria in (-pi, pi) and
// solves each change exactly; empty when the count never changes.
std::vector<Fold> FindFolds(const Model& model, const Gains& gains, FoldParameter parameter,
                            double lo, double hi, int scan_points = 200);

}  // namespace wip
