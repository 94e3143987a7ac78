// Soft ground (paper section 6, corrected as in SOFT.md): rolling resistance of size nu (units of
// M g r) opposes the wheel and is set-valued when it stands still, so the model is a differential
// inclusion. Modes SLIP(+1), SLIP(-1), STICK; the holding friction f is evaluated with beta'' = 0.
//   g_a = sin a - c_a h,   f = zeta a'^2 sin a + c_b h - zeta cos a g_a,   D = rho (2 + zeta sin^2 a)
//   SLIP(s): beta'' = (f - nu s)/D,  alpha'' = g_a - rho cos a beta''
//   STICK:   beta' = 0, beta frozen, alpha'' = g_a (A' = alpha still integrates)
// An exact event-driven (Filippov) integrator, and the integrators met in the literature for
// comparison: fixed-step RK4 with sign(), the tanh(beta'/delta) regularisation, and an implicit
// Moreau-Jean time-stepping with exact stick. Built on Odeint's Dormand-Prince dense output.
#pragma once

#include <complex>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wip/enum_names.h"
#include "wip/certify.h"
#include "wip/control.h"
#include "wip/equilibria.h"
#include "wip/model.h"
#include "wip/parallel.h"
#include "wip/simulate.h"

namespace wip {

enum class SoftMethod {
  kFilippov,    // exact: explicit mode, directional events on the dense output
  kNaiveSign,   // fixed-step RK4 with phi = -nu sign(beta'), sign(0) = 0 (what the paper did)
  kTanh,        // phi = -nu tanh(beta'/delta), adaptive Dormand-Prince
  kMoreauJean,  // first-order time-stepping, friction implicit in the new velocity (exact stick)
};
inline constexpr EnumName<SoftMethod> kSoftMethodNames[] = {
    {SoftMethod::kFilippov, "filippov"},
    {SoftMethod::kNaiveSign, "naive-sign"},
    {SoftMethod::kTanh, "tanh"},
    {SoftMethod::kMoreauJean, "moreau-jean"},
};
std::string_view ToString(SoftMethod m);
SoftMethod ParseSoftMethod(std::string_view name);  // throws invalid_argument("method")

// Kicks eps U(-1, 1) added to alpha' and/or beta' every `interval` from `start` (seeded).
struct Kicks {
  double amplitude = 0.0;
  double interval = 0.1;
  double start = 0.0;
  bool on_alpha_dot = true;
  bool on_beta_dot = true;
  std::uint64_t seed = 0;
};

struct SoftOptions {
  SoftMethod method = SoftMethod::kFilippov;
  double tau_end = 2000.0;
  double rtol = 1e-10, atol = 1e-12;  // filippov, tanh
  double step = 1e-2;                 // naive-sign, moreau-jean
  double delta = 1e-4;                // tanh
  double dt_out = 0.0;                // trajectory spacing; 0 records none
  double fall_angle = M_PI / 2;
  bool detect_fall = true;
  double hysteresis = 0.05;           // a "switch" is beta' crossing +-hysteresis in a new direction
  int zeno_switches = 50;             // the chattering guard: this many switches ...
  double zeno_window = 1e-6;          // ... within this time -> stick while |f| <= nu
  std::optional<Kicks> kicks;
  long max_steps = 100'000'000;
  // Where set, each trajectory sample (and its mode) goes here as it is produced, and not into
  // SoftSummary::trajectory: a long run streams to a file in constant memory.
  std::function<void(const Sample&, int mode)> on_sample;
  void Validate() const;
};

struct SoftSummary {
  State final;
  int final_mode = 0;
  double tau_final = 0.0;
  std::vector<Event> events;     // stick, slip (leaving stick), cross, fall, motor_limit
  std::vector<Sample> trajectory;
  std::vector<int> trajectory_modes;
  std::vector<std::pair<double, int>> switches;  // (tau, new direction) by the hysteresis rule
  long steps = 0, rejected = 0, rhs_evaluations = 0;
  long zeno_fallbacks = 0;
  Termination termination = Termination::kReachedEnd;
  std::string message;
};

// The holding friction f and the mass-matrix determinant D at a state (SOFT.md section 1).
double HoldingFriction(const Model& model, const Controller& controller, const State& s);
double SoftDeterminant(const Model& model, double alpha);
// beta'' on the slip branch `mode` (sgn beta' = +-1) at a state: (f - nu mode) / D (SOFT.md
// section 1); the wheel's acceleration that a PD on soft ground settles into.
double SlipWheelAcceleration(const Model& model, const Controller& controller, const State& s,
                             int mode);
// The initial mode: sgn beta' if beta' != 0; else stick if |f| <= nu, else sgn f.
int InitialMode(const Model& model, const Controller& controller, const State& s);

SoftSummary SimulateSoft(const Model& model, const Controller& controller, const State& initial,
                         const SoftOptions& options);

// ---- analysis ----------------------------------------------------------------------------
struct BranchEquilibrium {
  Equilibrium equilibrium;  // of the slip branch s (PD: alpha*; PID: alpha = 0 with A = A^s)
  bool is_virtual = false;  // beta'' has the wrong sign for the branch: it cannot persist there
};
std::vector<BranchEquilibrium> BranchEquilibria(const Model& model, const Controller& controller,
                                                int branch);

struct BlockedEquilibrium {
  double alpha = 0.0;                  // sin a = c_a k1 a (PD, wheel blocked)
  Enclosure enclosure;                 // proved to hold exactly this root (certify.h), or the
  bool certified = false;              //   undecided cell of a double root
  double required_friction = 0.0;      // |f| = |c_b h| there
  bool sticks = false;                 // required_friction <= nu
  std::vector<std::complex<double>> eigenvalues;  // of the blocked pendulum
};
// Eigenvalues of the blocked pendulum alpha'' = sin a - c_a (k1 a + k2 a') linearized at alpha.
std::vector<std::complex<double>> BlockedWheelEigenvalues(const Model& model,
                                                          const Controller& controller,
                                                          double alpha);
std::vector<BlockedEquilibrium> BlockedWheelEquilibria(const Model& model,
                                                       const Controller& controller);

// Is any branch fixed point an equilibrium of the inclusion? (SOFT.md D13: on a slip branch the
// wheel still decelerates; in stick the integral torque still tips the body.)
struct InclusionCheck {
  double A_branch = 0.0;             // A^+ (PID) or 0 (PD)
  double slip_beta_ddot = 0.0;       // beta'' at (0, 0, A^+) on SLIP(+1)
  double stick_alpha_ddot = 0.0;     // alpha'' at (0, 0, A^+) in STICK
  double f_over_nu = 0.0;            // f / nu there
  bool equilibrium_of_inclusion = false;
  std::vector<std::complex<double>> stick_roots;  // blocked-wheel (alpha, alpha', A) dynamics
};
InclusionCheck CheckBranchFixedPoint(const Model& model, const Controller& controller);

// ---- cycles and noise ----------------------------------------------------------------------
struct CycleOptions {
  SoftOptions soft;                 // tau_end is extended as needed
  int cycles = 3;                   // full periods to measure after the first stick exit
  double noise = 0.0;               // kick amplitude; 0 = deterministic only
  int noise_runs = 24;
  std::uint64_t seed = 0;
  double noise_start = 700.0;       // kicks from here (the reference switch window)
  double noise_horizon = 4000.0;    // each noisy run's length
  int threads = 0;
  void Validate() const;
};

// What a cycle's noise statistics rest on (CycleSummary): runs with a switch after noise_start and
// measured half periods. Where they are too few, the statistic is NaN internally and the status
// says which is missing (JSON gives null, CSV "none", text the status's name).
enum class NoiseStatus { kMeasured, kNoSwitch, kNoHalfPeriod, kOneSwitch, kOneHalfPeriod };
inline constexpr EnumName<NoiseStatus> kNoiseStatusNames[] = {
    {NoiseStatus::kMeasured, "measured"},
    {NoiseStatus::kNoSwitch, "no switch after noise_start"},
    {NoiseStatus::kNoHalfPeriod, "no half period after noise_start"},
    {NoiseStatus::kOneSwitch, "one run switched: no spread"},
    {NoiseStatus::kOneHalfPeriod, "one half period: no spread"},
};
inline std::string_view ToString(NoiseStatus status) { return NameIn(kNoiseStatusNames, status); }

struct CycleSummary {
  // The deterministic run's fate: a fall (or another early end) leaves no cycle, and the fields
  // below that describe one keep their defaults.
  Termination termination = Termination::kReachedEnd;
  double tau_final = 0.0;
  bool periodic = false;
  double period = 0.0;              // between stick exits two apart
  double half_period = 0.0;
  double stick_dwell = 0.0;
  double first_stick_entry = 0.0;
  double first_switch = 0.0;        // first stick exit (first sign change of beta')
  std::vector<double> switch_times; // stick exits
  std::vector<double> stick_entries;
  struct Range {
    double lo = 0.0, hi = 0.0;
  };
  Range alpha, alpha_dot, A, beta_dot, beta;  // over the last measured cycle (periodic only)
  double contraction = 0.0;         // |y(entry k+2) - y(entry k)| over the last pair
  // noise
  int noise_runs = 0;
  double switch_time_mean = 0.0, switch_time_std = 0.0;  // first hysteresis switch after start
  double period_mean = 0.0, period_std = 0.0;            // half periods (hysteresis), x 2
  double wrong_way_fraction = 0.0;
  // What the noise statistics rest on (NoiseStatus): runs with a switch after noise_start and
  // measured half periods.
  int noise_switching_runs = 0, noise_half_periods = 0;
  NoiseStatus noise_status = NoiseStatus::kMeasured;
  std::string message;
};

CycleSummary AnalyseCycle(const Model& model, const Controller& controller, const State& initial,
                          const CycleOptions& options, const ProgressCallback& progress = {});

}  // namespace wip
