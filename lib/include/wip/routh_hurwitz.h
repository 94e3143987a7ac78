// The Routh-Hurwitz test for a real polynomial of any degree, numerically, with its exceptional
// cases, and the closed-form PID conditions on the gains (ERRATA rows 8, 51).
#pragma once

#include <string>
#include <vector>

#include "wip/control.h"
#include "wip/model.h"

namespace wip {

struct RouthResult {
  std::vector<std::vector<double>> array;  // rows s^n ... s^0 (exceptional entries replaced)
  int sign_changes = 0;      // in the first column: the number of roots with Re > 0
  bool hurwitz = false;      // every root has Re < 0
  bool zero_first_element = false;  // a row started with 0 (replaced by eps -> 0+)
  bool zero_row = false;     // a whole row vanished (replaced by the auxiliary derivative):
                             // roots symmetric about the origin, some possibly on the axis
  std::string note;
};

// coefficients: highest degree first, a_n != 0. A negative leading coefficient is normalised.
RouthResult RouthHurwitz(const std::vector<double>& coefficients);

// The PID cubic on flat ground, in closed form (ERRATA.md 2.5, S = p + q):
//   Hurwitz <=> k2 > 0, k3 > 0, k3 < k2 (k1 S - zeta/2 - 1) (which forces k1 > k1_min).
struct PidConditions {
  double s = 0.0;
  double k1_min = 0.0;   // (zeta/2 + 1)/S
  double k3_max = 0.0;   // k2 (k1 S - zeta/2 - 1)
  bool k2_positive = false;
  bool k1_above_min = false;
  bool k3_positive = false;
  bool k3_below_max = false;
  bool hurwitz = false;          // all of the above
  // The paper's conditionsForStabilityPID: s k1 > zeta/2 + 1 and 0 < k3 < k2 s.
  double paper_k3_max = 0.0;     // k2 S
  bool paper_condition = false;
  bool paper_agrees = false;     // the paper's verdict equals the exact one
};
PidConditions PidStabilityConditions(const Model& model, const Gains& gains);
// The paper's printed characteristic polynomial of the PID loop, k1 lost (ERRATA.md row 50):
// lambda^3 + k2 S lambda^2 + (S - zeta/2 - 1) lambda + k3 S, highest degree first.
std::vector<double> PaperPidPolynomial(const PidConditions& conditions, const Gains& gains,
                                       double zeta);

}  // namespace wip
