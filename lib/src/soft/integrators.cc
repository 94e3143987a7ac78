// The soft-ground integrators (soft_simulate.h SimulateSoft): Filippov, naive sign, tanh, Moreau-Jean.
// The event-driven (Filippov) integrator drives Odeint's Dormand-Prince stepper phase by phase,
// each phase in one mode, and finds every mode switch by root finding on the dense output.
#include "soft_internal.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "../integrate/adaptive.h"

#include "wip/dynamics.h"
#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/simulate.h"
#include "wip/soft.h"
#include "wip/soft_simulate.h"

namespace wip {
namespace odeint = boost::numeric::odeint;
using namespace soft_detail;  // the soft model's shared parts (soft_internal.h)

namespace {

// The stick-mode flow: beta frozen, alpha'' = g_a.
struct StickSystem {
  Flow flow;
  long* evaluations;
  WIP_ALWAYS_INLINE void operator()(const Vec& y, Vec& d, double) const {
    ++*evaluations;
    const double h = Torque(flow, y[kAlpha], y[kAlphaDot], y[kIntegral]);
    d[kAlpha] = y[kAlphaDot];
    d[kAlphaDot] = StickAlphaDdot(flow, y[kAlpha], h);
    d[kBeta] = 0.0;
    d[kBetaDot] = 0.0;
    d[kIntegral] = y[kAlpha];
  }
};

// A slip branch (phi = -nu s), or a smooth regularisation phi = -nu tanh(beta'/delta).
struct SlipSystem {
  Flow flow;
  double nu;
  int mode;        // +1 / -1; 0 selects the tanh regularisation
  double delta;
  long* evaluations;
  WIP_ALWAYS_INLINE void operator()(const Vec& y, Vec& d, double) const {
    ++*evaluations;
    const double phi = mode != 0 ? -nu * mode : -nu * std::tanh(y[kBetaDot] / delta);
    FullRhs(flow, y.data(), d.data(), phi);
  }
};

struct EventSpec {
  int id;
  int direction;  // +1 rising, -1 falling
  std::function<double(const Vec&)> g;
};

// The termination of a run whose phase the engine could not finish: the step budget, a step-size
// underflow or a non-finite state; none when the phase reached its end or an event.
std::optional<Termination> EngineFailure(detail::Stop stop) {
  switch (stop) {
    case detail::Stop::kMaxSteps: return Termination::kMaxSteps;
    case detail::Stop::kUnderflow: return Termination::kStepSizeUnderflow;
    case detail::Stop::kNonFinite: return Termination::kNonFinite;
    case detail::Stop::kEnd:
    case detail::Stop::kObserver: return std::nullopt;
  }
  return std::nullopt;
}

struct PhaseEnd {
  double t;
  Vec x;
  detail::Stop stop = detail::Stop::kEnd;  // kObserver: an event ended the phase
  int event = -1;                          // the id of that event
};

// Integrates one phase of a mode on the integration engine (Dormand-Prince with dense output)
// until t_end or the earliest event; samples the trajectory on the global output grid. The step
// size and the step budget carry over from phase to phase.
class PhaseRunner {
 public:
  PhaseRunner(const SoftOptions& o, SoftSummary* s) : o_(o), s_(s) { st_.max_steps = o.max_steps; }

