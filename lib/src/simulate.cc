// The simulation driver (simulate.h): events, output and the fixed-step methods on the one
// integration engine (integrate/adaptive.h), and the basin classification of initial states.
#include "wip/simulate.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <ceres/jet.h>
#include <fmt/format.h>

#include "integrate/adaptive.h"
#include "roots.h"

#include "wip/digital_controller.h"
#include "wip/dynamics.h"
#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/limits.h"
#include "wip/parse.h"
#include "wip/simulation.h"

namespace wip {
namespace odeint = boost::numeric::odeint;
using detail::Stop;

std::string_view ToString(Method method) { return NameIn(kMethodNames, method); }

Method ParseMethod(std::string_view name) {
  return ValueIn(kMethodNames, "method", name);
}

std::string_view ToString(EventKind kind) { return NameIn(kEventKindNames, kind); }

std::string_view ToString(Termination termination) { return NameIn(kTerminationNames, termination); }

void State::Validate() const {
  RequireMagnitude("alpha0", alpha, limits::kMaxAngle);
  RequireMagnitude("alpha_dot0", alpha_dot, limits::kMaxAngle);
  RequireMagnitude("beta0", beta, 1e9);
  RequireMagnitude("beta_dot0", beta_dot, 1e6);
  RequireMagnitude("A0", A, 1e9);
}

Threshold ParseThreshold(const std::string& spec) {
  const auto c1 = spec.find(':');
  if (c1 == std::string::npos) {
    throw invalid_argument("threshold", fmt::format("threshold = '{}' is malformed: allowed "
                                                    "NAME:VALUE[:up|down], NAME in {}", spec,
                                                    AllowedNames(kStateVariableNames)));
  }
  const std::string name = spec.substr(0, c1);
  std::string rest = spec.substr(c1 + 1), dir = "both";
  if (const auto c2 = rest.find(':'); c2 != std::string::npos) {
    dir = rest.substr(c2 + 1);
    rest = rest.substr(0, c2);
  }
  Threshold t;
  auto unknown = [](const char* what, const std::string& text, const std::string& allowed) {
    return invalid_argument("threshold", fmt::format("threshold {} '{}' is unknown: allowed {}",
                                                     what, text, allowed));
  };
  const auto* variable = std::find_if(std::begin(kStateVariableNames), std::end(kStateVariableNames),
                                      [&](const auto& e) { return e.name == name; });
  if (variable == std::end(kStateVariableNames)) {
    throw unknown("variable", name, AllowedNames(kStateVariableNames));
  }
  t.index = variable->value;
  t.value = ParseReal("threshold", rest);
  const auto* crossing = std::find_if(std::begin(kCrossingNames), std::end(kCrossingNames),
                                      [&](const auto& e) { return e.name == dir; });
  if (crossing == std::end(kCrossingNames)) throw unknown("direction", dir, AllowedNames(kCrossingNames));
  t.direction = crossing->value;
  t.stop = true;
  return t;
}

void SimulateOptions::Validate() const {
  limits::RequireRunLength("tau", tau_end);
  RequireInRange("rtol", rtol, 1e-15, 1.0, true, false);
  RequireInRange("atol", atol, 1e-300, 1.0, true, true);
  RequireInRange("step", step, tau_end * 1e-12, tau_end, true, true);
  limits::RequireOutputSpacing("dt_out", dt_out, tau_end);
  if (dt_out > 0.0) limits::RequireMemory("dt_out", (tau_end / dt_out + 1.0) * limits::kBytesPerRow);
  RequirePositive("fall_angle", fall_angle);
  RequirePositive("caught_radius", caught_radius);
  if (target_alpha) RequireFinite("target_alpha", *target_alpha);
  for (const Threshold& t : thresholds) {
    if (t.index < 0 || t.index >= kFullDim) {
      throw invalid_argument("threshold", "threshold variable index must be in [0, 4]");
    }
    RequireFinite("threshold", t.value);
  }
  if (max_steps <= 0) throw invalid_argument("max_steps", "max_steps must be > 0");
  if (fixed_step && method == Method::kRosenbrock4) {
    throw invalid_argument("method", "method = rosenbrock4 has no fixed-step form: allowed fixed "
                                     "steps with rk4, dopri5 or rk78");
  }
}

std::string SimulateSummary::BriefReport() const {
  return fmt::format("{} at tau = {:.6g}: {} steps, {} rejected, {} rhs evaluations, {} events",
                     ToString(termination), tau_final, steps, rejected, rhs_evaluations,
                     events.size());
}

double NearestEquilibrium(const Model& model, const Gains& gains, double guess) {
  if (gains.k3 != 0.0) return 0.0;  // A' = alpha forces alpha* = 0 under PID
  const Flow flow = Flow::Of(model, ControllerWith(gains));
  const detail::NewtonResult r = detail::NewtonRoot(
      [&flow](double x) {
        const SecondOrder<double> g = StationaryTaylor(flow, x);
        return std::make_pair(g.value, g.first);
      },
      guess, -M_PI, M_PI);
  // At a double root Newton converges linearly and stalls short of 4 ulp: its last iterate is kept
  // where G vanishes there to within rounding.
  const bool root = r.converged || (std::isfinite(r.x) && std::fabs(r.x) <= M_PI &&
                                    std::fabs(StationaryFunction(flow, r.x)) < 1e-12);
  return root ? r.x : 0.0;
}

namespace {

using Vec = std::array<double, kFullDim>;

State ToState(const Vec& y) { return {y[kAlpha], y[kAlphaDot], y[kBeta], y[kBetaDot], y[kIntegral]}; }
Vec ToVec(const State& s) { return {s.alpha, s.alpha_dot, s.beta, s.beta_dot, s.A}; }

// The right-hand side as Odeint sees it, counting its calls, and its exact Jacobian (for the
// stiff method) by forward differentiation of the same right-hand side on Jets.
struct System {
  Flow flow;  // by value: see Flow
  Equations equations;
  long* evaluations;
  WIP_ALWAYS_INLINE void operator()(const Vec& y, Vec& dydt, double /*tau*/) const {
    ++*evaluations;
    Rhs(y, dydt);
  }
  template <typename Matrix>
  void Jacobian(const Vec& y, Matrix& j) const {
    using Jet = ceres::Jet<double, kFullDim>;
    std::array<Jet, kFullDim> yj, dj;
    for (int i = 0; i < kFullDim; ++i) yj[i] = Jet(y[i], i);
    Rhs(yj, dj);
    for (int r = 0; r < kFullDim; ++r) {
      for (int c = 0; c < kFullDim; ++c) j(r, c) = dj[r].v[c];
    }
  }
  template <typename T>
  WIP_ALWAYS_INLINE void Rhs(const std::array<T, kFullDim>& y, std::array<T, kFullDim>& dydt) const {
    if (equations == Equations::kFull) {
      FullRhs(flow, y.data(), dydt.data());
    } else {
      dydt[kAlpha] = y[kAlphaDot];
      dydt[kAlphaDot] = ReducedAlphaDdot(flow, y[kAlpha], y[kAlphaDot], y[kIntegral]);
      dydt[kBeta] = y[kBetaDot];
      dydt[kBetaDot] = ReducedWheelAcceleration(flow, y[kAlpha], y[kAlphaDot], y[kIntegral]);
      dydt[kIntegral] = y[kAlpha];
    }
  }
};

// One event function g(y) with a direction filter (+1 rising through 0, -1 falling, 0 either).
// The functions are few and fixed, so they are data evaluated by a switch (inlined in the step
// loop), not type-erased callables.
enum class EventShape {
  kOffset,     // y[index] - value
  kAbsOffset,  // |y[index]| - value
  kBall,       // (alpha - value)^2 + alpha'^2 - radius^2
};

struct EventFunction {
  EventKind kind;
  int direction;
  bool terminal;
  EventShape shape;
  int index;
  double value;
  double radius2 = 0.0;
  bool active = true;
  double g(const Vec& y) const {
    switch (shape) {
      case EventShape::kOffset: return y[index] - value;
      case EventShape::kAbsOffset: return std::fabs(y[index]) - value;
      case EventShape::kBall: {
        const double da = y[kAlpha] - value;
        return da * da + y[kAlphaDot] * y[kAlphaDot] - radius2;
      }
    }
    return 0.0;
  }
};

bool Crossed(const EventFunction& e, double g0, double g1) {
  if (e.direction > 0) return g0 < 0.0 && g1 >= 0.0;
  if (e.direction < 0) return g0 > 0.0 && g1 <= 0.0;
  return (g0 < 0.0 && g1 >= 0.0) || (g0 > 0.0 && g1 <= 0.0);
}

// Drives any Odeint stepper through [0, tau_end] with event location on an interpolant.
class Driver {
 public:
  Driver(const Model& m, const Controller& c, const SimulateOptions& o, SimulateSummary* s,
         const CommandSink* on_command = nullptr)
      : model_(m), controller_(c), options_(o), summary_(s),
        system_{Flow::Of(m, c), o.equations, &s->rhs_evaluations}, on_command_(on_command) {
    BuildEvents();
  }

