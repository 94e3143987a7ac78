// The equilibria of soft ground composed (SOFT.md sections 2, D2-D4, D13): the slip branches', the
// blocked wheel's and the inclusion check of soft.h, in the one order both faces report them.
#pragma once

#include <utility>
#include <vector>

#include "wip/control.h"
#include "wip/model.h"
#include "wip/soft.h"

namespace wip {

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
