// The JSON of a continued branch (wip continue) and its SI.
#include "wip/front/json.h"

#include <string>

namespace wip::front {

json SiJson(const SiUnits& si, const Branch& b) {
  json points = json::array();  // index for index with "branch"
  for (const ContinuationPoint& p : b.points) {
    points.push_back({{"period_s", p.period ? json(si.Seconds(*p.period)) : json(nullptr)},
                      {"dwell_s", p.dwell ? json(si.Seconds(*p.dwell)) : json(nullptr)}});
  }
  return {{"branch", points}};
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

}  // namespace wip::front