  // The sampled loop's held command u from now on: the flow's torque is u, a law with
  // k1 = k2 = k3 = 0 and h0 = u, unsaturated (u is). The events keep the controller's own target.
  void Hold(double u) {
    Flow& f = system_.flow;
    f.k1 = f.k2 = f.k3 = 0.0;
    f.h0 = u;
    f.saturated = false;
  }

  // interpolate(t, x): the state at t inside the last accepted step.
  // Returns true when the run must stop at an event inside [t0, t1].
  template <typename Interpolate>
  bool AfterStep(double t0, const Vec& x0, double t1, const Vec& x1, Interpolate&& interpolate) {
    // Earliest event in the step.
    int first = -1;
    double t_event = t1;
    for (size_t i = 0; i < events_.size(); ++i) {
      EventFunction& e = events_[i];
      if (!e.active) continue;
      const double g0 = e.g(x0), g1 = e.g(x1);
      if (!Crossed(e, g0, g1)) continue;
      const double root = detail::LocateEvent<Vec>([&e](const Vec& x) { return e.g(x); }, t0, t1,
                                                   g0, g1, interpolate);
      if (root < t_event || first < 0) {
        t_event = root;
        first = static_cast<int>(i);
      }
    }
    Vec x_event = x1;
    if (first >= 0 && t_event < t1) interpolate(t_event, x_event);
    const double t_limit = first >= 0 ? t_event : t1;
    // Trajectory samples up to the event (or the step end).
    if (options_.dt_out > 0.0) {
      while (next_out_ <= t_limit + 1e-12 * std::max(1.0, t_limit)) {
        Vec x;
        const double t = std::min(next_out_, t1);
        if (t >= t1) x = x1; else interpolate(t, x);
        Record({t, ToState(x)});
        next_out_ = (++out_index_) * options_.dt_out;
      }
    }
    if (first < 0) return false;
    EventFunction& e = events_[first];
    summary_->events.push_back({t_event, e.kind, +1, ToState(x_event)});
    if (e.kind == EventKind::kCaught) e.active = false;  // the first entry is what counts
    if (e.terminal) {
      Finish(t_event, x_event, TerminationOf(e.kind));
      return true;
    }
    // A non-terminal event: look for further events later in the same step, the one that just
    // fired excluded (its g is at round-off level at the event state).
    const bool was_active = e.active;
    e.active = false;
    const bool stop = AfterStepTail(t_event, x_event, t1, x1, interpolate);
    events_[first].active = was_active;
    return stop;
  }