  template <typename System>
  PhaseEnd Run(const System& sys, double t, Vec x, double t_end, const std::vector<EventSpec>& ev,
               int mode) {
    detail::Dopri5<Vec> stepper(o_.atol, o_.rtol);
    std::vector<double> g0(ev.size());
    for (size_t i = 0; i < ev.size(); ++i) g0[i] = ev[i].g(x);
    PhaseEnd end;
    auto observer = [&](double t0, const Vec&, double t1, const Vec& x1, auto& interpolate) {
      int first = -1;
      double t_event = t1;
      for (size_t i = 0; i < ev.size(); ++i) {
        const double g1 = ev[i].g(x1);
        const bool crossed = ev[i].direction > 0 ? (g0[i] < 0 && g1 >= 0) : (g0[i] > 0 && g1 <= 0);
        if (crossed) {
          const double root = detail::LocateEvent<Vec>(ev[i].g, t0, t1, g0[i], g1, interpolate);
          if (first < 0 || root < t_event) {
            first = static_cast<int>(i);
            t_event = root;
          }
        }
        g0[i] = g1;
      }
      Sample(t0, first >= 0 ? t_event : t1, t1, x1, interpolate, mode);
      if (first < 0) return false;
      end.t = t_event;
      if (t_event >= t1) end.x = x1; else interpolate(t_event, end.x);
      end.event = ev[first].id;
      return true;
    };
    const detail::Stop stop = detail::Integrate(stepper, sys, t, x, t_end, st_, observer);
    s_->steps = st_.steps;
    s_->rejected = st_.rejected;
    end.stop = stop;
    if (stop != detail::Stop::kObserver) {
      end.t = t;
      end.x = x;
    }
    return end;
  }

  // Output on the global grid k * dt_out for t in (t0, t1].
  template <typename Interpolate>
  void Sample(double t0, double t1, double t_step_end, const Vec& x_end, Interpolate&& interp,
              int mode) {
    if (o_.dt_out <= 0.0) return;
    (void)t0;
    while (next_out_ <= t1 + 1e-12) {
      Vec y;
      if (next_out_ >= t_step_end) y = x_end; else interp(next_out_, y);
      Emit({next_out_, ToState(y)}, mode);
      next_out_ = (++out_index_) * o_.dt_out;
    }
  }
  void SampleAt(double t, const Vec& y, int mode) {  // for fixed-step methods
    if (o_.dt_out <= 0.0) return;
    while (next_out_ <= t + 1e-9 * o_.step) {
      Emit({t, ToState(y)}, mode);
      next_out_ = (++out_index_) * o_.dt_out;
    }
  }
  // A sample to the caller's sink (SoftOptions::on_sample) or into the summary.
  void Emit(const wip::Sample& p, int mode) {
    if (o_.on_sample) {
      o_.on_sample(p, mode);
      return;
    }
    s_->trajectory.push_back(p);
    s_->trajectory_modes.push_back(mode);
  }

 private:
  const SoftOptions& o_;
  SoftSummary* s_;
  detail::StepState st_{1e-3};
  double next_out_ = 0.0;
  long out_index_ = 0;
};

// Hysteresis switches: beta' crossing +-theta in a new direction.
struct Hysteresis {
  double theta;
  int direction = 0;
  // The direction beta' already has at the start, if it is past the threshold.
  static Hysteresis From(double theta, double beta_dot0) {
    return {theta, std::fabs(beta_dot0) > theta ? (beta_dot0 > 0 ? 1 : -1) : 0};
  }
  void Update(double t, double beta_dot, std::vector<std::pair<double, int>>* out) {
    if (beta_dot > theta && direction != 1) {
      direction = 1;
      out->push_back({t, 1});
    } else if (beta_dot < -theta && direction != -1) {
      direction = -1;
      out->push_back({t, -1});
    }
  }
};

class KickSource {
 public:
  explicit KickSource(const std::optional<Kicks>& k)
      : kicks_(k), rng_(k ? k->seed : 0), next_(k ? k->start : std::numeric_limits<double>::infinity()) {
    if (k && k->amplitude == 0.0) next_ = std::numeric_limits<double>::infinity();
  }
  double next() const { return next_; }
  void Apply(Vec* y) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double a = u(rng_), b = u(rng_);
    if (kicks_->on_alpha_dot) (*y)[kAlphaDot] += kicks_->amplitude * a;
    if (kicks_->on_beta_dot) (*y)[kBetaDot] += kicks_->amplitude * b;
    ++count_;
    next_ = kicks_->start + count_ * kicks_->interval;
  }

