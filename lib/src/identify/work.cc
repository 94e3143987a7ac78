// The work of a fit bounded before it starts (identify_internal.h; README "Limits"): the
// integration, the linear algebra of each Ceres iteration and of the covariance, and the memory
// of the matrices (the Jacobian's non-zeros, the sparse KKT matrix and its LU, the q x q
// covariance of the free variables), all estimated from the logs and the options alone.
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
constexpr double kSparseFlopsPerUnit = 5e2;  // sparse products at about a tenth of that rate
constexpr double kNonZeroBytes = 12.0;        // a value and its index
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
  // The free variables F, q of them (theta and each log's first node): the covariance's columns.
  const double q = std::max(1.0, P - d / kStateSize * node), data_rows = R - d;
  // Dense QR of the Jacobian (2 R P^2), or sparse normal Cholesky: each row touches theta and two
  // nodes, the nodes' blocks banded.
  const double row = theta + 2.0 * node;
  w.solve = (P <= kDenseUnknowns ? 2.0 * R * P * P : R * row * row + P * row * row) / kFlopsPerUnit;
  // The non-zeros of the Jacobian (a data row: theta and its node; a defect: theta and two nodes)
  // and of the KKT matrix [[D^T D, C^T], [C, 0]] (a node's rows: theta and three nodes) and its
  // LU (about twice that, theta's columns last).
  const double band = theta + node;
  w.nonzeros = data_rows * band + d * row;
  const double kkt = (P + d) * (theta + 3.0 * node), lu = 2.0 * kkt;
  // Each linearization (the polish's 10 and the covariance's): D^T D (2 data_rows band^2), the LU
  // (about 2 (P + d) (theta + 3 node)^2), its solves (2 lu each: one for the step; the
  // covariance's q and 100 power iterations), sparse.
  const double once = 2.0 * data_rows * band * band + 2.0 * (P + d) * (theta + 3.0 * node) * (theta + 3.0 * node);
  w.covariance = (11.0 * (once + 2.0 * lu) + (q + 100.0) * 2.0 * lu) / kSparseFlopsPerUnit;
  w.work = w.iterations * (kJetLanes * w.steps + w.solve) + w.covariance;
  // The Jacobian's non-zeros four times (Ceres's own, its CRS copy, the four blocks and their
  // triplets), D, D^T D and K with their triplets, the LU, Ceres's normal matrix and its factor
  // (2 P row), the covariance (q^2) and its panels (16 (P + d)), Ceres's dense Jacobian (R P)
  // where it is dense.
  w.bytes = kNonZeroBytes * (4.0 * w.nonzeros + 2.0 * w.nonzeros + 4.0 * kkt + lu + 2.0 * P * row) +
            8.0 * (q * q + 16.0 * (P + d) + (P <= kDenseUnknowns ? R * P : 0.0));
  return w;
}

void RequireWork(const Work& w, const IdentifyOptions& options) {
  if (w.bytes > kMaxIdentifyBytes) {
    throw invalid_choice(
        "data", fmt::format("the fit's matrices would hold about {:.3g} GB ({:.4g} residual rows x "
                            "{:.4g} unknowns, {:.4g} non-zeros): allowed at most {:g} GB (fewer logs, "
                            "samples or {})", w.bytes / 1e9, w.rows, w.unknowns, w.nonzeros,
                            kMaxIdentifyBytes / 1e9, FieldMention("segments")));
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
