// The JSON of the digital loop: wip digital (CLI.md's third round), its controller echo and SI.
#include "wip/front/json.h"

namespace wip::front {
namespace {
json Optional(const std::optional<double>& x) { return x ? json(*x) : json(nullptr); }
}  // namespace

// The controller's echo (the model echo's "controller"): null for a delay or fraction not given.
json ToJson(const DigitalController& c) {
  return {{"sample_period", c.sample_period}, {"delay", Optional(c.delay)},
          {"delay_fraction", Optional(c.delay_fraction)}, {"effective_delay", c.Delay()},
          {"derivative", ToString(c.derivative)}, {"derivative_filter", c.derivative_filter},
          {"anti_windup", ToString(c.anti_windup)}};
}

json ToJson(const JuryResult& r) {
  return {{"outside_unit_circle", r.outside_unit_circle}, {"singular", r.singular},
          {"singularity", ToString(r.singularity)}, {"schur_stable", r.schur_stable},
          {"table", r.table}, {"note", r.note}};
}

// A bound: "value" (null: no loss over the scan), "crossing" (null where none), "argument" and
// "frequency" for a complex pair.
json ToJson(const StabilityBound& b) {
  json j = {{"value", Optional(b.value)},
            {"crossing", b.crossing == StabilityLoss::kNone ? json(nullptr) : json(ToString(b.crossing))},
            {"scanned_to", b.scanned_to}, {"note", b.note}};
  if (b.crossing == StabilityLoss::kComplex) {
    j["argument"] = b.argument;
    j["frequency"] = b.frequency;
  }
  return j;
}

json ToJson(const DelayMargin& m) {
  json crossings = json::array();
  for (const DelayCrossing& c : m.crossings) {
    crossings.push_back({{"frequency", c.frequency}, {"delay", c.delay}});
  }
  return {{"value", Optional(m.value)},
          {"frequency", m.value && !m.crossings.empty() ? json(m.frequency) : json(nullptr)},
          {"crossings", crossings}, {"stable_without_delay", m.stable_without_delay},
          {"p", m.p}, {"q", m.q}, {"roots", ToJson(m.roots)}, {"note", m.note}};
}

json DigitalJson(const DigitalSummary& s) {
  json j;
  const LinearPlant& p = s.plant;
  j["equilibrium"] = {{"alpha", p.alpha}, {"A", p.A}, {"torque", p.torque}};
  j["plant"] = {{"a21", p.a21}, {"a22", p.a22}, {"b", p.b}};
  if (s.loop) {
    const DigitalLoop& l = *s.loop;
    j["multipliers"] = ToJson(l.multipliers);
    j["spectral_radius"] = l.spectral_radius;
    j["spectral_radius_excess"] = l.radius_excess;
    j["states"] = l.states;
    json excluded = json::array();
    for (size_t i = 0; i < l.excluded_states.size(); ++i) {
      json e = ToJson(l.excluded_multipliers[i]);
      e["state"] = l.excluded_states[i];
      e["reason"] = "not fed back (k3 = 0): adds the multiplier 1, excluded from the verdict";
      excluded.push_back(e);
    }
    j["excluded_multipliers"] = excluded;
    j["characteristic_polynomial"] = l.characteristic_polynomial;
  } else {
    j["multipliers"] = json::array();
    j["spectral_radius"] = nullptr;
    j["spectral_radius_excess"] = nullptr;
    j["states"] = json::array();
    j["excluded_multipliers"] = json::array();
    j["characteristic_polynomial"] = json::array();
  }
  j["jury"] = s.jury ? ToJson(*s.jury) : json(nullptr);
  j["stable"] = s.stable;
  j["jury_agrees"] = s.jury_agrees;
  j["sample_period_max"] = ToJson(s.sample_period_max);
  j["delay_max"] = ToJson(s.delay_max);
  j["continuous_delay_margin"] = ToJson(s.continuous_delay_margin);
  j["saturated_at_equilibrium"] = s.saturated_at_equilibrium;
  j["message"] = s.message;
  return j;
}

json SiJson(const SiUnits& si, const DigitalSummary& s) {
  const auto ms = [&](const std::optional<double>& tau) {
    return tau ? json(1e3 * si.Seconds(*tau)) : json(nullptr);
  };
  const DigitalController& c = s.controller;
  return {{"sample_period_ms", 1e3 * si.Seconds(c.sample_period)},
          {"delay_ms", 1e3 * si.Seconds(c.Delay())},
          {"derivative_filter_ms", 1e3 * si.Seconds(c.derivative_filter)},
          {"sample_period_max_ms", ms(s.sample_period_max.value)},
          {"delay_max_ms", ms(s.delay_max.value)},
          {"continuous_delay_margin_ms", ms(s.continuous_delay_margin.value)}};
}

json DigitalDocument(const ModelAndController& r, const DigitalSummary& s) {
  json j = Envelope(r.model, r.controller, DigitalJson(s));
  j["model"]["controller"] = ToJson(s.controller);
  if (r.si) j["si"] = SiBlock(*r.si, r.model, r.controller, s);
  return j;
}

}  // namespace wip::front
