// The soft-ground integrators (soft.h's law): an exact event-driven (Filippov) integrator, and the
// integrators met in the literature for comparison: fixed-step RK4 with sign(), the tanh(beta'/delta)
// regularisation, and an implicit Moreau-Jean time-stepping with exact stick. Built on Odeint's
// Dormand-Prince dense output.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wip/control.h"
#include "wip/enum_names.h"
#include "wip/model.h"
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

SoftSummary SimulateSoft(const Model& model, const Controller& controller, const State& initial,
                         const SoftOptions& options);

}  // namespace wip
