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

#include "wip/digital_controller.h"
#include "wip/dynamics.h"
#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/simulate.h"
#include "wip/simulation.h"
#include "wip/soft.h"
#include "wip/soft_simulate.h"

namespace wip {
namespace odeint = boost::numeric::odeint;
using namespace soft_detail;  // the soft model's shared parts (soft_internal.h)

namespace {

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
    } else {
      s_->trajectory.push_back(p);
      s_->trajectory_modes.push_back(mode);
    }
    if (on_command) (*on_command)(held);
  }

  // The sampled loop's: where each sample's held command goes, and the command now held.
  const CommandSink* on_command = nullptr;
  double held = 0.0;

 private:
  const SoftOptions& o_;
  SoftSummary* s_;
  detail::StepState st_{1e-3};
  double next_out_ = 0.0;
  long out_index_ = 0;
};

enum EventId { kPhaseEnd = -1, kBetaDotZero = 0, kFrictionUp, kFrictionDown, kFallUp, kFallDown, kHystUp, kHystDown, kSpeed };

// One event-driven (Filippov) run: the state its phases share. Each phase integrates one mode
// until the earliest of its events (PhaseEvents), a kick or the horizon; OnEvent applies what
// ended it.
class FilippovRun {
 public:
  FilippovRun(const Model& model, const Controller& controller, const State& initial,
              const SoftOptions& options, SampledLaw* sampled = nullptr,
              const CommandSink* on_command = nullptr)
      : c(controller), o(options), flow(Flow::Of(model, controller)), nu(model.nu()),
        runner(options, &s), y(ToVec(initial)), mode(InitialMode(model, controller, initial)),
        hyst(Hysteresis::From(options.hysteresis, initial.beta_dot)), kicks(options.kicks),
        law(sampled) {
    if (mode == 0) y[kBetaDot] = 0.0;
    runner.on_command = on_command;
  }
  FilippovRun(const FilippovRun&) = delete;
  FilippovRun& operator=(const FilippovRun&) = delete;

  SoftSummary Run() {
    if (law) Sampled();
    while (t < o.tau_end) {
      const double phase_end = std::min({o.tau_end, kicks.next(), law ? law->Next() : o.tau_end});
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
      case kPhaseEnd:  // the horizon, a kick or an instant of the sampled loop
        if (law && t >= law->Next() && t < o.tau_end) Sampled();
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

  // An instant of the sampled loop: the law samples and lands its commands (SampledLaw::At), the
  // flow takes the held command (k1 = k2 = k3 = 0, h0 = u); a stuck wheel whose holding friction
  // the new torque puts past nu slips there (the rest rule, dynamics.h ModeAtRest).
  void Sampled() {
    law->At(t, y[kAlpha], y[kAlphaDot]);
    HoldCommand(&flow, runner.held = law->held());
    if (mode != 0) return;
    const int rest = ModeAtRest(StickFriction(flow, y[kAlpha], y[kAlphaDot], y[kIntegral]), nu);
    if (rest != 0) {
      mode = rest;
      stick_exit_disarmed = false;
      Record(EventKind::kSlip, mode);
    }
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
  Flow flow;  // under the sampled loop, the held command's (Sampled)
  const double nu;
  PhaseRunner runner;  // writes to s
  Vec y;
  int mode;
  double t = 0.0;
  Hysteresis hyst;
  KickSource kicks;
  std::vector<double> recent_switches;
  bool stick_exit_disarmed = false;  // a grazing touch of |f| = nu: wait until |f| < nu again
  SampledLaw* law;  // the sampled loop's, or none
};

SoftSummary RunFilippov(const Model& m, const Controller& c, const State& initial,
                        const SoftOptions& o, SampledLaw* law = nullptr,
                        const CommandSink* on_command = nullptr) {
  return FilippovRun(m, c, initial, o, law, on_command).Run();
}

// The one loop of the fixed-step methods: `step(t, h, y)` advances y by one step of size h and
// returns the mode it ends in; `mode_of(y, step_mode)` is the mode recorded after the step's kick.
// Kicks, hysteresis switches, output samples and the fall check follow every step. Under a
// sampled law (not null) the steps of each interval between its instants end there (the last one
// shortened), where the law acts and `flow`, the steps' flow, takes the held command.
template <typename Step, typename ModeOf>
SoftSummary RunFixedSteps(const SoftOptions& o, const State& initial, int mode, SoftSummary s,
                          Step&& step, ModeOf&& mode_of, SampledLaw* law = nullptr,
                          Flow* flow = nullptr, const CommandSink* on_command = nullptr) {
  PhaseRunner sampler(o, &s);
  sampler.on_command = on_command;
  Vec y = ToVec(initial);
  Hysteresis hyst = Hysteresis::From(o.hysteresis, initial.beta_dot);
  KickSource kicks(o.kicks);
  double t = 0.0;
  auto interval_end = [&] {  // the horizon, or the law's next instant after it acts now
    if (!law) return o.tau_end;
    law->At(t, y[kAlpha], y[kAlphaDot]);
    HoldCommand(flow, sampler.held = law->held());
    return std::min(law->Next(), o.tau_end);
  };
  double b = interval_end();
  sampler.SampleAt(0.0, y, mode);
  for (double a = 0.0;; a = t = b, b = interval_end()) {  // each interval (continuous: one)
    const long n = static_cast<long>(std::ceil((b - a) / o.step - 1e-9));
    for (long i = 0; i < n; ++i) {
      const double t_new = i + 1 == n ? b : a + (i + 1) * o.step;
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
    if (s.termination == Termination::kFell || b >= o.tau_end) break;
  }
  s.final = ToState(y);
  s.final_mode = mode;
  s.tau_final = t;
  return s;
}

// Fixed-step RK4 with phi = -nu sign(beta') (sign(0) = 0), the paper's integration.
SoftSummary RunNaive(const Model& m, const Controller& c, const State& initial, const SoftOptions& o,
                     SampledLaw* law = nullptr, const CommandSink* on_command = nullptr) {
  Flow flow = Flow::Of(m, c);  // under the sampled loop, the held command's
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
                       [](const Vec& y, int) { return Sgn(y[kBetaDot]); }, law, &flow, on_command);
}

// tanh regularisation, adaptive Dormand-Prince (one smooth phase; hysteresis events recorded).
SoftSummary RunTanh(const Model& m, const Controller& c, const State& initial, const SoftOptions& o,
                    SampledLaw* law = nullptr, const CommandSink* on_command = nullptr) {
  SoftSummary s;
  Flow flow = Flow::Of(m, c);
  PhaseRunner runner(o, &s);
  runner.on_command = on_command;
  Vec y = ToVec(initial);
  double t = 0.0;
  auto sampled = [&] {  // an instant of the sampled loop: the flow takes the held command
    law->At(t, y[kAlpha], y[kAlphaDot]);
    HoldCommand(&flow, runner.held = law->held());
  };
  if (law) sampled();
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
                                    std::min({o.tau_end, kicks.next(), law ? law->Next() : o.tau_end}),
                                    ev, 0);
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
    } else if (end.stop == detail::Stop::kEnd && t < o.tau_end) {
      if (law && t >= law->Next()) sampled();
      if (t >= kicks.next()) kicks.Apply(&y);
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
                          const SoftOptions& o, SampledLaw* law = nullptr,
                          const CommandSink* on_command = nullptr) {
  Flow flow = Flow::Of(m, c);  // under the sampled loop, the held command's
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
                       [](const Vec&, int step_mode) { return step_mode; }, law, &flow, on_command);
}

}  // namespace

