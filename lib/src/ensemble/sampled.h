// Private to lib/: the ensemble engine under the digital controller (digital_controller.h's
// semantics), on a lane type L as engine.h's. Every lane integrates the reduced (alpha, alpha')
// flow under the command it holds, its steps clipped so that it stops exactly at each of its
// sampling instants t_k = k T and each landing instant t_k + D; there, under masks, the lanes that reached an
// instant take their sample (the command u_k, the integral, the filter, the previous angle) or
// let the command due land, and their derivative is evaluated anew under the new torque. The
// lanes share the schedule in their own time (each trajectory starts at 0); they are refilled as
// engine.h's are, and decided by the same criteria (ClassifyInitialState's ball and fall angle).
//
// The commands in flight are a shift register per lane: position 0 the newest; a sample shifts it,
// and a landing at t_j + D (D = m T + delta, 0 <= delta < T) takes position m, which then holds
// u_{j-m} whatever the lane's phase. Before the first landing each lane holds u_0, the command of
// its initial state (the torque computed from the initial state). The scalar hybrid simulation
// runs the same law one trajectory at a time (digital_controller.h's SampledLaw, its commands in
// flight in a queue); tests/ensemble_sampled_test.cc checks the lanes against it on the fates.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "engine.h"
#include "wip/digital.h"

namespace wip::detail {

// The digital law in plain values, for the lanes.
struct LaneDigitalLaw {
  double T = 0.0, delta = 0.0;  // the period, and the delay's part below a period
  int m = 0;                    // whole periods of delay: D = m T + delta
  bool gyro = true;             // the derivative measured (else the difference of angles)
  double TF = 0.0;              // the derivative's low-pass time constant (0: none)
  double k1 = 0.0, k2 = 0.0, k3 = 0.0, h0 = 0.0;
  bool saturated = false, clamp = false;
  double limit = 0.0;

  static LaneDigitalLaw Of(const Controller& c, const DigitalController& d) {
    LaneDigitalLaw s;
    s.T = d.sample_period;
    // D / T as the linear analysis splits it (lib/src/digital/loop.cc): a fraction R exactly. A
    // delay given in time whose quotient rounds to within 1e-9 of a whole number is that number
    // (0.036 / 0.012 = 2.9999999999999996): the landing then coincides with a sample, as
    // SampledLaw counts instants within 1e-12 as one, rather than falling an ulp before or after
    // it, which would land the command of the wrong period.
    double r = d.delay_fraction ? *d.delay_fraction : d.Delay() / s.T;
    if (std::fabs(r - std::round(r)) <= 1e-9 * std::max(1.0, r)) r = std::round(r);
    s.m = static_cast<int>(std::floor(r));
    s.delta = (r - s.m) * s.T;
    s.gyro = d.derivative == DerivativeSource::kGyro;
    s.TF = d.derivative_filter;
    const Gains& g = c.gains;
    s.k1 = g.k1;
    s.k2 = g.k2;
    s.k3 = g.k3;
    s.h0 = g.h0;
    s.saturated = c.torque_limit.has_value();
    s.limit = c.torque_limit.value_or(0.0);
    s.clamp = d.anti_windup == AntiWindup::kClamp;
    return s;
  }
  // The first landing index after the start: D = 0 lands each command at its own sample.
  double FirstLanding() const { return (m == 0 && delta == 0.0) ? 1.0 : m; }
};

// The reduced flow under a held torque: control.h's law with k3 = 1 and the other gains 0 is the
// torque passed in the integral's place, unsaturated (the command was saturated when computed).
template <typename L>
struct HeldTorqueSystem {
  Flow flow;
  const L* u;
  void operator()(const std::array<L, 2>& y, std::array<L, 2>& dydt, const L&) const {
    dydt[0] = y[1];
    dydt[1] = ReducedAlphaDdot(flow, y[0], y[1], *u);
  }
};

inline Flow HeldTorqueFlow(Flow f) {
  f.k1 = f.k2 = f.h0 = 0.0;
  f.k3 = 1.0;
  f.saturated = false;
  return f;
}

// The lanes' digital state as doubles: loaded and stored with the rest at each decision, but for
// the commands in flight, which stay here.
template <typename L>
struct SampledState {
  static constexpr int W = LaneTraits<L>::kWidth;
  alignas(64) double u[W], A[W], filtered[W], previous[W], sample[W], landing[W];
  struct alignas(64) Slot {  // one position of the lanes, aligned for the lanes' loads
    double lane[W];
  };
  std::vector<Slot> queue;  // m + 1 positions
  explicit SampledState(int m) : queue(m + 1) {}

