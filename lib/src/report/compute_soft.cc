// The report's section on soft ground (study_results.h, paper section 6): computation only.
#include <algorithm>
#include <cmath>

#include "report_internal.h"
#include "wip/dynamics.h"

namespace wip::report {

namespace {

// The largest miss of the least-squares line through (tau, beta) (the paper's caption calls beta
// linear for large tau).
double LineMisfit(const std::vector<std::pair<double, double>>& points) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const auto& [t, b] : points) {
    sx += t;
    sy += b;
    sxx += t * t;
    sxy += t * b;
    ++n;
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx), icpt = (sy - slope * sx) / n;
  double misfit = 0.0;
  for (const auto& [t, b] : points) misfit = std::max(misfit, std::fabs(b - (slope * t + icpt)));
  return misfit;
}

// The branch curves k1 alpha = (N +- nu cos alpha) / (2 f) of the slips s = +-1 (phi = -s nu) (ERRATA.md 2.4)
// and the roots of both branches.
void BranchCurves(const Study& study, SoftSection* s) {
  const Model mb(study.params(), s->preset, Soft{study.nu_branches});
  const Flow flow = Flow::Of(mb, ControllerWith(Gains{}));
  s->k1 = study.soft_pd_gains[0] * s->gain_scale;
  for (int i = 0; i <= kCurveIntervals; ++i) {
    const double a = kCurveFrom + kCurveWidth * i / kCurveIntervals;
    s->alpha.push_back(a);
    s->rhs_plus.push_back(StationaryCurve(flow, a, -study.nu_branches));  // s = +1: phi = -nu
    s->rhs_minus.push_back(StationaryCurve(flow, a, study.nu_branches));
    s->k1_alpha.push_back(s->k1 * a);
  }
  const Controller pd = Pd(s->k1, study.soft_pd_gains[1] * s->gain_scale);
  for (int branch : {1, -1}) {
    for (const BranchEquilibrium& e : BranchEquilibria(mb, pd, branch)) {
      ++(e.equilibrium.certified ? s->certification.certified_roots
                                 : s->certification.undecided_cells);
      s->roots.push_back({branch, e});
    }
  }
}

// PD on soft ground: alpha settles while the wheel accelerates on a slip branch.
void PdRun(const Study& study, SoftSection* s) {
  const double g = s->gain_scale;
  const Model m(study.params(), s->preset, Soft{study.nu_pd});
  const Controller pd =
      Pd(study.soft_pd_gains[0] * g, study.soft_pd_gains[1] * g, study.soft_pd_gains[2] * g);
  SoftOptions so;
  so.tau_end = kSoftPdTau;
  so.dt_out = kSoftPdDt;
  so.max_steps = kSoftRunMaxSteps;
  s->pd = SimulateSoft(m, pd, SoftPdStart(), so);
  s->pd_beta_ddot = SlipWheelAcceleration(m, pd, s->pd.final, s->pd.final_mode);
  for (const Sample& q : s->pd.trajectory) {
    if (q.tau >= kFitFrom) s->pd_beta_window.push_back({q.tau, q.state.beta});
  }
  s->pd_line_misfit = LineMisfit(s->pd_beta_window);
}

// PID on soft ground: the run, its stick-slip cycle (with noisy runs' switch times), the branch
// fixed point A^+, a zoom at the first stick phase and one period of the cycle.
void PidRun(const Study& study, int threads, SoftSection* s) {
  const double g = s->gain_scale;
  const Model m(study.params(), s->preset, Soft{study.nu_pid});
  const Controller pid =
      Pd(study.soft_pid_gains[0] * g, study.soft_pid_gains[1] * g, study.soft_pid_gains[2] * g);
  const State ic = SoftPidStart();
  SoftOptions so;
  so.tau_end = study.soft_tau;
  so.dt_out = kSoftPidDt;
  so.max_steps = kSoftRunMaxSteps;
  s->pid = SimulateSoft(m, pid, ic, so);
  CycleOptions co;
  co.soft.max_steps = kSoftRunMaxSteps;
  co.threads = threads;
  co.noise = study.noise;
  co.noise_runs = study.noise_runs;
  co.noise_horizon = study.noise_horizon;
  s->cycle = AnalyseCycle(m, pid, ic, co);
  s->inclusion = CheckBranchFixedPoint(m, pid);
  SoftOptions zoom = so;
  zoom.tau_end = s->cycle.first_switch + kZoomAfter;
  zoom.dt_out = kZoomDt;
  const SoftSummary z = SimulateSoft(m, pid, ic, zoom);
  for (size_t i = 0; i < z.trajectory.size(); ++i) {
    if (z.trajectory[i].tau < s->cycle.first_stick_entry - kZoomBefore) continue;
    s->zoom.push_back(z.trajectory[i]);
    s->zoom_modes.push_back(z.trajectory_modes[i]);
  }
  const CycleSummary& cycle = s->cycle;
  if (cycle.periodic && cycle.switch_times.size() >= 3) {
    const double t0 = cycle.switch_times[cycle.switch_times.size() - 3];
    SoftOptions last = so;
    last.tau_end = t0 + cycle.period;
    last.dt_out = kCycleDt;
    for (const Sample& q : SimulateSoft(m, pid, ic, last).trajectory) {
      if (q.tau >= t0) s->limit_cycle.push_back(q);
    }
  }
}

}  // namespace

SoftSection ComputeSoft(const Study& study, int threads) {
  SoftSection s;
  s.preset = study.presets.front();
  s.gain_scale = GainScale(s.preset, study.params().rho());
  BranchCurves(study, &s);
  PdRun(study, &s);
  PidRun(study, threads, &s);
  return s;
}

}  // namespace wip::report
