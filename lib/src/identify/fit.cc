// `wip identify` (identify.h): multiple shooting with Ceres over the full equations.
//
// Each log is cut into segments; a segment's initial state (its node) is a parameter block, and
// its residuals are the samples' model - data, divided by the signal's sigma, plus the continuity
// defect to the next node, weighted kContinuityRatio times the heaviest signal's 1/sigma so that at
// the solution the defects are a thousandth of the noise: the estimates and their covariance are
// those of the continuous trajectory (the constrained problem) to that order, and an open-loop
// unstable run (a replayed torque log) never has to be integrated from its first sample to its last. The integrator is Odeint's Runge-Kutta 4
// on Jets, so the Jacobian is the exact derivative of the discrete flow. On soft ground the
// stick-slip law (SOFT.md section 1) switches mode at events located on the double part and
// timed on the Jet part by the implicit function theorem (dt_e/dp = -g_p / g'), so the residual
// is continuous and differentiable in nu wherever the mode sequence is kept.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <thread>

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <Eigen/Dense>
#include <ceres/ceres.h>
#include <glog/logging.h>
#include <fmt/format.h>

#include "identify/identify_internal.h"
#include "soft/soft_internal.h"
#include "wip/dynamics.h"
#include "wip/error.h"
#include "wip/identify.h"
#include "wip/limits.h"

namespace wip {
namespace {

namespace odeint = boost::numeric::odeint;

constexpr int kStride = 16;                 // Jet width of the dynamic autodiff
constexpr double kContinuityRatio = 1e3;    // a defect's weight over the heaviest 1/sigma
constexpr double kHuberScale = 1.345, kCauchyScale = 2.385;  // 95% efficiency at Gaussian noise
constexpr int kMaxEventsPerStep = 8;

double Val(double x) { return x; }
template <int N>
double Val(const ceres::Jet<double, N>& x) { return x.a; }

template <typename T>
using Vec = std::array<T, kFullDim>;

// What the fit holds fixed and where the estimates sit in the parameter block theta.
struct Layout {
  std::vector<FitParameter> physical;  // the fit list without initial_state, table order
  Preset preset = Preset::kPhysical;
  bool soft = false;
  double eps = 0.0;
  double zeta = 0.0, rho = 0.0, nu = 0.0, k1 = 0.0, k2 = 0.0, k3 = 0.0, h0 = 0.0;
  bool saturated = false;
  double torque_limit = 0.0;
  bool replay = false;     // the logs give the torque: the control law is not used
  bool integral = false;   // A enters the dynamics (k3 fitted or nonzero, no replay)
  int theta_size() const { return std::max<int>(1, static_cast<int>(physical.size())); }
};

template <typename T>
struct Values {
  T zeta, rho, nu, kappa, k1, k2, k3, h0;
};

template <typename T>
Values<T> Unpack(const Layout& L, const T* theta) {
  Values<T> v{T(L.zeta), T(L.rho), T(L.nu), T(1.0), T(L.k1), T(L.k2), T(L.k3), T(L.h0)};
  for (size_t i = 0; i < L.physical.size(); ++i) {
    const T& x = theta[i];
    switch (L.physical[i]) {
      case FitParameter::kZeta: v.zeta = x; break;
      case FitParameter::kRho: v.rho = x; break;
      case FitParameter::kNu: v.nu = x; break;
      case FitParameter::kMotorGain: v.kappa = x; break;
      case FitParameter::kK1: v.k1 = x; break;
      case FitParameter::kK2: v.k2 = x; break;
      case FitParameter::kK3: v.k3 = x; break;
      case FitParameter::kH0: v.h0 = x; break;
      case FitParameter::kInitialState: break;
    }
  }
  return v;
}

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
  const identify_detail::Cancel* cancel = nullptr;  // none: not cancellable (ShootLog)
};

// The right-hand side of one mode: slip (+1, -1) or stick (0) on soft ground, the smooth full
// equations elsewhere (mode +1, no friction); the applied torque kappa h, or kappa (u(tau) + h0)
// from a torque log, linear between samples.
template <typename T>
struct Dynamics {
  BasicFlow<T> flow;
  T nu;
  bool soft = false, replay = false;
  int mode = 1;
  T kappa, h0;
  double t0 = 0.0, t1 = 1.0, u0 = 0.0, u1 = 0.0;

