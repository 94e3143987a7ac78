// The JSON of a run: wip simulate (off and on soft ground) and wip cycle, with their SI.
#include "wip/front/json.h"

#include <variant>

namespace wip::front {

namespace {
// A list of times tau in seconds.
json Seconds(const SiUnits& si, const std::vector<double>& tau) {
  json a = json::array();
  for (double t : tau) a.push_back(si.Seconds(t));
  return a;
}
}  // namespace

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

json SiJson(const SiUnits& si, const SimulationResult& r) {
  return std::visit([&si](const auto& s) { return SiJson(si, s); }, r.summary);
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

json SimulateDocument(const ModelAndController& r, const SimulationResult& result,
                      const SimulationPlan& plan) {
  json j = Envelope(r, SimulateJson(result, plan));
  j["model"]["controller"] = ToJson(plan.digital);
  return j;
}

// A range over the measured cycle: [lo, hi].
json ToJson(const CycleSummary::Range& r) { return {r.lo, r.hi}; }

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
                     {"half_periods", s.noise_half_periods},
                     {"status", ToString(s.noise_status)}}}};
}

}  // namespace wip::front
