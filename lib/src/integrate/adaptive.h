// Private to lib/: the library's one adaptive integration engine. Odeint's controlled steppers
// (Dormand-Prince 5(4) with first-same-as-last and dense output, Fehlberg 7(8), and for stiff flows
// the L-stable Rosenbrock 4(3) with its exact Jacobian) are driven through
// one step loop with one rule for the end of the interval, the step-size underflow, the step
// budget and non-finite states; the caller's observer sees every accepted step with an
// interpolant of it, locates its events there (LocateEvent), samples output and says whether the
// run stops. The simulation driver, the soft-ground phases and the basin classification all run
// on it (STYLE.md practice 8: the only header that includes Odeint).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

// Odeint's steppers copy their uninitialised scratch arrays on construction (harmless: they are
// written before they are read); GCC 12 flags that at -O3 where the steppers are instantiated, so
// the warning stays off in the files that include this header.
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/numeric/odeint.hpp>

#include "../roots.h"
#include "step_rule.h"

// `flatten` inlines Odeint's stage computations together with the right-hand side into the step
// loop; without it GCC keeps do_step_impl out of line once the right-hand side is inlined into
// it, which measured 1.5x slower than a hand-written loop (bench/).
// Not under the sanitizers: flattening instrumented code makes GCC take many minutes and
// gigabytes, for a build whose speed does not matter.
#if defined(__GNUC__) && !defined(__SANITIZE_ADDRESS__)
#define WIP_FLATTEN __attribute__((flatten))
#else
#define WIP_FLATTEN
#endif

namespace wip::detail {

namespace odeint = boost::numeric::odeint;

// Why a run of the engine ended.
enum class Stop {
  kEnd,        // reached t_end
  kObserver,   // the observer stopped it (an event)
  kMaxSteps,   // the step budget is spent
  kUnderflow,  // the step size fell below the one underflow rule
  kNonFinite,  // a step produced a non-finite state
};


// The step state that persists across calls (a soft-ground run's phases share one step size) and
// the counters of the run.
struct StepState {
  double dt = 0.0;      // the next step size to try
  long steps = 0;       // accepted steps
  long rejected = 0;    // rejected step attempts
  long max_steps = -1;  // accepted-step budget; < 0: none
};

template <typename V>
bool AllFinite(const V& x) {
  return std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
}

// An attempt of step dt judged by its relative error: dt becomes the rule's next step size (shrunk
// on a rejection), and on acceptance t_new = t + the step tried.
inline bool Judge(double error, int error_order, int stepper_order, double t, double& t_new, double& dt) {
  const double tried = dt;
  dt = NextStepSize(tried, error, error_order, stepper_order);
  if (error > 1.0) return false;
  t_new = t + tried;
  return true;
}

// Dormand-Prince 5(4) with first-same-as-last and its Hermite dense output: Odeint's tableau
// (runge_kutta_dopri5) under the library's one step rule (step_rule.h), the rule the ensemble
// engine applies lane by lane.
template <typename V>
class Dopri5 {
 public:
  using Stepper = odeint::runge_kutta_dopri5<V>;
  Dopri5(double atol, double rtol) : atol_(atol), rtol_(rtol) {}

  template <typename System>
  void Start(const System& sys, const V& x, double t) { sys(x, dxdt_, t); }

  // One attempt from (t, x) with step dt: true and (t_new, x_new) on success; dt is updated by the
  // rule either way (shrunk on failure, the proposal for the next step on success).
  template <typename System>
  bool TryStep(const System& sys, const V& x, double t, double& t_new, V& x_new, double& dt) {
    stepper_.do_step(sys, x, dxdt_, t, x_new, dxdt_new_, dt, x_err_);
    const double error = RelativeError(x, dxdt_, x_err_, dt, atol_, rtol_);
    return Judge(error, Stepper::error_order_value, Stepper::stepper_order_value, t, t_new, dt);
  }

