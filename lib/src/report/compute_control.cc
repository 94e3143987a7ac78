// The report's sections on the PID (linearisation, Routh-Hurwitz, the (k2, k3) map) and on
// tuning (study_results.h): computation only.
#include <algorithm>

#include "report_internal.h"

namespace wip::report {

// The exact polynomial and the paper's printed one at the study's gains, each Routh-Hurwitz row
// with a nonlinear run, and the stability map over (k2, k3).
PidSection ComputePid(const Study& study, int threads) {
  const Params params = study.params();
  const Model m(params, study.presets.front());
  const auto& pg = study.pid_gains;
  PidSection s;
  s.preset = study.presets.front();
  s.gains = pg;
  s.linearization = Linearize(m, Pd(pg[0], pg[1], pg[2]));
  s.conditions = PidStabilityConditions(m, {pg[0], pg[1], pg[2], 0.0});
  s.printed_roots =
      PolynomialRoots(PaperPidPolynomial(s.conditions, {pg[0], pg[1], pg[2], 0.0}, params.zeta()));
  s.exact_slope = pg[0] * s.conditions.s - params.zeta() / 2 - 1;
  std::vector<double> k3s = {pg[2]};
  k3s.insert(k3s.end(), study.pid_k3_rows.begin(), study.pid_k3_rows.end());
  for (double k3 : k3s) {
    PidRow row;
    row.k3 = k3;
    const Controller c = Pd(pg[0], pg[1], k3);
    row.conditions = PidStabilityConditions(m, c.gains);
    row.linearization = Linearize(m, c);
    SimulateOptions so;
    so.equations = Equations::kReduced;
    so.tau_end = study.pid_run_tau;
    so.stop_when_caught = true;
    so.caught_radius = kPidCaughtRadius;
    State s0;
    s0.alpha = kPidTilt;
    row.nonlinear = Simulate(m, c, s0, so).termination;
    s.rows.push_back(row);
  }
  MapOptions mo;
  mo.x = {Parameter::kK2, 0.0, study.map_k2_max, study.map_points};
  mo.y = {Parameter::kK3, 0.0, study.map_k3_max, study.map_points};
  mo.threads = threads;
  s.map = StabilityMap(m, Pd(pg[0], pg[1], pg[2]), mo);
  s.boundary = s.map.boundary;
  std::sort(s.boundary.begin(), s.boundary.end());
  return s;
}

// Gains tuned for each objective within the study's bounds and limits (NLopt, tuning.h).
TuneOptions StudyTuneOptions(const Study& study, TuneObjective objective,
                             const std::array<double, 2>& k1_box) {
  TuneOptions o;
  o.objective = objective;
  o.bounds = {{Parameter::kK1, k1_box[0], k1_box[1]},
              {Parameter::kK2, study.tuning_k2[0], study.tuning_k2[1]},
              {Parameter::kK3, study.tuning_k3[0], study.tuning_k3[1]}};
  o.seed = study.tuning_seed;
  o.global_evaluations = study.tuning_evaluations * 2 / 3;
  o.local_evaluations = study.tuning_evaluations / 3;
  return o;
}

std::optional<TuningSection> ComputeTuning(const Study& study) {
  if (!study.tuning) return std::nullopt;
  const Model m(study.params(), study.presets.front());
  const auto& pg = study.pid_gains;
  Controller c = Pd(pg[0], pg[1], pg[2]);
  c.torque_limit = study.tuning_torque_limit;
  c.wheel_speed_limit = study.tuning_wheel_speed_limit;
  TuningSection s;
  for (TuneObjective objective : {TuneObjective::kDecay, TuneObjective::kIse}) {
    const TuneOptions o = StudyTuneOptions(study, objective, study.tuning_k1);
    s.rows.push_back({o, Tune(m, c, o)});
  }
  return s;
}

}  // namespace wip::report