  // A lane that took up (alpha0, alpha0'): its sample 0 taken (digital.h: d_0 = alpha0' for both
  // derivatives, since alpha_{-1} = alpha_0 - T alpha0'), u_0 held and in every position.
  void Start(const LaneDigitalLaw& s, int lane, double alpha0, double alpha_dot0) {
    const double d0 = alpha_dot0;
    const double h = s.h0 + s.k1 * alpha0 + s.k2 * d0;
    const double u0 = s.saturated ? Saturate(h, s.limit) : h;
    const bool hold_integral = s.clamp && s.saturated && std::fabs(h) > s.limit;
    u[lane] = u0;
    A[lane] = hold_integral ? 0.0 : s.T * alpha0;
    filtered[lane] = d0;
    previous[lane] = alpha0;
    sample[lane] = 1.0;
    landing[lane] = s.FirstLanding();
    for (Slot& q : queue) q.lane[lane] = u0;
  }
};

// The law's state on lanes, between the decisions (SampledState's, loaded and stored with it).
template <typename L>
struct LaneLawState {
  using T = LaneTraits<L>;
  L u, A, filtered, previous, sample, landing;
  void Load(const SampledState<L>& d) {
    u = T::Load(d.u);
    A = T::Load(d.A);
    filtered = T::Load(d.filtered);
    previous = T::Load(d.previous);
    sample = T::Load(d.sample);
    landing = T::Load(d.landing);
  }
  void Store(SampledState<L>& d) const {
    T::Store(u, d.u);
    T::Store(A, d.A);
    T::Store(filtered, d.filtered);
    T::Store(previous, d.previous);
    T::Store(sample, d.sample);
    T::Store(landing, d.landing);
  }
  // The lanes `due` at `instant` (the earlier of sample_at, landing_at): the sample (u_k from
  // alpha_k, D_k, A_k; then A_{k+1}, the filter, alpha_{k-1}), then the landing, both where the
  // instant is both (digital.h's order: u_k is computed, then lands). The mask of the lanes whose
  // torque changed.
  template <typename M>
  M Take(const LaneDigitalLaw& s, const M& due, const L& alpha, const L& alpha_dot, const L& instant,
         const L& sample_at, const L& landing_at, SampledState<L>& digital) {
    const auto sampling = And(due, Not(sample_at > instant));
    const L d = s.gyro ? alpha_dot : (alpha - previous) / s.T;
    const L dk = s.TF > 0.0 ? (s.TF * filtered + s.T * d) / (s.TF + s.T) : d;
    const L raw = s.h0 + s.k1 * alpha + s.k2 * dk + s.k3 * A;
    const L uk = s.saturated ? Saturate(raw, s.limit) : raw;
    const L integrated = A + s.T * alpha;
    const L next_A = (s.clamp && s.saturated) ? IfThenElse(Abs(raw) > s.limit, A, integrated)
                                               : integrated;
    // The commands in flight stay in memory (a lane type's vector on the heap is not aligned for
    // its loads); m + 1 loads and stores an instant.
    auto* q = digital.queue.data();
    for (int i = s.m; i > 0; --i) {
      T::Store(IfThenElse(sampling, T::Load(q[i - 1].lane), T::Load(q[i].lane)), q[i].lane);
    }
    T::Store(IfThenElse(sampling, uk, T::Load(q[0].lane)), q[0].lane);
    A = IfThenElse(sampling, next_A, A);
    filtered = IfThenElse(sampling, dk, filtered);
    previous = IfThenElse(sampling, alpha, previous);
    sample = sample + IfThenElse(sampling, L(1.0), L(0.0));
    const auto landing_now = And(due, Not(landing_at > instant));
    u = IfThenElse(landing_now, T::Load(q[s.m].lane), u);
    landing = landing + IfThenElse(landing_now, L(1.0), L(0.0));
    return landing_now;
  }
};

// The fates of cells[i], i < n, into out[i] under the digital law `s` (T > 0).
template <typename L>
void ClassifySampledCells(const Flow& flow, const LaneDigitalLaw& s, const FateOptions& o,
                          const std::array<double, 2>* cells, size_t n, FateResult* out) {
  if (n == 0) return;
  constexpr int W = LaneTraits<L>::kWidth;
  using T = LaneTraits<L>;
  using V = std::array<L, 2>;
  using Stepper = odeint::runge_kutta_dopri5<V, double, V, L, odeint::array_algebra>;
  LaneLawState<L> law;  // law.u: the held command of each lane
  const HeldTorqueSystem<L> sys{HeldTorqueFlow(flow), &law.u};
  Stepper stepper;
  LaneCells<L, 2> lanes(cells, n, out);
  SampledState<L> digital(s.m);
  V x, dxdt;
  L t, dt, step_count, evaluation_count;
  auto is_active = T::Load(lanes.active) > 0.5;
  auto load = [&] {
    is_active = T::Load(lanes.active) > 0.5;
    for (int k = 0; k < 2; ++k) {
      x[k] = T::Load(lanes.xs[k]);
      dxdt[k] = T::Load(lanes.ds[k]);
    }
    t = T::Load(lanes.ts);
    dt = T::Load(lanes.dts);
    step_count = T::Load(lanes.steps);
    evaluation_count = T::Load(lanes.evaluations);
    law.Load(digital);
  };
  auto store = [&] {
    for (int k = 0; k < 2; ++k) {
      T::Store(x[k], lanes.xs[k]);
      T::Store(dxdt[k], lanes.ds[k]);
    }
    T::Store(t, lanes.ts);
    T::Store(dt, lanes.dts);
    T::Store(step_count, lanes.steps);
    T::Store(evaluation_count, lanes.evaluations);
    law.Store(digital);
  };
  // The lanes that took up a cell: their sample 0, then their start derivative under u_0.
  auto start_fresh = [&] {
    bool any = false;
    for (int lane = 0; lane < W; ++lane) {
      if (lanes.fresh[lane] == 0.0) continue;
      any = true;
      digital.Start(s, lane, lanes.xs[0][lane], lanes.xs[1][lane]);
    }
    if (!any) return;
    load();
    V f;
    sys(x, f, L(0.0));
    const auto is_fresh = T::Load(lanes.fresh) > 0.5;
    for (int k = 0; k < 2; ++k) dxdt[k] = IfThenElse(is_fresh, f[k], dxdt[k]);
    evaluation_count = evaluation_count + IfThenElse(is_fresh, L(1.0), L(0.0));
    for (int lane = 0; lane < W; ++lane) lanes.fresh[lane] = 0.0;
    store();
  };
  for (int lane = 0; lane < W; ++lane) lanes.Start(lane);
  start_fresh();
  load();
  const double r2 = o.caught_radius * o.caught_radius;
  const double end = EndThreshold(o.tau_end);
  while (true) {
    const L sample_at = law.sample * s.T, landing_at = law.landing * s.T + s.delta;
    const L instant = MinOf(sample_at, landing_at);
    // One attempt, clipped at the end and at the lane's next instant (engine.h's, plus the instant).
    const L to_instant = instant - t;
    const L h = MinOf(MinOf(dt, L(o.tau_end) - t), to_instant);
    const auto clipped = h < dt;
    V xn, dn, err;
    stepper.do_step(sys, x, dxdt, t, xn, dn, h, err);
    const L e = RelativeError(x, dxdt, err, h, o.atol, o.rtol);
    const auto rejected = e > 1.0;
    const L proposal = NextStepSize(h, e, Stepper::error_order_value, Stepper::stepper_order_value);
    const auto finite = And(Abs(xn[0]) < INFINITY, Abs(xn[1]) < INFINITY);
    const auto accepted = Not(rejected);
    const auto advanced = And(accepted, finite);
    const L t_prev = t;
    evaluation_count = evaluation_count + 6.0;
    dt = IfThenElse(rejected, proposal, IfThenElse(clipped, dt, proposal));
    step_count = step_count + IfThenElse(advanced, L(1.0), L(0.0));
    const auto reached = And(advanced, Not(h < to_instant));  // the step ended on the instant
    const L t_new = IfThenElse(reached, instant, t + h);
    t = IfThenElse(advanced, IfThenElse(t_new < end, t_new, L(o.tau_end)), t);
    for (int k = 0; k < 2; ++k) {
      x[k] = IfThenElse(advanced, xn[k], x[k]);
      dxdt[k] = IfThenElse(advanced, dn[k], dxdt[k]);
    }
    const L da = x[0] - o.target_alpha;
    const auto fell = Or(And(advanced, Not(Abs(x[0]) < o.fall_angle)), And(accepted, Not(finite)));
    const auto caught = And(advanced, da * da + x[1] * x[1] < r2);
    const auto ended = And(advanced, Not(t < end));
    const auto underflow = And(rejected, StepUnderflows(dt, t_prev));
    const auto decided = And(is_active, Or(Or(fell, caught), Or(ended, underflow)));
    const auto due = And(And(reached, is_active), Not(decided));
    if (AnyTrue(due)) {
      const auto landing_now =
          law.Take(s, due, x[0], x[1], instant, sample_at, landing_at, digital);
      V f;  // the derivative under the new torque (the stored one is the old torque's)
      sys(x, f, L(0.0));
      for (int k = 0; k < 2; ++k) dxdt[k] = IfThenElse(landing_now, f[k], dxdt[k]);
      evaluation_count = evaluation_count + IfThenElse(landing_now, L(1.0), L(0.0));
    }
    if (!AnyTrue(decided)) continue;
    T::Store(IfThenElse(fell, L(1.0), L(0.0)), lanes.fell);
    T::Store(IfThenElse(caught, L(1.0), L(0.0)), lanes.caught);
    T::Store(IfThenElse(ended, L(1.0), L(0.0)), lanes.ended);
    T::Store(IfThenElse(underflow, L(1.0), L(0.0)), lanes.underflow);
    store();
    if (!lanes.Decide(o.tau_end, nullptr)) return;
    start_fresh();
    load();
  }
}

}  // namespace wip::detail
