// A part of the robot's section (robot.cc): [identify]'s fit of the model at the study's
// [controller] to the robot's logs (identify.h), its estimates in the model's units and in SI,
// and the fit's residuals and whiteness.
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "report/sections.h"
#include "wip/error.h"

namespace wip::report {

// The logs of [identify], read and converted first (a bad log is the study's error, naming the key
// and the log's own line), then the fit at the study's controller.
void IdentifyRobot(const Study& study, const SiUnits& si, const Model& model, const Gains& gains,
                   RobotSection* s) {
  namespace fs = std::filesystem;
  const StudyIdentify& id = *study.identify;
  std::vector<RunLog> logs;
  for (const std::string& name : id.data) {
    const fs::path path = fs::path(name).is_absolute()
                              ? fs::path(name)
                              : fs::path(study.source).parent_path() / name;
    try {
      logs.push_back(ToDimensionless(ReadRunLog(path.string()), &si));
    } catch (const invalid_argument& e) {
      throw invalid_argument("study", fmt::format("{}: identify.data = \"{}\": {}",
                                                  study.Where("identify.data"), name, e.what()));
    }
    s->identify_logs.push_back(name);
  }
  IdentifyOptions o;
  o.fit = ParseFitList(id.fit);
  UseRobotUnits(si, &o);
  try {
    s->identified = Identify(model, Pd(gains.k1, gains.k2, gains.k3), logs, o);
  } catch (const invalid_argument& e) {
    throw invalid_argument("study", fmt::format("{}: identify.fit = \"{}\": {}",
                                                study.Where("identify.fit"), id.fit, e.what()));
  }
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
  const IdentifySummary& f = *s.identified;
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
  q.push_back({"converged", f.converged() ? 1.0 : 0.0, "1"});
  q.push_back({"iterations", static_cast<double>(f.iterations), "1"});
  return q;
}

// robot-identify.csv, the estimates, and robot-identify-fit.csv, the residuals and whiteness.
void RobotIdentifyTables(const StudyResults& r, Tables* out) {
  const Study& st = r.study;
  const RobotSection& s = *r.robot;
  if (!s.identified) return;
  CsvTable e({"estimate", "value", "std", "si_value", "si_std", "si_unit"},
             {Provenance(st, fmt::format("[identify] fit {} to {} (identify.h)", st.identify->fit,
                                         fmt::join(s.identify_logs, " ")))});
  const auto cell = [](const std::optional<double>& v) { return v ? FormatNumber(*v) : kNone; };
  for (const RobotEstimate& q : RobotEstimates(s)) {
    e.AddTextRow({q.name, FormatNumber(q.value), cell(q.std), cell(q.in_si), cell(q.in_si_std),
                  q.si_unit.empty() ? "1" : q.si_unit});
  }
  out->push_back({"robot-identify.csv", e});
  AddRobotQuantities(
      st, "robot-identify-fit.csv", RobotFitQuantities(s),
      fmt::format("[identify] residual RMS and Ljung-Box whiteness ({}; worst signal {})",
                  ToString(s.identified->termination), s.identified->whiteness.worst),
      out);
}

std::string RobotIdentifyLatex(const RobotSection& s) {
  const auto T = [](std::string_view block, const TemplateValues& v = {}) {
    return ReportTemplate("robot", block, v);
  };
  if (!s.identified) return "";
  const IdentifySummary& f = *s.identified;
  const auto value = [&](double v, const std::optional<double>& sd) {
    return N(v, 8) + (sd ? Number("inline_math", {{"math", "\\pm " + M(*sd, 3)}}) : "");
  };
  std::string rows;
  for (const RobotEstimate& e : RobotEstimates(s)) {
    rows += T("identify_row", {{"name", Text(e.name)},
                               {"value", N(e.value, 8)},
                               {"std", e.std ? N(*e.std, 3) : T("no_std")},
                               {"si_value", e.in_si ? value(*e.in_si, e.in_si_std) : ""},
                               {"unit", Text(e.si_unit)}});
  }
  std::string rms;
  for (const RobotQuantity& q : RobotFitQuantities(s)) {
    if (q.name.rfind("rms_", 0) != 0) continue;
    if (!rms.empty()) rms += T("identify_separator");
    rms += T("identify_rms", {{"signal", Text(q.name.substr(4))}, {"rms", N(q.value, 4)},
                              {"unit", Text(q.unit)}});
  }
  std::string logs;
  for (const std::string& name : s.identify_logs) {
    if (!logs.empty()) logs += T("identify_separator");
    logs += T("identify_log", {{"name", Text(name)}});
  }
  return T("identify", {{"preset", Text(ToString(s.preset))},
                        {"logs", logs},
                        {"segments", std::to_string(f.segments)},
                        {"iterations", std::to_string(f.iterations)},
                        {"termination", Text(std::string(ToString(f.termination)))},
                        {"rows", rows},
                        {"rms", rms},
                        {"lags", std::to_string(f.whiteness.lags)},
                        {"verdict", T(f.whiteness.passed ? "white" : "not_white")},
                        {"significance", G(IdentifyOptions{}.significance)},
                        {"worst", Text(f.whiteness.worst)},
                        {"q", M(f.whiteness.statistic.value_or(std::nan("")), 6)},
                        {"p", M(f.whiteness.p_value.value_or(std::nan("")), 4)}});
}

}  // namespace wip::report