  // After an accepted step: remembers its ends for the interpolant and moves the derivative on.
  void Accept(double t0, const V& x0, double t1, const V& x1) {
    t0_ = t0;
    t1_ = t1;
    x0_ = x0;
    x1_ = x1;
    dxdt0_ = dxdt_;
    dxdt_ = dxdt_new_;  // first-same-as-last: the new start derivative
  }
  // The state at t inside the last accepted step.
  void Interpolate(double t, V& out) { stepper_.calc_state(t, out, x0_, dxdt0_, t0_, x1_, dxdt_, t1_); }

 private:
  Stepper stepper_;
  double atol_, rtol_;
  V dxdt_{}, dxdt_new_{}, dxdt0_{}, x0_{}, x1_{}, x_err_{};
  double t0_ = 0.0, t1_ = 0.0;
};

// Fehlberg 7(8) (Odeint's runge_kutta_fehlberg78) under the same step rule; inside a step the
// state is recomputed by one Fehlberg step of the needed length from the step's start: as accurate
// as the step itself.
template <typename V, typename System>
class Rk78 {
 public:
  using Stepper = odeint::runge_kutta_fehlberg78<V>;
  Rk78(double atol, double rtol) : atol_(atol), rtol_(rtol) {}
  void Start(const System& sys, const V&, double) { sys_ = &sys; }
  bool TryStep(const System& sys, const V& x, double t, double& t_new, V& x_new, double& dt) {
    V dxdt;
    sys(x, dxdt, t);
    stepper_.do_step(sys, x, dxdt, t, x_new, dt, x_err_);
    const double error = RelativeError(x, dxdt, x_err_, dt, atol_, rtol_);
    return Judge(error, Stepper::error_order_value, Stepper::stepper_order_value, t, t_new, dt);
  }
  void Accept(double t0, const V& x0, double, const V&) {
    t0_ = t0;
    x0_ = x0;
  }
  void Interpolate(double t, V& out) { plain_.do_step(*sys_, x0_, t0_, out, t - t0_); }

 private:
  Stepper stepper_, plain_;
  double atol_, rtol_;
  const System* sys_ = nullptr;  // the system Integrate runs (set by Start)
  V x0_{}, x_err_{};
  double t0_ = 0.0;
};

// Rosenbrock 4(3) (Odeint's rosenbrock4: Shampine's L-stable coefficients, an embedded
// third-order error, a third-order dense output) for stiff flows, under the same step rule: each
// attempt factors I/(gamma dt) - J once, with J exact from the system's Jacobian(y, J) (forward
// differentiation, not differences: a Rosenbrock method's order needs the true J). Its steps are
// not bound by the fast modes' stability limit, which takes an explicit method ~|lambda|/3 steps
// per unit of tau.
template <typename V, typename System>
class Rosenbrock4 {
 public:
  using Stepper = odeint::rosenbrock4<double>;
  using Vector = Stepper::state_type;
  using Matrix = Stepper::matrix_type;
  static constexpr size_t kN = std::tuple_size<V>::value;
  Rosenbrock4(double atol, double rtol)
      : atol_(atol), rtol_(rtol), x_(kN), x_new_(kN), x_err_(kN), x0_(kN), x1_(kN) {}

