// The only file of the analysis layer that includes Ceres' solver (STYLE.md practice 8); the
// residual's Jacobian by Jets (AutoDiffCostFunction).
#include "wip/folds.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <ceres/ceres.h>
#include <fmt/format.h>

#include "wip/dynamics.h"
#include "wip/error.h"
#include "wip/limits.h"

namespace wip {
namespace {

// Folds exist only along the parameters of G (k2 moves no equilibrium, k3 only the integral).
void RequireFoldParameter(Parameter p) {
  if (!EntersStationaryFunction(p)) {
    throw invalid_argument("parameter", fmt::format("parameter = {} moves no equilibrium, so it has "
                                                    "no fold: allowed {}", ToString(p),
                                                    AllowedNames(kFoldParameterNames)));
  }
}

// A fold of the PD flow: G = 0 and G' = 0 (ERRATA.md 2.4) in (alpha, p), p the free parameter,
// both from dynamics.h StationaryTaylor on the flow with p as a Jet.
struct FoldResidual {
  Preset preset;
  double zeta, rho, eps, k1, h0;
  Parameter which;
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    const T alpha = x[0], p = x[1];
    const auto free_or = [&](Parameter w, double value) { return which == w ? p : T(value); };
    const BasicFlow<T> flow =
        FlowOf<T>(preset, free_or(Parameter::kZeta, zeta), free_or(Parameter::kRho, rho),
                  free_or(Parameter::kEps, eps), free_or(Parameter::kH0, h0),
                  free_or(Parameter::kK1, k1), T(0.0), T(0.0));
    const SecondOrder<T> g = StationaryTaylor(flow, alpha);
    residual[0] = g.value;
    residual[1] = g.first;
    return true;
  }
};

}  // namespace

Fold SolveFold(const Model& model, const Gains& gains, Parameter parameter,
               double parameter_guess, double alpha_guess) {
  RequireFoldParameter(parameter);
  RequireFinite("parameter_guess", parameter_guess);
  RequireFinite("alpha_guess", alpha_guess);
  double x[2] = {alpha_guess, parameter_guess};
  const FoldResidual residual{model.preset(), model.zeta(), model.rho(), model.eps(),
                              gains.k1,       gains.h0,     parameter};
  ceres::Problem problem;
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<FoldResidual, 2, 2>(
                               new FoldResidual(residual)),
                           nullptr, x);
  if (parameter == Parameter::kEps) {
    problem.SetParameterLowerBound(x, 1, -M_PI / 2);
    problem.SetParameterUpperBound(x, 1, M_PI / 2);
  }
  if (parameter == Parameter::kZeta || parameter == Parameter::kRho) {
    problem.SetParameterLowerBound(x, 1, 1e-12);
  }
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.function_tolerance = 1e-20;
  o.gradient_tolerance = 1e-20;
  o.parameter_tolerance = 1e-16;
  o.max_num_iterations = 200;
  o.logging_type = ceres::SILENT;
  ceres::Solver::Summary s;
  ceres::Solve(o, &problem, &s);
  Fold f;
  f.alpha = x[0];
  f.parameter = x[1];
  f.iterations = static_cast<int>(s.iterations.size());
  double r[2];
  residual(x, r);
  f.converged = s.IsSolutionUsable() && std::hypot(r[0], r[1]) < 1e-10;
  f.message = s.BriefReport();
  return f;
}

ThresholdFolds FindThresholdFolds(const Model& model, const Gains& gains) {
  Gains pd = gains;
  pd.k2 = 0.0;
  pd.k3 = 0.0;
  ThresholdFolds t;
  if (model.eps() != 0.0) {
    t.k1 = FindFolds(model, pd, Parameter::kK1, 0.0, 4.0 * K1Threshold(model) + 1.0,
                     kThresholdScanPoints);
  }
  t.eps = FindFolds(model.WithSurface(Flat{}), pd, Parameter::kEps, 0.0, M_PI / 2 - 1e-6,
                    kThresholdScanPoints);
  return t;
}

std::vector<Fold> FindFolds(const Model& model, const Gains& gains, Parameter parameter,
                            double lo, double hi, int scan_points) {
  RequireFoldParameter(parameter);
  RequireFinite("lo", lo);
  RequireFinite("hi", hi);
  if (scan_points < 2) throw invalid_argument("scan_points", "scan_points must be >= 2");
  auto roots_at = [&](double value) {
    Model m = model;
    Gains g = gains;
    g.k2 = 0.0;
    g.k3 = 0.0;
    Controller c = ControllerWith(g);
    Apply(parameter, value, &m, &c);
    EquilibriaOptions o;
    o.lo = -M_PI + 1e-9;
    o.hi = M_PI - 1e-9;
    std::vector<double> alphas;
    for (const auto& e : FindEquilibria(m, c, o).equilibria) alphas.push_back(e.alpha);
    return alphas;
  };
  std::vector<Fold> folds;
  std::vector<double> prev = roots_at(lo);
  for (int i = 1; i < scan_points; ++i) {
    const double v0 = lo + (hi - lo) * (i - 1) / (scan_points - 1);
    const double v1 = lo + (hi - lo) * i / (scan_points - 1);
    std::vector<double> cur = roots_at(v1);
    if (cur.size() != prev.size()) {
      const std::vector<double>& more = cur.size() > prev.size() ? cur : prev;
      // The two roots born (or about to die) at the fold are the closest adjacent pair.
      double guess = more.empty() ? 0.0 : more.front();
      double best = std::numeric_limits<double>::infinity();
      for (size_t j = 1; j < more.size(); ++j) {
        if (more[j] - more[j - 1] < best) {
          best = more[j] - more[j - 1];
          guess = 0.5 * (more[j] + more[j - 1]);
        }
      }
      Fold f = SolveFold(model, gains, parameter, 0.5 * (v0 + v1), guess);
      // Flat ground without h0 is mirror-symmetric, G(-alpha; -eps) = -G(alpha; eps): a solve
      // that lands on the mirror image of the bracketed fold is reflected back into the range.
      if (parameter == Parameter::kEps && gains.h0 == 0.0 && f.parameter < std::min(lo, hi)) {
        f.parameter = -f.parameter;
        f.alpha = -f.alpha;
      }
      const double span = std::fabs(v1 - v0);
      if (f.converged && f.parameter >= std::min(v0, v1) - span &&
          f.parameter <= std::max(v0, v1) + span && std::fabs(f.alpha) < M_PI) {
        folds.push_back(f);
      }
    }
    prev = std::move(cur);
  }
  return folds;
}

}  // namespace wip