 private:
  std::optional<Kicks> kicks_;
  std::mt19937_64 rng_;
  double next_;
  long count_ = 0;
};

enum EventId { kPhaseEnd = -1, kBetaDotZero = 0, kFrictionUp, kFrictionDown, kFallUp, kFallDown, kHystUp, kHystDown, kSpeed };

// One event-driven (Filippov) run: the state its phases share. Each phase integrates one mode
// until the earliest of its events (PhaseEvents), a kick or the horizon; OnEvent applies what
// ended it.
class FilippovRun {
 public:
  FilippovRun(const Model& model, const Controller& controller, const State& initial,
              const SoftOptions& options)
      : c(controller), o(options), flow(Flow::Of(model, controller)), nu(model.nu()),
        runner(options, &s), y(ToVec(initial)), mode(InitialMode(model, controller, initial)),
        hyst(Hysteresis::From(options.hysteresis, initial.beta_dot)), kicks(options.kicks) {
    if (mode == 0) y[kBetaDot] = 0.0;
  }
  FilippovRun(const FilippovRun&) = delete;
  FilippovRun& operator=(const FilippovRun&) = delete;

  SoftSummary Run() {
    while (t < o.tau_end) {
      const double phase_end = std::min(o.tau_end, kicks.next());
      const std::vector<EventSpec> ev = PhaseEvents();
      PhaseEnd end;
      if (mode != 0) {
        end = runner.Run(SlipSystem{flow, nu, mode, o.delta, &s.rhs_evaluations}, t, y, phase_end, ev, mode);
      } else {
        end = runner.Run(StickSystem{flow, &s.rhs_evaluations}, t, y, phase_end, ev, 0);
      }
      t = end.t;
      y = end.x;
      if (const std::optional<Termination> why = EngineFailure(end.stop)) {
        s.termination = *why;
        break;
      }
      if (!OnEvent(end.stop == detail::Stop::kObserver ? end.event : kPhaseEnd)) break;
    }
    s.final = ToState(y);
    s.final_mode = mode;
    s.tau_final = std::min(t, o.tau_end);
    if (s.termination == Termination::kFell || s.termination == Termination::kMotorLimit) {
      s.tau_final = s.events.back().tau;
      if (o.dt_out > 0) {
        runner.Emit({s.tau_final, s.final}, mode);
      }
    }
    return std::move(s);
  }

 private:
  // The events that can end the next phase: the fall and the speed limit, then those of the mode.
  std::vector<EventSpec> PhaseEvents() {
    const double fa = o.fall_angle;
    std::vector<EventSpec> ev;
    if (o.detect_fall) {
      ev.push_back({kFallUp, +1, [fa](const Vec& v) { return v[kAlpha] - fa; }});
      ev.push_back({kFallDown, -1, [fa](const Vec& v) { return v[kAlpha] + fa; }});
    }
    if (c.wheel_speed_limit) {
      const double lim = *c.wheel_speed_limit;
      ev.push_back({kSpeed, +1, [lim](const Vec& v) { return std::fabs(v[kBetaDot]) - lim; }});
    }
    if (mode != 0) {
      const int sm = mode;
      ev.push_back({kBetaDotZero, -1, [sm](const Vec& v) { return sm * v[kBetaDot]; }});
      if (hyst.direction != 1) {
        const double th = o.hysteresis;
        ev.push_back({kHystUp, +1, [th](const Vec& v) { return v[kBetaDot] - th; }});
      }
      if (hyst.direction != -1) {
        const double th = o.hysteresis;
        ev.push_back({kHystDown, -1, [th](const Vec& v) { return v[kBetaDot] + th; }});
      }
    } else {
      const double f_now = StickFriction(flow, y[kAlpha], y[kAlphaDot], y[kIntegral]);
      if (stick_exit_disarmed && std::fabs(f_now) < nu * (1 - 1e-9)) stick_exit_disarmed = false;
      if (!stick_exit_disarmed) {
        ev.push_back({kFrictionUp, +1, [flow = flow, nu = nu](const Vec& v) {
                        return StickFriction(flow, v[kAlpha], v[kAlphaDot], v[kIntegral]) - nu;
                      }});
        ev.push_back({kFrictionDown, -1, [flow = flow, nu = nu](const Vec& v) {
                        return StickFriction(flow, v[kAlpha], v[kAlphaDot], v[kIntegral]) + nu;
                      }});
      }
    }
    return ev;
  }