  void Start(const System& sys, const V& x, double t) {
    sys_ = &sys;
    sys(x, dxdt_, t);
  }
  bool TryStep(const System& sys, const V& x, double t, double& t_new, V& x_new, double& dt) {
    auto rhs = [&sys](const Vector& y, Vector& dydt, double at) {
      V a, d;
      std::copy(y.begin(), y.end(), a.begin());
      sys(a, d, at);
      std::copy(d.begin(), d.end(), dydt.begin());
    };
    auto jacobian = [&sys](const Vector& y, Matrix& j, double, Vector& dfdt) {
      V a;
      std::copy(y.begin(), y.end(), a.begin());
      sys.Jacobian(a, j);
      std::fill(dfdt.begin(), dfdt.end(), 0.0);  // autonomous
    };
    std::copy(x.begin(), x.end(), x_.begin());
    stepper_.do_step(std::make_pair(rhs, jacobian), x_, t, x_new_, dt, x_err_);
    V err;
    std::copy(x_err_.begin(), x_err_.end(), err.begin());
    std::copy(x_new_.begin(), x_new_.end(), x_new.begin());
    const double error = RelativeError(x, dxdt_, err, dt, atol_, rtol_);
    return Judge(error, Stepper::error_order, Stepper::stepper_order, t, t_new, dt);
  }
  // The accepted step's dense output (its stages are the last attempt's), and the derivative at
  // the new start for the next attempt's error norm.
  void Accept(double t0, const V& x0, double t1, const V& x1) {
    stepper_.prepare_dense_output();
    t0_ = t0;
    t1_ = t1;
    std::copy(x0.begin(), x0.end(), x0_.begin());
    std::copy(x1.begin(), x1.end(), x1_.begin());
    (*sys_)(x1, dxdt_, t1);
  }
  void Interpolate(double t, V& out) {
    Vector y(kN);
    stepper_.calc_state(t, y, x0_, t0_, x1_, t1_);
    std::copy(y.begin(), y.end(), out.begin());
  }

 private:
  Stepper stepper_;
  double atol_, rtol_;
  const System* sys_ = nullptr;  // the system Integrate runs (set by Start)
  Vector x_, x_new_, x_err_, x0_, x1_;
  V dxdt_{};
  double t0_ = 0.0, t1_ = 0.0;
};

// Advances (t, x) towards t_end with the adaptive `stepper`. After every accepted step from
// (t0, x0) to (t1, x1), `observer(t0, x0, t1, x1, interpolate)` runs (interpolate(t, out): the
// state at t in [t0, t1]); it returns true to stop the run there (the observer keeps what it
// found: the event time and state). On return (t, x) is the last accepted step's end.
template <typename V, typename Stepper, typename System, typename Observer>
WIP_FLATTEN Stop Integrate(Stepper& stepper, const System& sys, double& t, V& x, double t_end,
                           StepState& st, Observer&& observer) {
  stepper.Start(sys, x, t);
  auto interpolate = [&stepper](double at, V& out) { stepper.Interpolate(at, out); };
  while (true) {
    if (t >= EndThreshold(t_end)) {  // within rounding of the end: there (a caller's loop on
      t = std::max(t, t_end);        // t < t_end must see it reached)
      return Stop::kEnd;
    }
    if (st.max_steps >= 0 && st.steps >= st.max_steps) return Stop::kMaxSteps;
    double dt = std::min(st.dt, t_end - t);
    const bool clipped = dt < st.dt;
    V x_new;
    double t_new;
    if (!stepper.TryStep(sys, x, t, t_new, x_new, dt)) {
      ++st.rejected;
      st.dt = dt;
      if (StepUnderflows(st.dt, t)) return Stop::kUnderflow;
      continue;
    }
    if (!AllFinite(x_new)) return Stop::kNonFinite;
    ++st.steps;
    if (!clipped) st.dt = dt;  // keep the controller's proposal unless the end shortened the step
    if (t_new >= EndThreshold(t_end)) t_new = t_end;
    stepper.Accept(t, x, t_new, x_new);
    const bool stop = observer(t, x, t_new, x_new, interpolate);
    t = t_new;
    x = x_new;
    if (stop) return Stop::kObserver;
  }
}

// Where an event function g crossed zero inside a step [t0, t1] (g0 = g(t0), g1 = g(t1) of
// different sign, or g1 = 0): the root on the interpolant, to the library's one bracketing
// tolerance, on the side of the bracket past the crossing (g has changed sign there).
template <typename V, typename G, typename Interpolate>
double LocateEvent(G&& g, double t0, double t1, double g0, double g1, Interpolate&& interpolate) {
  if (g1 == 0.0) return t1;
  auto at = [&](double t) {
    if (t <= t0) return g0;
    if (t >= t1) return g1;
    V y;
    interpolate(t, y);
    return g(y);
  };
  return BracketRoot(at, t0, t1, g0, g1).hi;
}

}  // namespace wip::detail
