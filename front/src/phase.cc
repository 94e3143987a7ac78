// The JSON of the phase-plane and parameter analyses: wip equilibria, separatrix, basin, sweep,
// map and uneven, their elements and their SI.
#include "wip/front/json.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "wip/field_mention.h"

namespace wip::front {

namespace {
// An area in the (alpha, alpha') plane, rad^2 per tau, in rad^2/s.
double AreaPerSecond(const SiUnits& si, double area) { return si.RatePerSecond(area); }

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
    case Parameter::kSamplePeriod: return {"sample_period_s", si.Seconds(1.0)};
    case Parameter::kDelay: return {"delay_s", si.Seconds(1.0)};
    case Parameter::kZeta:
    case Parameter::kRho:
    case Parameter::kDelayFraction: return {};
  }
  return {};
}
}  // namespace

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

json SiJson(const SiUnits& si, const SeparatrixSummary& s) {
  return {{"alpha_dot_max_rad_per_s", si.RatePerSecond(s.alpha_dot_max)},
          {"area_rad2_per_s", AreaPerSecond(si, s.area)}};
}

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
  } else if (quantity == SweepQuantity::kSpectralRadius) {
    const DigitalVerdict& l = row.loop;  // null where there is no equilibrium near upright
    j["spectral_radius"] = l.classified ? json(l.spectral_radius) : json(nullptr);
    j["radius_excess"] = l.classified ? json(l.radius_excess) : json(nullptr);
    j["stable"] = l.classified ? json(l.stable) : json(nullptr);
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
          {"grid_error_bound", exact(s.grid_error_bound)}, {"exact_message", PlainText(s.exact_message)},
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

// `wip map --json`: the points, the stable fraction and the traced boundary.
json ToJson(const MapSummary& s) {
  json j = {{"points", s.xs.size() * s.ys.size()}, {"stable_fraction", s.stable_fraction},
             {"rhs_evaluations", s.rhs_evaluations}, {"basin_exact_points", s.basin_exact_points},
             {"boundary", s.boundary}, {"digital", s.digital}};
  if (s.digital) j["outside_domain_points"] = s.outside_domain_points;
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

}  // namespace wip::front
