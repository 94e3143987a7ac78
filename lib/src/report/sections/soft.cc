// The report's section 6, soft ground: the branch curves and their roots, PD with the wheel on a
// slip branch, and the PID's stick-slip cycle with its noisy switch times; computed, written to
// soft-*.csv and typeset into soft.tex.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "report/sections.h"
#include "wip/dynamics.h"
#include "wip/soft.h"
#include "wip/soft_cycle.h"
#include "wip/soft_equilibria.h"
#include "wip/soft_simulate.h"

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

SoftSection ComputeSoft(const Study& study, int threads) {
  SoftSection s;
  s.preset = study.presets.front();
  s.gain_scale = GainScale(s.preset, study.params().rho());
  BranchCurves(study, &s);
  PdRun(study, &s);
  PidRun(study, threads, &s);
  return s;
}

void Compute(StudyResults* r, int threads) { r->soft = ComputeSoft(r->study, threads); }

// The table of the PID cycle on soft ground (soft-cycle-summary.csv and its LaTeX table).
std::vector<std::pair<std::string, double>> CycleQuantities(const SoftSection& s) {
  const InclusionCheck& in = s.inclusion;
  const CycleSummary& c = s.cycle;
  return {{"A_plus", in.A_branch},
          {"slip_beta_ddot_at_A_plus", in.slip_beta_ddot},
          {"stick_alpha_ddot_at_A_plus", in.stick_alpha_ddot},
          {"f_over_nu_at_A_plus", in.f_over_nu},
          {"first_stick_entry", c.first_stick_entry},
          {"first_switch", c.first_switch},
          {"stick_dwell", c.stick_dwell},
          {"period", c.period},
          {"alpha_max", c.alpha.hi},
          {"beta_dot_max", c.beta_dot.hi},
          {"noise_switch_time_mean", c.switch_time_mean},
          {"noise_switch_time_std", c.switch_time_std}};
}

void SoftBranchesAndPd(const Study& st, const SoftSection& s, Tables* out) {
  CsvTable br(
      {"alpha", "rhs_plus", "rhs_minus", "k1_alpha"},
      {Provenance(st, fmt::format("soft branch curves, nu {:g}, k1 {:g}", st.nu_branches, s.k1))});
  for (size_t i = 0; i < s.alpha.size(); ++i) {
    br.AddRow({s.alpha[i], s.rhs_plus[i], s.rhs_minus[i], s.k1_alpha[i]});
  }
  out->push_back({"soft-branches.csv", br});
  CsvTable bt({"branch", "alpha", "type", "beta_ddot", "virtual"},
              {Provenance(st, fmt::format("soft branch equilibria, nu {:g}", st.nu_branches))});
  for (const SoftBranchRoot& b : s.roots) {
    const Equilibrium& e = b.root.equilibrium;
    bt.AddTextRow({std::to_string(b.branch), FormatNumber(e.alpha), std::string(ToString(e.type)),
                   FormatNumber(e.beta_ddot), b.root.is_virtual ? "1" : "0"});
  }
  out->push_back({"soft-branch-equilibria.csv", bt});
  const double rtol = SoftOptions{}.rtol;
  CsvTable pdt({"tau", "alpha", "beta", "beta_dot", "mode"},
               {Provenance(st, fmt::format("PD on soft ground, nu {:g}, filippov rtol {:g}",
                                           st.nu_pd, rtol))});
  for (size_t i = 0; i < s.pd.trajectory.size(); ++i) {
    const auto& q = s.pd.trajectory[i];
    pdt.AddRow({q.tau, q.state.alpha, q.state.beta, q.state.beta_dot,
                static_cast<double>(s.pd.trajectory_modes[i])});
  }
  out->push_back({"soft-pd.csv", pdt});
}

