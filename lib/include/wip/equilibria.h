// Equilibria of the reduced flow on a straight path (flat ground, incline), with a guarantee that
// none is missed in the interval, their types, energy levels and wheel accelerations, the
// analytic pitchfork threshold, and folds (saddle-node points) located by solving G = G' = 0.
// Its source is the only file that uses Ceres' solver (least squares for the folds); Jets give
// exact Jacobians here and in uneven.cc and soft/model.cc.
#pragma once

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "wip/certify.h"
#include "wip/classify.h"
#include "wip/control.h"
#include "wip/model.h"
#include "wip/parameter.h"

namespace wip {

struct Equilibrium {
  double alpha = 0.0;
  double A = 0.0;  // integral state at the equilibrium (PID), 0 for PD
  EquilibriumType type = EquilibriumType::kNonHyperbolic;
  std::vector<std::complex<double>> eigenvalues;  // of the exact (Jet) Jacobian
  double energy = 0.0;     // conservation law at (alpha, 0) (ERRATA.md 2.4)
  double beta_ddot = 0.0;  // wheel acceleration there; zero only if the wheel can be held
  double stationary_slope = 0.0;  // G'(alpha); zero at a tangent root
  Enclosure enclosure;     // proved to hold exactly this one root of G (certify.h); or the
                           // undecided cell of a candidate double root
  bool certified = false;  // the enclosure is a proof of exactly one root
  bool tangent = false;    // an undecided cell (a double root at a fold): flagged, never lost
};

struct EquilibriaOptions {
  double lo = -M_PI;  // search interval for alpha, lo < hi
  double hi = M_PI;
  // The certified search of G's roots (certify.h): its first scan, refined until proved, its
  // smallest cell and its budget of cells. Its `odd` is the search's own (G is odd on flat ground
  // with h0 = 0 and phi = 0) and is not read.
  CertifyOptions certify{};
  // Rolling-resistance torque phi of a soft slip branch (SOFT.md), 0 elsewhere.
  double phi = 0.0;
  void Validate() const;
};

struct EquilibriaSummary {
  std::vector<Equilibrium> equilibria;  // sorted by alpha
  long function_evaluations = 0;
  long cells = 0;             // cells examined, refinements included
  long root_free_cells = 0;   // cells proved to hold no root
  std::vector<Enclosure> undecided;  // cells neither proved root-free nor single-root
  bool certified = false;     // every cell proved root-free or single-root: no undecided cell
  std::string message;
};

// All zeros of G(alpha) = N - 2 f (h0 + k1 alpha) - phi cos(theta) in [lo, hi] (PD, ERRATA.md 2.4),
// certified by interval arithmetic (CertifyRoots): every cell is proved root-free or to hold
// exactly one root, or is undecided and listed (and its G-extremum kept as a tangent candidate).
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

// Solves G(alpha; p) = 0, dG/dalpha = 0 with Ceres (Jet autodiff) from the initial guess, p one
// of k1, eps, h0, zeta, rho; the others keep the model's and the gains' values.
Fold SolveFold(const Model& model, const Gains& gains, Parameter parameter,
               double parameter_guess, double alpha_guess);

// Scans the parameter over [lo, hi] for a change in the number of equilibria in (-pi, pi) and
// solves each change exactly; empty when the count never changes.
std::vector<Fold> FindFolds(const Model& model, const Gains& gains, Parameter parameter,
                            double lo, double hi, int scan_points = 200);

// The folds that bound the PD thresholds at the gains' k1 (k2 and k3 do not enter), the one policy
// of `wip equilibria`, `wip sweep --quantity threshold` and the report: on an incline the
// saddle-nodes in k1 over [0, 4 k1* + 1]; on flat ground (the model's slope set to 0) the
// saddle-nodes in eps over [0, pi/2), the first of which is eps_max, the largest incline with three
// equilibria. Scanned at kThresholdScanPoints values, each change solved exactly.
inline constexpr int kThresholdScanPoints = 100;
struct ThresholdFolds {
  std::vector<Fold> k1;   // empty on flat ground
  std::vector<Fold> eps;
};
ThresholdFolds FindThresholdFolds(const Model& model, const Gains& gains);

}  // namespace wip
