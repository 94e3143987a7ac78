// The private parts of identification shared by its files (identify.h): the cancellation of a fit
// (fit.cc, shooting.cc), the work bound checked before it (work.cc) and the statistics of its
// residuals and its termination (statistics.cc). The flow is flow.h, the shooting problem shooting.h.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <thread>
#include <vector>

#include "wip/identify.h"
#include "wip/parallel.h"

namespace wip::identify_detail {

// A cancellation of the fit (parallel.h): `progress` runs on the calling thread at each Ceres
// iteration and, from the segments' integration there, about ten times a second; a cancellation it
// requests sets `stop`, which every thread's integration reads at each sample (its residuals then
// fail to evaluate) and the iteration callback (shooting.cc) turns into SOLVER_ABORT.
struct Cancel {
  const ProgressCallback* progress = nullptr;
  std::thread::id caller = std::this_thread::get_id();
  mutable std::atomic<bool> stop{false};
  mutable std::chrono::steady_clock::time_point last{};
  mutable size_t done = 0, total = 1;

  void Report() const {
    if (progress != nullptr && *progress) (*progress)(done, total);
    if (CancelRequested()) stop.store(true);
  }
  bool Stopped() const {  // polled in the integration loop
    if (std::this_thread::get_id() == caller) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last > std::chrono::milliseconds(100)) {
        last = now;
        Report();
      }
    }
    return stop.load(std::memory_order_relaxed);
  }
  // Throws wip::cancelled, clearing the request, once the fit has stopped for it.
  void ThrowIfStopped() const {
    if (!stop.load()) return;
    ClearCancel();
    throw cancelled();
  }
};

// The Runge-Kutta 4 steps between two samples dt apart with steps of at most `step`: ceil(dt /
// step), at least 1, as a double (never cast before it is bounded: --step 1e-300 gives 1e298).
double StepsBetween(double dt, double step);

// The work of a fit, estimated from its inputs before any of it is done: the RK4 steps of one
// evaluation of every residual, the Jacobian's rows, unknowns and non-zeros, the Ceres iterations
// allowed (max_iterations per solve: 3 solves, 7 under a robust loss), each iteration's linear
// algebra and the covariance's (with the constrained Gauss-Newton polish, 11 sparse linearizations
// and KKT factorisations, and q solves for the covariance, q the free variables) in units of one RK4 step in doubles
// (one on Jets is 17), and the bytes of the matrices. work = iterations (17 steps + solve) +
// covariance.
struct Work {
  double steps = 0.0, rows = 0.0, unknowns = 0.0, defects = 0.0, nonzeros = 0.0, iterations = 0.0;
  double solve = 0.0, covariance = 0.0, work = 0.0, bytes = 0.0;
};
// segments: per log; theta: the columns of the physical estimates (0 when none); node: the
// columns of a node (4, or 5 where A is an unknown). Solves above kDenseUnknowns unknowns are
// sparse (shooting.cc's Solve).
inline constexpr double kDenseUnknowns = 300;
Work EstimateWork(const std::vector<RunLog>& logs, const IdentifyOptions& options,
                  const std::vector<size_t>& segments, int theta, int node);
// Throws wip::invalid_argument before any work when the estimate exceeds limits::kMaxIdentifyWork
// ("step" where the integration dominates, else "data"), or the matrices more than
// kMaxIdentifyBytes or half the memory available, each message with the estimate.
void RequireWork(const Work& w, const IdentifyOptions& options);
inline constexpr double kMaxIdentifyBytes = 2e9;

// The residual RMS of each signal the logs have and the Ljung-Box whiteness test of alpha and beta
// in each log (`all`: rows of alpha, beta, alpha_dot, beta_dot; NaN where a log has no such column),
// none of them where the residuals are not finite. warnings gets the verdict where it fails.
void ResidualStatistics(const std::vector<RunLog>& logs, const std::vector<std::array<double, 4>>& all,
                        const IdentifyOptions& options, IdentifySummary* result);

// A solve that ended in CONVERGENCE, NO_CONVERGENCE (its iteration budget) or failed (`solver`,
// as shooting.cc's Solve reads Ceres's); a fit whose residuals (`all`, as ResidualStatistics) are
// not finite failed whatever Ceres said.
FitTermination TerminationOf(FitTermination solver, const std::vector<std::array<double, 4>>& all);

// The noise of a signal seen in its second differences (white noise of sigma gives 6 sigma^2):
// the first sigma of a fit, before any residual.
double RoughSigma(const std::vector<const std::vector<double>*>& signals);

// sigma of each signal from the residuals (`all`, as ResidualStatistics): their rms, or under a
// robust loss 1.4826 times their median absolute value (the Gaussian sigma that outliers do not
// inflate); `previous` where a signal has fewer than two residuals.
std::array<double, 4> SigmaOf(const std::vector<std::array<double, 4>>& all,
                              const std::array<double, 4>& previous, bool robust);

}  // namespace wip::identify_detail