  // What the event that ended a phase (at t, y) does: a kick, a fall, the motor limit, a
  // hysteresis switch, or a mode change; false when the run ends there.
  bool OnEvent(int event) {
    switch (event) {
      case kPhaseEnd:  // the horizon, or a kick
        if (t >= kicks.next() && t < o.tau_end) {
          kicks.Apply(&y);
          if (mode == 0 && y[kBetaDot] != 0.0) {
            mode = Sgn(y[kBetaDot]);  // a micro-slip, re-captured by the beta' = 0 event
            Record(EventKind::kSlip, mode);
          } else if (mode != 0 && Sgn(y[kBetaDot]) != mode && y[kBetaDot] != 0.0) {
            mode = Sgn(y[kBetaDot]);  // the kick reversed the wheel
            Record(EventKind::kCross, mode);
          }
        }
        break;
      case kFallUp:
      case kFallDown:
        s.events.push_back({t, EventKind::kFall, mode, ToState(y)});
        s.termination = Termination::kFell;
        return false;
      case kSpeed:
        s.events.push_back({t, EventKind::kMotorLimit, mode, ToState(y)});
        s.termination = Termination::kMotorLimit;
        return false;
      case kHystUp:
        hyst.direction = 1;
        s.switches.push_back({t, 1});
        break;
      case kHystDown:
        hyst.direction = -1;
        s.switches.push_back({t, -1});
        break;
      case kBetaDotZero: {
        y[kBetaDot] = 0.0;  // exactly
        // The rest rule (dynamics.h), or a stick where the switches come too fast (Zeno).
        const int rest = ModeAtRest(StickFriction(flow, y[kAlpha], y[kAlphaDot], y[kIntegral]), nu);
        if (rest == 0 || Zeno()) {
          if (Zeno()) ++s.zeno_fallbacks;
          mode = 0;
          Record(EventKind::kStick, 0);
        } else {
          mode = rest;
          Record(EventKind::kCross, mode);
        }
        break;
      }
      case kFrictionUp:
      case kFrictionDown: {
        const int sgn = event == kFrictionUp ? 1 : -1;
        // Grazing: leave stick only if f is moving outwards (s f' > 0); otherwise stay.
        if (sgn * FrictionRate(flow, y) > 0) {
          mode = sgn;
          y[kBetaDot] = 0.0;
          Record(EventKind::kSlip, mode);
        } else {
          stick_exit_disarmed = true;
        }
        break;
      }
      default:
        break;
    }
    return true;
  }

  void Record(EventKind kind, int after) {
    s.events.push_back({t, kind, after, ToState(y)});
    recent_switches.push_back(t);
    if (recent_switches.size() > static_cast<size_t>(o.zeno_switches)) {
      recent_switches.erase(recent_switches.begin());
    }
  }
  bool Zeno() const {
    return recent_switches.size() == static_cast<size_t>(o.zeno_switches) &&
           recent_switches.back() - recent_switches.front() < o.zeno_window;
  }