void SoftPid(const Study& st, const SoftSection& s, Tables* out) {
  CsvTable pt({"tau", "alpha", "alpha_dot", "A", "beta", "beta_dot", "mode"},
              {Provenance(st, fmt::format("PID on soft ground, nu {:g}, filippov rtol {:g}",
                                          st.nu_pid, SoftOptions{}.rtol))});
  for (size_t i = 0; i < s.pid.trajectory.size(); ++i) {
    const auto& q = s.pid.trajectory[i];
    pt.AddRow({q.tau, q.state.alpha, q.state.alpha_dot, q.state.A, q.state.beta, q.state.beta_dot,
               static_cast<double>(s.pid.trajectory_modes[i])});
  }
  out->push_back({"soft-pid.csv", pt});
  CsvTable zt({"tau", "alpha", "alpha_dot", "A", "beta_dot", "mode"},
              {Provenance(st, "PID on soft ground, zoom at the first stick phase")});
  for (size_t i = 0; i < s.zoom.size(); ++i) {
    const auto& q = s.zoom[i];
    zt.AddRow({q.tau, q.state.alpha, q.state.alpha_dot, q.state.A, q.state.beta_dot,
               static_cast<double>(s.zoom_modes[i])});
  }
  out->push_back({"soft-pid-zoom.csv", zt});
  CsvTable cyc({"alpha", "alpha_dot", "beta", "beta_dot"},
               {Provenance(st, "the stick-slip limit cycle, one period after the transient")});
  for (const Sample& q : s.limit_cycle) {
    cyc.AddRow({q.state.alpha, q.state.alpha_dot, q.state.beta, q.state.beta_dot});
  }
  out->push_back({"soft-cycle.csv", cyc});
  CsvTable ct(
      {"quantity", "value"},
      {Provenance(st, fmt::format("PID cycle on soft ground, nu {:g}; noise {} runs of {} kicks",
                                  st.nu_pid, st.noise_runs, Short(st.noise)))});
  for (const auto& [name, value] : CycleQuantities(s)) ct.AddTextRow({name, FormatNumber(value)});
  out->push_back({"soft-cycle-summary.csv", ct});
}

void WriteTables(const StudyResults& r, Tables* out) {
  SoftBranchesAndPd(r.study, r.soft.value(), out);
  SoftPid(r.study, r.soft.value(), out);
}

std::string Latex(const StudyResults& r) {
  const Study& st = r.study;
  const SoftSection& s = r.soft.value();
  std::string branch_rows;
  for (const SoftBranchRoot& b : s.roots) {
    const Equilibrium& e = b.root.equilibrium;
    branch_rows +=
        ReportTemplate("soft", "branch_row",
                       {{"branch", fmt::format("{:+d}", b.branch)},
                        {"alpha", N(e.alpha)},
                        {"type", Text(ToString(e.type))},
                        {"beta_ddot", N(e.beta_ddot, 6)},
                        {"virtual", b.root.is_virtual ? ReportTemplate("soft", "virtual") : ""}});
  }
  std::string quantity_rows;
  for (const auto& [name, value] : CycleQuantities(s)) {
    quantity_rows +=
        ReportTemplate("soft", "quantity_row", {{"quantity", Text(name)}, {"value", N(value)}});
  }
  const CycleSummary& c = s.cycle;
  return ReportTemplate("soft", "section",
                        {{"nu_branches", M(st.nu_branches)},
                         {"branch_rows", branch_rows},
                         {"nu_pd", M(st.nu_pd)},
                         {"pd_beta_ddot", M(s.pd_beta_ddot)},
                         {"fit_from", G(kFitFrom)},
                         {"fit_to", G(kSoftPdTau)},
                         {"line_misfit", N(s.pd_line_misfit, 4)},
                         {"nu_pid", M(st.nu_pid)},
                         {"first_stick_entry", M(c.first_stick_entry)},
                         {"first_switch", M(c.first_switch)},
                         {"period", N(c.period)},
                         {"stick_dwell", N(c.stick_dwell)},
                         {"contraction", N(c.contraction, 3)},
                         {"quantity_rows", quantity_rows}});
}

// PD's wheel acceleration and its line's misfit; the PID cycle's fixed point, times and period.
void AddKeyNumbers(const StudyResults& r, KeyNumberList* out) {
  const SoftSection& soft = r.soft.value();
  out->push_back({"soft_pd_beta_ddot", soft.pd_beta_ddot});
  out->push_back({"soft_pd_linear_fit_residual", soft.pd_line_misfit});
  out->push_back({"soft_A_plus", soft.inclusion.A_branch});
  out->push_back({"soft_first_stick_entry", soft.cycle.first_stick_entry});
  out->push_back({"soft_first_switch", soft.cycle.first_switch});
  out->push_back({"soft_stick_dwell", soft.cycle.stick_dwell});
  out->push_back({"soft_cycle_period", soft.cycle.period});
}

}  // namespace

const Section kSoftSection = {"soft", PaperStudy, Compute, WriteTables, Latex, AddKeyNumbers};

}  // namespace wip::report
