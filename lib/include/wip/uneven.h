// Uneven ground: a path of slope z(beta). The paper (section 3) asks when the pendulum can be held
// at a constant tilt alpha_s while the wheel rolls on the curve; the overdetermined system gives a
// condition on the curve (ERRATA row 18). With the tilt constant the control is a constant torque
// h_s = h0 + k1 alpha_s and the rows of ERRATA.md 2.2 give, generically (th = alpha_s - sigma z):
//   beta''   = B(beta) = (-gamma sin z + c_b h_s) / ((zeta + 2) rho)           (row 2)
//   beta'^2  = W(beta) = (sin alpha_s - c_a h_s - rho cos th B) / (sigma rho z' sin th)  (row 1)
// and the motion is consistent only where C(beta) = W'(beta) - 2 B(beta) = 0 (d beta'^2/d beta =
// 2 beta''), with W >= 0. The wheel can instead be held at rest where B = 0 and row 1 balances:
// sin alpha_s = c_a h_s and gamma sin z(beta*) = c_b h_s.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "wip/control.h"
#include "wip/model.h"

namespace wip {

struct CurveConditionValue {
  double beta = 0.0;
  double B = 0.0;          // wheel acceleration the tilt demands
  double W = 0.0;          // beta'^2 the tilt demands (nan where z' sin th = 0)
  double condition = 0.0;  // C = W' - 2 B; zero on a curve that admits the rolling motion
};

// The paper's curve condition at one point (exact derivative through a Jet in beta).
CurveConditionValue CurveCondition(const Model& model, const Gains& gains, double alpha_s,
                                   double beta);

struct RestPoint {
  double beta = 0.0;   // where the wheel stands
  Enclosure enclosure;  // proved to hold exactly this root of sin z(beta) = c_b h_s / gamma
  bool certified = false;
  double z = 0.0;      // path slope there
  std::vector<std::complex<double>> eigenvalues;  // of the full 2-DOF linearization (4x4)
  bool stable = false;                            // all real parts < 0
  double simulated_deviation = 0.0;  // max |alpha - alpha_s| + |beta - beta*| of a perturbed run
  bool simulation_confirms = false;  // the perturbed run shrinks (stable) or grows (unstable)
};

struct UnevenOptions {
  double beta_lo = -20.0, beta_hi = 20.0;  // wheel positions examined
  int grid = 2000;                         // cells of the root scan in beta
  double perturbation = 1e-6;              // initial offset of the confirming runs
  double tau = 200.0;                      // shortest confirming run
  void Validate() const;
};

struct UnevenSummary {
  std::vector<double> tilts;           // alpha_s with sin alpha_s = c_a (h0 + k1 alpha_s), |.|<pi/2
  std::vector<Enclosure> tilt_enclosures;  // each proved to hold exactly one tilt
  double alpha_s = 0.0;                // the tilt nearest upright (rest points are for it)
  double holding_torque = 0.0;         // h_s
  std::vector<RestPoint> rest_points;  // in [beta_lo, beta_hi]
  double moving_condition_max = 0.0;   // max |C| over the grid: the curve admits no rolling
  bool moving_condition_holds = false; //   motion at constant tilt unless this is ~0
  std::vector<Enclosure> undecided;    // cells of the tilt or rest-point search left unproved
  bool certified = false;              // every cell proved (needs the curve's enclosures)
  std::string message;
};

// Rest points and their stability (confirmed by simulation of the full model) and the rolling
// condition, for the PD controller on a curve.
UnevenSummary AnalyseUnevenGround(const Model& model, const Controller& controller,
                                  const UnevenOptions& options = {});

}  // namespace wip