  const Controller& c;
  const SoftOptions& o;
  SoftSummary s;
  const Flow flow;
  const double nu;
  PhaseRunner runner;  // writes to s
  Vec y;
  int mode;
  double t = 0.0;
  Hysteresis hyst;
  KickSource kicks;
  std::vector<double> recent_switches;
  bool stick_exit_disarmed = false;  // a grazing touch of |f| = nu: wait until |f| < nu again
};

SoftSummary RunFilippov(const Model& m, const Controller& c, const State& initial,
                        const SoftOptions& o) {
  return FilippovRun(m, c, initial, o).Run();
}

// The one loop of the fixed-step methods: `step(t, h, y)` advances y by one step of size h and
// returns the mode it ends in; `mode_of(y, step_mode)` is the mode recorded after the step's kick.
// Kicks, hysteresis switches, output samples and the fall check follow every step.
template <typename Step, typename ModeOf>
SoftSummary RunFixedSteps(const SoftOptions& o, const State& initial, int mode, SoftSummary s,
                          Step&& step, ModeOf&& mode_of) {
  PhaseRunner sampler(o, &s);
  Vec y = ToVec(initial);
  Hysteresis hyst = Hysteresis::From(o.hysteresis, initial.beta_dot);
  KickSource kicks(o.kicks);
  const long n = static_cast<long>(std::ceil(o.tau_end / o.step - 1e-9));
  double t = 0.0;
  sampler.SampleAt(0.0, y, mode);
  for (long i = 0; i < n; ++i) {
    const double t_new = i + 1 == n ? o.tau_end : (i + 1) * o.step;
    const int step_mode = step(t, t_new - t, y, s);
    t = t_new;
    ++s.steps;
    if (t >= kicks.next()) kicks.Apply(&y);
    mode = mode_of(y, step_mode);
    hyst.Update(t, y[kBetaDot], &s.switches);
    sampler.SampleAt(t, y, mode);
    if (o.detect_fall && std::fabs(y[kAlpha]) >= o.fall_angle) {
      s.termination = Termination::kFell;
      s.events.push_back({t, EventKind::kFall, mode, ToState(y)});
      break;
    }
  }
  s.final = ToState(y);
  s.final_mode = mode;
  s.tau_final = t;
  return s;
}

// Fixed-step RK4 with phi = -nu sign(beta') (sign(0) = 0), the paper's integration.
SoftSummary RunNaive(const Model& m, const Controller& c, const State& initial, const SoftOptions& o) {
  const Flow flow = Flow::Of(m, c);
  const double nu = m.nu();
  odeint::runge_kutta4<Vec> rk4;
  auto step = [&](double t, double h, Vec& y, SoftSummary& s) {
    auto sys = [&](const Vec& x, Vec& d, double) {
      ++s.rhs_evaluations;
      FullRhs(flow, x.data(), d.data(), -nu * Sgn(x[kBetaDot]));
    };
    rk4.do_step(sys, y, t, h);
    return Sgn(y[kBetaDot]);
  };
  return RunFixedSteps(o, initial, Sgn(initial.beta_dot), SoftSummary{}, step,
                       [](const Vec& y, int) { return Sgn(y[kBetaDot]); });
}

// tanh regularisation, adaptive Dormand-Prince (one smooth phase; hysteresis events recorded).
SoftSummary RunTanh(const Model& m, const Controller& c, const State& initial, const SoftOptions& o) {
  SoftSummary s;
  const Flow flow = Flow::Of(m, c);
  PhaseRunner runner(o, &s);
  Vec y = ToVec(initial);
  double t = 0.0;
  Hysteresis hyst = Hysteresis::From(o.hysteresis, initial.beta_dot);
  KickSource kicks(o.kicks);
  const double fa = o.fall_angle, th = o.hysteresis;
  while (t < o.tau_end) {
    std::vector<EventSpec> ev;
    if (o.detect_fall) {
      ev.push_back({kFallUp, +1, [fa](const Vec& v) { return v[kAlpha] - fa; }});
      ev.push_back({kFallDown, -1, [fa](const Vec& v) { return v[kAlpha] + fa; }});
    }
    if (hyst.direction != 1) ev.push_back({kHystUp, +1, [th](const Vec& v) { return v[kBetaDot] - th; }});
    if (hyst.direction != -1) ev.push_back({kHystDown, -1, [th](const Vec& v) { return v[kBetaDot] + th; }});
    const PhaseEnd end = runner.Run(SlipSystem{flow, m.nu(), 0, o.delta, &s.rhs_evaluations}, t, y,
                                    std::min(o.tau_end, kicks.next()), ev, 0);
    t = end.t;
    y = end.x;
    if (end.event == kFallUp || end.event == kFallDown) {
      s.termination = Termination::kFell;
      s.events.push_back({t, EventKind::kFall, Sgn(y[kBetaDot]), ToState(y)});
      break;
    }
    if (end.event == kHystUp || end.event == kHystDown) {
      hyst.direction = end.event == kHystUp ? 1 : -1;
      s.switches.push_back({t, hyst.direction});
    } else if (const std::optional<Termination> why = EngineFailure(end.stop)) {
      s.termination = *why;
      break;
    } else if (end.stop == detail::Stop::kEnd && t >= kicks.next() && t < o.tau_end) {
      kicks.Apply(&y);
    }
  }
  s.final = ToState(y);
  s.final_mode = Sgn(y[kBetaDot]);
  s.tau_final = t;
  return s;
}

// First-order time-stepping with the friction implicit in the new wheel velocity: the free
// velocity v* = beta' + h f/D sticks (beta'_new = 0, |phi| <= nu) when |v*| <= h nu/D, and
// otherwise slips with phi = -nu sgn(v*). Positions follow with the new velocities.
SoftSummary RunMoreauJean(const Model& m, const Controller& c, const State& initial,
                          const SoftOptions& o) {
  const Flow flow = Flow::Of(m, c);
  const double nu = m.nu();
  auto step = [&](double, double h, Vec& y, SoftSummary& s) {
    ++s.rhs_evaluations;
    const double alpha = y[kAlpha];
    const double torque = Torque(flow, alpha, y[kAlphaDot], y[kIntegral]);
    const double g_a = StickAlphaDdot(flow, alpha, torque);
    const double f = StickFriction(flow, alpha, y[kAlphaDot], y[kIntegral]);
    const double d = SoftDeterminant(m, alpha);
    const double v_free = y[kBetaDot] + h * f / d;
    // The rest rule (dynamics.h) on the step's impulse: h f/D replaced by v*, nu by h nu/D.
    const int mode = ModeAtRest(v_free, h * nu / d);
    const double phi = mode == 0 ? -d * y[kBetaDot] / h - f  // lands exactly on beta' = 0
                                 : -nu * mode;
    const double beta_ddot = (f + phi) / d;
    y[kBetaDot] = mode == 0 ? 0.0 : y[kBetaDot] + h * beta_ddot;
    y[kAlphaDot] += h * (g_a - flow.rho * std::cos(alpha) * beta_ddot);
    y[kAlpha] += h * y[kAlphaDot];
    y[kBeta] += h * y[kBetaDot];
    y[kIntegral] += h * y[kAlpha];
    return mode;
  };
  return RunFixedSteps(o, initial, InitialMode(m, c, initial), SoftSummary{}, step,
                       [](const Vec&, int step_mode) { return step_mode; });
}

}  // namespace

