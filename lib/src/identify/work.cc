// The work of a fit bounded before it starts (identify_internal.h; README "Limits"): the
// integration, the linear algebra of each Ceres iteration and of the covariance, and the memory
// of the dense matrices, all estimated from the logs and the options alone.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "identify/identify_internal.h"
#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/limits.h"

namespace wip::identify_detail {
namespace {

// The unit of work: one Runge-Kutta 4 step in doubles (about 1 us here). A step on the fit's Jets
// costs kJetLanes of them (the value and 16 derivatives; measured 17-22 us a Jet step on a loaded
// 2-core machine), and kFlopsPerUnit flops of dense linear algebra one (Eigen's blocked QR at a
// few GFlop/s: a 1601-sample log of 4 signals in 32 segments, 6559 x 129, costs about what its
// 3200 Jet steps do).
constexpr double kJetLanes = 17.0;
constexpr double kFlopsPerUnit = 5e3;
constexpr int kStateSize = 5;  // a defect's rows

}  // namespace

double StepsBetween(double dt, double step) {
  return std::max(1.0, std::ceil(dt / step - 1e-9));
}

Work EstimateWork(const std::vector<RunLog>& logs, const IdentifyOptions& options,
                  const std::vector<size_t>& segments, int theta, int node) {
  Work w;
  for (size_t li = 0; li < logs.size(); ++li) {
    const RunLog& log = logs[li];
    for (size_t i = 0; i + 1 < log.size(); ++i) w.steps += StepsBetween(log.time[i + 1] - log.time[i], options.step);
    const double signals = 2.0 + (log.alpha_dot.empty() ? 0.0 : 1.0) + (log.beta_dot.empty() ? 0.0 : 1.0);
    const double s = static_cast<double>(segments[li]);
    w.rows += static_cast<double>(log.size()) * signals + (s - 1.0) * kStateSize;
    w.defects += (s - 1.0) * kStateSize;
    w.unknowns += s * node;
  }
  w.unknowns += theta;
  const double solves = options.loss == FitLoss::kSquared ? 3.0 : 7.0;
  w.iterations = solves * options.max_iterations;
  const double P = w.unknowns, R = w.rows, d = w.defects;
  const double kept = std::max(1.0, P - d);  // the null space of the continuity constraints
  // Dense QR of the Jacobian (2 R P^2), or sparse normal Cholesky: each row touches theta and two
  // nodes, the nodes' blocks banded.
  const double row = theta + 2.0 * node;
  w.solve = (P <= kDenseUnknowns ? 2.0 * R * P * P : R * row * row + P * row * row) / kFlopsPerUnit;
  // Each linearisation: QR of C^T and its Q (4 P^2 d), D Z and its QR (2 R P kept), the SVD of
  // the reduced normal matrix (kept^3).
  w.covariance = 11.0 * (4.0 * P * P * d + 2.0 * R * P * kept + 10.0 * kept * kept * kept) / kFlopsPerUnit;
  w.work = w.iterations * (kJetLanes * w.steps + w.solve) + w.covariance;
  // D and C (R P), Q and Z (2 P^2), D Z (R kept), Ceres's dense Jacobian (R P) where it is dense.
  w.bytes = 8.0 * (R * P + 2.0 * P * P + R * kept + (P <= kDenseUnknowns ? R * P : 0.0));
  return w;
}

void RequireWork(const Work& w, const IdentifyOptions& options) {
  if (w.bytes > kMaxIdentifyBytes) {
    throw invalid_choice(
        "data", fmt::format("the fit's dense matrices would hold about {:.3g} GB ({:.4g} residual rows "
                            "x {:.4g} unknowns): allowed at most {:g} GB (fewer logs, samples or "
                            "{})", w.bytes / 1e9, w.rows, w.unknowns, kMaxIdentifyBytes / 1e9,
                            FieldMention("segments")));
  }
  limits::RequireMemory("data", w.bytes);
  if (!(w.work <= limits::kMaxIdentifyWork)) {
    const bool integration = w.iterations * kJetLanes * w.steps >= w.iterations * w.solve + w.covariance;
    throw invalid_choice(
        integration ? "step" : "data",
        fmt::format("the fit's work is estimated at {:.3g} units ({:.4g} Ceres iterations allowed x "
                    "({:.4g} RK4 steps at step = {:g}, {:g} units each, + {:.4g} of linear algebra) + "
                    "{:.4g} for the covariance; {:.4g} residual rows x {:.4g} unknowns): allowed at "
                    "most {:g} units, one RK4 step in doubles each (a "
                    "larger {}, fewer {} or {}, fewer or shorter logs)",
                    w.work, w.iterations, w.steps, options.step, kJetLanes, w.solve, w.covariance, w.rows,
                    w.unknowns, limits::kMaxIdentifyWork, FieldMention("step"),
                    FieldMention("max_iterations"), FieldMention("segments")));
  }
}

}  // namespace wip::identify_detail