  BasicFlow<T> FlowAt(double t) const {
    if (!replay) return flow;
    BasicFlow<T> f = flow;
    const double s = t1 > t0 ? (t - t0) / (t1 - t0) : 0.0;
    f.h0 = kappa * (T(u0 + s * (u1 - u0)) + h0);
    return f;
  }
  void operator()(const Vec<T>& y, Vec<T>& dydt, const T& t) const {
    const BasicFlow<T> f = FlowAt(Val(t));
    if (soft && mode == 0) {  // stick: beta frozen, alpha'' = g_a (SOFT.md section 1)
      dydt[kAlpha] = y[kAlphaDot];
      dydt[kAlphaDot] = StickAlphaDdot(f, y[kAlpha], Torque(f, y[kAlpha], y[kAlphaDot], y[kIntegral]));
      dydt[kBeta] = T(0.0);
      dydt[kBetaDot] = T(0.0);
      dydt[kIntegral] = y[kAlpha];
      return;
    }
    const T phi = soft ? T(-static_cast<double>(mode)) * nu : T(0.0);
    FullRhs(f, y.data(), dydt.data(), phi);
  }
  // Positive inside the mode, negative past its event: s beta' in slip, nu - |f| in stick.
  T Guard(const Vec<T>& y, double t) const {
    if (mode != 0) return T(static_cast<double>(mode)) * y[kBetaDot];
    using std::abs;
    return nu - abs(soft_detail::Friction(FlowAt(t), y[kAlpha], y[kAlphaDot], y[kIntegral]));
  }
  // The mode entered at a state with beta' = 0: stick while |f| <= nu, else slip along f.
  int ModeAtRest(const Vec<T>& y, double t) const {
    const double f = Val(soft_detail::Friction(FlowAt(t), y[kAlpha], y[kAlphaDot], y[kIntegral]));
    if (std::fabs(f) <= Val(nu)) return 0;
    return f > 0 ? 1 : -1;
  }
};

template <typename T>
Dynamics<T> MakeDynamics(const Layout& L, const Values<T>& v) {
  Dynamics<T> d;
  const T zero(0.0);
  d.flow = L.replay ? FlowOf<T>(L.preset, v.zeta, v.rho, T(L.eps), zero, zero, zero, zero)
                    : FlowOf<T>(L.preset, v.zeta, v.rho, T(L.eps), v.kappa * v.h0, v.kappa * v.k1,
                                v.kappa * v.k2, v.kappa * v.k3);
  d.flow.saturated = L.saturated;
  d.flow.torque_limit = T(L.torque_limit);
  d.nu = v.nu;
  d.soft = L.soft;
  d.replay = L.replay;
  d.kappa = v.kappa;
  d.h0 = v.h0;
  return d;
}

template <typename T>
Dynamics<double> ValueDynamics(const Layout& L, const Dynamics<T>& d, const Values<T>& v) {
  const Values<double> w{Val(v.zeta), Val(v.rho), Val(v.nu), Val(v.kappa),
                         Val(v.k1),   Val(v.k2),  Val(v.k3), Val(v.h0)};
  Dynamics<double> e = MakeDynamics(L, w);
  e.mode = d.mode;
  e.t0 = d.t0;
  e.t1 = d.t1;
  e.u0 = d.u0;
  e.u1 = d.u1;
  return e;
}

template <typename T>
Vec<double> ValueOf(const Vec<T>& y) {
  Vec<double> x;
  for (int k = 0; k < kFullDim; ++k) x[k] = Val(y[k]);
  return x;
}

// One Runge-Kutta 4 step of Odeint on the state's scalar, time and step of that scalar.
template <typename T>
void Rk4Step(const Dynamics<T>& d, Vec<T>* y, const T& t, const T& dt) {
  odeint::runge_kutta4<Vec<T>, double, Vec<T>, T> stepper;  // coefficients double, time T
  stepper.do_step(std::cref(d), *y, t, dt);
}

// Advances y from t to t + h in d's mode, switching mode at the stick-slip events.
template <typename T>
void Advance(Dynamics<T>* d, const Values<T>& v, const Layout& L, Vec<T>* y, double t, double h) {
  T t_now(t);
  const double t_end = t + h;
  for (int events = 0;; ++events) {
    const double remaining = t_end - Val(t_now);
    Vec<T> trial = *y;
    Rk4Step(*d, &trial, t_now, T(t_end) - t_now);
    if (!d->soft || events >= kMaxEventsPerStep || Val(d->Guard(trial, t_end)) >= 0.0) {
      *y = trial;
      return;
    }
    // The event on the double part: bisection of the guard along the step.
    Dynamics<double> dv = ValueDynamics(L, *d, v);
    const Vec<double> y0 = ValueOf(*y);
    const double tv = Val(t_now);
    const auto guard_at = [&](double dt) {
      Vec<double> x = y0;
      Rk4Step(dv, &x, tv, dt);
      return dv.Guard(x, tv + dt);
    };
    double lo = 0.0, hi = remaining;
    for (int it = 0; it < 60 && hi - lo > 1e-15 * std::max(1.0, std::fabs(t_end)); ++it) {
      const double mid = 0.5 * (lo + hi);
      (guard_at(mid) >= 0.0 ? lo : hi) = mid;
    }
    const double t_event = tv + hi;
    Vec<T> at = *y;
    Rk4Step(*d, &at, t_now, T(t_event) - t_now);
    // The event time as a function of the parameters: g(y(t_e)) = 0, dt_e = -g_p / g'.
    const double delta = 1e-6 * std::max(1e-3, hi);
    const double rate = (guard_at(hi + delta) - guard_at(hi - delta)) / (2.0 * delta);
    T te(t_event);
    if (std::fabs(rate) > 1e-300) te = T(t_event) - (d->Guard(at, t_event) - T(Val(d->Guard(at, t_event)))) / rate;
    Vec<T> slope;
    (*d)(at, slope, T(t_event));
    for (int k = 0; k < kFullDim; ++k) at[k] += Val(slope[k]) * (te - T(t_event));
    // The new mode.
    if (d->mode != 0) {
      at[kBetaDot] = T(0.0);
      d->mode = d->ModeAtRest(at, t_event);
    } else {
      at[kBetaDot] = T(0.0);
      const double f = Val(soft_detail::Friction(d->FlowAt(t_event), at[kAlpha], at[kAlphaDot], at[kIntegral]));
      d->mode = f > 0 ? 1 : -1;
    }
    *y = at;
    t_now = te;
  }
}

// Propagates y from sample i to sample i + 1 of a log in steps of at most `step`.
template <typename T>
void Propagate(Dynamics<T>* d, const Values<T>& v, const Layout& L, const RunLog& log, size_t i,
               double step, Vec<T>* y) {
  const double t0 = log.time[i], t1 = log.time[i + 1];
  d->t0 = t0;
  d->t1 = t1;
  if (L.replay) {
    d->u0 = log.torque[i];
    d->u1 = log.torque[i + 1];
  }
  // Bounded before any work (identify_internal.h's RequireWork): never cast an unbounded count.
  const double steps = identify_detail::StepsBetween(t1 - t0, step);
  if (!(steps <= 1e12)) throw std::logic_error("identify: a sample interval's steps were not bounded");
  const long n = static_cast<long>(steps);
  const double h = (t1 - t0) / static_cast<double>(n);
  for (long k = 0; k < n; ++k) Advance(d, v, L, y, t0 + static_cast<double>(k) * h, h);
}

// The mode a node starts in: from the sign of beta', or the rest rule at beta' = 0.
template <typename T>
int InitialMode(const Dynamics<T>& d, const Vec<T>& y, double t) {
  if (!d.soft) return 1;
  const double bd = Val(y[kBetaDot]);
  if (bd > 0) return 1;
  if (bd < 0) return -1;
  return d.ModeAtRest(y, t);
}

int SignalCount(const RunLog& log) {
  return 2 + (log.alpha_dot.empty() ? 0 : 1) + (log.beta_dot.empty() ? 0 : 1);
}

// The residuals of one segment: samples [begin, end) of log `index` from its node, and where
// `defect` the continuity defect between the state reached at sample `end` and the next node.
struct SegmentCost {
  const Data* data;
  size_t index, begin, end;
  bool defect;

