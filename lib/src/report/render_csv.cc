// The report's CSV files and key numbers, rendered from StudyResults: formatting only.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "report_internal.h"

namespace wip {

namespace report {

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

std::vector<RobotQuantity> RobotParameters(const RobotSection& s) {
  const PhysicalRobot& b = s.robot;
  const SiUnits si(b, s.preset);
  std::vector<RobotQuantity> q = {{"pendulum_mass", b.pendulum_mass, "kg"},
                                  {"wheel_mass", b.wheel_mass, "kg"},
                                  {"wheel_radius", b.wheel_radius, "m"},
                                  {"pendulum_length", b.pendulum_length, "m"},
                                  {"gravity", b.gravity, "m/s^2"}};
  if (b.torque_limit) q.push_back({"torque_limit", *b.torque_limit, "N m"});
  if (b.wheel_speed_limit) q.push_back({"wheel_speed_limit", *b.wheel_speed_limit, "rad/s"});
  q.push_back({"zeta", s.zeta, "1"});
  q.push_back({"rho", s.rho, "1"});
  q.push_back({"time_scale", si.time_scale(), "s"});
  q.push_back({"torque_unit", si.torque_unit(), "N m"});
  q.push_back({"k1_threshold", s.k1_threshold, "1"});
  q.push_back({"kp_threshold", si.Kp(s.k1_threshold), "N m/rad"});
  return q;
}

std::vector<RobotQuantity> RobotStability(const RobotSection& s) {
  const SiUnits si(s.robot, s.preset);
  const Linearization& l = s.linearization;
  std::vector<RobotQuantity> q = {
      {"stable", s.stable ? 1.0 : 0.0, "1"},
      {"routh_hurwitz", s.conditions.hurwitz ? 1.0 : 0.0, "1"},
      {"spectral_abscissa", l.spectral_abscissa, "1"},
      {"spectral_abscissa_per_s", si.RatePerSecond(l.spectral_abscissa), "1/s"},
      {"damping_ratio", l.damping_ratio, "1"},
      {"k3_max", s.conditions.k3_max, "1"},
      {"ki_max", si.Ki(s.conditions.k3_max), "N m/(rad s)"},
      {"basin_cells", static_cast<double>(s.basin.fates.size()), "1"},
      {"basin_caught_cells", static_cast<double>(s.basin.caught), "1"},
      {"basin_caught_area", si.RatePerSecond(s.basin.caught_area), "rad^2/s"}};
  if (s.basin.exact) q.push_back({"basin_exact_area", si.RatePerSecond(s.basin.exact_area), "rad^2/s"});
  q.push_back({"map_stable_fraction", s.map.stable_fraction, "1"});
  return q;
}

std::vector<RobotQuantity> RobotSoftQuantities(const RobotSection& s) {
  if (!s.soft) return {};
  const SiUnits si(s.robot, s.preset);
  const RobotSoft& f = *s.soft;
  const CycleSummary& c = f.cycle;
  std::vector<RobotQuantity> q = {
      {"nu_N_m", f.nu_N_m, "N m"},
      {"nu", f.nu, "1"},
      {"fell", f.run.termination == Termination::kFell ? 1.0 : 0.0, "1"},
      {"t_end", si.Seconds(f.run.tau_final), "s"},
      {"final_alpha", f.run.final.alpha, "rad"},
      {"final_beta_dot", si.RatePerSecond(f.run.final.beta_dot), "rad/s"},
      {"final_mode", static_cast<double>(f.run.final_mode), "1"},
      {"periodic", c.periodic ? 1.0 : 0.0, "1"}};
  if (c.periodic) {
    q.push_back({"period", si.Seconds(c.period), "s"});
    q.push_back({"stick_dwell", si.Seconds(c.stick_dwell), "s"});
    q.push_back({"first_switch", si.Seconds(c.first_switch), "s"});
    q.push_back({"alpha_min", c.alpha.lo, "rad"});
    q.push_back({"alpha_max", c.alpha.hi, "rad"});
  }
  return q;
}

std::vector<RobotEstimate> RobotEstimates(const RobotSection& s) {
  if (!s.identified) return {};
  const SiUnits si(s.robot, s.preset);
  std::vector<RobotEstimate> out;
  for (const Estimate& e : s.identified->estimates) {
    RobotEstimate r{e.name, e.value, e.std, std::nullopt, std::nullopt, ""};
    // The factor of each estimate with a unit: linear maps, so the std scales alike.
    const std::pair<const char*, std::pair<double, const char*>> units[] = {
        {"nu", {si.RollingResistance(1.0), "N m"}}, {"k1", {si.Kp(1.0), "N m/rad"}},
        {"k2", {si.Kd(1.0), "N m s/rad"}},          {"k3", {si.Ki(1.0), "N m/(rad s)"}},
        {"h0", {si.Torque(1.0), "N m"}}};
    for (const auto& [name, unit] : units) {
      if (e.name != name) continue;
      r.in_si = unit.first * e.value;
      if (e.std) r.in_si_std = unit.first * *e.std;
      r.si_unit = unit.second;
    }
    out.push_back(r);
  }
  return out;
}

std::vector<RobotQuantity> RobotFitQuantities(const RobotSection& s) {
  if (!s.identified) return {};
  const SiUnits si(s.robot, s.preset);
  const IdentifyResult& f = *s.identified;
  std::vector<RobotQuantity> q;
  for (const SignalRms& r : f.residual_rms) {
    const bool rate = r.signal.find("_dot") != std::string::npos;  // the logs are in tau's units
    const double rms = r.rms.value_or(std::nan(""));  // none: a failed fit
    q.push_back({"rms_" + r.signal, rate ? si.RatePerSecond(rms) : rms, rate ? "rad/s" : "rad"});
  }
  q.push_back({"white", f.whiteness.passed ? 1.0 : 0.0, "1"});
  q.push_back({"ljung_box_q", f.whiteness.statistic.value_or(std::nan("")), "1"});
  q.push_back({"ljung_box_p", f.whiteness.p_value.value_or(std::nan("")), "1"});
  q.push_back({"ljung_box_lags", static_cast<double>(f.whiteness.lags), "1"});
  q.push_back({"converged", f.converged ? 1.0 : 0.0, "1"});
  q.push_back({"iterations", static_cast<double>(f.iterations), "1"});
  return q;
}

std::string RobotCommand(const RobotSection& s, const std::string& sub, bool limits,
                         const std::string& extra) {
  std::string c = fmt::format("wip {} --zeta {} --rho {} --model {} --k1 {} --k2 {} --k3 {}", sub,
                              FormatNumber(s.zeta), FormatNumber(s.rho), ToString(s.preset),
                              FormatNumber(s.gains.k1), FormatNumber(s.gains.k2),
                              FormatNumber(s.gains.k3));
  if (limits) {
    if (const auto h = s.robot.DimensionlessTorqueLimit(TorqueScaleOf(s.preset))) {
      c += " --torque-limit " + FormatNumber(*h);
    }
    if (const auto w = s.robot.DimensionlessWheelSpeedLimit()) {
      c += " --wheel-speed-limit " + FormatNumber(*w);
    }
  }
  return c + extra;
}

std::string RobotBasinCommand(const RobotSection& s) {
  return RobotCommand(s, "basin", true, fmt::format(" --grid {0}x{0}", kRobotBasinPoints));
}

std::string RobotMapCommand(const RobotSection& s) {
  const MapSummary& ms = s.map;
  return RobotCommand(s, "map", false,
                      fmt::format(" --x k2:0:{1}:{0} --y k3:0:{2}:{0}", ms.xs.size(),
                                  FormatNumber(ms.xs.back()), FormatNumber(ms.ys.back())));
}

std::string RobotSoftCommand(const RobotSection& s, const Study& study) {
  return RobotCommand(s, "simulate", true,
                      fmt::format(" --surface soft --nu {} --alpha0 {} --alpha-dot0 {} --tau {}",
                                  FormatNumber(s.soft ? s.soft->nu : 0.0),
                                  FormatNumber(SoftPidStart().alpha),
                                  FormatNumber(SoftPidStart().alpha_dot),
                                  FormatNumber(study.soft_tau)));
}

namespace {

using Tables = std::vector<std::pair<std::string, CsvTable>>;

void ModelAndFlat(const StudyResults& r, Tables* out) {
  const Study& st = r.study;
  CsvTable t({"preset", "sigma", "gamma", "c_a", "c_b", "p", "q", "k1_threshold"},
             {Provenance(st, "preset coefficients (ERRATA.md 2.3)")});
  for (const PresetCoefficients& row : r.model.presets) {
    const Coefficients& k = row.coefficients;
    t.AddTextRow({std::string(ToString(row.preset)), FormatNumber(k.sigma), FormatNumber(k.gamma),
                  FormatNumber(k.c_a), FormatNumber(k.c_b), FormatNumber(k.p), FormatNumber(k.q),
                  FormatNumber(row.k1_threshold)});
  }
  out->push_back({"presets.csv", t});
  const FlatPreset& main = r.flat.presets.front();
  const std::string preset(ToString(main.preset));
  CsvTable curve({"alpha", "alpha_dot"},
                 {Provenance(st, fmt::format("flat separatrix, preset {}, k1 {:g} (k2 = 0 flow)",
                                             preset, main.k1))});
  AddPhaseCurve(main.separatrix, &curve);
  out->push_back({"flat-separatrix.csv", curve});
  CsvTable traj(
      {"tau", "alpha", "alpha_dot"},
      {Provenance(
          st, fmt::format(
                  "flat trajectories, preset {}, k1 {:g}, k2 {:g}, alpha'(0) = 0, rk78 rtol {:g}",
                  preset, main.k1, main.k2, kRtol))});
  for (const std::vector<Sample>& run : r.flat.portrait) {
    for (const Sample& q : run) traj.AddRow({q.tau, q.state.alpha, q.state.alpha_dot});
    traj.AddRow({NAN, NAN, NAN});
  }
  out->push_back({"flat-trajectories.csv", traj});
  CsvTable eq({"preset", "k1", "alpha", "type_k2_0", "type_k2", "energy", "beta_ddot"},
              {Provenance(st, fmt::format("flat-ground equilibria at k1 = {:g} (x 1/rho for "
                                          "physical), k2 = {:g}",
                                          st.k1, st.k2))});
  for (const FlatPreset& f : r.flat.presets) {
    for (size_t i = 0; i < f.damped.size(); ++i) {
      const Equilibrium& e = f.damped[i];
      const std::string t0(i < f.conservative.size() ? ToString(f.conservative[i].type) : "");
      eq.AddTextRow({std::string(ToString(f.preset)), FormatNumber(f.k1), FormatNumber(e.alpha), t0,
                     std::string(ToString(e.type)), FormatNumber(e.energy),
                     FormatNumber(e.beta_ddot)});
    }
  }
  out->push_back({"flat-equilibria.csv", eq});
}

void Incline(const StudyResults& r, Tables* out) {
  const Study& st = r.study;
  const InclineSection& s = r.incline;
  const InclinePreset& main = s.presets.front();
  const std::string preset(ToString(main.preset));
  std::vector<std::string> cols = {"alpha", "rhs"};
  for (size_t i = 0; i < s.lines.size(); ++i) cols.push_back(fmt::format("line{}", i));
  CsvTable gr(cols, {Provenance(st, fmt::format("incline stationary-point equation, preset {}, eps "
                                                "{:g}: k1 alpha = N/(2f)",
                                                preset, st.eps))});
  for (size_t i = 0; i < s.alpha.size(); ++i) {
    std::vector<double> row = {s.alpha[i], s.curve[i]};
    for (const GraphicalLine& line : s.lines) row.push_back(line.values[i]);
    gr.AddRow(row);
  }
  out->push_back({"incline-graphical.csv", gr});
  CsvTable loop(
      {"alpha", "alpha_dot"},
      {Provenance(st, fmt::format("incline smaller homoclinic loop, preset {}, eps {:g}, k1 {:g}",
                                  preset, st.eps, main.k1))});
  AddPhaseCurve(main.at_eps, &loop);
  out->push_back({"incline-loop.csv", loop});
  CsvTable other({"alpha", "alpha_dot"},
                 {Provenance(st, "level set of the other saddle within |alpha| < pi/2")});
  for (const LevelSetCurve& c : s.other_saddles) {
    for (double sign : {1.0, -1.0}) {  // the upper branch, then the lower
      for (size_t i = 0; i < c.alpha.size(); ++i) {
        other.AddRow({c.alpha[i], c.speed[i] >= 0 ? sign * c.speed[i] : NAN});
      }
      other.AddRow({NAN, NAN});
    }
  }
  out->push_back({"incline-other-saddle.csv", other});
  CsvTable caught(
      {"tau", "alpha", "alpha_dot"},
      {Provenance(st, fmt::format("caught trajectory, k2 {:g}, from inside the loop", s.k2))});
  for (const Sample& q : s.caught) caught.AddRow({q.tau, q.state.alpha, q.state.alpha_dot});
  out->push_back({"incline-caught.csv", caught});
  CsvTable area({"preset", "eps", "kind", "area", "level", "alpha_dot_max"},
                {Provenance(st, fmt::format("smaller-loop area against eps at k1 = {:g} (x 1/rho "
                                            "for physical)",
                                            st.k1))});
  for (const InclinePreset& ip : s.presets) {
    for (size_t i = 0; i < st.eps_table.size(); ++i) {
      const SeparatrixSummary& l = ip.by_eps[i];
      area.AddTextRow({std::string(ToString(ip.preset)), FormatNumber(st.eps_table[i]),
                       std::string(ToString(l.kind)), FormatNumber(l.area), FormatNumber(l.level),
                       FormatNumber(l.alpha_dot_max)});
    }
  }
  out->push_back({"incline-area.csv", area});
}

void Pid(const StudyResults& r, Tables* out) {
  const Study& st = r.study;
  const PidSection& s = r.pid;
  const auto& pg = st.pid_gains;
  CsvTable rh(
      {"k1", "k2", "k3", "exact_hurwitz", "paper_condition", "agrees", "spectral_abscissa",
       "nonlinear"},
      {Provenance(st, fmt::format("PID Routh-Hurwitz, preset {}; nonlinear: reduced PID "
                                  "from alpha = {:g}, tau {:g}",
                                  ToString(st.presets.front()), kPidTilt, st.pid_run_tau))});
  for (const PidRow& row : s.rows) {
    const PidConditions& q = row.conditions;
    rh.AddTextRow({FormatNumber(pg[0]), FormatNumber(pg[1]), FormatNumber(row.k3),
                   std::string(StabilityLabel(q.hurwitz)),
                   std::string(StabilityLabel(q.paper_condition)), q.paper_agrees ? "yes" : "no",
                   FormatNumber(row.linearization.spectral_abscissa),
                   std::string(FateLabel(row.nonlinear))});
  }
  out->push_back({"pid-routh-hurwitz.csv", rh});
  const MapSummary& ms = s.map;
  CsvTable map({"k2", "k3", "spectral_abscissa", "hurwitz"},
               {Provenance(st, fmt::format("(k2, k3) stability map, k1 {:g}", pg[0]))});
  for (size_t iy = 0; iy < ms.ys.size(); ++iy) {
    for (size_t ix = 0; ix < ms.xs.size(); ++ix) {
      const size_t i = iy * ms.xs.size() + ix;
      const double a = ms.spectral_abscissa[i];
      map.AddRow({ms.xs[ix], ms.ys[iy], std::isfinite(a) ? std::min(a, kMapCap) : kMapCap,
                  static_cast<double>(ms.hurwitz[i])});
    }
  }
  out->push_back({"pid-map.csv", map});
  CsvTable b({"k2", "k3"}, {Provenance(st, "traced stability boundary (spectral abscissa = 0)")});
  for (const auto& q : s.boundary) b.AddRow({q[0], q[1]});
  out->push_back({"pid-map-boundary.csv", b});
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

void ComparedAndTuning(const StudyResults& r, Tables* out) {
  const Study& st = r.study;
  CsvTable t({"preset", "k1", "k2", "k3", "k1_threshold", "flat_area", "incline_area",
              "pid_hurwitz", "pid_abscissa", "soft_period"},
             {Provenance(st, "the presets side by side; physical at the paper's gains / rho")});
  for (size_t i = 0; i < r.compared.presets.size(); ++i) {
    const ComparedPreset& c = r.compared.presets[i];
    t.AddTextRow({std::string(ToString(c.preset)), FormatNumber(c.k1), FormatNumber(c.pid_gains[1]),
                  FormatNumber(c.pid_gains[2]),
                  FormatNumber(CoefficientsOf(r.model, c.preset).k1_threshold),
                  FormatNumber(r.flat.presets[i].separatrix.area),
                  FormatNumber(r.incline.presets[i].at_eps.area), c.hurwitz ? "1" : "0",
                  FormatNumber(c.linearization.spectral_abscissa),
                  c.cycle.periodic ? FormatNumber(c.cycle.period) : kNone});
  }
  out->push_back({"presets-compared.csv", t});
  if (!r.tuning) return;
  CsvTable tu({"objective", "k1", "k2", "k3", "optimum", "paper", "evaluations"},
              {Provenance(st, fmt::format("NLopt ISRES + COBYLA, seed {}, {} evaluations each; ise "
                                          "with |h| <= {:g}, |beta'| <= {:g}",
                                          st.tuning_seed, st.tuning_evaluations,
                                          st.tuning_torque_limit, st.tuning_wheel_speed_limit))});
  for (const TuningRow& row : r.tuning->rows) {
    const TuneSummary& s = row.summary;
    tu.AddTextRow({std::string(ToString(row.options.objective)), FormatNumber(s.gains.k1),
                   FormatNumber(s.gains.k2), FormatNumber(s.gains.k3), FormatNumber(s.objective),
                   FormatNumber(s.paper_objective), std::to_string(s.evaluations)});
  }
  out->push_back({"tuning.csv", tu});
}

// The continuation runs: each branch as `wip continue --out` writes it (an empty table with the
// branch's columns where the run found no starting point), and every special point.
void Continuation(const StudyResults& r, Tables* out) {
  const Study& st = r.study;
  const ContinuationSection& s = r.continuation;
  const auto table = [&](const std::string& file, const ContinuationRun& run, CurveKind curve,
                         Parameter p, std::optional<Parameter> p2, const std::string& what) {
    Branch empty;
    empty.curve = curve;
    empty.parameter = p;
    empty.parameter2 = p2;
    empty.pid = true;
    std::vector<std::string> provenance = {Provenance(st, what)};
    if (!run.branch) provenance.push_back("no branch: " + run.message);
    out->push_back({file, BranchTable(run.branch ? *run.branch : empty, provenance)});
  };
  table("continuation-fold-curve.csv", s.fold_curve, CurveKind::kFolds, Parameter::kK1,
        Parameter::kEps, fmt::format("PD fold curve in (k1, eps) from eps = {:g}", s.fold_eps));
  table("continuation-hopf-curve.csv", s.hopf_curve, CurveKind::kHopf, Parameter::kK1,
        Parameter::kEps, fmt::format("PID Hopf curve in (k1, eps) from eps = {:g}", s.hopf_eps));
  table("continuation-cycles-flat.csv", s.cycles_flat, CurveKind::kCycles, Parameter::kK3,
        std::nullopt, "cycles born at the flat Hopf point, continued in k3 by shooting");
  table("continuation-cycles-incline.csv", s.cycles_incline, CurveKind::kCycles, Parameter::kK3,
        std::nullopt, fmt::format("cycles born at the Hopf point on the incline eps = {:g}",
                                  s.cycle_eps));
  table("continuation-stick-slip.csv", s.stick_slip, CurveKind::kStickSlip, Parameter::kNu,
        std::nullopt, fmt::format("the stick-slip cycle continued in nu from {:g}", st.nu_pid));
  CsvTable sp({"run", "kind", "parameter", "value", "parameter2", "value2", "alpha", "A",
               "lyapunov_coefficient", "period", "note"},
              {Provenance(st, "the special points of the continuation runs")});
  const std::pair<const char*, const ContinuationRun*> runs[] = {
      {"equilibria_k3", &s.equilibria_k3}, {"fold_curve", &s.fold_curve},
      {"hopf_curve", &s.hopf_curve},       {"cycles_flat", &s.cycles_flat},
      {"cycles_incline", &s.cycles_incline}, {"stick_slip", &s.stick_slip}};
  for (const auto& [name, run] : runs) {
    if (!run->branch) continue;
    const Branch& b = *run->branch;
    for (const SpecialPoint& p : b.special_points) {
      sp.AddTextRow({name, std::string(ToString(p.kind)), std::string(ToString(b.parameter)),
                     FormatNumber(p.point.parameter),
                     b.parameter2 ? std::string(ToString(*b.parameter2)) : kNone,
                     p.point.parameter2 ? FormatNumber(*p.point.parameter2) : kNone,
                     FormatNumber(p.point.alpha), FormatNumber(p.point.A),
                     p.lyapunov_coefficient ? FormatNumber(*p.lyapunov_coefficient) : kNone,
                     p.point.period ? FormatNumber(*p.point.period) : kNone, Clean(p.note)});
    }
  }
  out->push_back({"continuation-special-points.csv", sp});
}

void ErrataAndClaims(const StudyResults& r, Tables* out) {
  const Study& st = r.study;
  CsvTable proofs({"preset", "surface", "check", "passed", "difference"},
                  {Provenance(st, "the library proved against the derivation (wip derive)")});
  for (const Derivation& d : r.errata.derivations) {
    for (const SymbolicCheck& c : d.checks) {
      proofs.AddTextRow({std::string(ToString(d.preset)), std::string(ToString(d.surface)),
                         Clean(c.name), c.passed ? "1" : "0", c.difference});
    }
  }
  out->push_back({"derivation-checks.csv", proofs});
  CsvTable t({"equation", "errata", "reference", "verdict", "agrees_with_paper_model",
              "agrees_with_physics"},
             {Provenance(st,
                         "the paper's printed equations checked against the derivation (wip "
                         "derive --check-paper)")});
  for (const PaperVerdict& v : r.errata.verdicts) {
    t.AddTextRow({Clean(v.name()), Clean(v.errata), std::string(ToString(v.reference)), std::string(ToString(v.verdict)),
                  v.agrees_with_paper_model ? "1" : "0", v.agrees_with_physics ? "1" : "0"});
  }
  out->push_back({"errata.csv", t});
  CsvTable c({"id", "claim", "verdict", "qualifier", "evidence"},
             {Provenance(st, "the paper's claims, each verdict computed (claims.h)")});
  for (const Claim& claim : r.claims) {
    std::string numbers;
    for (const ClaimNumber& n : claim.evidence) {
      numbers += (numbers.empty() ? "" : " ") + n.name + "=" + FormatNumber(n.value);
    }
    c.AddTextRow({claim.id, Clean(claim.statement), std::string(ToString(claim.verdict)),
                  Clean(claim.qualifier), numbers});
  }
  out->push_back({"claims.csv", c});
}

}  // namespace

void RobotTables(const StudyResults& r, Tables* out) {
  const Study& st = r.study;
  const RobotSection& s = *r.robot;
  const SiUnits si(s.robot, s.preset);
  const auto quantities = [&](const std::string& file, const std::vector<RobotQuantity>& rows,
                              const std::string& what) {
    CsvTable t({"quantity", "value", "unit"}, {Provenance(st, what)});
    for (const RobotQuantity& q : rows) t.AddTextRow({q.name, FormatNumber(q.value), q.unit});
    out->push_back({file, t});
  };
  quantities("robot.csv", RobotParameters(s),
             fmt::format("the robot, preset {}, and its flat PD threshold (SiUnits)", ToString(s.preset)));
  CsvTable g({"gain", "value", "si_gain", "si_value", "si_unit", "source"},
             {Provenance(st, fmt::format("the robot's gains ({})", ToString(s.source)))});
  const std::string source(ToString(s.source));
  g.AddTextRow({"k1", FormatNumber(s.gains.k1), "kp", FormatNumber(s.si.kp), "N m/rad", source});
  g.AddTextRow({"k2", FormatNumber(s.gains.k2), "kd", FormatNumber(s.si.kd), "N m s/rad", source});
  g.AddTextRow({"k3", FormatNumber(s.gains.k3), "ki", FormatNumber(s.si.ki), "N m/(rad s)", source});
  out->push_back({"robot-gains.csv", g});
  quantities("robot-stability.csv", RobotStability(s),
             "the robot's gains on rigid ground: linearisation, Routh-Hurwitz, basin, map");
  CsvTable b({"alpha_rad", "alpha_dot_rad_per_s", "caught", "fate"},
             {Provenance(st, RobotBasinCommand(s)),
              s.basin.fates.empty() ? "no basin: " + s.basin.message : "caught 1 where caught else 0"});
  for (size_t row = 0; row < s.basin.alpha_dots.size(); ++row) {
    for (size_t col = 0; col < s.basin.alphas.size(); ++col) {
      const Fate fate = s.basin.at(static_cast<int>(row), static_cast<int>(col));
      b.AddTextRow({FormatNumber(s.basin.alphas[col]),
                    FormatNumber(si.RatePerSecond(s.basin.alpha_dots[row])),
                    fate == Fate::kCaught ? "1" : "0", std::string(ToString(fate))});
    }
  }
  out->push_back({"robot-basin.csv", b});
  const MapSummary& ms = s.map;
  CsvTable map({"kd_N_m_s_per_rad", "ki_N_m_per_rad_s", "k2", "k3", "spectral_abscissa_per_s",
                "hurwitz"},
               {Provenance(st, RobotMapCommand(s)),
                fmt::format("spectral abscissa capped at {:g} per unit tau", kMapCap)});
  for (size_t iy = 0; iy < ms.ys.size(); ++iy) {
    for (size_t ix = 0; ix < ms.xs.size(); ++ix) {
      const size_t i = iy * ms.xs.size() + ix;
      const double a = ms.spectral_abscissa[i];
      map.AddRow({si.Kd(ms.xs[ix]), si.Ki(ms.ys[iy]), ms.xs[ix], ms.ys[iy],
                  si.RatePerSecond(std::isfinite(a) ? std::min(a, kMapCap) : kMapCap),
                  static_cast<double>(ms.hurwitz[i])});
    }
  }
  out->push_back({"robot-map.csv", map});
  if (s.identified) {
    CsvTable e({"estimate", "value", "std", "si_value", "si_std", "si_unit"},
               {Provenance(st, fmt::format("[identify] fit {} to {} (identify.h)", st.identify->fit,
                                           fmt::join(s.identify_logs, " ")))});
    const auto cell = [](const std::optional<double>& v) { return v ? FormatNumber(*v) : kNone; };
    for (const RobotEstimate& q : RobotEstimates(s)) {
      e.AddTextRow({q.name, FormatNumber(q.value), cell(q.std), cell(q.in_si), cell(q.in_si_std),
                    q.si_unit.empty() ? "1" : q.si_unit});
    }
    out->push_back({"robot-identify.csv", e});
    quantities("robot-identify-fit.csv", RobotFitQuantities(s),
               fmt::format("[identify] residual RMS and Ljung-Box whiteness ({}; worst signal {})",
                           ToString(s.identified->termination), s.identified->whiteness.worst));
  }
  if (!s.soft) return;
  const RobotSoft& f = *s.soft;
  CsvTable t({"t_s", "alpha_rad", "alpha_dot_rad_per_s", "beta_dot_rad_per_s", "mode"},
             {Provenance(st, RobotSoftCommand(s, st))});
  for (size_t i = 0; i < f.run.trajectory.size(); ++i) {
    const Sample& q = f.run.trajectory[i];
    t.AddRow({si.Seconds(q.tau), q.state.alpha, si.RatePerSecond(q.state.alpha_dot),
              si.RatePerSecond(q.state.beta_dot), static_cast<double>(f.run.trajectory_modes[i])});
  }
  out->push_back({"robot-soft.csv", t});
  quantities("robot-soft-summary.csv", RobotSoftQuantities(s),
             fmt::format("the robot on a soft floor of {:g} N m (nu = {:g}); the run ends {}",
                         f.nu_N_m, f.nu, ToString(f.run.termination)));
}

namespace {

// A unit as a name's suffix: "N m/(rad s)" -> "_N_m_per_rad_s", "1/s" -> "_per_s", "1" -> "".
std::string UnitSuffix(const std::string& unit) {
  if (unit == "1") return "";
  std::string out = "_";
  for (size_t i = unit.rfind("1/", 0) == 0 ? 1 : 0; i < unit.size(); ++i) {
    const char ch = unit[i];
    if (ch == ' ') out += '_';
    else if (ch == '/') out += out.size() > 1 ? "_per_" : "per_";
    else if (ch != '(' && ch != ')' && ch != '^') out += ch;
  }
  return out;
}

}  // namespace

std::vector<std::pair<std::string, double>> RobotKeyNumbers(const RobotSection& s) {
  std::vector<std::pair<std::string, double>> k;
  const auto add = [&](const std::vector<RobotQuantity>& rows, std::initializer_list<const char*> names) {
    for (const RobotQuantity& q : rows) {
      for (const char* n : names) {
        if (q.name == n) k.push_back({"robot_" + q.name + UnitSuffix(q.unit), q.value});
      }
    }
  };
  add(RobotParameters(s), {"time_scale", "torque_unit", "k1_threshold", "kp_threshold"});
  k.push_back({"robot_kp_N_m_per_rad", s.si.kp});
  k.push_back({"robot_kd_N_m_s_per_rad", s.si.kd});
  k.push_back({"robot_ki_N_m_per_rad_s", s.si.ki});
  add(RobotStability(s), {"stable", "spectral_abscissa_per_s", "ki_max", "basin_caught_cells",
                          "basin_caught_area", "basin_exact_area", "map_stable_fraction"});
  add(RobotSoftQuantities(s), {"nu", "fell", "periodic", "period"});
  for (const RobotEstimate& e : RobotEstimates(s)) k.push_back({"robot_identified_" + e.name, e.value});
  add(RobotFitQuantities(s), {"white"});
  return k;
}

std::vector<std::pair<std::string, CsvTable>> ReportTables(const StudyResults& r) {
  Tables out;
  if (r.robot) RobotTables(r, &out);
  if (r.study.PaperSections()) {
    ModelAndFlat(r, &out);
    Incline(r, &out);
    Pid(r, &out);
    SoftBranchesAndPd(r.study, r.soft.value(), &out);
    SoftPid(r.study, r.soft.value(), &out);
    ComparedAndTuning(r, &out);
    Continuation(r, &out);
    ErrataAndClaims(r, &out);
  }
  CsvTable keys({"name", "value"}, {Provenance(r.study, "key numbers of the report")});
  for (const auto& [k, v] : KeyNumbers(r)) keys.AddTextRow({k, FormatNumber(v)});
  out.push_back({"key-numbers.csv", keys});
  return out;
}

}  // namespace report

std::vector<std::pair<std::string, double>> KeyNumbers(const StudyResults& r) {
  std::vector<std::pair<std::string, double>> k;
  if (r.robot) k = report::RobotKeyNumbers(*r.robot);
  if (!r.study.PaperSections()) return k;
  for (const PresetCoefficients& row : r.model.presets) {
    k.push_back({fmt::format("k1_threshold_{}", ToString(row.preset)), row.k1_threshold});
  }
  const SeparatrixSummary& flat = r.flat.presets.front().separatrix;
  k.push_back({"flat_separatrix_area", flat.area});
  k.push_back({"flat_separatrix_level", flat.level});
  for (const FlatPreset& f : r.flat.presets) {
    if (f.preset != Preset::kPaper) continue;
    for (const Equilibrium& e : f.damped) {
      if (e.alpha > 0.1) k.push_back({"flat_saddle_alpha", e.alpha});
    }
  }
  const SeparatrixSummary& loop = r.incline.presets.front().at_eps;
  k.push_back({"incline_loop_area", loop.area});
  k.push_back({"incline_loop_level", loop.level});
  for (const InclinePreset& ip : r.incline.presets) {
    if (ip.preset == Preset::kPhysicalL && !ip.eps_folds.empty()) {
      k.push_back({"eps_max_physical_l", ip.eps_folds.front().parameter});
    }
  }
  if (!r.incline.k1_folds.empty()) {
    k.push_back({"incline_k1_fold", r.incline.k1_folds.front().parameter});
  }
  k.push_back({"pid_s", r.pid.conditions.s});
  k.push_back({"pid_k3_max", r.pid.conditions.k3_max});
  k.push_back({"pid_map_stable_fraction", r.pid.map.stable_fraction});
  const SoftSection& soft = r.soft.value();
  k.push_back({"soft_pd_beta_ddot", soft.pd_beta_ddot});
  k.push_back({"soft_pd_linear_fit_residual", soft.pd_line_misfit});
  k.push_back({"soft_A_plus", soft.inclusion.A_branch});
  k.push_back({"soft_first_stick_entry", soft.cycle.first_stick_entry});
  k.push_back({"soft_first_switch", soft.cycle.first_switch});
  k.push_back({"soft_stick_dwell", soft.cycle.stick_dwell});
  k.push_back({"soft_cycle_period", soft.cycle.period});
  if (r.tuning) {
    for (const TuningRow& row : r.tuning->rows) {
      k.push_back(
          {fmt::format("tune_{}_optimum", ToString(row.options.objective)), row.summary.objective});
    }
  }
  const auto special = [&](const ContinuationRun& run, SpecialKind kind) {
    return run.branch ? FirstSpecialPoint(*run.branch, kind) : nullptr;
  };
  const ContinuationSection& cs = r.continuation;
  if (const SpecialPoint* h = special(cs.equilibria_k3, SpecialKind::kHopf)) {
    k.push_back({"continuation_hopf_k3", h->point.parameter});
    if (h->lyapunov_coefficient) k.push_back({"continuation_hopf_l1", *h->lyapunov_coefficient});
  }
  if (const SpecialPoint* h = special(cs.cycles_incline, SpecialKind::kHopf)) {
    k.push_back({"continuation_incline_hopf_k3", h->point.parameter});
    if (h->lyapunov_coefficient) {
      k.push_back({"continuation_incline_hopf_l1", *h->lyapunov_coefficient});
    }
  }
  if (const SpecialPoint* f = special(cs.cycles_incline, SpecialKind::kFoldOfCycles)) {
    k.push_back({"continuation_incline_fold_of_cycles_k3", f->point.parameter});
  }
  if (const SpecialPoint* c = special(cs.fold_curve, SpecialKind::kCusp)) {
    k.push_back({"continuation_cusp_k1", c->point.parameter});
  }
  if (const SpecialPoint* g = special(cs.hopf_curve, SpecialKind::kGeneralisedHopf)) {
    k.push_back({"continuation_generalised_hopf_k1", g->point.parameter});
    k.push_back({"continuation_generalised_hopf_eps", g->point.parameter2.value_or(NAN)});
  }
  if (cs.stick_slip.branch && !cs.stick_slip.branch->points.empty()) {
    const ContinuationPoint& p = cs.stick_slip.branch->points.front();
    if (p.period) k.push_back({"continuation_stick_slip_period", *p.period});
  }
  k.push_back({"symbolic_checks", r.errata.checks});
  k.push_back({"symbolic_checks_passed", r.errata.checks_passed});
  k.push_back({"paper_equations_checked", static_cast<double>(r.errata.verdicts.size())});
  k.push_back({"paper_equations_flagged", r.errata.flagged});
  Certification all;
  for (const Certification* c :
       {&r.flat.certification, &r.incline.certification, &soft.certification}) {
    all.certified_roots += c->certified_roots;
    all.undecided_cells += c->undecided_cells;
  }
  k.push_back({"equilibria_certified_roots", static_cast<double>(all.certified_roots)});
  k.push_back({"equilibria_undecided_cells", static_cast<double>(all.undecided_cells)});
  return k;
}

}  // namespace wip
