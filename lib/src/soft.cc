// The soft-ground inclusion and its integrators. The event-driven (Filippov) integrator drives
// Odeint's Dormand-Prince stepper phase by phase, each phase in one mode, and finds every mode
// switch by root finding on the dense output.
#include "wip/soft.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <random>

#include <Eigen/Dense>
#include "roots.h"
#include <boost/numeric/odeint.hpp>
#include <ceres/jet.h>
#include <fmt/format.h>

#include "wip/certify.h"
#include "wip/dynamics.h"
#include "wip/error.h"
#include "wip/limits.h"
#include "wip/parallel.h"
#include "wip/interval.h"

namespace wip {
namespace odeint = boost::numeric::odeint;

std::string_view ToString(SoftMethod m) {
  switch (m) {
    case SoftMethod::kFilippov: return "filippov";
    case SoftMethod::kNaiveSign: return "naive-sign";
    case SoftMethod::kTanh: return "tanh";
    case SoftMethod::kMoreauJean: return "moreau-jean";
  }
  return "?";
}

SoftMethod ParseSoftMethod(std::string_view name) {
  for (SoftMethod m : {SoftMethod::kFilippov, SoftMethod::kNaiveSign, SoftMethod::kTanh,
                       SoftMethod::kMoreauJean}) {
    if (name == ToString(m)) return m;
  }
  throw invalid_argument("method", fmt::format("method = '{}' is unknown on soft ground: allowed "
                                               "filippov, naive-sign, tanh, moreau-jean", name));
}

void SoftOptions::Validate() const {
  limits::RequireRunLength("tau", tau_end);
  RequireInRange("rtol", rtol, 1e-15, 1.0, true, false);
  RequireInRange("atol", atol, 1e-300, 1.0, true, true);
  RequireInRange("step", step, tau_end * 1e-12, tau_end, true, true);
  RequireInRange("delta", delta, 1e-12, 1.0, true, true);
  if (max_steps < 1) throw invalid_argument("max_steps", "max_steps is not positive: allowed >= 1");
  if (method == SoftMethod::kNaiveSign || method == SoftMethod::kMoreauJean) {
    const double floor = tau_end / static_cast<double>(max_steps);  // the fixed steps are bounded
    if (step < floor) {
      throw invalid_argument("step", fmt::format("step = {:g} gives {:.3g} fixed steps over tau = {:g}: "
                                                 "allowed step >= tau / {} = {:g}", step,
                                                 tau_end / step, tau_end, max_steps, floor));
    }
  }
  limits::RequireOutputSpacing("dt_out", dt_out, tau_end);
  if (dt_out > 0.0) limits::RequireMemory("dt_out", (tau_end / dt_out + 1.0) * limits::kBytesPerRow);
  RequirePositive("fall_angle", fall_angle);
  RequirePositive("hysteresis", hysteresis);
  if (zeno_switches < 2) throw invalid_argument("zeno_switches", "zeno_switches must be >= 2");
  RequirePositive("zeno_window", zeno_window);
  if (kicks) {
    RequireInRange("noise", kicks->amplitude, 0.0, 10.0, true, true);
    RequireInRange("kick_interval", kicks->interval, tau_end / limits::kMaxRows, tau_end, true, true);
    RequireInRange("kick_start", kicks->start, 0.0, limits::kMaxTau, true, true);
  }
}

namespace {

using Vec = std::array<double, kFullDim>;

State ToState(const Vec& y) { return {y[kAlpha], y[kAlphaDot], y[kBeta], y[kBetaDot], y[kIntegral]}; }
Vec ToVec(const State& s) { return {s.alpha, s.alpha_dot, s.beta, s.beta_dot, s.A}; }

// f with beta'' = 0 (SOFT.md section 1), templated for exact df/dtau.
template <typename T>
T Friction(const Flow& f, const T& alpha, const T& alpha_dot, const T& A) {
  using std::cos;
  using std::sin;
  const T h = Torque(f, alpha, alpha_dot, A);
  const T sa = sin(alpha), ca = cos(alpha);
  const T g_a = sa - f.c_a * h;
  return f.zeta * alpha_dot * alpha_dot * sa + f.c_b * h - f.zeta * ca * g_a;
}

// The stick-mode flow: beta frozen, alpha'' = g_a.
struct StickSystem {
  Flow flow;
  long* evaluations;
  WIP_ALWAYS_INLINE void operator()(const Vec& y, Vec& d, double) const {
    ++*evaluations;
    const double h = Torque(flow, y[kAlpha], y[kAlphaDot], y[kIntegral]);
    d[kAlpha] = y[kAlphaDot];
    d[kAlphaDot] = std::sin(y[kAlpha]) - flow.c_a * h;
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

// df/dtau along the stick flow, exact through a Jet.
double FrictionRate(const Flow& f, const Vec& y) {
  using Jet = ceres::Jet<double, 1>;
  const double h = Torque(f, y[kAlpha], y[kAlphaDot], y[kIntegral]);
  const double alpha_ddot = std::sin(y[kAlpha]) - f.c_a * h;
  Jet a(y[kAlpha], 0), ad(y[kAlphaDot], 0), A(y[kIntegral], 0);
  a.v[0] = y[kAlphaDot];
  ad.v[0] = alpha_ddot;
  A.v[0] = y[kAlpha];
  return Friction<Jet>(f, a, ad, A).v[0];
}

struct EventSpec {
  int id;
  int direction;  // +1 rising, -1 falling
  std::function<double(const Vec&)> g;
};

struct PhaseEnd {
  double t;
  Vec x;
  int event = -1;  // id of the event that ended the phase; -1: reached t_end
};

// Integrates one phase of a mode with Dormand-Prince dense output until t_end or the earliest
// event; samples the trajectory on the global output grid.
class PhaseRunner {
 public:
  PhaseRunner(const SoftOptions& o, SoftSummary* s) : o_(o), s_(s) {}

  template <typename System>
  PhaseEnd Run(const System& sys, double t, Vec x, double t_end, const std::vector<EventSpec>& ev,
               int mode) {
    using Stepper = odeint::runge_kutta_dopri5<Vec>;
    using Checker = odeint::default_error_checker<double, odeint::array_algebra,
                                                  odeint::default_operations>;
    odeint::controlled_runge_kutta<Stepper> c{Checker(o_.atol, o_.rtol)};
    Vec dxdt, x_new, dxdt_new;
    sys(x, dxdt, t);
    std::vector<double> g0(ev.size());
    for (size_t i = 0; i < ev.size(); ++i) g0[i] = ev[i].g(x);
    while (t < t_end) {
      if (s_->steps >= o_.max_steps) return {t, x, -2};
      double h = std::min(dt_, t_end - t);
      const bool clipped = h < dt_;
      double tt = t;
      if (c.try_step(sys, x, dxdt, tt, x_new, dxdt_new, h) != odeint::success) {
        ++s_->rejected;
        dt_ = h;
        if (dt_ < 1e-15 * std::max(1.0, t)) return {t, x, -3};
        continue;
      }
      ++s_->steps;
      if (!clipped) dt_ = h;
      if (tt > t_end) tt = t_end;
      auto interpolate = [&](double at, Vec& out) {
        c.stepper().calc_state(at, out, x, dxdt, t, x_new, dxdt_new, tt);
      };
      int first = -1;
      double t_event = tt;
      for (size_t i = 0; i < ev.size(); ++i) {
        const double g1 = ev[i].g(x_new);
        const bool crossed = ev[i].direction > 0 ? (g0[i] < 0 && g1 >= 0) : (g0[i] > 0 && g1 <= 0);
        if (crossed) {
          double root = tt;
          if (g1 != 0.0) {
            auto fn = [&](double at) {
              Vec y;
              interpolate(at, y);
              return ev[i].g(y);
            };
            root = detail::BracketRoot(fn, t, tt, g0[i], g1).hi;  // the side past the crossing
          }
          if (first < 0 || root < t_event) {
            first = static_cast<int>(i);
            t_event = root;
          }
        }
        g0[i] = g1;
      }
      const double t_stop = first >= 0 ? t_event : tt;
      Sample(t, t_stop, tt, x_new, interpolate, mode);
      if (first >= 0) {
        Vec xe;
        if (t_event >= tt) xe = x_new; else interpolate(t_event, xe);
        return {t_event, xe, ev[first].id};
      }
      t = tt;
      x = x_new;
      dxdt = dxdt_new;
    }
    return {t, x, -1};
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
      s_->trajectory.push_back({next_out_, ToState(y)});
      s_->trajectory_modes.push_back(mode);
      next_out_ = (++out_index_) * o_.dt_out;
    }
  }
  void SampleAt(double t, const Vec& y, int mode) {  // for fixed-step methods
    if (o_.dt_out <= 0.0) return;
    while (next_out_ <= t + 1e-9 * o_.step) {
      s_->trajectory.push_back({t, ToState(y)});
      s_->trajectory_modes.push_back(mode);
      next_out_ = (++out_index_) * o_.dt_out;
    }
  }

 private:
  const SoftOptions& o_;
  SoftSummary* s_;
  double dt_ = 1e-3;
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

int Sgn(double v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); }

enum EventId { kBetaDotZero = 0, kFrictionUp, kFrictionDown, kFallUp, kFallDown, kHystUp, kHystDown, kSpeed };

SoftSummary RunFilippov(const Model& m, const Controller& c, const State& initial,
                        const SoftOptions& o) {
  SoftSummary s;
  const Flow flow = Flow::Of(m, c);
  const double nu = m.nu();
  PhaseRunner runner(o, &s);
  Vec y = ToVec(initial);
  int mode = InitialMode(m, c, initial);
  if (mode == 0) y[kBetaDot] = 0.0;
  double t = 0.0;
  Hysteresis hyst = Hysteresis::From(o.hysteresis, initial.beta_dot);
  KickSource kicks(o.kicks);
  std::vector<double> recent_switches;
  bool stick_exit_disarmed = false;  // a grazing touch of |f| = nu: wait until |f| < nu again
  auto record = [&](EventKind kind, int after) {
    s.events.push_back({t, kind, after, ToState(y)});
    recent_switches.push_back(t);
    if (recent_switches.size() > static_cast<size_t>(o.zeno_switches)) {
      recent_switches.erase(recent_switches.begin());
    }
  };
  auto zeno = [&]() {
    return recent_switches.size() == static_cast<size_t>(o.zeno_switches) &&
           recent_switches.back() - recent_switches.front() < o.zeno_window;
  };
  const double fa = o.fall_angle;
  while (t < o.tau_end) {
    const double phase_end = std::min(o.tau_end, kicks.next());
    std::vector<EventSpec> ev;
    if (o.detect_fall) {
      ev.push_back({kFallUp, +1, [fa](const Vec& v) { return v[kAlpha] - fa; }});
      ev.push_back({kFallDown, -1, [fa](const Vec& v) { return v[kAlpha] + fa; }});
    }
    if (c.wheel_speed_limit) {
      const double lim = *c.wheel_speed_limit;
      ev.push_back({kSpeed, +1, [lim](const Vec& v) { return std::fabs(v[kBetaDot]) - lim; }});
    }
    PhaseEnd end;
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
      end = runner.Run(SlipSystem{flow, nu, mode, o.delta, &s.rhs_evaluations}, t, y, phase_end, ev, mode);
    } else {
      const double f_now = Friction(flow, y[kAlpha], y[kAlphaDot], y[kIntegral]);
      if (stick_exit_disarmed && std::fabs(f_now) < nu * (1 - 1e-9)) stick_exit_disarmed = false;
      if (!stick_exit_disarmed) {
        ev.push_back({kFrictionUp, +1, [flow, nu](const Vec& v) {
                        return Friction(flow, v[kAlpha], v[kAlphaDot], v[kIntegral]) - nu;
                      }});
        ev.push_back({kFrictionDown, -1, [flow, nu](const Vec& v) {
                        return Friction(flow, v[kAlpha], v[kAlphaDot], v[kIntegral]) + nu;
                      }});
      }
      end = runner.Run(StickSystem{flow, &s.rhs_evaluations}, t, y, phase_end, ev, 0);
    }
    t = end.t;
    y = end.x;
    if (end.event == -2) {
      s.termination = Termination::kMaxSteps;
      break;
    }
    if (end.event == -3) {
      s.termination = Termination::kStepSizeUnderflow;
      break;
    }
    switch (end.event) {
      case -1:  // phase end: the horizon, or a kick
        if (t >= kicks.next() && t < o.tau_end) {
          kicks.Apply(&y);
          if (mode == 0 && y[kBetaDot] != 0.0) {
            mode = Sgn(y[kBetaDot]);  // a micro-slip, re-captured by the beta' = 0 event
            record(EventKind::kSlip, mode);
          } else if (mode != 0 && Sgn(y[kBetaDot]) != mode && y[kBetaDot] != 0.0) {
            mode = Sgn(y[kBetaDot]);  // the kick reversed the wheel
            record(EventKind::kCross, mode);
          }
        }
        break;
      case kFallUp:
      case kFallDown:
        s.events.push_back({t, EventKind::kFall, mode, ToState(y)});
        s.termination = Termination::kFell;
        t = o.tau_end + 1;  // leave the loop
        break;
      case kSpeed:
        s.events.push_back({t, EventKind::kMotorLimit, mode, ToState(y)});
        s.termination = Termination::kMotorLimit;
        t = o.tau_end + 1;
        break;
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
        const double f = Friction(flow, y[kAlpha], y[kAlphaDot], y[kIntegral]);
        if (std::fabs(f) <= nu || zeno()) {
          if (zeno()) ++s.zeno_fallbacks;
          mode = 0;
          record(EventKind::kStick, 0);
        } else {
          mode = Sgn(f);
          record(EventKind::kCross, mode);
        }
        break;
      }
      case kFrictionUp:
      case kFrictionDown: {
        const int sgn = end.event == kFrictionUp ? 1 : -1;
        // Grazing: leave stick only if f is moving outwards (s f' > 0); otherwise stay.
        if (sgn * FrictionRate(flow, y) > 0) {
          mode = sgn;
          y[kBetaDot] = 0.0;
          record(EventKind::kSlip, mode);
        } else {
          stick_exit_disarmed = true;
        }
        break;
      }
      default:
        break;
    }
  }
  if (t > o.tau_end) t = s.events.empty() ? o.tau_end : s.events.back().tau;
  s.final = ToState(y);
  s.final_mode = mode;
  s.tau_final = std::min(t, o.tau_end);
  if (s.termination == Termination::kFell || s.termination == Termination::kMotorLimit) {
    s.tau_final = s.events.back().tau;
    if (o.dt_out > 0) {
      s.trajectory.push_back({s.tau_final, s.final});
      s.trajectory_modes.push_back(mode);
    }
  }
  return s;
}

// Fixed-step RK4 with phi = -nu sign(beta') (sign(0) = 0), the paper's integration.
SoftSummary RunNaive(const Model& m, const Controller& c, const State& initial, const SoftOptions& o) {
  SoftSummary s;
  const Flow flow = Flow::Of(m, c);
  const double nu = m.nu();
  auto sys = [&](const Vec& y, Vec& d, double) {
    ++s.rhs_evaluations;
    FullRhs(flow, y.data(), d.data(), -nu * Sgn(y[kBetaDot]));
  };
  odeint::runge_kutta4<Vec> rk4;
  PhaseRunner sampler(o, &s);
  Vec y = ToVec(initial);
  Hysteresis hyst = Hysteresis::From(o.hysteresis, initial.beta_dot);
  KickSource kicks(o.kicks);
  const long n = static_cast<long>(std::ceil(o.tau_end / o.step - 1e-9));
  double t = 0.0;
  sampler.SampleAt(0.0, y, Sgn(y[kBetaDot]));
  for (long i = 0; i < n; ++i) {
    const double t_new = i + 1 == n ? o.tau_end : (i + 1) * o.step;
    rk4.do_step(sys, y, t, t_new - t);
    t = t_new;
    ++s.steps;
    if (t >= kicks.next()) kicks.Apply(&y);
    hyst.Update(t, y[kBetaDot], &s.switches);
    sampler.SampleAt(t, y, Sgn(y[kBetaDot]));
    if (o.detect_fall && std::fabs(y[kAlpha]) >= o.fall_angle) {
      s.termination = Termination::kFell;
      s.events.push_back({t, EventKind::kFall, Sgn(y[kBetaDot]), ToState(y)});
      break;
    }
  }
  s.final = ToState(y);
  s.final_mode = Sgn(y[kBetaDot]);
  s.tau_final = t;
  return s;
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
    } else if (end.event == -1 && t >= kicks.next() && t < o.tau_end) {
      kicks.Apply(&y);
    } else if (end.event < -1) {
      s.termination = end.event == -2 ? Termination::kMaxSteps : Termination::kStepSizeUnderflow;
      break;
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
  SoftSummary s;
  const Flow flow = Flow::Of(m, c);
  const double nu = m.nu();
  PhaseRunner sampler(o, &s);
  Vec y = ToVec(initial);
  Hysteresis hyst = Hysteresis::From(o.hysteresis, initial.beta_dot);
  KickSource kicks(o.kicks);
  const long n = static_cast<long>(std::ceil(o.tau_end / o.step - 1e-9));
  double t = 0.0;
  int mode = InitialMode(m, c, initial);
  sampler.SampleAt(0.0, y, mode);
  for (long i = 0; i < n; ++i) {
    const double t_new = i + 1 == n ? o.tau_end : (i + 1) * o.step;
    const double h = t_new - t;
    ++s.rhs_evaluations;
    const double alpha = y[kAlpha];
    const double torque = Torque(flow, alpha, y[kAlphaDot], y[kIntegral]);
    const double g_a = std::sin(alpha) - flow.c_a * torque;
    const double f = Friction(flow, alpha, y[kAlphaDot], y[kIntegral]);
    const double d = SoftDeterminant(m, alpha);
    const double v_free = y[kBetaDot] + h * f / d;
    double phi;
    if (std::fabs(v_free) <= h * nu / d) {
      phi = -d * y[kBetaDot] / h - f;  // lands exactly on beta' = 0
      mode = 0;
    } else {
      phi = -nu * Sgn(v_free);
      mode = Sgn(v_free);
    }
    const double beta_ddot = (f + phi) / d;
    y[kBetaDot] = mode == 0 ? 0.0 : y[kBetaDot] + h * beta_ddot;
    y[kAlphaDot] += h * (g_a - flow.rho * std::cos(alpha) * beta_ddot);
    y[kAlpha] += h * y[kAlphaDot];
    y[kBeta] += h * y[kBetaDot];
    y[kIntegral] += h * y[kAlpha];
    t = t_new;
    ++s.steps;
    if (t >= kicks.next()) kicks.Apply(&y);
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

}  // namespace

double HoldingFriction(const Model& model, const Controller& controller, const State& st) {
  return Friction(Flow::Of(model, controller), st.alpha, st.alpha_dot, st.A);
}

double SoftDeterminant(const Model& model, double alpha) {
  const double s = std::sin(alpha);
  return model.rho() * (2.0 + model.zeta() * s * s);
}

double SlipWheelAcceleration(const Model& model, const Controller& controller, const State& st,
                             int mode) {
  return (HoldingFriction(model, controller, st) - model.nu() * mode) / SoftDeterminant(model, st.alpha);
}

int InitialMode(const Model& model, const Controller& controller, const State& st) {
  if (st.beta_dot != 0.0) return Sgn(st.beta_dot);
  const double f = HoldingFriction(model, controller, st);
  return std::fabs(f) <= model.nu() ? 0 : Sgn(f);
}

SoftSummary SimulateSoft(const Model& model, const Controller& controller, const State& initial,
                         const SoftOptions& options) {
  options.Validate();
  controller.Validate();
  initial.Validate();
  if (!model.is_soft()) {
    throw invalid_argument("surface", "the stick-slip integrator needs soft ground: allowed --surface soft");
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

// ---- analysis -------------------------------------------------------------------------------

std::vector<BranchEquilibrium> BranchEquilibria(const Model& model, const Controller& controller,
                                                int branch) {
  if (branch != 1 && branch != -1) {
    throw invalid_argument("branch", fmt::format("branch = {} is out of range: allowed +1, -1",
                                                 branch));
  }
  EquilibriaOptions o;
  o.phi = -model.nu() * branch;
  o.lo = -M_PI / 2;
  o.hi = M_PI / 2;
  const Model flat = model.WithSurface(Flat{});
  std::vector<BranchEquilibrium> out;
  for (const Equilibrium& e : FindEquilibria(flat, controller, o).equilibria) {
    BranchEquilibrium b;
    b.equilibrium = e;
    b.is_virtual = e.beta_ddot * branch < 0;
    out.push_back(b);
  }
  return out;
}

std::vector<std::complex<double>> BlockedWheelEigenvalues(const Model& model,
                                                          const Controller& controller,
                                                          double alpha) {
  const Flow f = Flow::Of(model, controller);
  // alpha'' = sin a - c_a (k1 a + k2 a'): [[0, 1], [cos a - c_a k1, -c_a k2]]
  const double j21 = std::cos(alpha) - f.c_a * controller.gains.k1;
  const double j22 = -f.c_a * controller.gains.k2;
  const std::complex<double> disc = std::sqrt(std::complex<double>(j22 * j22 + 4 * j21));
  return {(j22 + disc) / 2.0, (j22 - disc) / 2.0};
}

std::vector<BlockedEquilibrium> BlockedWheelEquilibria(const Model& model,
                                                       const Controller& controller) {
  const Flow f = Flow::Of(model, controller);
  const double k1 = controller.gains.k1;
  // g(a) = sin a - c_a k1 a, enclosed with g' and g'' for the certified search.
  const double c_a = f.c_a;
  const EnclosedFunction g = [c_a, k1](const Enclosure& e) {
    const Interval a = ToInterval(e);
    const Interval gain = Interval(c_a) * k1;
    return TaylorEnclosure{ToEnclosure(sin(a) - gain * a), ToEnclosure(cos(a) - gain),
                           ToEnclosure(-sin(a))};
  };
  const RootCertificate proof = CertifyRoots(g, -M_PI, M_PI);
  std::vector<BlockedEquilibrium> out;
  auto add = [&](double root, const Enclosure& enclosure, bool certified) {
    BlockedEquilibrium b;
    b.alpha = root;
    b.enclosure = enclosure;
    b.certified = certified;
    b.required_friction = std::fabs(f.c_b * k1 * root);
    b.sticks = b.required_friction <= model.nu();
    b.eigenvalues = BlockedWheelEigenvalues(model, controller, root);
    out.push_back(b);
  };
  const auto point = [&](double a) {
    return std::make_pair(std::sin(a) - f.c_a * k1 * a, std::cos(a) - f.c_a * k1);
  };
  for (const CertifiedRoot& r : proof.roots) add(Polish(r.enclosure, r.value, point), r.enclosure, true);
  for (const Enclosure& u : proof.undecided) {  // a double root where g may vanish: kept, flagged
    const Enclosure gm = g({u.mid(), u.mid()}).f;
    if (gm.lo <= 0.0 && 0.0 <= gm.hi) add(u.mid(), u, false);
  }
  std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return x.alpha < y.alpha; });
  return out;
}

InclusionCheck CheckBranchFixedPoint(const Model& model, const Controller& controller) {
  InclusionCheck r;
  const Flow f = Flow::Of(model, controller);
  const double nu = model.nu();
  const double s = f.p + f.q;
  r.A_branch = controller.gains.k3 != 0.0 ? nu / (2 * s * controller.gains.k3) : 0.0;  // A^+
  const State st{0.0, 0.0, 0.0, 0.0, r.A_branch};
  const double fr = HoldingFriction(model, controller, st);
  r.f_over_nu = nu > 0 ? fr / nu : NAN;
  r.slip_beta_ddot = (fr - nu) / SoftDeterminant(model, 0.0);
  const double h = Torque(f, 0.0, 0.0, r.A_branch);
  r.stick_alpha_ddot = -f.c_a * h;
  r.equilibrium_of_inclusion = std::fabs(r.slip_beta_ddot) < 1e-14 && std::fabs(r.stick_alpha_ddot) < 1e-14;
  // Blocked-wheel dynamics (alpha, alpha', A): alpha'' = sin a - c_a (k1 a + k2 a' + k3 A).
  Eigen::Matrix3d J;
  J << 0, 1, 0, 1 - f.c_a * f.k1, -f.c_a * f.k2, -f.c_a * f.k3, 1, 0, 0;
  Eigen::EigenSolver<Eigen::Matrix3d> es(J, false);
  for (int i = 0; i < 3; ++i) r.stick_roots.push_back(es.eigenvalues()[i]);
  std::sort(r.stick_roots.begin(), r.stick_roots.end(),
            [](const auto& a, const auto& b) { return a.real() > b.real(); });
  return r;
}

void CycleOptions::Validate() const {
  soft.Validate();
  limits::RequireCount("cycles", cycles, 1, limits::kMaxCycles);
  RequireInRange("noise", noise, 0.0, 10.0, true, true);
  limits::RequireCount("noise_runs", noise_runs, 1, limits::kMaxRuns);
  RequireInRange("noise_start", noise_start, 0.0, limits::kMaxTau, true, true);
  limits::RequireRunLength("noise_horizon", noise_horizon);
  ValidateThreads(threads);
}

CycleSummary AnalyseCycle(const Model& model, const Controller& controller, const State& initial,
                          const CycleOptions& o, const ProgressCallback& progress) {
  o.Validate();
  CycleSummary r;
  SoftOptions so = o.soft;
  so.kicks.reset();
  so.dt_out = 0.0;
  // Run long enough for the requested number of full cycles after the first stick exit.
  double horizon = std::max(so.tau_end, 1000.0);
  SoftSummary run;
  std::vector<const Event*> entries, exits;
  for (int attempt = 0; attempt < 6; ++attempt) {
    so.tau_end = horizon;
    run = SimulateSoft(model, controller, initial, so);
    entries.clear();
    exits.clear();
    for (const Event& e : run.events) {
      if (e.kind == EventKind::kStick) entries.push_back(&e);
      if (e.kind == EventKind::kSlip && !entries.empty()) exits.push_back(&e);
    }
    if (static_cast<int>(exits.size()) >= 2 * o.cycles + 1 || run.termination != Termination::kReachedEnd) break;
    horizon *= 2;
  }
  if (!entries.empty()) r.first_stick_entry = entries.front()->tau;
  if (!exits.empty()) r.first_switch = exits.front()->tau;
  for (const Event* e : exits) r.switch_times.push_back(e->tau);
  for (const Event* e : entries) r.stick_entries.push_back(e->tau);
  const size_t k = exits.size();
  if (k >= 3) {
    r.periodic = true;
    r.period = exits[k - 1]->tau - exits[k - 3]->tau;
    r.half_period = exits[k - 1]->tau - exits[k - 2]->tau;
    // The stick phase that ended with the last exit.
    const Event* last_exit = exits[k - 1];
    const Event* entry = nullptr;
    for (const Event* e : entries) {
      if (e->tau < last_exit->tau) entry = e;
    }
    r.stick_dwell = entry ? last_exit->tau - entry->tau : 0.0;
    // Ranges over one full cycle, from a re-run that starts at a stick entry (beta' = 0 and
    // |f| < nu: an unambiguous initial mode) and samples finely.
    const Event* start = entries[entries.size() >= 3 ? entries.size() - 3 : 0];
    SoftOptions sample = so;
    sample.tau_end = r.period;
    sample.dt_out = 0.01;
    const SoftSummary cyc = SimulateSoft(model, controller, start->state, sample);
    auto range = [&](auto get) {
      CycleSummary::Range q{1e300, -1e300};
      for (const Sample& p : cyc.trajectory) {
        q.lo = std::min(q.lo, get(p.state));
        q.hi = std::max(q.hi, get(p.state));
      }
      return q;
    };
    r.alpha = range([](const State& s) { return s.alpha; });
    r.alpha_dot = range([](const State& s) { return s.alpha_dot; });
    r.A = range([](const State& s) { return s.A; });
    r.beta_dot = range([](const State& s) { return s.beta_dot; });
    r.beta = range([](const State& s) { return s.beta; });
    if (entries.size() >= 3) {
      const State& a = entries[entries.size() - 3]->state;
      const State& b = entries[entries.size() - 1]->state;
      r.contraction = std::sqrt(std::pow(a.alpha - b.alpha, 2) + std::pow(a.alpha_dot - b.alpha_dot, 2) +
                                std::pow(a.A - b.A, 2));
    }
  }
  if (o.noise > 0.0) {
    struct NoiseRun {
      double first = NAN;
      std::vector<double> halves;
      int same = 0, opposite = 0;
    };
    std::vector<NoiseRun> runs(o.noise_runs);
    ParallelFor(
        runs.size(), o.threads,
        [&](size_t i) {
          SoftOptions ns = o.soft;
          ns.dt_out = 0.0;
          ns.tau_end = o.noise_horizon;
          Kicks kick;
          kick.amplitude = o.noise;
          kick.start = o.noise_start;
          kick.seed = o.seed * 1000003u + i;
          ns.kicks = kick;
          const SoftSummary s = SimulateSoft(model, controller, initial, ns);
          NoiseRun& nr = runs[i];
          int previous = 0;
          double previous_t = NAN;
          for (const auto& [tau, dir] : s.switches) {
            if (tau >= o.noise_start) {
              if (std::isnan(nr.first)) nr.first = tau;
              if (!std::isnan(previous_t) && previous_t >= o.noise_start) nr.halves.push_back(tau - previous_t);
            }
            if (previous != 0 && tau >= o.noise_start) (dir == previous ? nr.same : nr.opposite)++;
            previous = dir;
            previous_t = tau;
          }
        },
        progress);
    std::vector<double> firsts, halves;
    int same = 0, total = 0;
    for (const NoiseRun& nr : runs) {
      if (!std::isnan(nr.first)) firsts.push_back(nr.first);
      halves.insert(halves.end(), nr.halves.begin(), nr.halves.end());
      same += nr.same;
      total += nr.same + nr.opposite;
    }
    // A mean needs one sample and a spread two; else NaN, and noise_status says which is missing.
    auto mean_std = [](const std::vector<double>& v, double* mean, double* sd) {
      *mean = *sd = NAN;
      if (v.empty()) return;
      *mean = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
      double acc = 0.0;
      for (double x : v) acc += (x - *mean) * (x - *mean);
      if (v.size() > 1) *sd = std::sqrt(acc / (v.size() - 1));
    };
    r.noise_switching_runs = static_cast<int>(firsts.size());
    r.noise_half_periods = static_cast<int>(halves.size());
    r.noise_status = firsts.empty()      ? "no switch after noise_start"
                     : halves.empty()    ? "no half period after noise_start"
                     : firsts.size() < 2 ? "one run switched: no spread"
                     : halves.size() < 2 ? "one half period: no spread"
                                         : "measured";
    mean_std(firsts, &r.switch_time_mean, &r.switch_time_std);
    double half_mean = NAN, half_std = NAN;
    mean_std(halves, &half_mean, &half_std);
    r.period_mean = 2 * half_mean;
    r.period_std = 2 * half_std;
    r.wrong_way_fraction = total > 0 ? static_cast<double>(same) / total : 0.0;
    r.noise_runs = o.noise_runs;
  }
  r.message = r.periodic
                  ? fmt::format("stick-slip limit cycle: period {:.10g}, stick dwell {:.10g}, first "
                                "switch {:.10g}", r.period, r.stick_dwell, r.first_switch)
                  : "no periodic stick-slip cycle found";
  return r;
}

}  // namespace wip