  template <typename T>
  bool operator()(T const* const* p, T* r) const {
    const Layout& L = data->layout;
    const LogData& ld = data->logs[index];
    const RunLog& log = ld.log;
    const Values<T> v = Unpack(L, p[0]);
    Dynamics<T> d = MakeDynamics(L, v);
    Vec<T> y;
    for (int k = 0; k < kFullDim; ++k) y[k] = p[1][k];
    if (!L.integral) y[kIntegral] = T(0.0);
    d.t0 = log.time[begin];
    d.t1 = begin + 1 < log.size() ? log.time[begin + 1] : log.time[begin];
    if (L.replay) d.u0 = d.u1 = log.torque[begin];
    d.mode = InitialMode(d, y, log.time[begin]);
    if (d.mode == 0) y[kBetaDot] = T(0.0);
    const std::array<double, 4>& s = data->sigma;
    int out = 0;
    for (size_t i = begin; i < end; ++i) {
      if (data->cancel != nullptr && data->cancel->Stopped()) return false;
      const double w = std::sqrt(ld.weight[i]);  // the loss's weight multiplies the square
      r[out++] = (y[kAlpha] - log.alpha[i]) * (w / s[0]);
      r[out++] = (y[kBeta] - log.beta[i]) * (w / s[1]);
      if (!log.alpha_dot.empty()) r[out++] = (y[kAlphaDot] - log.alpha_dot[i]) * (w / s[2]);
      if (!log.beta_dot.empty()) r[out++] = (y[kBetaDot] - log.beta_dot[i]) * (w / s[3]);
      if (i + 1 < end || defect) Propagate(&d, v, L, log, i, data->step, &y);
    }
    if (defect) {
      for (int k = 0; k < kFullDim; ++k) {
        r[out++] = (k == kIntegral && !L.integral) ? T(0.0) : (y[k] - p[2][k]) * data->continuity_weight;
      }
    }
    for (int k = 0; k < out; ++k) {
      if (!std::isfinite(Val(r[k]))) return false;
    }
    return true;
  }
};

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

// The noise of a signal seen in its second differences (white noise of sigma gives 6 sigma^2).
double RoughSigma(const std::vector<const std::vector<double>*>& signals) {
  double sum = 0.0;
  size_t count = 0;
  for (const std::vector<double>* x : signals) {
    for (size_t i = 1; i + 1 < x->size(); ++i) {
      const double d2 = (*x)[i + 1] - 2.0 * (*x)[i] + (*x)[i - 1];
      sum += d2 * d2;
      ++count;
    }
  }
  if (count == 0) return 1.0;  // no such signal: its sigma is never used
  return std::max(std::sqrt(sum / (6.0 * static_cast<double>(count))), 1e-9);
}

// The domain an estimate is held to (limits.h): zeta and rho in [kMinRatio, kMaxRatio], nu in
// [0, kMaxNu], the motor factor in (0, 1e3], the gains and h0 in [-kMaxGain, kMaxGain].
std::pair<double, double> DomainOf(FitParameter p) {
  switch (p) {
    case FitParameter::kZeta:
    case FitParameter::kRho: return {limits::kMinRatio, limits::kMaxRatio};
    case FitParameter::kNu: return {0.0, limits::kMaxNu};
    case FitParameter::kMotorGain: return {1e-9, 1e3};
    default: return {-limits::kMaxGain, limits::kMaxGain};
  }
}

// Ceres reports each residual block that fails to evaluate (a trial step whose trajectory left
// the finite numbers) as a glog warning on stderr; such steps are rejected and the fit goes on,
// and Ceres logs a failed evaluation as an ERROR, so the command's stderr keeps to its one-line
// errors: glog's threshold raised to FATAL (which aborts in any case).
void QuietCeres() {
  static const bool quiet = [] {
    FLAGS_minloglevel = std::max(FLAGS_minloglevel, 3);
    return true;
  }();
  (void)quiet;
}

// A defect's weight: `ratio` over the smallest sigma of the signals the logs have.
double ContinuityWeight(const std::array<double, 4>& sigma, bool alpha_dot, bool beta_dot,
                        double ratio) {
  double smallest = std::min(sigma[0], sigma[1]);
  if (alpha_dot) smallest = std::min(smallest, sigma[2]);
  if (beta_dot) smallest = std::min(smallest, sigma[3]);
  return ratio / smallest;
}

struct Shooting {
  std::vector<std::vector<size_t>> starts;  // per log, the segments' first samples
  std::vector<std::vector<Vec<double>>> nodes;
};

// Builds the problem over `nodes` and solves it; theta and nodes are updated in place. A
// cancellation throws wip::cancelled once Ceres has stopped.
void Solve(const Data& data, std::vector<double>* theta, Shooting* s, int max_iterations,
           int threads, ceres::Solver::Summary* summary, std::unique_ptr<ceres::Problem>* kept) {
  ceres::Problem::Options po;
  auto problem = std::make_unique<ceres::Problem>(po);
  const Layout& L = data.layout;
  problem->AddParameterBlock(theta->data(), L.theta_size());
  if (L.physical.empty()) problem->SetParameterBlockConstant(theta->data());
  for (size_t i = 0; i < L.physical.size(); ++i) {  // the model's domains (limits.h)
    const auto [lo, hi] = DomainOf(L.physical[i]);
    problem->SetParameterLowerBound(theta->data(), static_cast<int>(i), lo);
    problem->SetParameterUpperBound(theta->data(), static_cast<int>(i), hi);
  }
  for (size_t li = 0; li < data.logs.size(); ++li) {
    const RunLog& log = data.logs[li].log;
    std::vector<Vec<double>>& nodes = s->nodes[li];
    const std::vector<size_t>& starts = s->starts[li];
    for (Vec<double>& node : nodes) {
      problem->AddParameterBlock(node.data(), kFullDim);
      if (!L.integral) {
        problem->SetManifold(node.data(), new ceres::SubsetManifold(kFullDim, {kIntegral}));
      }
    }
    for (size_t k = 0; k < starts.size(); ++k) {
      const bool last = k + 1 == starts.size();
      const size_t end = last ? log.size() : starts[k + 1];
      auto* cost = new ceres::DynamicAutoDiffCostFunction<SegmentCost, kStride>(
          new SegmentCost{&data, li, starts[k], end, !last});
      cost->AddParameterBlock(L.theta_size());
      cost->AddParameterBlock(kFullDim);
      std::vector<double*> blocks{theta->data(), nodes[k].data()};
      if (!last) {
        cost->AddParameterBlock(kFullDim);
        blocks.push_back(nodes[k + 1].data());
      }
      cost->SetNumResiduals(static_cast<int>((end - starts[k]) * SignalCount(log)) +
                            (last ? 0 : kFullDim));
      problem->AddResidualBlock(cost, nullptr, blocks);
    }
  }
  ceres::Solver::Options o;
  // Dense QR for the usual few dozen unknowns; a long replayed log's hundreds of nodes, each tied
  // to its neighbours only, by sparse Cholesky where Ceres has a sparse library.
  o.linear_solver_type = ceres::DENSE_QR;
  if (problem->NumParameters() > 300) {
    if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
      o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      o.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    } else if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)) {
      o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      o.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
    }
  }
  o.max_num_iterations = max_iterations;
  o.num_threads = threads;
  o.function_tolerance = 1e-12;
  o.gradient_tolerance = 1e-14;
  o.parameter_tolerance = 1e-12;
  o.logging_type = ceres::SILENT;
  identify_detail::CancelCallback callback(data.cancel);
  o.callbacks.push_back(&callback);
  ceres::Solve(o, problem.get(), summary);
  *kept = std::move(problem);
  if (data.cancel != nullptr) data.cancel->ThrowIfStopped();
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

