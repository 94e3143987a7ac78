// Equilibria of the reduced flow on a straight path (flat ground, incline), with a guarantee that
// none is missed in the interval, their types, energy levels and wheel accelerations, and the
// analytic pitchfork threshold. A part of the core (Eigen and Boost): Jets (ceres/jet.h, header
// only) give exact Jacobians here and in uneven.cc and soft/model.cc; the folds, which need Ceres'
// solver, are folds.h, a layer above.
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

}  // namespace wip
