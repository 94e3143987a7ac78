// The equilibria of soft ground (SOFT.md sections 2, D2-D4, D13): the slip branches', the blocked
// wheel's and the inclusion check, each certified where it is a root, and SoftEquilibria, which
// composes them in the one order both faces report them.
#pragma once

#include <complex>
#include <utility>
#include <vector>

#include "wip/enclosure.h"
#include "wip/control.h"
#include "wip/equilibria.h"
#include "wip/model.h"

namespace wip {

struct BranchEquilibrium {
  Equilibrium equilibrium;  // of the slip branch s (PD: alpha*; PID: alpha = 0 with A = A^s)
  bool is_virtual = false;  // beta'' has the wrong sign for the branch: it cannot persist there
};
std::vector<BranchEquilibrium> BranchEquilibria(const Model& model, const Controller& controller,
                                                int branch);

struct BlockedEquilibrium {
  double alpha = 0.0;                  // sin a = c_a k1 a (PD, wheel blocked)
  Enclosure enclosure;                 // proved to hold exactly this root (certify.h), or the
  bool certified = false;              //   undecided cell of a double root
  double required_friction = 0.0;      // |f| = |c_b h| there
  bool sticks = false;                 // required_friction <= nu
  std::vector<std::complex<double>> eigenvalues;  // of the blocked pendulum
};
// Eigenvalues of the blocked pendulum alpha'' = sin a - c_a (k1 a + k2 a') linearized at alpha.
std::vector<std::complex<double>> BlockedWheelEigenvalues(const Model& model,
                                                          const Controller& controller,
                                                          double alpha);
std::vector<BlockedEquilibrium> BlockedWheelEquilibria(const Model& model,
                                                       const Controller& controller);

// Is any branch fixed point an equilibrium of the inclusion? (SOFT.md D13: on a slip branch the
// wheel still decelerates; in stick the integral torque still tips the body.)
struct InclusionCheck {
  double A_branch = 0.0;             // A^+ (PID) or 0 (PD)
  double slip_beta_ddot = 0.0;       // beta'' at (0, 0, A^+) on SLIP(+1)
  double stick_alpha_ddot = 0.0;     // alpha'' at (0, 0, A^+) in STICK
  double f_over_nu = 0.0;            // f / nu there
  bool equilibrium_of_inclusion = false;
  std::vector<std::complex<double>> stick_roots;  // blocked-wheel (alpha, alpha', A) dynamics
};
InclusionCheck CheckBranchFixedPoint(const Model& model, const Controller& controller);

struct SoftEquilibriaSummary {
  std::vector<std::pair<int, BranchEquilibrium>> branches;  // (sgn beta', equilibrium), in order
  std::vector<BlockedEquilibrium> blocked_wheel;
  InclusionCheck branch_fixed_point;  // is the branch fixed point an equilibrium of the inclusion?
  bool certified = true;  // every branch and blocked-wheel root proved (undecided ones are listed)
};

// `branch` +1 or -1 for that slip branch alone, 0 for both (+1, then -1); else refused ("branch =
// 2 is out of range: allowed -1 or +1 (0 or none: both)").
SoftEquilibriaSummary SoftEquilibria(const Model& model, const Controller& controller, int branch);

}  // namespace wip