// sigma of each signal from the residuals: their rms, or under a robust loss 1.4826 times their
// median absolute value (the Gaussian sigma that outliers do not inflate).
std::array<double, 4> SigmaOf(const Residuals& r, const std::array<double, 4>& previous, bool robust) {
  std::array<double, 4> sigma = previous;
  for (int k = 0; k < 4; ++k) {
    std::vector<double> x;
    for (const auto& row : r.all) {
      if (!std::isnan(row[k])) x.push_back(row[k]);
    }
    if (x.size() < 2) continue;
    double s = 0.0;
    if (robust) {
      for (double& v : x) v = std::fabs(v);
      std::nth_element(x.begin(), x.begin() + static_cast<long>(x.size() / 2), x.end());
      s = 1.4826 * x[x.size() / 2];
    } else {
      for (double v : x) s += v * v;
      s = std::sqrt(s / static_cast<double>(x.size()));
    }
    sigma[k] = std::max(s, 1e-12);
  }
  return sigma;
}

std::string StateName(int k) {
  static const char* const names[] = {"alpha0", "alpha_dot0", "beta0", "beta_dot0", "A0"};
  return names[k];
}

// The problem linearised at its current point: the data rows (residuals r, Jacobian D) and the
// defect rows (c, C) of the Jacobian Ceres evaluates. Columns: theta (where anything physical is
// fitted), then each log's nodes in order, in their tangent space (4 per node where A is held).
struct Linearised {
  Eigen::MatrixXd D, C;
  Eigen::VectorXd r, c;
  double cost = 0.0;  // Ceres's, of the penalised problem
};
std::optional<Linearised> Linearise(ceres::Problem* problem, const Data& data,
                                    std::vector<double>* theta, Shooting* s) {
  ceres::Problem::EvaluateOptions eo;
  if (!data.layout.physical.empty()) eo.parameter_blocks.push_back(theta->data());
  std::vector<bool> defect_rows;
  for (size_t li = 0; li < s->nodes.size(); ++li) {
    for (Vec<double>& node : s->nodes[li]) eo.parameter_blocks.push_back(node.data());
    const RunLog& log = data.logs[li].log;
    const std::vector<size_t>& starts = s->starts[li];
    for (size_t k = 0; k < starts.size(); ++k) {
      const bool last = k + 1 == starts.size();
      const size_t end = last ? log.size() : starts[k + 1];
      defect_rows.insert(defect_rows.end(), (end - starts[k]) * static_cast<size_t>(SignalCount(log)), false);
      if (!last) defect_rows.insert(defect_rows.end(), kFullDim, true);
    }
  }
  ceres::CRSMatrix crs;
  std::vector<double> residuals;
  double cost = 0.0;
  if (!problem->Evaluate(eo, &cost, &residuals, nullptr, &crs)) return std::nullopt;
  if (static_cast<size_t>(crs.num_rows) != defect_rows.size()) {
    throw std::logic_error("identify: the Jacobian's rows are not the segments' residuals");
  }
  long defects = 0;
  for (bool d : defect_rows) defects += d;
  Linearised l;
  l.cost = cost;
  l.D = Eigen::MatrixXd::Zero(crs.num_rows - defects, crs.num_cols);
  l.C = Eigen::MatrixXd::Zero(defects, crs.num_cols);
  l.r.resize(crs.num_rows - defects);
  l.c.resize(defects);
  for (int row = 0, d = 0, r = 0; row < crs.num_rows; ++row) {
    const bool defect = defect_rows[static_cast<size_t>(row)];
    Eigen::MatrixXd& target = defect ? l.C : l.D;
    const int at = defect ? d++ : r++;
    (defect ? l.c : l.r)(at) = residuals[static_cast<size_t>(row)];
    for (int k = crs.rows[row]; k < crs.rows[row + 1]; ++k) target(at, crs.cols[k]) = crs.values[k];
  }
  return l;
}

