// Private to lib/: the ensemble engine, written once on a lane type L: double (one trajectory on
// libm, the reference) or a SIMD pack (ensemble/simd.cc, one trajectory per lane). Every lane
// advances its own trajectory of the reduced flow with its own step size, error and masked
// accept/reject, is classified caught / fell / undecided after each accepted step by the criteria of
// ClassifyInitialState, and is refilled from the work list the moment it is decided, so that no lane
// idles while work is left. The pieces are the library's: Odeint's Dormand-Prince tableau
// (runge_kutta_dopri5 on lanes of state and time), the one step rule (integrate/step_rule.h), the
// templated flow (dynamics.h ReducedAlphaDdot); the per-lane loop below reproduces
// detail::Integrate's (integrate/adaptive.h) decisions one for one.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "../integrate/adaptive.h"
#include "ensemble_testing.h"
#include "wip/dynamics.h"
#include "wip/ensemble.h"
#include "wip/simulate.h"

namespace wip::detail {

// Lanes of a lane type and their loads and stores: double has one.
template <typename L>
struct LaneTraits {
  static constexpr int kWidth = L::kWidth;
  static L Load(const double* p) { return L::Load(p); }
  static void Store(const L& v, double* p) { v.Store(p); }
};
template <>
struct LaneTraits<double> {
  static constexpr int kWidth = 1;
  static double Load(const double* p) { return *p; }
  static void Store(double v, double* p) { *p = v; }
};

// The reduced PD flow (alpha, alpha') or PID flow (alpha, alpha', A) on lanes.
template <typename L, int N>
struct EnsembleSystem {
  Flow flow;  // by value: see Flow
  void operator()(const std::array<L, N>& y, std::array<L, N>& dydt, const L&) const {
    dydt[0] = y[1];
    if constexpr (N == 3) {
      dydt[1] = ReducedAlphaDdot(flow, y[0], y[1], y[2]);
      dydt[2] = y[0];
    } else {
      dydt[1] = ReducedAlphaDdot(flow, y[0], y[1], L(0.0));
    }
  }
};

// The lanes as doubles, between the decisions: state, derivative (first-same-as-last), t, the
// step to try next, the counters; each lane's cell (< 0: idle, no work is left) and whether it
// has just taken up a cell (its derivative is due); the work list cells[i], i < n, taken in order,
// and its results out[i]. The attempt's outcome per lane, stored when a lane is decided (or a
// trace is kept): fell, caught, ended, underflow, and t, h and rejected for the trace. (On L, not
// only its width: each instruction set's engine has its own, as it has its own ClassifyCells.)
template <typename L, int N>
struct LaneCells {
  static constexpr int W = LaneTraits<L>::kWidth;
  const std::array<double, 2>* cells;
  size_t n;
  FateResult* out;
  size_t next = 0;
  alignas(64) double xs[N][W], ds[N][W], ts[W], dts[W], steps[W], evaluations[W], fresh[W];
  alignas(64) double active[W], t_old[W], h[W], rejected[W];
  alignas(64) double fell[W], caught[W], ended[W], underflow[W];
  long cell[W];

  LaneCells(const std::array<double, 2>* work, size_t count, FateResult* results)
      : cells(work), n(count), out(results) {}

  // Lane `lane` takes up the next cell at ClassifyInitialState's start, or idles if none is left.
  void Start(int lane) {
    fresh[lane] = 0.0;
    for (int k = 0; k < N; ++k) xs[k][lane] = ds[k][lane] = 0.0;
    ts[lane] = steps[lane] = evaluations[lane] = 0.0;
    dts[lane] = 1e-2;  // ClassifyInitialState's first try
    active[lane] = 0.0;
    if (next >= n) {
      cell[lane] = -1;
      return;
    }
    active[lane] = 1.0;
    cell[lane] = static_cast<long>(next);
    xs[0][lane] = cells[next][0];
    xs[1][lane] = cells[next][1];
    fresh[lane] = 1.0;
    ++next;
  }

  // Lane `lane`'s fate into out, and a new cell.
  void Finish(int lane, Fate fate, double tau) {
    out[cell[lane]] = FateResult{fate, tau, static_cast<long>(steps[lane]),
                                 static_cast<long>(evaluations[lane])};
    Start(lane);
  }

