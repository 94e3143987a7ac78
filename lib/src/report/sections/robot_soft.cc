// A part of the robot's section (robot.cc): the robot on the study's soft floor (soft.nu_N_m), a
// run from the soft-ground start at its gains and limits, with its stick-slip cycle where it has
// one; computed in the dimensionless model, written in SI.
#include <fmt/format.h>

#include "report/sections.h"
#include "wip/soft_cycle.h"
#include "wip/soft_simulate.h"

namespace wip::report {

namespace {

std::string RobotSoftCommand(const RobotSection& s, const Study& study) {
  return RobotCommand(s, "simulate", true,
                      fmt::format(" --surface soft --nu {} --alpha0 {} --alpha-dot0 {} --tau {}",
                                  FormatNumber(s.soft ? s.soft->nu : 0.0),
                                  FormatNumber(SoftPidStart().alpha),
                                  FormatNumber(SoftPidStart().alpha_dot),
                                  FormatNumber(study.soft_tau)));
}

}  // namespace

// The run on the floor of soft.nu_N_m at the robot's controller `c` (its gains and limits), and
// its cycle.
void RobotFloor(const Study& study, const Controller& c, int threads, RobotSection* s) {
  const Params params = study.params();
  const SiUnits si(s->robot, s->preset);
  RobotSoft f;
  f.nu_N_m = *study.nu_N_m;
  f.nu = si.Nu(f.nu_N_m);
  const Model ms(params, s->preset, Soft{f.nu});
  SoftOptions so;
  so.tau_end = study.soft_tau;
  so.dt_out = kSoftPidDt;
  so.max_steps = kSoftRunMaxSteps;
  f.run = SimulateSoft(ms, c, SoftPidStart(), so);
  // The cycle where the run has one: three stick exits (AnalyseCycle's first horizon is the run's).
  long exits = 0;
  bool stuck = false;
  for (const Event& e : f.run.events) {
    if (e.kind == EventKind::kStick) stuck = true;
    if (e.kind == EventKind::kSlip && stuck) ++exits;
  }
  if (exits >= 3 && f.run.termination == Termination::kReachedEnd) {
    CycleOptions co;
    co.soft.tau_end = study.soft_tau;
    co.soft.max_steps = kSoftRunMaxSteps;
    co.threads = threads;
    f.cycle = AnalyseCycle(ms, c, SoftPidStart(), co);
  } else {
    f.cycle.message = "no periodic stick-slip cycle within soft.tau";
  }
  s->soft = f;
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

// robot-soft.csv, the run in SI, and robot-soft-summary.csv.
void RobotSoftTables(const StudyResults& r, Tables* out) {
  const Study& st = r.study;
  const RobotSection& s = *r.robot;
  if (!s.soft) return;
  const SiUnits si(s.robot, s.preset);
  const RobotSoft& f = *s.soft;
  CsvTable t({"t_s", "alpha_rad", "alpha_dot_rad_per_s", "beta_dot_rad_per_s", "mode"},
             {Provenance(st, RobotSoftCommand(s, st))});
  for (size_t i = 0; i < f.run.trajectory.size(); ++i) {
    const Sample& q = f.run.trajectory[i];
    t.AddRow({si.Seconds(q.tau), q.state.alpha, si.RatePerSecond(q.state.alpha_dot),
              si.RatePerSecond(q.state.beta_dot), static_cast<double>(f.run.trajectory_modes[i])});
  }
  out->push_back({"robot-soft.csv", t});
  AddRobotQuantities(
      st, "robot-soft-summary.csv", RobotSoftQuantities(s),
      fmt::format("the robot on a soft floor of {:g} N m (nu = {:g}); the run ends {}", f.nu_N_m,
                  f.nu, ToString(f.run.termination)),
      out);
}

std::string RobotSoftLatex(const Study& st, const RobotSection& s, const SiUnits& si) {
  const auto T = [](std::string_view block, const TemplateValues& v = {}) {
    return ReportTemplate("robot", block, v);
  };
  if (!s.soft) return T("no_soft");
  const RobotSoft& f = *s.soft;
  const CycleSummary& c = f.cycle;
  std::string outcome;
  if (f.run.termination == Termination::kFell) {
    outcome = T("soft_fell", {{"t", M(si.Seconds(f.run.tau_final), 6)}});
  } else if (c.periodic) {
    outcome = T("soft_cycle", {{"period", N(si.Seconds(c.period), 8)},
                               {"dwell", N(si.Seconds(c.stick_dwell), 6)},
                               {"first_switch", M(si.Seconds(c.first_switch), 8)},
                               {"alpha_lo", M(c.alpha.lo, 6)},
                               {"alpha_hi", M(c.alpha.hi, 6)}});
  } else {
    outcome = T("soft_no_cycle", {{"termination", Text(ToString(f.run.termination))},
                                  {"t", M(si.Seconds(f.run.tau_final), 6)},
                                  {"alpha", M(f.run.final.alpha, 6)},
                                  {"rate", M(si.RatePerSecond(f.run.final.beta_dot), 6)}});
  }
  return T("soft", {{"nu_N_m", M(f.nu_N_m)},
                    {"nu", M(f.nu, 6)},
                    {"alpha0", M(SoftPidStart().alpha)},
                    {"rate0", M(si.RatePerSecond(SoftPidStart().alpha_dot), 6)},
                    {"outcome", outcome},
                    {"command", T("command", {{"text", Text(RobotSoftCommand(s, st))}})}});
}

}  // namespace wip::report