// A basis Z of C's null space and the least-norm solution p of C p = -c (QR of C^T).
std::pair<Eigen::MatrixXd, Eigen::VectorXd> NullSpace(const Linearised& l) {
  const long n = l.D.cols();
  if (l.C.rows() == 0) return {Eigen::MatrixXd::Identity(n, n), Eigen::VectorXd::Zero(n)};
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(l.C.transpose());
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(n, n);
  const long rank = qr.rank();
  // C^T P = Q R: C = P R^T Q^T, so C p = -c with p = Q_1 y, R_1^T y = -(P^T c)_1.
  const Eigen::VectorXd pc = qr.colsPermutation().transpose() * (-l.c);
  const Eigen::MatrixXd R1 = qr.matrixR().topLeftCorner(rank, rank).template triangularView<Eigen::Upper>();
  const Eigen::VectorXd y = R1.transpose().triangularView<Eigen::Lower>().solve(pc.head(rank));
  return {Q.rightCols(n - rank), Q.leftCols(rank) * y};
}

// Gauss-Newton steps of the constrained problem (min |r + D d|^2 with c + C d = 0), from the
// solution of the penalised one: they remove what the defects' finite weight left, so that the
// estimates are those of the continuous trajectory however many segments. Bounds are not active
// there (the estimates are far inside them).
void ConstrainedGaussNewton(ceres::Problem* problem, const Data& data, std::vector<double>* theta,
                            Shooting* s, int steps) {
  // A step moves from the penalised optimum to the constrained one, so the penalised cost may
  // rise; a step is kept where the residuals stay finite and the data's cost |r|^2 does not grow
  // by more than 1% (a diverging step does); otherwise it is undone and the polish stops.
  std::vector<double> theta_before;
  std::vector<std::vector<Vec<double>>> nodes_before;
  double data_cost_before = HUGE_VAL;
  for (int step = 0; step <= steps; ++step) {
    if (data.cancel != nullptr && data.cancel->Stopped()) return;
    std::optional<Linearised> l = Linearise(problem, data, theta, s);
    const double data_cost = l ? l->r.squaredNorm() : HUGE_VAL;
    const bool better = l && std::isfinite(data_cost) && l->c.allFinite() &&
                        data_cost <= 1.01 * data_cost_before;
    if (!better) {
      if (step > 0) {
        *theta = theta_before;
        s->nodes = nodes_before;
      }
      return;
    }
    if (step == steps) return;
    const auto [Z, p] = NullSpace(*l);
    const Eigen::MatrixXd DZ = l->D * Z;
    const Eigen::VectorXd y = DZ.colPivHouseholderQr().solve(-(l->r + l->D * p));
    const Eigen::VectorXd d = p + Z * y;
    if (!d.allFinite()) return;
    theta_before = *theta;
    nodes_before = s->nodes;
    data_cost_before = data_cost;
    long at = 0;
    if (!data.layout.physical.empty()) {
      for (int i = 0; i < data.layout.theta_size(); ++i) (*theta)[static_cast<size_t>(i)] += d(at++);
    }
    const int tangent = data.layout.integral ? kFullDim : kFullDim - 1;
    for (auto& nodes : s->nodes) {
      for (Vec<double>& node : nodes) {
        for (int k = 0; k < tangent; ++k) node[static_cast<size_t>(k)] += d(at++);
      }
    }
    // The estimates stay in their domains (a step outside is undone at the next evaluation).
    for (size_t i = 0; i < data.layout.physical.size(); ++i) {
      const auto [lo, hi] = DomainOf(data.layout.physical[i]);
      (*theta)[i] = std::clamp((*theta)[i], lo, hi);
    }
    const double scale = 1.0 + Eigen::Map<const Eigen::VectorXd>(theta->data(), static_cast<long>(theta->size())).norm();
    if (d.norm() < 1e-14 * scale) return;
  }
}

