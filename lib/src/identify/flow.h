// The flow of a fit (fit.cc's driver, shooting.cc's problem): the layout of the estimates, the
// full equations in one mode of the stick-slip law (SOFT.md section 1) and their Runge-Kutta 4
// integration across its events, each templated on the scalar: double for the residuals, a
// ceres::Jet for the exact derivative of the discrete flow.
//
// On soft ground the law switches mode at events located on the double part and timed on the Jet
// part by the implicit function theorem (dt_e/dp = -g_p / g'), so the residual is continuous and
// differentiable in nu wherever the mode sequence is kept.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <vector>

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>

#include "identify/identify_internal.h"
#include "wip/dynamics.h"
#include "wip/identify.h"

namespace wip::identify_detail {

inline constexpr int kMaxEventsPerStep = 8;

// The value part of a scalar: the double itself, a ceres::Jet's `a` (the Jet found by its field,
// as dynamics.h's HasGradient does, so that this header needs no Ceres).
inline double Val(double x) { return x; }
template <typename Jet>
double Val(const Jet& x) { return x.a; }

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
    return nu - abs(StickFriction(FlowAt(t), y[kAlpha], y[kAlphaDot], y[kIntegral]));
  }
  // The mode entered at a state with beta' = 0: the rest rule (dynamics.h ModeAtRest).
  int ModeAtRest(const Vec<T>& y, double t) const {
    return wip::ModeAtRest(Val(StickFriction(FlowAt(t), y[kAlpha], y[kAlphaDot], y[kIntegral])), Val(nu));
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
  boost::numeric::odeint::runge_kutta4<Vec<T>, double, Vec<T>, T> stepper;  // coefficients double, time T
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
      const double f = Val(StickFriction(d->FlowAt(t_event), at[kAlpha], at[kAlphaDot], at[kIntegral]));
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

// The residuals a log's samples give: alpha and beta, and the rates where the log has them.
inline int SignalCount(const RunLog& log) {
  return 2 + (log.alpha_dot.empty() ? 0 : 1) + (log.beta_dot.empty() ? 0 : 1);
}

// The layout of a fit: what it holds fixed and what it estimates, every refusal of the options
// against the model and the logs made here, before any work (fit.cc).
Layout BuildLayout(const Model& model, const Controller& controller, const std::vector<RunLog>& logs,
                   const IdentifyOptions& options);

}  // namespace wip::identify_detail
