// The stick-slip limit cycle of soft ground (SOFT.md): its period, dwell and ranges measured on the
// Filippov integrator's runs (soft_simulate.h), and its switch times and periods under noise.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "wip/control.h"
#include "wip/enum_names.h"
#include "wip/model.h"
#include "wip/parallel.h"
#include "wip/simulate.h"
#include "wip/soft_simulate.h"

namespace wip {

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