  void Finish(double t, const Vec& x, Termination why) {
    summary_->final = ToState(x);
    summary_->tau_final = t;
    summary_->termination = why;
    if (options_.dt_out > 0.0 && !(last_sample_ >= t)) Record({t, ToState(x)});
  }

  // A trajectory sample: to the options' sink where there is one, else into the summary.
  void Record(const Sample& p) {
    last_sample_ = p.tau;
    if (options_.on_sample) {
      options_.on_sample(p);
    } else {
      summary_->trajectory.push_back(p);
    }
    if (on_command_ && *on_command_) (*on_command_)(system_.flow.h0);
  }

  const System& system() const { return system_; }

 private:
  template <typename Interpolate>
  bool AfterStepTail(double t0, const Vec& x0, double t1, const Vec& x1, Interpolate&& interp) {
    return AfterStep(t0, x0, t1, x1, interp);  // the same step, not a new one
  }

  static Termination TerminationOf(EventKind kind) {
    switch (kind) {
      case EventKind::kFall: return Termination::kFell;
      case EventKind::kCaught: return Termination::kCaught;
      case EventKind::kMotorLimit: return Termination::kMotorLimit;
      default: return Termination::kThreshold;
    }
  }

  void BuildEvents() {
    if (options_.detect_fall) {
      const double a = options_.fall_angle;
      events_.push_back({EventKind::kFall, +1, true, EventShape::kOffset, kAlpha, a});
      events_.push_back({EventKind::kFall, -1, true, EventShape::kOffset, kAlpha, -a});
    }
    const double target = options_.target_alpha
                              ? *options_.target_alpha
                              : NearestEquilibrium(model_, controller_.gains);
    events_.push_back({EventKind::kCaught, -1, options_.stop_when_caught, EventShape::kBall,
                       kAlpha, target, options_.caught_radius * options_.caught_radius});
    if (controller_.wheel_speed_limit) {
      events_.push_back({EventKind::kMotorLimit, 0, true, EventShape::kAbsOffset, kBetaDot,
                         *controller_.wheel_speed_limit});
    }
    for (const Threshold& th : options_.thresholds) {
      events_.push_back({EventKind::kThreshold, th.direction, th.stop, EventShape::kOffset,
                         th.index, th.value});
    }
  }