// The covariance of the estimates under the continuity constraints: Cov = Z (Z^T D^T D Z)^-1 Z^T
// (the Gauss-Newton covariance of the constrained least squares problem, as in Bock's multiple
// shooting). The defects' own weight does not enter, so the covariance is that of the continuous
// trajectory however many segments; one segment gives (D^T D)^-1. None when Z^T D^T D Z is
// singular to working precision.
std::optional<Eigen::MatrixXd> ConstrainedCovariance(ceres::Problem* problem, const Data& data,
                                                     std::vector<double>* theta, Shooting* s) {
  const std::optional<Linearised> l = Linearise(problem, data, theta, s);
  if (!l) return std::nullopt;
  const Eigen::MatrixXd Z = NullSpace(*l).first;
  const Eigen::MatrixXd DZ = l->D * Z;
  const Eigen::MatrixXd M = DZ.transpose() * DZ;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd& sv = svd.singularValues();
  if (sv.size() == 0 || !(sv(sv.size() - 1) > 1e-14 * sv(0))) return std::nullopt;
  return Eigen::MatrixXd(Z * svd.solve(Eigen::MatrixXd::Identity(M.rows(), M.cols())) * Z.transpose());
}

}  // namespace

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

// The layout of a fit: what it holds fixed and what it estimates, every refusal of the options
// against the model and the logs made here, before any work.
Layout BuildLayout(const Model& model, const Controller& controller, const std::vector<RunLog>& logs,
                   const IdentifyOptions& options) {
  options.Validate();
  if (logs.empty()) throw invalid_argument("data", "no log given: allowed one or more --data LOG.csv");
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
    throw invalid_argument("fit", "fit names nu but surface is not 'soft': allowed nu only with --surface soft");
  }
  if (fits(FitParameter::kRho) && options.rho_sets_torque_unit) {
    throw invalid_argument("fit", "fit names rho, but the robot file's r and l also set the torque "
                                  "unit U = 2 M r g of its gains and logged torques: allowed rho with "
                                  "--model physical-l (U = 2 M l g), or without a robot file");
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
  identify_detail::RequireWork(
      identify_detail::EstimateWork(logs, options, segments, theta, L.integral ? kFullDim : kFullDim - 1),
      options);
  return segments;
}

