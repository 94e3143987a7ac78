// A subcommand's document (json.h "documents"): ToJson(summary) and the fields the command adds,
// written here once for `wip CMD --json` and the Python module's results.
#include "wip/front/json.h"

#include <variant>

namespace wip::front {

// `wip simulate --json` off soft ground: the summary, the method and the equations integrated.
json SimulateJson(const SimulateSummary& s, const SimulateOptions& o) {
  json j = ToJson(s);
  j["method"] = ToString(o.method);
  j["equations"] = ToString(o.equations);
  return j;
}

// `wip simulate --json` on soft ground: the summary and the method.
json SimulateJson(const SoftSummary& s, const SoftOptions& o) {
  json j = ToJson(s);
  j["method"] = ToString(o.method);
  return j;
}

// `wip simulate --json` on any ground: the document of the summary the plan's integrator made.
json SimulateJson(const SimulationResult& r, const SimulationPlan& p) {
  if (const auto* s = std::get_if<SoftSummary>(&r.summary)) {
    return SimulateJson(*s, std::get<SoftOptions>(p.options));
  }
  return SimulateJson(std::get<SimulateSummary>(r.summary), std::get<SimulateOptions>(p.options));
}

// `wip cycle --json`: the summary, and under "noise" the amplitude asked for.
json CycleJson(const CycleSummary& s, const CycleOptions& o) {
  json j = ToJson(s);
  j["noise"]["amplitude"] = o.noise;
  return j;
}

// `wip equilibria --json` off soft ground: the summary, the threshold k1*, the folds and the range.
json EquilibriaJson(const EquilibriaSummary& s, bool pid, double k1_threshold,
                    const ThresholdFolds& folds, const EquilibriaOptions& o) {
  json j = ToJson(s, pid);
  j["k1_threshold"] = k1_threshold;
  j["folds"] = ToJson(folds);
  j["range"] = {o.lo, o.hi};
  return j;
}

// `wip equilibria --json` on soft ground (SOFT.md sections 2, D2-D4, D13).
json SoftEquilibriaJson(const SoftEquilibriaSummary& s, bool pid, double k1_threshold) {
  json equilibria = json::array();
  for (const auto& [b, e] : s.branches) {
    json q = ToJson(e, pid);
    q["branch"] = b;
    equilibria.push_back(q);
  }
  return {{"equilibria", equilibria}, {"blocked_wheel", ToJson(s.blocked_wheel)},
          {"branch_fixed_point", ToJson(s.branch_fixed_point)}, {"k1_threshold", k1_threshold},
          {"folds", json::array()}, {"certified", s.certified}};
}

// `wip separatrix --json`: the summary and what it ignores.
json SeparatrixJson(const SeparatrixSummary& s) {
  json j = ToJson(s);
  j["note"] = "separatrices of the conservative flow (k2 = 0); k2 is ignored";
  return j;
}

// `wip sweep --json`: the rows and folds, the parameter swept and the quantity.
json SweepJson(const SweepSummary& s, const SweepOptions& o) {
  json j = ToJson(s, o.quantity);
  j["param"] = ToString(o.parameter);
  j["quantity"] = ToString(o.quantity);
  return j;
}

// `wip rh --json`: the linearisation, the Routh-Hurwitz test and the closed-form PID conditions.
json RhJson(const Linearization& l, const RouthResult& r, const PidConditions& c,
            bool closed_form_applies) {
  json j = ToJson(l);
  j.update(ToJson(r));
  j.update(ToJson(c));
  j["conditions"]["closed_form_applies"] = closed_form_applies;
  return j;
}

// `wip map --json`: the summary, the axes and the metric.
json MapJson(const MapSummary& s, const MapOptions& o) {
  json j = ToJson(s);
  j["x"] = ToJson(o.x);
  j["y"] = ToJson(o.y);
  j["metric"] = ToString(o.metric);
  return j;
}

// `wip tune --json`: the summary, the objective's name, the seed and the basin objective's area.
json TuneJson(const TuneSummary& s, const TuneOptions& o) {
  json j = ToJson(s);
  j["objective_name"] = ToString(o.objective);
  j["seed"] = o.seed;
  if (o.objective == TuneObjective::kBasin) j["basin_caught_area"] = s.basin_caught_area;
  return j;
}

// `wip identify --json`: the result, and the fit and loss as given.
json IdentifyJson(const IdentifySummary& r, const std::string& fit, const std::string& loss) {
  json j = ToJson(r);
  j["fit"] = fit;
  j["loss"] = loss;
  return j;
}

}  // namespace wip::front
