// `wip identify` (identify.h), its driver: multiple shooting with Ceres over the full equations
// in six steps (Identify), each a function here over the fit's state (Fit).
//
// Each log is cut into segments (shooting.h); the estimates and their covariance are those of the
// continuous trajectory (the constrained problem) to the defects' weight, polished to it exactly
// (constrained.cc), and an open-loop unstable run (a replayed torque log) never has to be
// integrated from its first sample to its last. The flow, on doubles and on Jets, is flow.h; the
// statistics of the residuals statistics.cc; the bound on the work work.cc.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <fmt/format.h>

#include "identify/identify_internal.h"
#include "identify/shooting.h"
#include "wip/dynamics.h"
#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/identify.h"

namespace wip {
namespace identify_detail {
namespace {

constexpr double kContinuityRatio = 1e3;  // a defect's weight over the heaviest 1/sigma

// A first guess of each node: the data's alpha and beta, rates from the columns or central
// differences, A from the trapezoidal integral of alpha.
Vec<double> NodeGuess(const RunLog& log, size_t i, const std::vector<double>& integral) {
  const size_t n = log.size();
  const size_t a = i == 0 ? 0 : i - 1, b = i + 1 < n ? i + 1 : n - 1;
  const double dt = log.time[b] - log.time[a];
  Vec<double> y{};
  y[kAlpha] = log.alpha[i];
  y[kBeta] = log.beta[i];
  y[kAlphaDot] = log.alpha_dot.empty() ? (log.alpha[b] - log.alpha[a]) / dt : log.alpha_dot[i];
  y[kBetaDot] = log.beta_dot.empty() ? (log.beta[b] - log.beta[a]) / dt : log.beta_dot[i];
  y[kIntegral] = integral[i];
  return y;
}

// A defect's weight: `ratio` over the smallest sigma of the signals the logs have.
double ContinuityWeight(const std::array<double, 4>& sigma, bool alpha_dot, bool beta_dot,
                        double ratio) {
  double smallest = std::min(sigma[0], sigma[1]);
  if (alpha_dot) smallest = std::min(smallest, sigma[2]);
  if (beta_dot) smallest = std::min(smallest, sigma[3]);
  return ratio / smallest;
}

// The model - data of every sample at the current estimates, each segment from its own node:
// rows (alpha, beta) and, where the log has them, the rates.
struct Residuals {
  std::vector<ResidualRow> rows;
  std::vector<std::array<double, 4>> all;  // alpha, beta, alpha_dot, beta_dot (NaN: none)
};
Residuals Evaluate(const Data& data, const std::vector<double>& theta, const Shooting& s) {
  Residuals out;
  const Layout& L = data.layout;
  const Values<double> v = Unpack(L, theta.data());
  for (size_t li = 0; li < data.logs.size(); ++li) {
    const RunLog& log = data.logs[li].log;
    const std::vector<size_t>& starts = s.starts[li];
    for (size_t k = 0; k < starts.size(); ++k) {
      const size_t begin = starts[k], end = k + 1 < starts.size() ? starts[k + 1] : log.size();
      Dynamics<double> d = MakeDynamics(L, v);
      Vec<double> y = s.nodes[li][k];
      if (!L.integral) y[kIntegral] = 0.0;
      d.t0 = log.time[begin];
      d.t1 = begin + 1 < log.size() ? log.time[begin + 1] : log.time[begin];
      if (L.replay) d.u0 = d.u1 = log.torque[begin];
      d.mode = InitialMode(d, y, log.time[begin]);
      if (d.mode == 0) y[kBetaDot] = 0.0;
      for (size_t i = begin; i < end; ++i) {
        const double nan = std::nan("");
        out.all.push_back({y[kAlpha] - log.alpha[i], y[kBeta] - log.beta[i],
                           log.alpha_dot.empty() ? nan : y[kAlphaDot] - log.alpha_dot[i],
                           log.beta_dot.empty() ? nan : y[kBetaDot] - log.beta_dot[i]});
        out.rows.push_back({static_cast<int>(li), log.time[i], y[kAlpha] - log.alpha[i],
                            y[kBeta] - log.beta[i], data.logs[li].weight[i]});
        if (i + 1 < end) Propagate(&d, v, L, log, i, data.step, &y);
      }
    }
  }
  return out;
}

// The name of a node's component k as an estimate (initial_state).
std::string StateName(int k) {
  static const char* const names[] = {"alpha0", "alpha_dot0", "beta0", "beta_dot0", "A0"};
  return names[k];
}

// The segments of a log: options.segments, or one per 50 samples (at most 32), or with a replayed
// torque one per unit of tau (at most 256); more than a quarter of the samples is refused.
size_t SegmentsOf(const RunLog& log, const Layout& L, const IdentifyOptions& options) {
  const size_t n = log.size();
  const size_t most = std::max<size_t>(1, n / 4);
  if (options.segments > 0) {
    if (static_cast<size_t>(options.segments) > most) {
      throw invalid_argument("segments", fmt::format("segments = {} is out of range for {} ({} samples): "
                                                     "allowed [1, {}], a quarter of the samples",
                                                     options.segments, log.source, n, most));
    }
    return static_cast<size_t>(options.segments);
  }
  const double duration = log.time.back() - log.time.front();
  const size_t wanted = L.replay ? static_cast<size_t>(std::ceil(duration)) : n / 50;
  return std::min(std::clamp<size_t>(wanted, 1, L.replay ? 256 : 32), most);
}

// Each log's segments, every bound on the work checked before any of it: the residuals against
// the unknowns, then the work and memory the fit would take (identify_internal.h).
std::vector<size_t> SegmentsBounded(const std::vector<RunLog>& logs, const Layout& L,
                                    const IdentifyOptions& options) {
  size_t residuals = 0, samples = 0;
  const size_t unknowns = L.physical.size() + logs.size() * (L.integral ? 5 : 4);
  for (const RunLog& log : logs) {
    samples += log.size();
    residuals += log.size() * static_cast<size_t>(SignalCount(log));
  }
  if (residuals <= unknowns) {
    const RunLog& log = logs.back();
    throw invalid_argument("data", fmt::format("{}:{}: {} samples give {} residuals, too few for the "
                                               "{} unknowns asked (the estimates and each log's "
                                               "initial state): allowed more residuals than unknowns",
                                               log.source, log.line.back(), samples, residuals,
                                               unknowns));
  }
  std::vector<size_t> segments;
  for (const RunLog& log : logs) segments.push_back(SegmentsOf(log, L, options));
  const int theta = L.physical.empty() ? 0 : L.theta_size();
  RequireWork(EstimateWork(logs, options, segments, theta, L.integral ? kFullDim : kFullDim - 1), options);
  return segments;
}

// A fit between its steps: the problem's data and nodes, the estimates, the last solve (its
// problem kept for the linearizations after it) and the residuals at the current estimates.
struct Fit {
  Data data;
  Shooting s;
  std::vector<double> theta;
  ShootingProblem problem;
  SolveEnd solved;
  Residuals r;
};

// The first guess: each log's segments and their nodes from the data, sigma from the data's second
// differences with a defect weighted as a sample (the first solve's nodes move freely towards
// the trajectory; the later ones hold them to it, kContinuityRatio), theta the model's values.
void FirstGuess(const std::vector<RunLog>& logs, const std::vector<size_t>& segments, Fit* fit) {
  Data& data = fit->data;
  for (size_t li = 0; li < logs.size(); ++li) {
    const RunLog& log = logs[li];
    data.logs.push_back({log, std::vector<double>(log.size(), 1.0)});
    const size_t n = log.size();
    const size_t segment_count = segments[li];
    std::vector<double> integral(n, 0.0);
    for (size_t i = 1; i < n; ++i) {
      integral[i] = integral[i - 1] + 0.5 * (log.alpha[i] + log.alpha[i - 1]) * (log.time[i] - log.time[i - 1]);
    }
    std::vector<size_t> starts;
    std::vector<Vec<double>> nodes;
    for (size_t k = 0; k < segment_count; ++k) {
      starts.push_back(k * n / segment_count);
      nodes.push_back(NodeGuess(log, starts.back(), integral));
    }
    fit->s.starts.push_back(starts);
    fit->s.nodes.push_back(nodes);
  }
  std::vector<const std::vector<double>*> a, b, ad, bd;
  for (const RunLog& log : logs) {
    a.push_back(&log.alpha);
    b.push_back(&log.beta);
    if (!log.alpha_dot.empty()) ad.push_back(&log.alpha_dot);
    if (!log.beta_dot.empty()) bd.push_back(&log.beta_dot);
  }
  data.sigma = {RoughSigma(a), RoughSigma(b), RoughSigma(ad), RoughSigma(bd)};
  data.continuity_weight = ContinuityWeight(data.sigma, !ad.empty(), !bd.empty(), 1.0);
  const Layout& L = data.layout;
  fit->theta.assign(static_cast<size_t>(L.theta_size()), 0.0);
  const double v[] = {L.zeta, L.rho, L.nu, 1.0, L.k1, L.k2, L.k3, L.h0};
  for (size_t i = 0; i < L.physical.size(); ++i) fit->theta[i] = v[static_cast<int>(L.physical[i])];
}

// One Ceres solve from the current nodes and estimates, its iterations counted in the result.
void SolveFromNodes(const IdentifyOptions& options, Fit* fit, IdentifySummary* result) {
  fit->solved = Solve(fit->data, &fit->theta, &fit->s, options.max_iterations, &fit->problem);
  result->iterations += fit->solved.iterations;
}

// Step 2: rounds (2, or 6 under a robust loss) of sigma from the residuals, the defects' weight
// at kContinuityRatio, the loss's weights (iteratively reweighted least squares) and the solve
// again; the residuals of the last solve in fit->r.
void Reweighted(const IdentifyOptions& options, Fit* fit, IdentifySummary* result) {
  const bool robust = options.loss != FitLoss::kSquared;
  const int rounds = robust ? 6 : 2;
  bool has_alpha_dot = false, has_beta_dot = false;
  for (const LogData& ld : fit->data.logs) {
    has_alpha_dot = has_alpha_dot || !ld.log.alpha_dot.empty();
    has_beta_dot = has_beta_dot || !ld.log.beta_dot.empty();
  }
  Data& data = fit->data;
  fit->r = Evaluate(data, fit->theta, fit->s);
  for (int round = 0; round < rounds; ++round) {
    data.sigma = SigmaOf(fit->r.all, data.sigma, robust);
    data.continuity_weight = ContinuityWeight(data.sigma, has_alpha_dot, has_beta_dot, kContinuityRatio);
    WeighByLoss(options.loss, fit->r.all, &data);
    SolveFromNodes(options, fit, result);
    fit->r = Evaluate(data, fit->theta, fit->s);
  }
}

// Step 3: the constrained problem's own solution from the penalised one's (constrained.cc), its
// residuals and the fit's termination.
void Constrained(Fit* fit, IdentifySummary* result) {
  ConstrainedGaussNewton(&fit->problem, fit->data, &fit->theta, &fit->s, 10);
  fit->data.cancel->ThrowIfStopped();
  fit->r = Evaluate(fit->data, fit->theta, fit->s);
  result->termination = TerminationOf(fit->solved.termination, fit->r.all);
  result->segments = static_cast<int>(fit->s.starts.front().size());
}

// Step 4: the estimates and their covariance, that of the constrained problem (the defects zero)
// from the Jacobian Ceres evaluates at the solution (ConstrainedCovariance); the correlations
// and standard deviations where it is not singular, else a warning.
void Estimates(const IdentifyOptions& options, Fit* fit, IdentifySummary* result) {
  const Layout& L = fit->data.layout;
  std::vector<int> columns;  // each estimate's index among the free variables (theta, first nodes)
  const int theta_columns = L.physical.empty() ? 0 : L.theta_size();
  const int node_columns = L.integral ? kFullDim : kFullDim - 1;
  for (size_t i = 0; i < L.physical.size(); ++i) {
    result->estimates.push_back({std::string(ToString(L.physical[i])), fit->theta[i], std::nullopt});
    columns.push_back(static_cast<int>(i));
  }
  if (std::find(options.fit.begin(), options.fit.end(), FitParameter::kInitialState) != options.fit.end()) {
    int offset = theta_columns;
    for (size_t li = 0; li < fit->s.nodes.size(); ++li) {
      for (int k = 0; k < node_columns; ++k) {
        const std::string suffix = li == 0 ? "" : fmt::format("_{}", li + 1);
        result->estimates.push_back({StateName(k) + suffix, fit->s.nodes[li][0][k], std::nullopt});
        columns.push_back(offset + k);
      }
      offset += node_columns;
    }
  }
  if (columns.empty() || result->termination == FitTermination::kFailure) return;
  const std::optional<Eigen::MatrixXd> c = ConstrainedCovariance(&fit->problem, fit->data, &fit->theta, &fit->s);
  if (!c) {
    fit->data.cancel->ThrowIfStopped();
    result->warnings.push_back("the covariance is rank-deficient: the data do not determine every "
                               "estimate (no standard deviations)");
    return;
  }
  const size_t m = columns.size();
  result->correlation.assign(m, std::vector<double>(m, 0.0));
  for (size_t i = 0; i < m; ++i) {
    const double vi = (*c)(columns[i], columns[i]);
    result->estimates[i].std = std::sqrt(std::max(0.0, vi));
    for (size_t j = 0; j < m; ++j) {
      const double d = std::sqrt(vi * (*c)(columns[j], columns[j]));
      result->correlation[i][j] = d > 0 ? (*c)(columns[i], columns[j]) / d : (i == j ? 1.0 : 0.0);
    }
  }
}

// Step 6: the model and the controller with the estimates in place.
void FittedModel(const Model& model, const Controller& controller, const Fit& fit,
                 IdentifySummary* result) {
  const Values<double> v = Unpack(fit.data.layout, fit.theta.data());
  Surface surface = model.surface();
  if (fit.data.layout.soft) surface = Soft{v.nu};
  try {
    result->model = Model(Params(v.zeta, v.rho), model.preset(), surface);
  } catch (const invalid_argument& e) {  // the estimates are held to the domains; a last guard
    result->model = model;
    result->termination = FitTermination::kFailure;
    result->warnings.push_back(std::string("the estimates left the model's domain: ") + e.what());
  }
  result->controller = controller;
  result->controller.gains = {v.k1, v.k2, v.k3, v.h0};
}

}  // namespace

// flow.h: every refusal of the options against the model and the logs, before any work.
Layout BuildLayout(const Model& model, const Controller& controller, const std::vector<RunLog>& logs,
                   const IdentifyOptions& options) {
  options.Validate();
  if (logs.empty()) throw invalid_choice("data", "no log given: allowed one or more " + FieldMention("data", {"LOG.csv"}));
  if (model.curve() != nullptr) {
    throw invalid_argument("surface", "surface = 'curve' is not identifiable: allowed flat, incline or soft");
  }
  for (const RunLog& log : logs) {  // a log built in code is held to what ReadRunLog checks
    const size_t n = log.size();
    const bool sizes = log.alpha.size() == n && log.beta.size() == n && log.line.size() == n &&
                       (log.alpha_dot.empty() || log.alpha_dot.size() == n) &&
                       (log.beta_dot.empty() || log.beta_dot.size() == n) &&
                       (log.torque.empty() || log.torque.size() == n);
    bool increasing = n >= 2;
    for (size_t i = 1; i < n; ++i) increasing = increasing && log.time[i] > log.time[i - 1];
    if (!sizes || !increasing) {
      throw invalid_argument("data", fmt::format("{}: a log with too few samples, columns of "
                                                 "unequal lengths or time not increasing: allowed "
                                                 "at least two samples, columns of one length and "
                                                 "strictly increasing time",
                                                 log.source));
    }
    if (!log.dimensionless) throw std::logic_error("Identify: a log not in tau (ToDimensionless)");
  }
  const auto fits = [&](FitParameter p) {
    return std::find(options.fit.begin(), options.fit.end(), p) != options.fit.end();
  };
  Layout L;
  for (FitParameter p : options.fit) {
    if (p != FitParameter::kInitialState) L.physical.push_back(p);
  }
  L.preset = model.preset();
  L.soft = model.is_soft();
  L.eps = model.eps();
  L.zeta = model.zeta();
  L.rho = model.rho();
  L.nu = model.nu();
  L.k1 = controller.gains.k1;
  L.k2 = controller.gains.k2;
  L.k3 = controller.gains.k3;
  L.h0 = controller.gains.h0;
  L.saturated = controller.torque_limit.has_value();
  L.torque_limit = controller.torque_limit.value_or(0.0);
  if (fits(FitParameter::kNu) && !L.soft) {
    throw invalid_choice("fit", "fit names nu but surface is not 'soft': allowed nu only with " +
                                   FieldMention("surface", {"soft"}));
  }
  if (fits(FitParameter::kRho) && options.rho_sets_torque_unit) {
    throw invalid_choice("fit", "fit names rho, but the robot file's r and l also set the torque "
                                  "unit U = 2 M r g of its gains and logged torques: allowed rho with " +
                                      FieldMention("model", {"physical-l"}) + " (U = 2 M l g), or without a robot file");
  }
  const bool replay = !logs.front().torque.empty();
  for (const RunLog& log : logs) {
    if (log.torque.empty() != replay) continue;  // like the first
    throw invalid_argument("data", fmt::format("{}:{}: this log {} a torque column and the first "
                                               "({}) {}: allowed all logs with one or none",
                                               log.source, log.line.front(),
                                               replay ? "has no" : "has", logs.front().source,
                                               replay ? "has" : "has none"));
  }
  L.replay = replay;
  if (replay) {
    for (FitParameter g : {FitParameter::kK1, FitParameter::kK2, FitParameter::kK3}) {
      if (fits(g)) {
        throw invalid_argument("fit", fmt::format("fit names {} but the logs give the torque, so the "
                                                  "control law is not used: allowed zeta, rho, nu, "
                                                  "motor_gain, h0, initial_state", ToString(g)));
      }
    }
  }
  L.integral = !replay && (fits(FitParameter::kK3) || L.k3 != 0.0);
  return L;
}

}  // namespace identify_detail

using namespace identify_detail;  // the flow, the shooting problem and the steps above

IdentifySummary Identify(const Model& model, const Controller& controller,
                         const std::vector<RunLog>& logs, const IdentifyOptions& options,
                         const ProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  Fit fit;
  fit.data.layout = BuildLayout(model, controller, logs, options);
  fit.data.step = options.step;
  const std::vector<size_t> segments = SegmentsBounded(logs, fit.data.layout, options);
  Cancel cancel;
  cancel.progress = &progress;
  cancel.total = static_cast<size_t>(options.max_iterations) * (options.loss == FitLoss::kSquared ? 3 : 7);
  fit.data.cancel = &cancel;
  FirstGuess(logs, segments, &fit);

  IdentifySummary result;
  // 1. Multiple shooting from the data's nodes.
  SolveFromNodes(options, &fit, &result);
  // 2. sigma from the residuals, the loss's weights by iteratively reweighted least squares
  // (Ceres's loss: the weight rho'(s) at s = (r/sigma)^2), and the solve again.
  Reweighted(options, &fit, &result);
  // 3. The constrained problem's own solution, from the penalised one's.
  Constrained(&fit, &result);
  // 4. The estimates and their covariance: that of the constrained problem (the defects zero),
  // from the Jacobian Ceres evaluates at the solution (ConstrainedCovariance).
  Estimates(options, &fit, &result);
  // 5. Residual RMS per signal and the whiteness test (none of them where the fit failed).
  ResidualStatistics(logs, fit.r.all, options, &result);
  if (!result.converged()) {
    result.warnings.push_back(fmt::format("the fit did not converge ({}): {}", ToString(result.termination),
                                          fit.solved.message));
  }
  // 6. The model with the estimates in place.
  FittedModel(model, controller, fit, &result);
  result.residuals = std::move(fit.r.rows);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void IdentifyOptions::Validate() const {
  if (fit.empty()) throw invalid_argument("fit", "fit is empty: allowed a list of " + AllowedNames(kFitParameterNames));
  if (segments < 0 || segments > 100000) {
    throw invalid_argument("segments", fmt::format("segments = {} is out of range: allowed 0 (one per "
                                                   "50 samples) or [1, 100000]", segments));
  }
  RequireInRange("step", step, 0.0, 1.0, false, true);
  RequireInRange("max_iterations", max_iterations, 1, 10000, true, true);
  RequireInRange("significance", significance, 0.0, 0.5, false, false);
  RequireInRange("lags", lags, 1, 200, true, true);
}

IdentifySummary InLogUnits(IdentifySummary result, const SiUnits* si, bool seconds) {
  if (!seconds || si == nullptr) return result;
  for (SignalRms& s : result.residual_rms) {
    if ((s.signal == "alpha_dot" || s.signal == "beta_dot") && s.rms) s.rms = si->RatePerSecond(*s.rms);
  }
  for (ResidualRow& row : result.residuals) row.time = si->Seconds(row.time);
  return result;
}

}  // namespace wip
