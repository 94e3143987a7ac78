// Folds (saddle-node points) of the stationary equation, located by solving G = G' = 0: the
// analysis layer (wip::analysis), since its source is the only one there that uses Ceres' solver
// (least squares); the equilibria they bound are equilibria.h, in the core.
#pragma once

#include <string>
#include <vector>

#include "wip/control.h"
#include "wip/equilibria.h"
#include "wip/model.h"
#include "wip/parameter.h"

namespace wip {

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
