// The report's sections on the model, flat ground and the incline (study_results.h): computation
// only, each quantity once.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "report_internal.h"
#include "wip/dynamics.h"

namespace wip {

const PresetCoefficients& CoefficientsOf(const ModelSection& model, Preset preset) {
  for (const PresetCoefficients& row : model.presets) {
    if (row.preset == preset) return row;
  }
  throw std::logic_error(fmt::format("the model section holds no preset {}", ToString(preset)));
}

// Each preset's coefficients and flat threshold k1* (ERRATA.md 2.3).
ModelSection ComputeModelSection(const Study& study) {
  ModelSection s;
  for (Preset p : {Preset::kPaper, Preset::kPhysical, Preset::kPhysicalL}) {
    const Model m(study.params(), p);
    s.presets.push_back({p, m.coefficients(), K1Threshold(m)});
  }
  return s;
}

namespace report {

namespace {

// Same value and sign: the eps of the study is one of the eps table's.
bool SameEps(double a, double b) { return a == b && std::signbit(a) == std::signbit(b); }

}  // namespace

// Section 4: each preset's separatrix and equilibria (PD, k2 = 0 and k2), the main preset's
// portrait from each tilt and its mirror image.
FlatSection ComputeFlat(const Study& study) {
  const Params params = study.params();
  FlatSection s;
  for (Preset q : study.presets) {
    FlatPreset f;
    f.preset = q;
    f.k1 = study.k1 * GainScale(q, params.rho());
    f.k2 = study.k2 * GainScale(q, params.rho());
    const Model m(params, q);
    f.separatrix = TraceSeparatrix(m, Pd(f.k1, f.k2).gains);  // of the k2 = 0 flow
    f.conservative = CountedEquilibria(m, Pd(f.k1, 0.0), &s.certification);
    f.damped = CountedEquilibria(m, Pd(f.k1, f.k2), &s.certification);
    s.presets.push_back(f);
  }
  const FlatPreset& main = s.presets.front();
  const Model m(params, main.preset);
  SimulateOptions so = FigureRun(study.portrait_tau);
  so.fall_angle = kPortraitFall;
  for (double a0 : study.portrait_tilts) {
    for (double sign : {1.0, -1.0}) {
      State s0;
      s0.alpha = sign * a0;
      s.portrait.push_back(Simulate(m, Pd(main.k1, main.k2), s0, so).trajectory);
    }
  }
  return s;
}

// Section 5: the graphical solution k1 alpha = N / (2 f) with its crossings, the loops of every
// preset against eps with the fold, the main preset's loops at the study's eps and a caught run.
InclineSection ComputeIncline(const Study& study) {
  const Params params = study.params();
  const Preset p = study.presets.front();
  const double g = GainScale(p, params.rho());
  const Model m(params, p, Incline{study.eps});
  InclineSection s;
  const Flow flow = Flow::Of(m, ControllerWith(Gains{}));
  for (int i = 0; i <= kCurveIntervals; ++i) {
    const double a = CurvePoint(kCurveFrom, kCurveWidth, i);
    s.alpha.push_back(a);
    s.curve.push_back(StationaryCurve(flow, a));
  }
  for (double k1 : study.k1_graphical) {
    GraphicalLine line;
    line.k1 = k1 * g;
    for (double a : s.alpha) line.values.push_back(k1 * g * a);
    line.crossings = CountedEquilibria(m, Pd(line.k1, 0.0), &s.certification);
    s.lines.push_back(line);
  }
  for (Preset q : study.presets) {
    InclinePreset ip;
    ip.preset = q;
    ip.k1 = study.k1 * GainScale(q, params.rho());
    const Gains conservative = Pd(ip.k1, 0.0).gains;
    bool listed = false;
    for (double e : study.eps_table) {
      ip.by_eps.push_back(TraceSeparatrix(Model(params, q, Incline{e}), conservative));
      if (!listed && SameEps(e, study.eps)) {
        ip.at_eps = ip.by_eps.back();
        listed = true;
      }
    }
    if (!listed) ip.at_eps = TraceSeparatrix(Model(params, q, Incline{study.eps}), conservative);
    ip.eps_folds = FindThresholdFolds(Model(params, q), conservative).eps;
    s.presets.push_back(ip);
  }
  // The main preset's loops at the study's eps, and a damped run caught from inside the loop.
  const SeparatrixSummary& loop = s.presets.front().at_eps;
  s.k2 = study.k2 * g;
  const Controller damped = Pd(study.k1 * g, s.k2);
  for (const SeparatrixLoop& l : loop.loops) {
    if (l.bounds_region) continue;
    LevelSetCurve curve;
    for (int i = 0; i <= kCurveIntervals; ++i) {
      const double a = CurvePoint(kLevelFrom, kLevelWidth, i);
      curve.alpha.push_back(a);
      curve.speed.push_back(LevelSetSpeed(m, damped.gains, l.level, a));
    }
    s.other_saddles.push_back(curve);
  }
  if (loop.found()) {
    State s0;
    s0.alpha = loop.center;
    s0.alpha_dot = kInsideLoop * loop.alpha_dot_max;
    s.caught = Simulate(m, damped, s0, FigureRun(study.caught_tau)).trajectory;
  }
  s.k1_folds = FindThresholdFolds(m, Pd(1.0, 0.0).gains).k1;
  // The claims' loop is the paper preset's (scale 1), traced above where the study lists it.
  const auto paper = std::find_if(s.presets.begin(), s.presets.end(), [](const InclinePreset& ip) {
    return ip.preset == Preset::kPaper;
  });
  s.paper_loop = paper != s.presets.end()
                     ? paper->at_eps
                     : TraceSeparatrix(Model(params, Preset::kPaper, Incline{study.eps}),
                                       Pd(study.k1, 0.0).gains);
  return s;
}

}  // namespace report
}  // namespace wip