IdentifyResult Identify(const Model& model, const Controller& controller,
                        const std::vector<RunLog>& logs, const IdentifyOptions& options,
                        const ProgressCallback& progress) {
  const auto start = std::chrono::steady_clock::now();
  const auto fits = [&](FitParameter p) {
    return std::find(options.fit.begin(), options.fit.end(), p) != options.fit.end();
  };
  Data data;
  data.layout = BuildLayout(model, controller, logs, options);
  Layout& L = data.layout;
  data.step = options.step;
  QuietCeres();

  const std::vector<size_t> segments = SegmentsBounded(logs, L, options);
  identify_detail::Cancel cancel;
  cancel.progress = &progress;
  cancel.total = static_cast<size_t>(options.max_iterations) * (options.loss == FitLoss::kSquared ? 3 : 7);
  data.cancel = &cancel;

  Shooting s;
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
    s.starts.push_back(starts);
    s.nodes.push_back(nodes);
  }
  {
    std::vector<const std::vector<double>*> a, b, ad, bd;
    for (const RunLog& log : logs) {
      a.push_back(&log.alpha);
      b.push_back(&log.beta);
      if (!log.alpha_dot.empty()) ad.push_back(&log.alpha_dot);
      if (!log.beta_dot.empty()) bd.push_back(&log.beta_dot);
    }
    data.sigma = {RoughSigma(a), RoughSigma(b), RoughSigma(ad), RoughSigma(bd)};
    // The first solve from the data's nodes weights a defect as a sample: the nodes move freely
    // towards the trajectory; the later ones hold them to it (kContinuityRatio).
    data.continuity_weight = ContinuityWeight(data.sigma, !ad.empty(), !bd.empty(), 1.0);
  }
  std::vector<double> theta(static_cast<size_t>(L.theta_size()), 0.0);
  {
    const double v[] = {L.zeta, L.rho, L.nu, 1.0, L.k1, L.k2, L.k3, L.h0};
    for (size_t i = 0; i < L.physical.size(); ++i) theta[i] = v[static_cast<int>(L.physical[i])];
  }
  const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  IdentifyResult result;
  std::unique_ptr<ceres::Problem> problem;
  ceres::Solver::Summary summary;
  // 1. Multiple shooting from the data's nodes.
  Solve(data, &theta, &s, options.max_iterations, threads, &summary, &problem);
  result.iterations += static_cast<int>(summary.iterations.size());
  // 2. sigma from the residuals, the loss's weights by iteratively reweighted least squares
  // (Ceres's loss: the weight rho'(s) at s = (r/sigma)^2), and the solve again.
  std::unique_ptr<ceres::LossFunction> loss;
  if (options.loss == FitLoss::kHuber) loss = std::make_unique<ceres::HuberLoss>(kHuberScale);
  if (options.loss == FitLoss::kCauchy) loss = std::make_unique<ceres::CauchyLoss>(kCauchyScale);
  const int rounds = loss ? 6 : 2;
  bool has_alpha_dot = false, has_beta_dot = false;
  for (const RunLog& log : logs) {
    has_alpha_dot = has_alpha_dot || !log.alpha_dot.empty();
    has_beta_dot = has_beta_dot || !log.beta_dot.empty();
  }
  Residuals r = Evaluate(data, theta, s);
  for (int round = 0; round < rounds; ++round) {
    data.sigma = SigmaOf(r, data.sigma, loss != nullptr);
    data.continuity_weight = ContinuityWeight(data.sigma, has_alpha_dot, has_beta_dot, kContinuityRatio);
    if (loss) {
      size_t row = 0;
      for (LogData& ld : data.logs) {
        for (size_t i = 0; i < ld.log.size(); ++i, ++row) {
          double worst = 0.0;
          for (int k = 0; k < 4; ++k) {
            if (!std::isnan(r.all[row][k])) worst = std::max(worst, std::fabs(r.all[row][k]) / data.sigma[k]);
          }
          double rho[3];
          loss->Evaluate(worst * worst, rho);
          ld.weight[i] = rho[1];
        }
      }
    }
    Solve(data, &theta, &s, options.max_iterations, threads, &summary, &problem);
    result.iterations += static_cast<int>(summary.iterations.size());
    r = Evaluate(data, theta, s);
  }
  // 3. The constrained problem's own solution, from the penalised one's.
  ConstrainedGaussNewton(problem.get(), data, &theta, &s, 10);
  cancel.ThrowIfStopped();
  r = Evaluate(data, theta, s);
  result.termination = identify_detail::TerminationOf(summary.termination_type, r.all);
  result.converged = result.termination == FitTermination::kConvergence;
  result.segments = static_cast<int>(s.starts.front().size());

  // 4. The estimates and their covariance: that of the constrained problem (the defects zero),
  // from the Jacobian Ceres evaluates at the solution (ConstrainedCovariance).
  std::vector<int> columns;  // the Jacobian column of each estimate
  const int theta_columns = L.physical.empty() ? 0 : L.theta_size();
  const int node_columns = L.integral ? kFullDim : kFullDim - 1;
  for (size_t i = 0; i < L.physical.size(); ++i) {
    result.estimates.push_back({std::string(ToString(L.physical[i])), theta[i], std::nullopt});
    columns.push_back(static_cast<int>(i));
  }
  if (fits(FitParameter::kInitialState)) {
    int offset = theta_columns;
    for (size_t li = 0; li < logs.size(); ++li) {
      for (int k = 0; k < node_columns; ++k) {
        const std::string suffix = li == 0 ? "" : fmt::format("_{}", li + 1);
        result.estimates.push_back({StateName(k) + suffix, s.nodes[li][0][k], std::nullopt});
        columns.push_back(offset + k);
      }
      offset += node_columns * static_cast<int>(s.nodes[li].size());
    }
  }
  if (!columns.empty() && result.termination != FitTermination::kFailure) {
    const std::optional<Eigen::MatrixXd> c = ConstrainedCovariance(problem.get(), data, &theta, &s);
    if (c) {
      const size_t m = columns.size();
      result.correlation.assign(m, std::vector<double>(m, 0.0));
      for (size_t i = 0; i < m; ++i) {
        const double vi = (*c)(columns[i], columns[i]);
        result.estimates[i].std = std::sqrt(std::max(0.0, vi));
        for (size_t j = 0; j < m; ++j) {
          const double d = std::sqrt(vi * (*c)(columns[j], columns[j]));
          result.correlation[i][j] = d > 0 ? (*c)(columns[i], columns[j]) / d : (i == j ? 1.0 : 0.0);
        }
      }
    } else {
      cancel.ThrowIfStopped();
      result.warnings.push_back("the covariance is rank-deficient: the data do not determine every "
                                "estimate (no standard deviations)");
    }
  }

  // 5. Residual RMS per signal and the whiteness test (none of them where the fit failed).
  identify_detail::ResidualStatistics(logs, r.all, options, &result);
  if (!result.converged) {
    result.warnings.push_back(fmt::format("the fit did not converge ({}): {}", ToString(result.termination),
                                          summary.message));
  }

  // 6. The model with the estimates in place.
  const Values<double> v = Unpack(L, theta.data());
  Surface surface = model.surface();
  if (L.soft) surface = Soft{v.nu};
  try {
    result.model = Model(Params(v.zeta, v.rho), model.preset(), surface);
  } catch (const invalid_argument& e) {  // the estimates are held to the domains; a last guard
    result.model = model;
    result.converged = false;
    result.warnings.push_back(std::string("the estimates left the model's domain: ") + e.what());
  }
  result.controller = controller;
  result.controller.gains = {v.k1, v.k2, v.k3, v.h0};
  result.residuals = std::move(r.rows);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

