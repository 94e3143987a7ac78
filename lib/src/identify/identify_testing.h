// Identification's hook for its tests (tests/identify_test.cc), a private header: not installed
// with identify.h, which a user of the fit reads.
#pragma once

#include <array>
#include <vector>

#include "wip/control.h"
#include "wip/identify.h"
#include "wip/model.h"

namespace wip {

namespace detail {
// The residuals (model - data of alpha and beta at each sample, unweighted) of `log` shot in one
// segment from `node` with the estimates `theta` (options.fit's entries other than
// initial_state, in the table's order), and their Jacobian, row-major, in (theta, node): the Jets
// the fit differentiates with, across the stick-slip events, for the tests to check against
// finite differences.
struct Shot {
  std::vector<double> residuals;
  std::vector<std::vector<double>> jacobian;  // [residual][theta..., alpha, alpha', beta, beta', A]
};
Shot ShootLog(const Model& model, const Controller& controller, const RunLog& log,
              const IdentifyOptions& options, const std::vector<double>& theta,
              const std::array<double, 5>& node);
}  // namespace detail

}  // namespace wip