  // After the stored attempt: each lane's fate where it is decided (fell, caught, at the end, the
  // step underflowed) and a new cell; the attempt of cells[0] into *trace if given. Whether a lane
  // is still active.
  bool Decide(double tau_end, std::vector<StepRecord>* trace) {
    bool any_active = false;
    for (int lane = 0; lane < W; ++lane) {
      if (cell[lane] < 0) continue;
      if (trace != nullptr && cell[lane] == 0) trace->push_back({t_old[lane], h[lane], rejected[lane] == 0.0});
      if (fell[lane] != 0.0) {
        Finish(lane, Fate::kFell, ts[lane]);  // t of the fall, or of the step before a non-finite one
      } else if (caught[lane] != 0.0) {
        Finish(lane, Fate::kCaught, ts[lane]);
      } else if (ended[lane] != 0.0) {
        Finish(lane, Fate::kUndecided, std::max(ts[lane], tau_end));
      } else if (underflow[lane] != 0.0) {
        Finish(lane, Fate::kUndecided, ts[lane]);
      }
      any_active |= cell[lane] >= 0;
    }
    return any_active;
  }
};

// The fates of cells[i], i < n, into out[i]; the attempted steps of cells[0] into *trace if given.
// The lanes stay in registers from step to step; they are stored to doubles only when a lane is
// decided (about once a trajectory), to write its result and refill it.
template <typename L, int N>
void ClassifyCells(const Flow& flow, const FateOptions& o, const std::array<double, 2>* cells,
                   size_t n, FateResult* out, std::vector<StepRecord>* trace) {
  if (n == 0) return;  // every lane would idle, and no lane would ever be decided
  constexpr int W = LaneTraits<L>::kWidth;
  using T = LaneTraits<L>;
  using V = std::array<L, N>;
  using Stepper = odeint::runge_kutta_dopri5<V, double, V, L, odeint::array_algebra>;
  const EnsembleSystem<L, N> sys{flow};
  Stepper stepper;
  LaneCells<L, N> lanes(cells, n, out);
  using M = decltype(std::declval<L>() > 0.5);  // a mask of lanes (bool for double)
  V x, dxdt;
  L t, dt, step_count, evaluation_count;
  M is_active;
  auto load = [&] {
    is_active = T::Load(lanes.active) > 0.5;
    for (int k = 0; k < N; ++k) {
      x[k] = T::Load(lanes.xs[k]);
      dxdt[k] = T::Load(lanes.ds[k]);
    }
    t = T::Load(lanes.ts);
    dt = T::Load(lanes.dts);
    step_count = T::Load(lanes.steps);
    evaluation_count = T::Load(lanes.evaluations);
  };
  auto store = [&] {
    for (int k = 0; k < N; ++k) {
      T::Store(x[k], lanes.xs[k]);
      T::Store(dxdt[k], lanes.ds[k]);
    }
    T::Store(t, lanes.ts);
    T::Store(dt, lanes.dts);
    T::Store(step_count, lanes.steps);
    T::Store(evaluation_count, lanes.evaluations);
  };
  // The start derivative of the lanes that took up a cell, from one evaluation of the batch.
  auto derive_fresh = [&] {
    bool any = false;
    for (int lane = 0; lane < W; ++lane) any |= lanes.fresh[lane] != 0.0;
    if (!any) return;
    load();
    V f;
    sys(x, f, L(0.0));
    const auto is_fresh = T::Load(lanes.fresh) > 0.5;
    for (int k = 0; k < N; ++k) dxdt[k] = IfThenElse(is_fresh, f[k], dxdt[k]);
    evaluation_count = evaluation_count + IfThenElse(is_fresh, L(1.0), L(0.0));
    for (int lane = 0; lane < W; ++lane) lanes.fresh[lane] = 0.0;
    store();
  };
  for (int lane = 0; lane < W; ++lane) lanes.Start(lane);
  derive_fresh();
  load();
  const double r2 = o.caught_radius * o.caught_radius;
  const double end = EndThreshold(o.tau_end);
  while (true) {
    // One attempt on every lane: Integrate's loop body (adaptive.h) under masks.
    const L h = MinOf(dt, L(o.tau_end) - t);
    const auto clipped = h < dt;
    V xn, dn, err;
    stepper.do_step(sys, x, dxdt, t, xn, dn, h, err);
    const L e = RelativeError(x, dxdt, err, h, o.atol, o.rtol);
    const auto rejected = e > 1.0;
    const L proposal = NextStepSize(h, e, Stepper::error_order_value, Stepper::stepper_order_value);
    auto finite = Abs(xn[0]) < INFINITY;
    for (int k = 1; k < N; ++k) finite = And(finite, Abs(xn[k]) < INFINITY);
    const auto accepted = Not(rejected);
    const auto advanced = And(accepted, finite);  // a non-finite step ends the lane (fell)
    const L t_prev = t;
    if (trace != nullptr) {  // the attempt, before the lanes move
      T::Store(t, lanes.t_old);
      T::Store(h, lanes.h);
      T::Store(IfThenElse(rejected, L(1.0), L(0.0)), lanes.rejected);
    }
    evaluation_count = evaluation_count + 6.0;  // the five stages and the end derivative
    // rejected: the decreased step; accepted: the proposal unless the end shortened the step
    dt = IfThenElse(rejected, proposal, IfThenElse(clipped, dt, proposal));
    step_count = step_count + IfThenElse(advanced, L(1.0), L(0.0));
    const L t_new = t + h;
    t = IfThenElse(advanced, IfThenElse(t_new < end, t_new, L(o.tau_end)), t);
    for (int k = 0; k < N; ++k) {
      x[k] = IfThenElse(advanced, xn[k], x[k]);
      dxdt[k] = IfThenElse(advanced, dn[k], dxdt[k]);
    }
    const L da = x[0] - o.target_alpha;
    const auto fell = Or(And(advanced, Not(Abs(x[0]) < o.fall_angle)), And(accepted, Not(finite)));
    const auto caught = And(advanced, da * da + x[1] * x[1] < r2);
    const auto ended = And(advanced, Not(t < end));
    const auto underflow = And(rejected, StepUnderflows(dt, t_prev));
    const auto decided = And(is_active, Or(Or(fell, caught), Or(ended, underflow)));
    if (trace == nullptr && !AnyTrue(decided)) continue;
    // A lane decided (or a trace is kept): per lane, its result and a new cell.
    T::Store(IfThenElse(fell, L(1.0), L(0.0)), lanes.fell);
    T::Store(IfThenElse(caught, L(1.0), L(0.0)), lanes.caught);
    T::Store(IfThenElse(ended, L(1.0), L(0.0)), lanes.ended);
    T::Store(IfThenElse(underflow, L(1.0), L(0.0)), lanes.underflow);
    store();
    if (!lanes.Decide(o.tau_end, trace)) return;
    derive_fresh();
    load();
  }
}

}  // namespace wip::detail
