// The report's section on a robot study's robot: its thresholds, the gains it runs (the study's
// [controller] or tuned), their linearization, basin and (k2, k3) map on rigid ground, computed in
// the dimensionless model and written in SI (SiUnits); [identify]'s fit and the soft floor are its
// parts in robot_identify.cc and robot_soft.cc.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "report/sections.h"
#include "wip/equilibria.h"
#include "wip/error.h"

namespace wip::report {

namespace {

// ---- computation ----
// The gains of the study's [controller] (SI through SiUnits, or dimensionless; 0 where not named).
Gains ControllerGains(const StudyController& c, const SiUnits& si) {
  Gains g;
  g.k1 = c.kp ? si.K1(*c.kp) : c.k1.value_or(0.0);
  g.k2 = c.kd ? si.K2(*c.kd) : c.k2.value_or(0.0);
  g.k3 = c.ki ? si.K3(*c.ki) : c.k3.value_or(0.0);
  return g;
}

// The robot's own limits on a controller of the given gains (dimensionless, where set).
Controller RobotController(const PhysicalRobot& robot, Preset preset, const Gains& gains) {
  Controller c = Pd(gains.k1, gains.k2, gains.k3);
  c.torque_limit = robot.DimensionlessTorqueLimit(TorqueScaleOf(preset));
  c.wheel_speed_limit = robot.DimensionlessWheelSpeedLimit();
  return c;
}

// The robot's thresholds, the gains it runs, and their linearization, basin and map on rigid
// ground; [identify]'s fit where the study has one, and its soft floor where it gives soft.nu_N_m.
RobotSection ComputeRobot(const Study& study, int threads) {
  RobotSection s;
  s.robot = *study.robot;
  s.preset = study.RobotPreset();
  const Params params = study.params();
  s.zeta = params.zeta();
  s.rho = params.rho();
  const SiUnits si(s.robot, s.preset);
  s.time_scale = si.time_scale();
  s.torque_unit = si.torque_unit();
  const Model m(params, s.preset);
  s.k1_threshold = K1Threshold(m);
  if (study.controller) {
    const StudyController& c = *study.controller;
    s.source = c.kp || c.kd || c.ki ? GainSource::kControllerSi : GainSource::kControllerDimensionless;
    s.gains = ControllerGains(c, si);
    if (study.identify) {
      const Model floor = study.nu_N_m ? Model(params, s.preset, Soft{si.Nu(*study.nu_N_m)}) : m;
      IdentifyRobot(study, si, floor, s.gains, &s);
    }
  } else {
    // The fastest decay within the study's box; k1 from the threshold up unless the study sets it.
    s.source = GainSource::kTuned;
    s.tune_k1 = study.key_lines.count("tuning.k1_range")
                    ? study.tuning_k1
                    : std::array<double, 2>{s.k1_threshold, kRobotTuneK1Span * s.k1_threshold};
    const TuneOptions o = StudyTuneOptions(study, TuneObjective::kDecay, s.tune_k1);
    s.tuned = Tune(m, Pd(s.tune_k1[0], study.tuning_k2[0], study.tuning_k3[0]), o);
    s.gains = s.tuned->gains;
    s.gains.h0 = 0.0;
  }
  s.si = si.ToSi(s.gains);
  const Controller c = RobotController(s.robot, s.preset, s.gains);
  s.linearization = Linearize(m, Pd(s.gains.k1, s.gains.k2, s.gains.k3));
  s.conditions = PidStabilityConditions(m, s.gains);
  s.stable = s.linearization.spectral_abscissa < 0.0;
  if (s.stable) {
    BasinOptions bo;  // the default window, |alpha| and |alpha'| <= 1.5 (the LaTeX's axes below)
    bo.alpha_points = bo.alpha_dot_points = kRobotBasinPoints;
    bo.threads = threads;
    s.basin = Basin(m, c, bo);
  } else {
    s.basin.message = "the gains do not stabilise the upright: no basin";
  }
  MapOptions mo;
  mo.x = {Parameter::kK2, 0.0, std::max(study.map_k2_max, 2.0 * s.gains.k2), study.map_points};
  mo.y = {Parameter::kK3, 0.0, std::max(study.map_k3_max, 2.0 * s.gains.k3), study.map_points};
  mo.threads = threads;
  s.map = StabilityMap(m, Pd(s.gains.k1, s.gains.k2, s.gains.k3), mo);
  if (study.nu_N_m) RobotFloor(study, c, threads, &s);
  return s;
}

// ---- CSV ----
std::string RobotBasinCommand(const RobotSection& s) {
  return RobotCommand(s, "basin", true, fmt::format(" --grid {0}x{0}", kRobotBasinPoints));
}

std::string RobotMapCommand(const RobotSection& s) {
  const MapSummary& ms = s.map;
  return RobotCommand(s, "map", false,
                      fmt::format(" --x k2:0:{1}:{0} --y k3:0:{2}:{0}", ms.xs.size(),
                                  FormatNumber(ms.xs.back()), FormatNumber(ms.ys.back())));
}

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

// ---- LaTeX ----
std::string RobotBasinLatex(const RobotSection& s, const SiUnits& si) {
  const auto T = [](std::string_view block, const TemplateValues& v = {}) {
    return ReportTemplate("robot", block, v);
  };
  const BasinSummary& b = s.basin;
  if (b.fates.empty()) return T("no_basin");
  const BasinOptions window;  // the window ComputeRobot's grid covers
  return T("basin",
           {{"alpha_lo", G(window.alpha_lo)},
            {"alpha_hi", G(window.alpha_hi)},
            {"rate_lo", G(si.RatePerSecond(window.alpha_dot_lo))},
            {"rate_hi", G(si.RatePerSecond(window.alpha_dot_hi))},
            {"points", std::to_string(b.alphas.size())},
            {"command", T("command", {{"text", Text(RobotBasinCommand(s))}})},
            {"caught", std::to_string(b.caught)},
            {"cells", std::to_string(b.fates.size())},
            {"area", N(si.RatePerSecond(b.caught_area), 6)},
            {"exact", b.exact ? T("exact_area", {{"area", N(si.RatePerSecond(b.exact_area), 6)}})
                              : ""}});
}

}  // namespace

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

void AddRobotQuantities(const Study& study, const std::string& file,
                        const std::vector<RobotQuantity>& rows, const std::string& what,
                        Tables* out) {
  CsvTable t({"quantity", "value", "unit"}, {Provenance(study, what)});
  for (const RobotQuantity& q : rows) t.AddTextRow({q.name, FormatNumber(q.value), q.unit});
  out->push_back({file, t});
}

namespace {

void Compute(StudyResults* r, int threads) { r->robot = ComputeRobot(r->study, threads); }

// The robot's CSVs: robot.csv, its gains, their stability, basin and map, then its parts'.
void WriteTables(const StudyResults& r, Tables* out) {
  const Study& st = r.study;
  const RobotSection& s = *r.robot;
  const SiUnits si(s.robot, s.preset);
  const auto quantities = [&](const std::string& file, const std::vector<RobotQuantity>& rows,
                              const std::string& what) {
    AddRobotQuantities(st, file, rows, what, out);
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
  RobotIdentifyTables(r, out);
  RobotSoftTables(r, out);
}

std::string Latex(const StudyResults& r) {
  const auto T = [](std::string_view block, const TemplateValues& v = {}) {
    return ReportTemplate("robot", block, v);
  };
  const RobotSection& s = *r.robot;
  const SiUnits si(s.robot, s.preset);
  std::string parameter_rows;
  for (const RobotQuantity& q : RobotParameters(s)) {
    parameter_rows += T("parameter_row", {{"quantity", Text(q.name)},
                                          {"value", N(q.value, 8)},
                                          {"unit", UnitText(q.unit)}});
  }
  std::string gain_rows;
  const std::array<std::array<std::string, 3>, 3> names = {
      {{"k_1", "K_p", "N m/rad"}, {"k_2", "K_d", "N m s/rad"}, {"k_3", "K_i", "N m/(rad s)"}}};
  const std::array<double, 3> k = {s.gains.k1, s.gains.k2, s.gains.k3};
  const std::array<double, 3> si_k = {s.si.kp, s.si.kd, s.si.ki};
  for (size_t i = 0; i < 3; ++i) {
    gain_rows += T("gain_row", {{"gain", names[i][0]},
                                {"value", N(k[i], 8)},
                                {"si_gain", names[i][1]},
                                {"si_value", N(si_k[i], 8)},
                                {"unit", Text(names[i][2])}});
  }
  std::string gains_sentence = T("gains_given");
  if (s.tuned) {
    const TuneOptions defaults;
    const Study& st = r.study;
    gains_sentence = T("gains_tuned", {{"damping_floor", G(defaults.damping_floor)},
                                       {"seed", std::to_string(st.tuning_seed)},
                                       {"k1_lo", M(s.tune_k1[0], 6)},
                                       {"k1_hi", M(s.tune_k1[1], 6)},
                                       {"k2_lo", M(st.tuning_k2[0])},
                                       {"k2_hi", M(st.tuning_k2[1])},
                                       {"k3_lo", M(st.tuning_k3[0])},
                                       {"k3_hi", M(st.tuning_k3[1])},
                                       {"status", Text(ToString(s.tuned->status))},
                                       {"evaluations", std::to_string(s.tuned->evaluations)}});
  }
  const Linearization& l = s.linearization;
  const MapSummary& ms = s.map;
  // The colour scale: from the map's least spectral abscissa to the cap (1/s), never empty (a map
  // unstable throughout is the cap everywhere).
  const double meta_max = si.RatePerSecond(kMapCap);
  double meta_min = meta_max;
  for (double a : ms.spectral_abscissa) {
    if (std::isfinite(a)) meta_min = std::min(meta_min, si.RatePerSecond(std::min(a, kMapCap)));
  }
  if (!(meta_min < meta_max)) meta_min = meta_max - 1.0;
  return T("section",
           {{"preset", Text(ToString(s.preset))},
            {"zeta", M(s.zeta)},
            {"rho", M(s.rho)},
            {"time_scale", M(si.time_scale(), 8)},
            {"torque_unit", M(si.torque_unit(), 8)},
            {"parameter_rows", parameter_rows},
            {"rh_command", T("command", {{"text", Text(RobotCommand(s, "rh", false, ""))}})},
            {"kp_threshold", M(si.Kp(s.k1_threshold), 8)},
            {"gains_sentence", gains_sentence},
            {"gain_rows", gain_rows},
            {"source", Text(ToString(s.source))},
            {"verdict", T(s.stable ? "stable" : "unstable")},
            {"abscissa_per_s", N(si.RatePerSecond(l.spectral_abscissa), 6)},
            {"abscissa", N(l.spectral_abscissa, 6)},
            {"damping_ratio", N(l.damping_ratio, 4)},
            {"hurwitz", Text(StabilityLabel(s.conditions.hurwitz))},
            {"ki_max", M(si.Ki(s.conditions.k3_max), 6)},
            {"k3_max", M(s.conditions.k3_max, 6)},
            {"basin", RobotBasinLatex(s, si)},
            {"kd_max", G(si.Kd(ms.xs.back()))},
            {"ki_max_map", G(si.Ki(ms.ys.back()))},
            {"points", std::to_string(ms.xs.size())},
            {"kd", fmt::format("{:.10g}", s.si.kd)},
            {"ki", fmt::format("{:.10g}", s.si.ki)},
            {"kp", M(s.si.kp, 6)},
            {"cap", G(meta_max)},
            {"meta_min", fmt::format("{:.10g}", meta_min)},
            {"meta_max", fmt::format("{:.10g}", meta_max)},
            {"map_command", T("command", {{"text", Text(RobotMapCommand(s))}})},
            {"stable_fraction", N(ms.stable_fraction, 4)},
            {"soft", RobotSoftLatex(r.study, s, si)},
            {"identify", RobotIdentifyLatex(s)}});
}

// The robot's key numbers, SI (their names carry the unit), first in key-numbers.csv.
void AddKeyNumbers(const StudyResults& r, KeyNumberList* out) {
  const RobotSection& s = *r.robot;
  KeyNumberList& k = *out;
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
}

}  // namespace

const Section kRobotSection = {"robot", RobotStudy, Compute, WriteTables, Latex, AddKeyNumbers};

}  // namespace wip::report