  const Model& model_;
  const Controller& controller_;
  const SimulateOptions& options_;
  SimulateSummary* summary_;
  System system_;
  std::vector<EventFunction> events_;
  double next_out_ = 0.0;
  long out_index_ = 0;
  double last_sample_ = NAN;  // tau of the last trajectory sample recorded (none: NaN)
  const CommandSink* on_command_;  // the sampled loop's: each sample's held command
};

// The next interval's end: the horizon, or under the sampled loop its next instant (a sample or
// a landing, SampledLaw::Next), where the law acts first (At) and the held command changes.
double IntervalEnd(Driver& driver, SampledLaw* law, double t, const Vec& x, double tau_end) {
  if (!law) return tau_end;
  law->At(t, x[kAlpha], x[kAlphaDot]);
  driver.Hold(law->held());
  return std::min(law->Next(), tau_end);
}

// An adaptive method on the engine; the driver locates events and samples output after each step.
template <typename Stepper>
void RunAdaptive(Driver& driver, Stepper& stepper, const SimulateOptions& o, SimulateSummary* s,
                 const Vec& x0, SampledLaw* law) {
  detail::StepState st{std::min(o.step, o.tau_end)};
  st.max_steps = o.max_steps;
  double t = 0.0;
  Vec x = x0;
  Stop stop = Stop::kEnd;
  for (double t_end = 0.0; t_end < o.tau_end;) {  // one interval (the continuous run: one)
    t_end = IntervalEnd(driver, law, t, x, o.tau_end);
    stop = detail::Integrate(
        stepper, driver.system(), t, x, t_end, st,
        [&driver](double t0, const Vec& xa, double t1, const Vec& xb, auto& interpolate) {
          return driver.AfterStep(t0, xa, t1, xb, interpolate);
        });
    if (stop != Stop::kEnd) break;
  }
  s->steps = st.steps;
  s->rejected = st.rejected;
  switch (stop) {
    case Stop::kObserver: return;  // the driver finished at its terminal event
    case Stop::kEnd: return driver.Finish(t, x, Termination::kReachedEnd);
    case Stop::kMaxSteps: return driver.Finish(t, x, Termination::kMaxSteps);
    case Stop::kUnderflow: return driver.Finish(t, x, Termination::kStepSizeUnderflow);
    case Stop::kNonFinite: return driver.Finish(t, x, Termination::kNonFinite);
  }
}

// Fixed steps of size options.step with any explicit Odeint stepper (RK4 is the paper's method;
// Dormand-Prince and Fehlberg with fixed steps serve the convergence-order tests). Events and
// output points are located on a re-step of the needed length from the step's start.
template <typename Stepper>
WIP_FLATTEN void RunFixed(Driver& driver, const SimulateOptions& o, SimulateSummary* s, const Vec& x0,
                          SampledLaw* law) {
  Stepper stepper;
  const System& sys = driver.system();
  Vec x = x0;
  double t = 0.0;
  // Each interval [a, b] (the continuous run: one) in steps of `step`, its last shortened to b.
  for (double b = 0.0; b < o.tau_end; t = b) {
    const double a = t;
    b = IntervalEnd(driver, law, t, x, o.tau_end);
    if (law) stepper = Stepper();  // a first-same-as-last derivative is stale past an instant
    const long n = static_cast<long>(std::ceil((b - a) / o.step - 1e-9));
    for (long i = 0; i < n; ++i) {
      if (s->steps >= o.max_steps) return driver.Finish(t, x, Termination::kMaxSteps);
      const double t_new = (i + 1 == n) ? b : a + (i + 1) * o.step;
      Vec x_new;
      stepper.do_step(sys, x, t, x_new, t_new - t);
      if (!detail::AllFinite(x_new)) return driver.Finish(t, x, Termination::kNonFinite);
      ++s->steps;
      const Vec xa = x;
      const double ta = t;
      auto interpolate = [&](double tt, Vec& out) {
        Stepper fresh;  // a re-step must not disturb the FSAL state of the main stepper
        fresh.do_step(sys, xa, ta, out, tt - ta);
      };
      if (driver.AfterStep(t, x, t_new, x_new, interpolate)) return;
      t = t_new;
      x = x_new;
    }
  }
  driver.Finish(t, x, Termination::kReachedEnd);
}

}  // namespace

std::string_view ToString(Fate fate) { return NameIn(kFateNames, fate); }

void FateOptions::Validate() const {
  limits::RequireRunLength("tau", tau_end);
  RequireInRange("rtol", rtol, 1e-15, 1.0, true, false);
  RequireInRange("atol", atol, 1e-300, 1.0, true, true);
  RequirePositive("fall_angle", fall_angle);
  RequirePositive("caught_radius", caught_radius);
  RequireFinite("target_alpha", target_alpha);
}

namespace {

// The reduced PD flow (alpha, alpha') or PID flow (alpha, alpha', A) with its own small state.
template <int N>
struct ReducedSystem {
  Flow flow;  // by value: see Flow
  long* evaluations;
  WIP_ALWAYS_INLINE void operator()(const std::array<double, N>& y, std::array<double, N>& dydt,
                                    double) const {
    ++*evaluations;
    const double A = N == 3 ? y[N - 1] : 0.0;
    dydt[0] = y[1];
    dydt[1] = ReducedAlphaDdot(flow, y[0], y[1], A);
    if constexpr (N == 3) dydt[2] = y[0];
  }
};

// Caught (inside the ball around the target), fell (past the fall angle; a non-finite state
// counts as fallen) or undecided at the horizon, judged after every accepted step.
template <int N>
FateResult ClassifyReduced(const Model& m, const Controller& c, double alpha0, double alpha_dot0,
                           const FateOptions& o) {
  using V = std::array<double, N>;
  FateResult r;
  ReducedSystem<N> sys{Flow::Of(m, c), &r.rhs_evaluations};
  V x{};
  x[0] = alpha0;
  x[1] = alpha_dot0;
  const double r2 = o.caught_radius * o.caught_radius;
  detail::Dopri5<V> stepper(o.atol, o.rtol);
  detail::StepState st{1e-2};
  double t = 0.0;
  const Stop stop = detail::Integrate(
      stepper, sys, t, x, o.tau_end, st, [&](double, const V&, double, const V& x1, auto&) {
        if (!(std::fabs(x1[0]) < o.fall_angle)) {
          r.fate = Fate::kFell;
          return true;
        }
        const double da = x1[0] - o.target_alpha;
        if (da * da + x1[1] * x1[1] < r2) {
          r.fate = Fate::kCaught;
          return true;
        }
        return false;
      });
  if (stop == Stop::kNonFinite) r.fate = Fate::kFell;
  r.steps = st.steps;
  r.tau = t;
  return r;
}

}  // namespace

FateResult ClassifyInitialState(const Model& model, const Controller& controller, double alpha0,
                                double alpha_dot0, const FateOptions& options) {
  RequireIdealTorque(controller, "the fate classification");  // the reduced flow: no motor
  options.Validate();
  if (!model.is_straight()) {
    throw invalid_choice("surface", "basin classification needs a straight path: allowed " +
                                    FieldMention("surface", {"flat", "incline"}));
  }
  return controller.is_pid() ? ClassifyReduced<3>(model, controller, alpha0, alpha_dot0, options)
                             : ClassifyReduced<2>(model, controller, alpha0, alpha_dot0, options);
}

namespace {

// Simulate, and under a sampled law (not null) its hybrid loop.
SimulateSummary Run(const Model& model, const Controller& controller, const State& initial,
                    const SimulateOptions& options, SampledLaw* law, const CommandSink* on_command) {
  controller.Validate();
  initial.Validate();
  options.Validate();
  if (model.is_soft()) {
    throw invalid_choice("surface", "the soft surface is a differential inclusion: allowed " +
                                    FieldMention("surface", {"flat", "incline", "curve"}) +
                                    " here (soft ground: " + AnalysisMention("simulate") + " with " +
                                    FieldMention("surface", {"soft"}) + ", its stick-slip events "
                                    "located exactly, or " + AnalysisMention("cycle") + ")");
  }
  if (options.equations == Equations::kReduced && controller.motor.has_value()) {
    throw invalid_argument("motor", "motor: the reduced equations eliminate beta', which the "
                                    "motor's back-EMF reads: allowed equations full with a motor");
  }
  if (options.equations == Equations::kReduced && !model.is_straight()) {
    throw invalid_choice("equations", "the reduced equation needs a straight path (flat or incline): "
                                      "allowed " + FieldMention("equations", {"full"}) + " on a curve");
  }
  SimulateSummary summary;
  Driver driver(model, controller, options, &summary, on_command);
  const Vec x0 = ToVec(initial);
  if (options.method == Method::kRk4) {
    RunFixed<odeint::runge_kutta4<Vec>>(driver, options, &summary, x0, law);
  } else if (options.fixed_step && options.method == Method::kDopri5) {
    RunFixed<odeint::runge_kutta_dopri5<Vec>>(driver, options, &summary, x0, law);
  } else if (options.fixed_step) {
    RunFixed<odeint::runge_kutta_fehlberg78<Vec>>(driver, options, &summary, x0, law);
  } else if (options.method == Method::kDopri5) {
    detail::Dopri5<Vec> stepper(options.atol, options.rtol);
    RunAdaptive(driver, stepper, options, &summary, x0, law);
  } else if (options.method == Method::kRosenbrock4) {
    detail::Rosenbrock4<Vec, System> stepper(options.atol, options.rtol);
    RunAdaptive(driver, stepper, options, &summary, x0, law);
  } else {
    detail::Rk78<Vec, System> stepper(options.atol, options.rtol);
    RunAdaptive(driver, stepper, options, &summary, x0, law);
  }
  summary.message = summary.BriefReport();
  return summary;
}

}  // namespace

SimulateSummary Simulate(const Model& model, const Controller& controller, const State& initial,
                         const SimulateOptions& options) {
  return Run(model, controller, initial, options, nullptr, nullptr);
}

SimulateSummary SimulateSampled(const Model& model, const Controller& controller,
                                const DigitalController& digital, const State& initial,
                                const SimulateOptions& options, const CommandSink& on_command) {
  digital.ValidateWith(controller.gains);
  if (digital.continuous()) return Simulate(model, controller, initial, options);
  if (controller.motor && controller.motor->compensated) {
    // The firmware would sample the wheel's speed and hold the compensated voltage; the flow
    // compensates continuously (dynamics.h), which under a period would be a different loop.
    throw invalid_argument(
        "motor", fmt::format("motor: back_emf_compensation = true with {} > 0: the firmware's "
                             "sampled, held compensation is not modelled (the run would "
                             "compensate continuously): allowed with {} or "
                             "back_emf_compensation = false", FieldMention("sample_period"),
                             NumberMention("sample_period", "0")));
  }
  initial.Validate();
  SampledLaw law(controller, digital, initial.alpha, initial.alpha_dot, initial.A);
  return Run(model, controller, initial, options, &law, &on_command);
}

}  // namespace wip