IdentifyResult InLogUnits(IdentifyResult result, const SiUnits* si, bool seconds) {
  if (!seconds || si == nullptr) return result;
  for (SignalRms& s : result.residual_rms) {
    if ((s.signal == "alpha_dot" || s.signal == "beta_dot") && s.rms) s.rms = si->RatePerSecond(*s.rms);
  }
  for (ResidualRow& row : result.residuals) row.time = si->Seconds(row.time);
  return result;
}

namespace detail {

Shot ShootLog(const Model& model, const Controller& controller, const RunLog& log,
              const IdentifyOptions& options, const std::vector<double>& theta,
              const std::array<double, 5>& node) {
  Data data;
  data.layout = BuildLayout(model, controller, {log}, options);
  const Layout& L = data.layout;
  if (theta.size() != L.physical.size()) {
    throw std::invalid_argument("ShootLog: theta has one value per fitted parameter");
  }
  data.step = options.step;
  data.logs.push_back({log, std::vector<double>(log.size(), 1.0)});
  data.sigma = {1.0, 1.0, 1.0, 1.0};
  std::vector<double> t = theta;
  t.resize(static_cast<size_t>(L.theta_size()), 0.0);
  std::array<double, 5> y = node;
  ceres::DynamicAutoDiffCostFunction<SegmentCost, kStride> cost(
      new SegmentCost{&data, 0, 0, log.size(), false});
  cost.AddParameterBlock(L.theta_size());
  cost.AddParameterBlock(kFullDim);
  const int n = static_cast<int>(log.size()) * SignalCount(log);
  cost.SetNumResiduals(n);
  std::vector<double> residuals(static_cast<size_t>(n));
  std::vector<double> jt(static_cast<size_t>(n * L.theta_size())), jn(static_cast<size_t>(n * kFullDim));
  const double* parameters[] = {t.data(), y.data()};
  double* jacobians[] = {jt.data(), jn.data()};
  if (!cost.Evaluate(parameters, residuals.data(), jacobians)) {
    throw std::runtime_error("ShootLog: the trajectory left the finite numbers");
  }
  Shot shot;
  shot.residuals = residuals;
  for (int r = 0; r < n; ++r) {
    std::vector<double> row;
    for (size_t k = 0; k < L.physical.size(); ++k) row.push_back(jt[static_cast<size_t>(r * L.theta_size()) + k]);
    for (int k = 0; k < kFullDim; ++k) row.push_back(jn[static_cast<size_t>(r * kFullDim + k)]);
    shot.jacobian.push_back(row);
  }
  return shot;
}

}  // namespace detail

}  // namespace wip
