// The JSON of the loop's margins: wip margins (CLI.md's third round) and wip.margins.
#include <cmath>

#include "wip/front/json.h"

namespace wip::front {
namespace {
json Finite(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }
json Optional(const std::optional<double>& x) { return x ? json(*x) : json(nullptr); }
}  // namespace

json ToJson(const GainMargin& g) {
  return {{"factor", g.factor}, {"db", g.db}, {"frequency", g.frequency},
          {"direction", g.lower ? "lower" : "upper"}};
}

json ToJson(const PhaseMargin& p) {
  return {{"degrees", p.degrees}, {"frequency", p.frequency}, {"delay_margin", p.delay_margin}};
}

// A peak's frequency is null where the supremum is the limit omega -> infinity.
json ToJson(const Peak& p) { return {{"value", p.value}, {"frequency", Finite(p.frequency)}}; }

json ToJson(const NyquistCount& n) {
  return {{"encirclements", n.encirclements}, {"consistent", n.consistent},
          {"open_loop_unstable", n.open_loop_unstable},
          {"closed_loop_unstable", n.closed_loop_unstable},
          {"closed_loop_unstable_roots", n.closed_loop_unstable_roots}, {"note", n.note}};
}

json MarginsJson(const LoopMargins& m) {
  json j;
  j["loop"] = m.loop.digital ? "digital" : "continuous";
  const LinearPlant& p = m.plant;
  j["equilibrium"] = {{"alpha", p.alpha}, {"A", p.A}, {"torque", p.torque}};
  j["plant"] = {{"a21", p.a21}, {"a22", p.a22}, {"b", p.b}};
  j["transfer_function"] = {{"variable", m.loop.digital ? "z" : "s"}, {"num", m.loop.L.num},
                            {"den", m.loop.L.den}};
  j["open_loop_unstable_poles"] = m.open_loop_unstable_poles;
  j["gain_margins"] = ToJson(m.gain_margins);
  j["phase_margins"] = ToJson(m.phase_margins);
  j["delay_margin"] = Optional(m.delay_margin);
  j["delay_margin_note"] = m.delay_margin_note;
  j["exact_delay_margin"] = Optional(m.exact_delay_margin);
  j["sensitivity_peak"] = ToJson(m.sensitivity);
  j["complementary_peak"] = ToJson(m.complementary);
  j["nyquist"] = ToJson(m.nyquist);
  return j;
}

json MarginsDocument(const ModelAndController& r, const LoopMargins& m) {
  json j = Envelope(r, MarginsJson(m));
  j["model"]["controller"] = ToJson(m.controller);
  return j;
}

}  // namespace wip::front
