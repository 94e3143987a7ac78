#include "to_json.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>


namespace wip::cli {

void PrintJson(const json& j) { std::printf("%s\n", j.dump(2).c_str()); }

// The model echo (CLI.md "model"): what the run was computed for.
json ModelJson(const Model& m, const Controller& c) {
  const Coefficients& k = m.coefficients();
  json j = {
      {"preset", ToString(m.preset())}, {"zeta", m.zeta()}, {"rho", m.rho()},
      {"surface", SurfaceName(m.surface())}, {"eps", m.eps()}, {"nu", m.nu()}, {"sigma", k.sigma},
      {"gamma", k.gamma}, {"c_a", k.c_a}, {"c_b", k.c_b}, {"p", k.p}, {"q", k.q},
      {"gains", ToJson(c.gains)}, {"convention", SignConvention(m.preset())},
  };
  if (const Curve* curve = m.curve()) j["curve"] = curve->description;
  j["torque_limit"] = c.torque_limit ? json(*c.torque_limit) : json(nullptr);
  j["wheel_speed_limit"] = c.wheel_speed_limit ? json(*c.wheel_speed_limit) : json(nullptr);
  return j;
}

// {"wip_version", "model"}: the head of every model-based document.
json Envelope(const Model& m, const Controller& c) {
  return {{"wip_version", WIP_VERSION}, {"model", ModelJson(m, c)}};
}

// The head of a document and the summary's fields beside it.
json Envelope(const Model& m, const Controller& c, const json& fields) {
  json j = Envelope(m, c);
  j.update(fields);
  return j;
}

// The head of a document, the summary's fields and, with a robot file, their units.
json Envelope(const ModelAndController& r, const json& fields) {
  json j = Envelope(r.model, r.controller, fields);
  if (r.si) j["si"] = SiJson(*r.si, r.model, r.controller);
  return j;
}

json SiGainsJson(const SiUnits& si, const Gains& g) {
  return {{"kp_N_m_per_rad", si.Kp(g.k1)}, {"kd_N_m_s_per_rad", si.Kd(g.k2)},
          {"ki_N_m_per_rad_s", si.Ki(g.k3)}, {"h0_N_m", si.Torque(g.h0)}};
}

json SecondsJson(const SiUnits& si, const json& tau) {
  if (tau.is_number()) return si.Seconds(tau.get<double>());
  if (!tau.is_array()) return tau;
  json a = json::array();
  for (const json& t : tau) a.push_back(SecondsJson(si, t));
  return a;
}

json SiJson(const SiUnits& si, const Model& m, const Controller& c) {
  const PhysicalRobot& robot = si.robot();
  json j = {{"physical", si.physical()},
            {"preset", ToString(si.preset())},
            {"torque_scale", TorqueScaleOf(si.preset()) == TorqueScale::kWheelRadius ? "2 M r g"
                                                                                     : "2 M l g"},
            {"time_scale_s", si.time_scale()},
            {"torque_unit_N_m", si.torque_unit()},
            {"robot", {{"pendulum_mass_kg", robot.pendulum_mass}, {"wheel_mass_kg", robot.wheel_mass},
                       {"wheel_radius_m", robot.wheel_radius},
                       {"pendulum_length_m", robot.pendulum_length},
                       {"gravity_m_per_s2", robot.gravity}}}};
  j.update(SiGainsJson(si, c.gains));
  j["torque_limit_N_m"] = c.torque_limit ? json(si.Torque(*c.torque_limit)) : json(nullptr);
  j["wheel_speed_limit_rad_per_s"] =
      c.wheel_speed_limit ? json(si.RatePerSecond(*c.wheel_speed_limit)) : json(nullptr);
  j["wheel_speed_limit_m_per_s"] =
      c.wheel_speed_limit ? json(si.GroundSpeed(*c.wheel_speed_limit)) : json(nullptr);
  if (std::holds_alternative<Soft>(m.surface())) j["nu_N_m"] = si.RollingResistance(m.nu());
  return j;
}

// ---- SI (si.h) -------------------------------------------------------------------------------
namespace {
// A list of times tau in seconds.
json Seconds(const SiUnits& si, const std::vector<double>& tau) {
  json a = json::array();
  for (double t : tau) a.push_back(si.Seconds(t));
  return a;
}
// An area in the (alpha, alpha') plane, rad^2 per tau, in rad^2/s.
double AreaPerSecond(const SiUnits& si, double area) { return si.RatePerSecond(area); }
}  // namespace

json SiJson(const SiUnits& si, const State& s) {
  return {{"alpha_rad", s.alpha}, {"alpha_dot_rad_per_s", si.RatePerSecond(s.alpha_dot)},
          {"beta_rad", s.beta}, {"beta_dot_rad_per_s", si.RatePerSecond(s.beta_dot)},
          {"ground_speed_m_per_s", si.GroundSpeed(s.beta_dot)},
          {"distance_m", si.robot().wheel_radius * s.beta}, {"A_rad_s", si.Seconds(s.A)}};
}

json SiJson(const SiUnits& si, const SimulateSummary& s) {
  json events = json::array();
  for (const Event& e : s.events) events.push_back({{"t_s", si.Seconds(e.tau)}, {"kind", ToString(e.kind)}});
  json final = SiJson(si, s.final);
  final["t_s"] = si.Seconds(s.tau_final);
  return {{"final", final}, {"events", events}};
}

json SiJson(const SiUnits& si, const SoftSummary& s) {
  json events = json::array();
  for (const Event& e : s.events) events.push_back({{"t_s", si.Seconds(e.tau)}, {"kind", ToString(e.kind)}});
  json switches = json::array();
  for (const auto& [tau, dir] : s.switches) switches.push_back(si.Seconds(tau));
  json final = SiJson(si, s.final);
  final["t_s"] = si.Seconds(s.tau_final);
  return {{"final", final}, {"events", events}, {"switch_times_s", switches}};
}

json SiJson(const SiUnits& si, const CycleSummary& s) {
  auto rate = [&](const CycleSummary::Range& r) {
    return json::array({si.RatePerSecond(r.lo), si.RatePerSecond(r.hi)});
  };
  return {{"period_s", si.Seconds(s.period)}, {"half_period_s", si.Seconds(s.half_period)},
          {"dwell_s", si.Seconds(s.stick_dwell)},
          {"first_stick_entry_s", si.Seconds(s.first_stick_entry)},
          {"first_switch_s", si.Seconds(s.first_switch)},
          {"switch_times_s", Seconds(si, s.switch_times)},
          {"stick_entries_s", Seconds(si, s.stick_entries)},
          {"amplitude", {{"alpha_rad", ToJson(s.alpha)}, {"alpha_dot_rad_per_s", rate(s.alpha_dot)},
                         {"beta_dot_rad_per_s", rate(s.beta_dot)},
                         {"ground_speed_m_per_s",
                          json::array({si.GroundSpeed(s.beta_dot.lo), si.GroundSpeed(s.beta_dot.hi)})},
                         {"A_rad_s", json::array({si.Seconds(s.A.lo), si.Seconds(s.A.hi)})}}},
          {"noise", {{"switch_time_mean_s", si.Seconds(s.switch_time_mean)},
                     {"switch_time_std_s", si.Seconds(s.switch_time_std)},
                     {"period_mean_s", si.Seconds(s.period_mean)},
                     {"period_std_s", si.Seconds(s.period_std)}}}};
}

json SiJson(const SiUnits& si, const BasinSummary& s, const BasinOptions& o) {
  auto exact = [&](double v) { return s.exact ? json(AreaPerSecond(si, v)) : json(nullptr); };
  return {{"alpha_window_rad", json::array({o.alpha_lo, o.alpha_hi})},
          {"alpha_dot_window_rad_per_s",
           json::array({si.RatePerSecond(o.alpha_dot_lo), si.RatePerSecond(o.alpha_dot_hi)})},
          {"horizon_s", si.Seconds(o.fate.tau_end)},
          {"caught_area_rad2_per_s", AreaPerSecond(si, s.caught_area)},
          {"separatrix_area_rad2_per_s", AreaPerSecond(si, s.separatrix_area)},
          {"exact_area_rad2_per_s", exact(s.exact_area)}};
}

json SiJson(const SiUnits& si, const TuneSummary& s) { return SiGainsJson(si, s.gains); }

json SiJson(const SiUnits& si, const Linearization& l, const PidConditions& c) {
  json roots = json::array();  // exp(s tau) = exp((s / T) t): a root per second
  for (const auto& z : l.roots) {
    roots.push_back({{"re_per_s", si.RatePerSecond(z.real())}, {"im_per_s", si.RatePerSecond(z.imag())}});
  }
  return {{"kp_threshold_N_m_per_rad", si.Kp(c.k1_min)}, {"ki_max_N_m_per_rad_s", si.Ki(c.k3_max)},
          {"roots_per_s", roots},
          {"spectral_abscissa_per_s", si.RatePerSecond(l.spectral_abscissa)},
          {"holding_torque_N_m", si.Torque(l.holding_torque)},
          {"holding_mu0_N_m", si.Torque(l.holding_h0)}};
}

json SiJson(const SiUnits& si, const SeparatrixSummary& s) {
  return {{"alpha_dot_max_rad_per_s", si.RatePerSecond(s.alpha_dot_max)},
          {"area_rad2_per_s", AreaPerSecond(si, s.area)}};
}

json SiJson(const SiUnits& si, const Branch& b) {
  json points = json::array();  // index for index with "branch"
  for (const ContinuationPoint& p : b.points) {
    points.push_back({{"period_s", p.period ? json(si.Seconds(*p.period)) : json(nullptr)},
                      {"dwell_s", p.dwell ? json(si.Seconds(*p.dwell)) : json(nullptr)}});
  }
  return {{"branch", points}};
}

namespace {
// A parameter's SI name and its unit per dimensionless unit (si.h; each conversion is linear):
// the gains as Kp, Kd, Ki, h0 and nu in N m, eps in rad; none for zeta and rho.
struct SiParameter {
  const char* name = nullptr;
  double scale = 0.0;
  json operator()(double v) const { return name ? json(scale * v) : json(nullptr); }
};
SiParameter SiParameterOf(const SiUnits& si, Parameter p) {
  switch (p) {
    case Parameter::kK1: return {"kp_N_m_per_rad", si.Kp(1.0)};
    case Parameter::kK2: return {"kd_N_m_s_per_rad", si.Kd(1.0)};
    case Parameter::kK3: return {"ki_N_m_per_rad_s", si.Ki(1.0)};
    case Parameter::kH0: return {"h0_N_m", si.Torque(1.0)};
    case Parameter::kEps: return {"eps_rad", 1.0};
    case Parameter::kNu: return {"nu_N_m", si.RollingResistance(1.0)};
    case Parameter::kZeta:
    case Parameter::kRho: return {};
  }
  return {};
}
}  // namespace

json SiJson(const SiUnits& si, const SweepSummary& s, Parameter p, SweepQuantity quantity) {
  const SiParameter value = SiParameterOf(si, p);
  json values = json::array(), folds = json::array(), thresholds = json::array();
  for (const SweepRow& row : s.rows) {
    values.push_back(value(row.value));
    thresholds.push_back(si.Kp(row.k1_threshold));
  }
  for (const Fold& f : s.folds) folds.push_back(value(f.parameter));
  json j = {{"sweep", {{"param", value.name ? json(value.name) : json(nullptr)}, {"values", values},
                       {"folds", folds}}}};
  if (quantity == SweepQuantity::kThreshold) j["sweep"]["kp_threshold_N_m_per_rad"] = thresholds;
  return j;
}

json SiJson(const SiUnits& si, const MapSummary& s, const MapOptions& o) {
  const SiParameter x = SiParameterOf(si, o.x.parameter), y = SiParameterOf(si, o.y.parameter);
  const auto axis = [](const SiParameter& p, const MapAxis& a) -> json {
    return {{"param", p.name ? json(p.name) : json(nullptr)}, {"lo", p(a.lo)}, {"hi", p(a.hi)}};
  };
  json boundary = json::array();
  for (const auto& point : s.boundary) boundary.push_back({x(point[0]), y(point[1])});
  double abscissa_max = -HUGE_VAL;
  for (double v : s.spectral_abscissa) abscissa_max = std::max(abscissa_max, v);
  return {{"map", {{"x", axis(x, o.x)}, {"y", axis(y, o.y)}, {"boundary", boundary},
                   {"spectral_abscissa_max_per_s",
                    s.spectral_abscissa.empty() ? json(nullptr) : json(si.RatePerSecond(abscissa_max))}}}};
}

json SiJson(const SiUnits& si, const UnevenSummary& s) {
  return {{"holding_torque_N_m", si.Torque(s.holding_torque)}};
}

// ---- elements ------------------------------------------------------------------------------

// An eigenvalue or root: {"re", "im"}.
json ToJson(const std::complex<double>& z) { return {{"re", z.real()}, {"im", z.imag()}}; }

// A proved enclosure (certify.h): [lo, hi].
json ToJson(const Enclosure& e) { return json::array({e.lo, e.hi}); }

// The gains of h = k1 alpha + k2 alpha' + k3 A + h0.
json ToJson(const Gains& g) { return {{"k1", g.k1}, {"k2", g.k2}, {"k3", g.k3}, {"h0", g.h0}}; }

// A state (alpha, alpha', beta, beta', A) by its names.
json ToJson(const State& s) {
  return {{"alpha", s.alpha}, {"alpha_dot", s.alpha_dot}, {"beta", s.beta},
          {"beta_dot", s.beta_dot}, {"A", s.A}};
}

// An event of a run: when, what, the mode after it and the state there.
json ToJson(const Event& e) {
  return {{"tau", e.tau}, {"kind", ToString(e.kind)}, {"mode_after", e.mode_after},
          {"state", ToJson(e.state)}};
}

// A sweep row's equilibrium: where, its type, energy, wheel acceleration and tangency.
json BriefJson(const Equilibrium& e) {
  return {{"alpha", e.alpha}, {"type", ToString(e.type)}, {"energy", e.energy},
          {"beta_ddot", e.beta_ddot}, {"tangent", e.tangent}};
}

// An equilibrium of `wip equilibria`: the brief form, its eigenvalues, slope and proof.
json ToJson(const Equilibrium& e, bool pid) {
  json j = BriefJson(e);
  j["eigenvalues"] = ToJson(e.eigenvalues);
  j["stationary_slope"] = e.stationary_slope;
  j["enclosure"] = ToJson(e.enclosure);
  j["certified"] = e.certified;
  if (pid) j["A"] = e.A;
  return j;
}

// An equilibrium of a soft slip branch, and whether it is virtual (SOFT.md D2).
json ToJson(const BranchEquilibrium& e, bool pid) {
  json j = ToJson(e.equilibrium, pid);
  j["virtual"] = e.is_virtual;
  return j;
}

// A blocked-wheel equilibrium: where, its proof, the friction it needs and whether it sticks.
json ToJson(const BlockedEquilibrium& e) {
  return {{"alpha", e.alpha}, {"enclosure", ToJson(e.enclosure)}, {"certified", e.certified},
          {"required_friction", e.required_friction}, {"sticks", e.sticks},
          {"eigenvalues", ToJson(e.eigenvalues)}};
}

// Whether the slip branch's fixed point is an equilibrium of the inclusion (SOFT.md D13).
json ToJson(const InclusionCheck& c) {
  return {{"A_plus", c.A_branch}, {"slip_beta_ddot", c.slip_beta_ddot},
          {"stick_alpha_ddot", c.stick_alpha_ddot}, {"f_over_nu", c.f_over_nu},
          {"equilibrium_of_inclusion", c.equilibrium_of_inclusion},
          {"stick_roots", ToJson(c.stick_roots)}};
}

// A saddle-node: the parameter's value and the equilibrium there.
json ToJson(const Fold& f) { return {{"value", f.parameter}, {"alpha", f.alpha}}; }

// The folds in k1 and in eps, each naming its parameter.
json ToJson(const ThresholdFolds& folds) {
  json a = json::array();
  for (const auto& [name, list] : {std::pair{"k1", &folds.k1}, std::pair{"eps", &folds.eps}}) {
    for (const Fold& f : *list) {
      json j = ToJson(f);
      j["parameter"] = name;
      a.push_back(j);
    }
  }
  return a;
}

// One saddle's loop of the separatrix: its level, where it turns, its area, what it bounds.
json ToJson(const SeparatrixLoop& l) {
  return {{"saddle", l.saddle},
          {"level", l.level}, {"closes", l.closes}, {"turning_point", l.turning_point},
          {"area", l.area}, {"alpha_dot_max", l.alpha_dot_max},
          {"closes_in_range", l.closes_in_range},
          {"bounds_region", l.bounds_region}};
}

// A rest point on the curve: where, its proof (null when found by a scan), its stability and
// the confirming simulation.
json ToJson(const RestPoint& p) {
  return {{"beta", p.beta},
          {"enclosure", p.certified ? ToJson(p.enclosure) : json(nullptr)},
          {"certified", p.certified}, {"z", p.z}, {"eigenvalues", ToJson(p.eigenvalues)},
          {"stable", p.stable}, {"simulated_deviation", p.simulated_deviation},
          {"simulation_confirms", p.simulation_confirms}};
}

// A sweep row: the value and the quantity's fields (null where there is no separatrix, fold or
// eps limit, not zeros).
json ToJson(const SweepRow& row, SweepQuantity quantity) {
  json j = {{"value", row.value}};
  if (quantity == SweepQuantity::kEquilibria) {
    j["equilibria"] = json::array();
    for (const Equilibrium& e : row.equilibria) j["equilibria"].push_back(BriefJson(e));
  } else if (quantity == SweepQuantity::kArea) {
    const bool found = row.kind != SeparatrixKind::kNone;
    auto value = [&](double v) { return found ? json(v) : json(nullptr); };
    j["kind"] = ToString(row.kind);
    j["area"] = value(row.area);
    j["level"] = value(row.level);
    j["alpha_dot_max"] = value(row.alpha_dot_max);
    j["n_equilibria"] = row.equilibria.size();
  } else {
    j["k1_threshold"] = row.k1_threshold;
    j["k1_fold"] = row.has_k1_fold ? json(row.k1_fold) : json(nullptr);
    j["eps_max"] = row.has_eps_max ? json(row.eps_max) : json(nullptr);
  }
  return j;
}

// A map axis: the parameter, its interval and its number of points.
json ToJson(const MapAxis& axis) {
  return {{"param", ToString(axis.parameter)}, {"lo", axis.lo}, {"hi", axis.hi}, {"n", axis.points}};
}

// A range over the measured cycle: [lo, hi].
json ToJson(const CycleSummary::Range& r) { return {r.lo, r.hi}; }

// A verdict on one of the paper's printed equations (ERRATA.md).
json ToJson(const PaperVerdict& v) {
  return {{"label", v.label},
          {"part", v.part}, {"section", v.section}, {"errata", v.errata},
          {"reference", ToString(v.reference)}, {"verdict", std::string(ToString(v.verdict))},
          {"difference", v.difference}, {"difference_latex", v.difference_latex},
          {"numeric_difference", v.numeric_difference}, {"fix", v.fix}, {"fix_latex", v.fix_latex},
          {"agrees_with_paper_model", v.agrees_with_paper_model},
          {"agrees_with_physics", v.agrees_with_physics}, {"printed", v.printed},
          {"printed_latex", v.printed_latex},
          {"derived_latex", v.derived_latex}};
}

namespace {

// A derived equation: its name, expression and LaTeX.
json EquationJson(const DerivedEquation& e) {
  return {{"name", e.name}, {"expression", e.expression}, {"latex", e.latex}};
}

// A check of the library against the derivation: proved ("passed") or its difference.
json CheckJson(const SymbolicCheck& c) {
  return {{"name", c.name}, {"passed", c.passed}, {"difference", c.difference},
          {"numeric_difference", c.numeric_difference}, {"states", c.states}};
}

// A property of the preset's model: it "holds" or not (no defect either way).
json PropertyJson(const SymbolicCheck& c) {
  return {{"name", c.name}, {"holds", c.passed}, {"difference", c.difference}};
}

}  // namespace

// One derivation: model and surface, its equations, the checks and the model's properties.
json ToJson(const Derivation& d) {
  json equations = json::array(), checks = json::array(), properties = json::array();
  for (const DerivedEquation& e : d.equations) equations.push_back(EquationJson(e));
  for (const SymbolicCheck& c : d.checks) checks.push_back(CheckJson(c));
  for (const SymbolicCheck& c : d.properties) properties.push_back(PropertyJson(c));
  return {{"model", std::string(ToString(d.preset))},
          {"properties", properties}, {"surface", std::string(ToString(d.surface))},
          {"equations", equations}, {"checks", checks},
          {"all_passed", d.all_passed()}};
}

// ---- summaries -----------------------------------------------------------------------------
namespace {

// The last state of a run, when it was reached and the mode it is in.
json FinalJson(const State& s, double tau, int mode) {
  json j = ToJson(s);
  j["tau"] = tau;
  j["mode"] = mode;
  return j;
}

}  // namespace

// `wip simulate --json` off soft ground: the final state (mode +1), the events, the work counters.
json ToJson(const SimulateSummary& s) {
  return {{"final", FinalJson(s.final, s.tau_final, 1)}, {"events", ToJson(s.events)},
          {"steps", s.steps}, {"rejected", s.rejected}, {"rhs_evaluations", s.rhs_evaluations},
          {"termination", ToString(s.termination)}};
}

// `wip simulate --json` on soft ground: as off it, with the mode, the switches and the
// chattering guard's fallbacks.
json ToJson(const SoftSummary& s) {
  json switches = json::array();
  for (const auto& [tau, dir] : s.switches) switches.push_back({{"tau", tau}, {"direction", dir}});
  return {{"final", FinalJson(s.final, s.tau_final, s.final_mode)}, {"events", ToJson(s.events)},
          {"switches", switches}, {"steps", s.steps}, {"rejected", s.rejected},
          {"rhs_evaluations", s.rhs_evaluations}, {"zeno_fallbacks", s.zeno_fallbacks},
          {"termination", ToString(s.termination)}};
}

// `wip equilibria --json` off soft ground: the equilibria, their proof and the search's cells.
json ToJson(const EquilibriaSummary& s, bool pid) {
  json equilibria = json::array();
  for (const Equilibrium& e : s.equilibria) equilibria.push_back(ToJson(e, pid));
  return {{"equilibria", equilibria}, {"certified", s.certified}, {"undecided", ToJson(s.undecided)},
          {"cells", s.cells}, {"root_free_cells", s.root_free_cells}};
}

// `wip separatrix --json`: the bounding curve, its level and area (two ways), and every loop.
json ToJson(const SeparatrixSummary& s) {
  return {{"kind", ToString(s.kind)}, {"saddles", s.saddles}, {"center", s.center},
          {"level", s.level}, {"area", s.area}, {"area_trajectory", s.area_trajectory},
          {"alpha_dot_max", s.alpha_dot_max}, {"alpha_range", s.alpha_range},
          {"agreement", s.agreement}, {"level_drift", s.level_drift}, {"loops", ToJson(s.loops)},
          {"message", s.message}};
}

// `wip basin --json`: the fates counted, the caught fraction and area, the separatrix area, and the
// exact basin's area, its error estimate, boundary length and the grid's bound L h (null where it
// does not apply; exact_message says why).
json ToJson(const BasinSummary& s) {
  auto exact = [&](double v) { return s.exact ? json(v) : json(nullptr); };
  return {{"trajectories", s.fates.size()}, {"caught", s.caught}, {"fell", s.fell},
          {"undecided", s.undecided}, {"caught_fraction", s.caught_fraction},
          {"caught_area", s.caught_area}, {"separatrix_area", s.separatrix_area},
          {"exact", s.exact}, {"exact_area", exact(s.exact_area)},
          {"exact_area_error", exact(s.exact_area_error)}, {"boundary_length", exact(s.boundary_length)},
          {"grid_error_bound", exact(s.grid_error_bound)}, {"exact_message", s.exact_message},
          {"target_alpha", s.target_alpha}, {"rhs_evaluations", s.rhs_evaluations},
          {"engine", ToString(s.engine)},
          {"simd_target", s.engine == Engine::kSimd ? json(s.simd_target) : json(nullptr)},
          {"lanes", s.lanes}};
}

// `wip sweep --json`: a row per value and the folds along the sweep.
json ToJson(const SweepSummary& s, SweepQuantity quantity) {
  json rows = json::array();
  for (const SweepRow& row : s.rows) rows.push_back(ToJson(row, quantity));
  return {{"rows", rows}, {"folds", ToJson(s.folds)}};
}

// `wip uneven --json`: the tilts, the rest points and the rolling condition.
json ToJson(const UnevenSummary& s) {
  return {{"tilts", s.tilts},
          {"tilt_enclosures", ToJson(s.tilt_enclosures)}, {"certified", s.certified},
          {"undecided", ToJson(s.undecided)}, {"alpha_s", s.alpha_s},
          {"holding_torque", s.holding_torque}, {"rest_points", ToJson(s.rest_points)},
          {"rolling_condition", {{"max_abs", s.moving_condition_max},
                                 {"holds", s.moving_condition_holds}}},
          {"message", s.message}};
}

// `wip rh --json`, the linearisation: the equilibrium, the characteristic polynomial, its roots,
// and how the wheel is held on a slope.
json ToJson(const Linearization& l) {
  return {{"equilibrium", {{"alpha", l.alpha}, {"A", l.A}, {"beta_ddot", l.beta_ddot}}},
          {"coefficients", l.coefficients}, {"roots", ToJson(l.roots)},
          {"spectral_abscissa", l.spectral_abscissa},
          {"wheel_holding", {{"torque", l.holding_torque}, {"alpha", l.holding_alpha},
                             {"h0", l.holding_h0}}}};
}

// `wip rh --json`, the Routh-Hurwitz test: verdict, array, sign changes, exceptional cases.
json ToJson(const RouthResult& r) {
  return {{"hurwitz", r.hurwitz},
          {"routh_array", r.array}, {"sign_changes", r.sign_changes},
          {"exceptional", {{"zero_first_element", r.zero_first_element},
                           {"zero_row", r.zero_row}, {"note", r.note}}}};
}

// `wip rh --json`, the closed-form PID conditions (ERRATA.md 2.5) and the paper's.
json ToJson(const PidConditions& c) {
  return {{"s", c.s},
          {"conditions", {{"k2_positive", c.k2_positive}, {"k1_above_min", c.k1_above_min},
                          {"k3_positive", c.k3_positive}, {"k3_below_max", c.k3_below_max},
                          {"closed_form_hurwitz", c.hurwitz}}},
          {"k1_min", c.k1_min},
          {"k3_max", c.k3_max},
          {"paper_condition", {{"holds", c.paper_condition}, {"k3_max", c.paper_k3_max},
                               {"agrees_with_exact", c.paper_agrees},
                               {"statement", "s k1 > zeta/2 + 1 and 0 < k3 < k2 s"}}}};
}

// `wip map --json`: the points, the stable fraction and the traced boundary.
json ToJson(const MapSummary& s) {
  return {{"points", s.spectral_abscissa.size()}, {"stable_fraction", s.stable_fraction},
          {"rhs_evaluations", s.rhs_evaluations}, {"basin_exact_points", s.basin_exact_points},
          {"boundary", s.boundary}};
}

// `wip tune --json`: the tuned gains, their objective and the paper's, the status.
json ToJson(const TuneSummary& s) {
  return {{"gains", ToJson(s.gains)}, {"objective", s.objective},
          {"paper_objective", s.paper_objective}, {"paper_feasible", s.paper_feasible},
          {"feasible", s.feasible}, {"status", ToString(s.status)}, {"evaluations", s.evaluations},
          {"termination", ToString(s.termination)}};
}

// `wip cycle --json`: period, switches, amplitudes, contraction and the noise statistics.
json ToJson(const CycleSummary& s) {
  return {{"periodic", s.periodic},
          {"period", s.period}, {"half_period", s.half_period}, {"stick_dwell", s.stick_dwell},
          {"first_stick_entry", s.first_stick_entry}, {"first_switch", s.first_switch},
          {"switch_times", s.switch_times}, {"stick_entries", s.stick_entries},
          {"amplitude", {{"alpha", ToJson(s.alpha)}, {"alpha_dot", ToJson(s.alpha_dot)},
                         {"A", ToJson(s.A)}, {"beta_dot", ToJson(s.beta_dot)},
                         {"beta", ToJson(s.beta)}}},
          {"contraction", s.contraction},
          {"noise", {{"runs", s.noise_runs}, {"switch_time_mean", s.switch_time_mean},
                     {"switch_time_std", s.switch_time_std}, {"period_mean", s.period_mean},
                     {"period_std", s.period_std}, {"wrong_way_fraction", s.wrong_way_fraction},
                     {"switching_runs", s.noise_switching_runs},
                     {"half_periods", s.noise_half_periods}, {"status", s.noise_status}}}};
}

// `wip report --json`: the files written, what became of the PDF, the key numbers.
json ToJson(const ReportSummary& s) {
  json j = {{"files", s.files}, {"pdf", s.pdf == PdfStatus::kBuilt}, {"pdf_message", s.pdf_message}};
  if (s.pdf == PdfStatus::kBuilt) {
    j["overfull_boxes"] = s.overfull_boxes;
    j["undefined_references"] = s.undefined_references;
  }
  json keys = json::object();
  for (const auto& [k, v] : s.key_numbers) keys[k] = v;
  j["key_numbers"] = keys;
  return j;
}

// ---- continuation (wip continue) -----------------------------------------------------------
namespace {

json PointJson(const Branch& b, const ContinuationPoint& p) {
  json j;
  j[std::string(ToString(b.parameter))] = p.parameter;
  if (b.parameter2) j[std::string(ToString(*b.parameter2))] = *p.parameter2;
  j["alpha"] = p.alpha;
  j["A"] = p.A;
  j["type"] = PointType(b, p);
  j["eigenvalues"] = ToJson(p.eigenvalues);
  if (p.lyapunov_coefficient) j["lyapunov_coefficient"] = *p.lyapunov_coefficient;
  if (p.period) j["period"] = *p.period;
  if (p.dwell) j["dwell"] = *p.dwell;
  if (p.amplitude) j["amplitude"] = {{"alpha", p.amplitude->alpha}, {"beta_dot", p.amplitude->beta_dot}};
  if (b.curve == CurveKind::kCycles || b.curve == CurveKind::kStickSlip) {
    j["multipliers"] = ToJson(p.multipliers);
    j["stable"] = p.stable;
  }
  return j;
}

json SpecialJson(const Branch& b, const SpecialPoint& s) {
  json j = PointJson(b, s.point);
  j.erase("lyapunov_coefficient");
  j["kind"] = ToString(s.kind);
  if (s.lyapunov_coefficient) j["lyapunov_coefficient"] = *s.lyapunov_coefficient;
  if (s.frequency) j["frequency"] = *s.frequency;
  j["note"] = s.note;
  return j;
}

}  // namespace

json ToJson(const Branch& b) {
  json j = {{"curve", ToString(b.curve)}, {"branch", json::array()}, {"special_points", json::array()},
            {"lyapunov_normalisation", kLyapunovNormalisation},
            {"rejected_neutral_saddles", b.rejected_neutral_saddles}, {"message", b.message}};
  for (const ContinuationPoint& p : b.points) j["branch"].push_back(PointJson(b, p));
  for (const SpecialPoint& s : b.special_points) j["special_points"].push_back(SpecialJson(b, s));
  return j;
}

json ToJson(const IdentifyResult& r) {
  json estimates = json::object();
  for (const Estimate& e : r.estimates) {
    estimates[e.name] = {{"value", e.value}, {"std", e.std ? json(*e.std) : json(nullptr)}};
  }
  json rms = json::object();
  const auto or_null = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  for (const SignalRms& s : r.residual_rms) rms[s.signal] = or_null(s.rms);
  const bool tested = r.whiteness.p_value.has_value();  // no test of residuals that are not finite
  return {{"estimates", estimates},
          {"correlation", r.correlation},
          {"residual_rms", rms},
          {"whiteness", {{"passed", tested ? json(r.whiteness.passed) : json(nullptr)},
                         {"statistic", or_null(r.whiteness.statistic)},
                         {"p_value", or_null(r.whiteness.p_value)}, {"lags", r.whiteness.lags},
                         {"worst", r.whiteness.worst}}},
          {"iterations", r.iterations},
          {"termination", ToString(r.termination)},
          {"converged", r.converged},
          {"segments", r.segments},
          {"seconds", r.seconds},
          {"warnings", r.warnings}};
}

// Each estimate with a unit, in SI: {value, std} under the unit's name (si.h); zeta and rho also
// as the pendulum mass m = zeta M and the wheel radius r = rho l they imply for the file's wheel
// mass M and length l, the values a robot file would need to hold the identified model (M stays:
// it sets the torque unit U = 2 M r g, so that motor_gain is the motor's factor on that unit; rho
// is fitted with a robot file only under physical-l, whose unit 2 M l g does not hold r).
json SiJson(const SiUnits& si, const IdentifyResult& r) {
  json j = json::object();
  const auto put = [&j](const std::string& name, double value, const std::optional<double>& std) {
    j[name] = {{"value", value}, {"std", std ? json(*std) : json(nullptr)}};
  };
  const auto scaled = [](const std::optional<double>& std, double scale) {
    return std ? std::optional<double>(std::fabs(scale) * *std) : std::nullopt;
  };
  const double T = si.time_scale();
  const double M = si.robot().wheel_mass, l = si.robot().pendulum_length;
  // nu is in units of M g r: of the fitted r = rho l where rho is fitted (physical-l only, whose
  // torque unit 2 M l g does not hold r), else of the file's.
  double nu_unit = si.RollingResistance(1.0);
  for (const Estimate& e : r.estimates) {
    if (e.name == "rho") nu_unit = M * si.robot().gravity * e.value * l;
  }
  for (const Estimate& e : r.estimates) {
    const std::string& n = e.name;
    if (n == "zeta") put("pendulum_mass_kg", e.value * M, scaled(e.std, M));
    if (n == "rho") put("wheel_radius_m", e.value * l, scaled(e.std, l));
    if (n == "nu") put("nu_N_m", nu_unit * e.value, scaled(e.std, nu_unit));
    if (n == "k1") put("kp_N_m_per_rad", si.Kp(e.value), scaled(e.std, si.Kp(1.0)));
    if (n == "k2") put("kd_N_m_s_per_rad", si.Kd(e.value), scaled(e.std, si.Kd(1.0)));
    if (n == "k3") put("ki_N_m_per_rad_s", si.Ki(e.value), scaled(e.std, si.Ki(1.0)));
    if (n == "h0") put("h0_N_m", si.Torque(e.value), scaled(e.std, si.Torque(1.0)));
    if (n.rfind("alpha_dot0", 0) == 0) put("alpha_dot0_rad_per_s" + n.substr(10), e.value / T, scaled(e.std, 1.0 / T));
    if (n.rfind("beta_dot0", 0) == 0) put("beta_dot0_rad_per_s" + n.substr(9), e.value / T, scaled(e.std, 1.0 / T));
    if (n.rfind("A0", 0) == 0) put("integral0_rad_s" + n.substr(2), e.value * T, scaled(e.std, T));
  }
  return j;
}

json TuneSiBlock(const SiUnits& si, const Model& m, const Controller& start, const TuneSummary& s) {
  json j = SiJson(si, m, start);
  j["start"] = SiGainsJson(si, start.gains);
  j.update(SiJson(si, s));
  return j;
}

json IdentifySiBlock(const SiUnits& si, const Model& fitted, const Controller& c,
                     const IdentifyResult& r) {
  json j = SiJson(si, fitted, c);
  j["estimates"] = SiJson(si, r);
  return j;
}

json EquilibriaSiBlock(const SiUnits& si, const Model& m, const Controller& c, double k1_threshold,
                       const ThresholdFolds* folds) {
  json j = SiJson(si, m, c);
  j["kp_threshold_N_m_per_rad"] = si.Kp(k1_threshold);
  if (folds != nullptr) {
    j["kp_folds_N_m_per_rad"] = json::array();
    for (const Fold& f : folds->k1) j["kp_folds_N_m_per_rad"].push_back(si.Kp(f.parameter));
  }
  return j;
}

}  // namespace wip::cli
