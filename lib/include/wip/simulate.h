// Simulation of the controlled WIP on the library's integration engine (Boost.Odeint's steppers,
// lib/src/integrate/adaptive.h). Events are located by root finding on the dense output (Dormand-Prince)
// or on a re-step from the last accepted state (fixed-step RK4, Fehlberg 7(8)), never at step ends.
#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wip/enum_names.h"
#include "wip/control.h"
#include "wip/dynamics.h"
#include "wip/model.h"

namespace wip {

struct State {
  double alpha = 0.0;
  double alpha_dot = 0.0;
  double beta = 0.0;
  double beta_dot = 0.0;
  double A = 0.0;  // integral of alpha (PID)
  void Validate() const;  // finite values; throws wip::invalid_argument naming alpha0, ...
};

enum class Method {
  kDopri5,  // adaptive Dormand-Prince 5(4) with dense output (default)
  kRk4,     // classical fixed-step Runge-Kutta 4 (the paper's method)
  kRk78,    // adaptive Runge-Kutta-Fehlberg 7(8), the high-order reference
  kRosenbrock4,  // adaptive Rosenbrock 4(3), L-stable: stiff flows (a fast wheel mode at large rho)
};
inline constexpr EnumName<Method> kMethodNames[] = {
    {Method::kDopri5, "dopri5"},
    {Method::kRk4, "rk4"},
    {Method::kRk78, "rk78"},
    {Method::kRosenbrock4, "rosenbrock4"},
};
std::string_view ToString(Method method);
Method ParseMethod(std::string_view name);  // throws wip::invalid_argument("method", ...)

// Which equations are integrated: the full 2-DOF system (alpha, alpha', beta, beta', A), or the
// reduced one-degree-of-freedom equation (alpha, alpha', A) on a straight path; beta stays 0 then.
enum class Equations { kFull, kReduced };
inline constexpr EnumName<Equations> kEquationsNames[] = {
    {Equations::kFull, "full"},
    {Equations::kReduced, "reduced"},
};
inline std::string_view ToString(Equations e) { return NameIn(kEquationsNames, e); }

enum class EventKind { kFall, kCaught, kMotorLimit, kThreshold, kStick, kSlip, kCross };
inline constexpr EnumName<EventKind> kEventKindNames[] = {
    {EventKind::kFall, "fall"},
    {EventKind::kCaught, "caught"},
    {EventKind::kMotorLimit, "motor_limit"},
    {EventKind::kThreshold, "threshold"},
    {EventKind::kStick, "stick"},
    {EventKind::kSlip, "slip"},
    {EventKind::kCross, "cross"},
};
std::string_view ToString(EventKind kind);

enum class Termination {
  kReachedEnd,         // tau_end reached
  kFell,               // |alpha| reached the fall angle
  kCaught,             // entered the catch ball (stop_when_caught)
  kMotorLimit,         // |beta'| reached the wheel-speed limit
  kThreshold,          // the user threshold was crossed (stop_at_threshold)
  kStepSizeUnderflow,  // the adaptive step collapsed
  kMaxSteps,           // step budget exhausted
  kNonFinite,          // the state became NaN or infinite
};
inline constexpr EnumName<Termination> kTerminationNames[] = {
    {Termination::kReachedEnd, "reached_end"},
    {Termination::kFell, "fell"},
    {Termination::kCaught, "caught"},
    {Termination::kMotorLimit, "motor_limit"},
    {Termination::kThreshold, "threshold"},
    {Termination::kStepSizeUnderflow, "step_size_underflow"},
    {Termination::kMaxSteps, "max_steps"},
    {Termination::kNonFinite, "non_finite"},
};
std::string_view ToString(Termination termination);

// A user threshold: variable `index` (FullIndex) crossing `value`; direction +1 rising, -1
// falling, 0 either.
struct Threshold {
  int index = kAlpha;
  double value = 0.0;
  int direction = 0;
  bool stop = false;
};
// The state variables a threshold watches and the directions of its crossing, by name.
inline constexpr EnumName<FullIndex> kStateVariableNames[] = {
    {kAlpha, "alpha"}, {kAlphaDot, "alpha_dot"}, {kBeta, "beta"}, {kBetaDot, "beta_dot"},
    {kIntegral, "A"},
};
inline constexpr EnumName<int> kCrossingNames[] = {{1, "up"}, {-1, "down"}, {0, "both"}};
// NAME:VALUE[:DIR] (the CLI's --threshold), a stopping threshold; DIR both where not given.
// Throws wip::invalid_argument("threshold") naming what is malformed or unknown and what is allowed.
Threshold ParseThreshold(const std::string& spec);

struct Sample {
  double tau;
  State state;
};

struct SimulateOptions {
  Method method = Method::kDopri5;
  Equations equations = Equations::kFull;
  double tau_end = 20.0;       // (0, inf)
  double rtol = 1e-10;         // (0, 1); tighten for conservation tests
  double atol = 1e-12;         // (0, inf)
  double step = 1e-3;          // fixed step of RK4, initial step of the adaptive methods, (0, inf)
  bool fixed_step = false;     // dopri5 / rk78 with fixed steps of `step`, no error control
  double dt_out = 0.0;         // trajectory spacing; 0 records no trajectory
  double fall_angle = M_PI / 2;  // the pendulum falls when |alpha| reaches it, (0, inf)
  bool detect_fall = true;
  // The catch ball: (alpha - alpha*)^2 + alpha'^2 < caught_radius^2 around the target equilibrium.
  double caught_radius = 1e-3;
  std::optional<double> target_alpha;  // default: the equilibrium nearest alpha = 0 (Newton)
  bool stop_when_caught = false;
  std::vector<Threshold> thresholds;  // user thresholds, each with its own stop flag
  long max_steps = 50'000'000;
  // Where the trajectory's samples go when set: each one as it is produced, none kept in
  // SimulateSummary::trajectory (a long run streamed to disk in constant memory).
  std::function<void(const Sample&)> on_sample;
  void Validate() const;
};

struct Event {
  double tau;
  EventKind kind;
  int mode_after;  // +1 / -1 slip direction, 0 stick; +1 off soft ground
  State state;
};


struct SimulateSummary {
  State final;
  double tau_final = 0.0;
  std::vector<Event> events;
  std::vector<Sample> trajectory;
  long steps = 0;             // accepted steps
  long rejected = 0;          // rejected step attempts
  long rhs_evaluations = 0;   // right-hand-side calls, event location included
  Termination termination = Termination::kReachedEnd;
  std::string message;
  std::string BriefReport() const;
};

// Integrates from `initial` (validated) to options.tau_end or the first stopping event.
// Bad input throws wip::invalid_argument; numerical outcomes are statuses in the summary.
SimulateSummary Simulate(const Model& model, const Controller& controller, const State& initial,
                         const SimulateOptions& options);

// The fate of one initial state of the reduced flow on a straight path, for basin grids: the
// cheapest integration that decides caught / fell / undecided. Checks are made at accepted step
// ends (the classification, not the event time, is wanted), the same checks as in Simulate.
enum class Fate { kCaught, kFell, kUndecided };
inline constexpr EnumName<Fate> kFateNames[] = {
    {Fate::kCaught, "caught"},
    {Fate::kFell, "fell"},
    {Fate::kUndecided, "undecided"},
};
std::string_view ToString(Fate fate);

struct FateOptions {
  double tau_end = 200.0;
  double rtol = 1e-8;
  double atol = 1e-10;
  double fall_angle = M_PI / 2;
  double caught_radius = 1e-3;
  double target_alpha = 0.0;  // the equilibrium that catches
  void Validate() const;
};

struct FateResult {
  Fate fate = Fate::kUndecided;
  double tau = 0.0;  // when it was decided (tau_end if undecided)
  long steps = 0;
  long rhs_evaluations = 0;
};

FateResult ClassifyInitialState(const Model& model, const Controller& controller, double alpha0,
                                double alpha_dot0, const FateOptions& options);

// The equilibrium of the PD/PID flow nearest alpha = 0 on a straight path (Newton on G), used as
// the catch target; falls back to 0 when Newton fails.
double NearestEquilibrium(const Model& model, const Gains& gains, double guess = 0.0);

}  // namespace wip
