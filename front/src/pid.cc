// The JSON of the linear analysis and the tuning: wip rh and wip tune, with their SI.
#include "wip/front/json.h"

namespace wip::front {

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

// `wip rh --json`, the linearization: the equilibrium, the characteristic polynomial, its roots,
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

// `wip tune --json`: the tuned gains, their objective and the paper's, the status.
json ToJson(const TuneSummary& s) {
  return {{"gains", ToJson(s.gains)}, {"objective", s.objective},
          {"paper_objective", s.paper_objective}, {"paper_feasible", s.paper_feasible},
          {"feasible", s.feasible}, {"status", ToString(s.status)}, {"evaluations", s.evaluations},
          {"termination", ToString(s.termination)}};
}

// One evaluation of the tuning (Python's `history`; the CLI writes them as --history's CSV): an
// objective or constraint that is not finite (an infeasible or failed evaluation) is null.
json ToJson(const TuneEvaluation& e) {
  return {{"index", e.index},         {"phase", ToString(e.phase)}, {"gains", ToJson(e.gains)},
          {"objective", e.objective}, {"constraint", e.constraint}, {"feasible", e.feasible},
          {"failed", e.failed},       {"note", e.note}};
}

json TuneSiBlock(const SiUnits& si, const Model& m, const Controller& start, const TuneSummary& s) {
  json j = SiJson(si, m, start);
  j["start"] = SiGainsJson(si, start.gains);
  j.update(SiJson(si, s));
  return j;
}

}  // namespace wip::front
