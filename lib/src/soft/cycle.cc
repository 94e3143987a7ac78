// The stick-slip limit cycle (soft_cycle.h AnalyseCycle): its period, dwell and ranges, and under noise.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include <fmt/format.h>

#include "wip/error.h"
#include "wip/limits.h"
#include "wip/parallel.h"
#include "wip/simulate.h"
#include "wip/soft_cycle.h"
#include "wip/soft_simulate.h"

namespace wip {

void CycleOptions::Validate() const {
  soft.Validate();
  limits::RequireCount("cycles", cycles, 1, limits::kMaxCycles);
  RequireInRange("noise", noise, 0.0, 10.0, true, true);
  limits::RequireCount("noise_runs", noise_runs, 1, limits::kMaxRuns);
  RequireInRange("noise_start", noise_start, 0.0, limits::kMaxTau, true, true);
  limits::RequireRunLength("noise_horizon", noise_horizon);
  ValidateThreads(threads);
}

namespace {

// The noisy runs: kicks of size o.noise from o.noise_start, their switch times and half periods.
void MeasureNoise(const Model& model, const Controller& controller, const State& initial,
                  const CycleOptions& o, const ProgressCallback& progress, CycleSummary* r) {
  struct NoiseRun {
    double first = NAN;
    std::vector<double> halves;
    int same = 0, opposite = 0;
  };
  std::vector<NoiseRun> runs(o.noise_runs);
  DistributedFor(
      runs.size(), o.threads,
      [&](size_t i) {
        SoftOptions ns = o.soft;
        ns.dt_out = 0.0;
        ns.on_sample = nullptr;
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
      [&](size_t i, Archive& ar) {  // a run: its first switch, half periods and directions
        NoiseRun& nr = runs[i];
        ar(nr.first);
        ar(nr.halves);
        ar(nr.same);
        ar(nr.opposite);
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
  r->noise_switching_runs = static_cast<int>(firsts.size());
  r->noise_half_periods = static_cast<int>(halves.size());
  r->noise_status = firsts.empty()      ? NoiseStatus::kNoSwitch
                    : halves.empty()    ? NoiseStatus::kNoHalfPeriod
                    : firsts.size() < 2 ? NoiseStatus::kOneSwitch
                    : halves.size() < 2 ? NoiseStatus::kOneHalfPeriod
                                        : NoiseStatus::kMeasured;
  mean_std(firsts, &r->switch_time_mean, &r->switch_time_std);
  double half_mean = NAN, half_std = NAN;
  mean_std(halves, &half_mean, &half_std);
  r->period_mean = 2 * half_mean;
  r->period_std = 2 * half_std;
  r->wrong_way_fraction = total > 0 ? static_cast<double>(same) / total : 0.0;
  r->noise_runs = o.noise_runs;
}

}  // namespace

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
  r.termination = run.termination;
  r.tau_final = run.tau_final;
  if (!entries.empty()) r.first_stick_entry = entries.front()->tau;
  if (!exits.empty()) r.first_switch = exits.front()->tau;
  for (const Event* e : exits) r.switch_times.push_back(e->tau);
  for (const Event* e : entries) r.stick_entries.push_back(e->tau);
  const size_t k = exits.size();
  // A run that falls (or ends early otherwise) after some stick exits has no limit cycle.
  if (k >= 3 && run.termination == Termination::kReachedEnd) {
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
    sample.on_sample = nullptr;  // its samples are this function's, not the caller's sink's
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
  if (o.noise > 0.0) MeasureNoise(model, controller, initial, o, progress, &r);
  r.message = r.periodic
                  ? fmt::format("stick-slip limit cycle: period {:.10g}, stick dwell {:.10g}, first "
                                "switch {:.10g}", r.period, r.stick_dwell, r.first_switch)
              : r.termination != Termination::kReachedEnd
                  ? fmt::format("no cycle: the run ends at tau = {:.10g} ({})", r.tau_final,
                                ToString(r.termination))
                  : "no periodic stick-slip cycle found";
  return r;
}

}  // namespace wip
