// The multiple-shooting problem of a fit (shooting.cc, the only file that calls Ceres): its data,
// its nodes, the solve and the linearization at its solution, and the constrained problem's
// Gauss-Newton polish and covariance built on that linearization (constrained.cc).
//
// Each log is cut into segments; a segment's initial state (its node) is a parameter block, and
// its residuals are the samples' model - data, divided by the signal's sigma, plus the continuity
// defect to the next node, weighted kContinuityRatio times the heaviest signal's 1/sigma (fit.cc)
// so that at the solution the defects are a thousandth of the noise.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "identify/flow.h"
#include "identify/identify_internal.h"
#include "wip/identify.h"

namespace ceres {
class Problem;
}  // namespace ceres

namespace wip::identify_detail {

// The logs' data and the weights of the current solve.
struct LogData {
  RunLog log;  // dimensionless
  std::vector<double> weight;  // the robust loss's per-sample weight
};
struct Data {
  Layout layout;
  std::vector<LogData> logs;
  double step = 0.02;
  // sigma of alpha, beta, alpha_dot, beta_dot (the residuals are divided by them)
  std::array<double, 4> sigma{1.0, 1.0, 1.0, 1.0};
  double continuity_weight = 1.0;  // of a defect, per unit of state
  const Cancel* cancel = nullptr;  // none: not cancellable (ShootLog)
};

struct Shooting {
  std::vector<std::vector<size_t>> starts;  // per log, the segments' first samples
  std::vector<std::vector<Vec<double>>> nodes;
};

// The domain an estimate is held to (limits.h): zeta and rho in [kMinRatio, kMaxRatio], nu in
// [0, kMaxNu], the motor factor in (0, 1e3], the gains and h0 in [-kMaxGain, kMaxGain].
std::pair<double, double> DomainOf(FitParameter p);

// The Ceres problem of the last solve, kept for the linearizations after it.
struct ShootingProblem {
  ShootingProblem();
  ~ShootingProblem();
  std::unique_ptr<ceres::Problem> problem;
};

// How a solve ended: its Ceres iterations, Ceres's termination (CONVERGENCE, NO_CONVERGENCE or
// a failure) and message.
struct SolveEnd {
  int iterations = 0;
  FitTermination termination = FitTermination::kFailure;
  std::string message;
};

// Builds the problem over `nodes` and solves it; theta and nodes are updated in place, the
// problem kept in `kept`. A cancellation throws wip::cancelled once Ceres has stopped.
SolveEnd Solve(const Data& data, std::vector<double>* theta, Shooting* s, int max_iterations,
               ShootingProblem* kept);

// The robust loss's per-sample weight by iteratively reweighted least squares: Ceres's loss
// (Huber, Cauchy), the weight rho'(s) at s = (r/sigma)^2 of the sample's worst signal. `all`:
// the residuals of every sample (Residuals::all), the logs' in order.
void WeighByLoss(FitLoss loss, const std::vector<std::array<double, 4>>& all, Data* data);

// The problem linearized at its current point: the data rows (residuals r, Jacobian [D_F D_N]) and
// the defect rows (c, [C_F C_N]) of the Jacobian Ceres evaluates, sparse. Its columns (theta where
// anything physical is fitted, then each log's nodes in order, in their tangent space: 4 per node
// where A is held) are split into the free variables F (theta, then each log's first node) and the
// later nodes N (each log's nodes 2.. in order); the defects' rows of A, identically zero where A is
// held, are dropped. Defect k of a log is (minus) the identity in node k+1, so C_N is square, block
// lower-bidiagonal and invertible: the constraints fix N given F, and F's covariance is the fit's.
struct LinearizedProblem {
  Eigen::SparseMatrix<double> DF, DN, CF, CN;
  Eigen::VectorXd r, c;
  std::vector<long> place;  // each Jacobian column's index in [F, N]
  double cost = 0.0;  // Ceres's, of the penalised problem
};
// None where the residuals or the Jacobian fail to evaluate.
std::optional<LinearizedProblem> LinearizeProblem(ShootingProblem* problem, const Data& data,
                                                  std::vector<double>* theta, Shooting* s);

// Gauss-Newton steps of the constrained problem (min |r + D d|^2 with c + C d = 0), from the
// solution of the penalised one (constrained.cc).
void ConstrainedGaussNewton(ShootingProblem* problem, const Data& data, std::vector<double>* theta,
                            Shooting* s, int steps);
// The covariance of the free variables F (theta, then each log's first node, as
// LinearizedProblem's) under the continuity constraints (constrained.cc); none when it is singular
// to working precision.
std::optional<Eigen::MatrixXd> ConstrainedCovariance(ShootingProblem* problem, const Data& data,
                                                     std::vector<double>* theta, Shooting* s);

}  // namespace wip::identify_detail