namespace {

// The message of a soft-ground run.
void Describe(SoftSummary* s) {
  s->message = fmt::format("{} at tau = {:.6g}: {} steps, {} rejected, {} rhs evaluations, {} mode "
                           "events, {} switches", ToString(s->termination), s->tau_final, s->steps,
                           s->rejected, s->rhs_evaluations, s->events.size(), s->switches.size());
}

void RequireSoft(const Model& model, const SoftOptions& options, const Controller& controller,
                 const State& initial) {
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
}

}  // namespace

SoftSummary SimulateSoft(const Model& model, const Controller& controller, const State& initial,
                         const SoftOptions& options) {
  RequireSoft(model, options, controller, initial);
  SoftSummary s;
  switch (options.method) {
    case SoftMethod::kFilippov: s = RunFilippov(model, controller, initial, options); break;
    case SoftMethod::kNaiveSign: s = RunNaive(model, controller, initial, options); break;
    case SoftMethod::kTanh: s = RunTanh(model, controller, initial, options); break;
    case SoftMethod::kMoreauJean: s = RunMoreauJean(model, controller, initial, options); break;
  }
  Describe(&s);
  return s;
}

SoftSummary SimulateSoftSampled(const Model& model, const Controller& controller,
                                const DigitalController& digital, const State& initial,
                                const SoftOptions& options, const CommandSink& on_command) {
  digital.ValidateWith(controller.gains);
  if (digital.continuous()) return SimulateSoft(model, controller, initial, options);
  RequireSoft(model, options, controller, initial);
  SampledLaw law(controller, digital, initial.alpha, initial.alpha_dot, initial.A);
  SoftSummary s;
  const Model& m = model;
  switch (options.method) {
    case SoftMethod::kFilippov: s = RunFilippov(m, controller, initial, options, &law, &on_command); break;
    case SoftMethod::kNaiveSign: s = RunNaive(m, controller, initial, options, &law, &on_command); break;
    case SoftMethod::kTanh: s = RunTanh(m, controller, initial, options, &law, &on_command); break;
    case SoftMethod::kMoreauJean: s = RunMoreauJean(m, controller, initial, options, &law, &on_command); break;
  }
  Describe(&s);
  return s;
}

}  // namespace wip