SoftSummary SimulateSoft(const Model& model, const Controller& controller, const State& initial,
                         const SoftOptions& options) {
  options.Validate();
  controller.Validate();
  if (controller.motor.has_value()) {
    throw invalid_argument("motor", "motor: soft ground's stick mode does not carry the motor: "
                                    "allowed surface flat, incline or curve with a motor");
  }
  initial.Validate();
  if (!model.is_soft()) {
    throw invalid_choice("surface", "the stick-slip integrator needs soft ground: allowed " +
                                    FieldMention("surface", {"soft"}));
  }
  SoftSummary s;
  switch (options.method) {
    case SoftMethod::kFilippov: s = RunFilippov(model, controller, initial, options); break;
    case SoftMethod::kNaiveSign: s = RunNaive(model, controller, initial, options); break;
    case SoftMethod::kTanh: s = RunTanh(model, controller, initial, options); break;
    case SoftMethod::kMoreauJean: s = RunMoreauJean(model, controller, initial, options); break;
  }
  s.message = fmt::format("{} at tau = {:.6g}: {} steps, {} rejected, {} rhs evaluations, {} mode "
                          "events, {} switches", ToString(s.termination), s.tau_final, s.steps,
                          s.rejected, s.rhs_evaluations, s.events.size(), s.switches.size());
  return s;
}

}  // namespace wip
