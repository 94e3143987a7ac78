#include "wip/sweep.h"

#include <algorithm>
#include <cmath>

#include "roots.h"
#include <fmt/format.h>

#include "wip/dynamics.h"
#include "wip/error.h"
#include "wip/limits.h"
#include "wip/parallel.h"

namespace wip {

std::string_view ToString(SweepQuantity q) { return NameIn(kSweepQuantityNames, q); }

SweepQuantity ParseSweepQuantity(std::string_view name) {
  return ValueIn(kSweepQuantityNames, "quantity", name);
}

void SweepOptions::Validate() const {
  RequireSmoothParameter("param", parameter);
  RequireParameterValue(parameter, "from", from);
  RequireParameterValue(parameter, "to", to);
  limits::RequireCount("steps", steps, 2, limits::kMaxSweepSteps);
  ValidateThreads(threads);
  digital.Validate();
  if (IsDigital(parameter) && quantity != SweepQuantity::kSpectralRadius) {
    throw invalid_argument("quantity", fmt::format(
        "quantity = {} with param = {}: the continuous law's equilibria, areas and thresholds do "
        "not depend on the digital loop's settings: allowed quantity = spectral_radius",
        ToString(quantity), ToString(parameter)));
  }
  if (quantity == SweepQuantity::kSpectralRadius && parameter != Parameter::kSamplePeriod &&
      digital.continuous()) {
    throw invalid_argument("quantity", fmt::format(
        "quantity = spectral_radius with param = {} and no sample period: the spectral radius is "
        "the sampled loop's: allowed with param = sample_period or a sample period T > 0",
        ToString(parameter)));
  }
  if (parameter == Parameter::kSamplePeriod) {  // every value after T = 0 is a sample period
    for (double v : {from, to}) {
      if (v != 0.0) continue;
      RequireParameterValue(parameter, v == from ? "from" : "to",
                            std::fabs(to - from) / (steps - 1));
    }
  }
}

namespace {

// Flat ground with no constant torque: G is odd, equilibria are born in symmetric pairs at 0.
bool IsPitchfork(const Model& m, const Controller& c) {
  return m.eps() == 0.0 && c.gains.h0 == 0.0;
}

// The folds along a sweep in a parameter of G: between two consecutive values whose numbers of
// equilibria differ, on symmetric flat ground the pitchfork at alpha = 0 (G'(0; value) = 0,
// bracketed), else the fold solved from the middle value and the closest pair of equilibria, kept
// where it lies within a step of the two values.
std::vector<Fold> FoldsBetweenRows(const Model& model, const Controller& controller,
                                   const SweepOptions& o, const std::vector<Model>& models,
                                   const std::vector<Controller>& controllers,
                                   const std::vector<SweepRow>& rows) {
  std::vector<Fold> folds;
  for (int i = 1; i < o.steps; ++i) {
    const auto& a = rows[i - 1].equilibria;
    const auto& b = rows[i].equilibria;
    if (a.size() == b.size()) continue;
    const auto& more = a.size() > b.size() ? a : b;
    double guess = more.empty() ? 0.0 : more.front().alpha, best = 1e300;
    for (size_t j = 1; j < more.size(); ++j) {
      if (more[j].alpha - more[j - 1].alpha < best) {
        best = more[j].alpha - more[j - 1].alpha;
        guess = 0.5 * (more[j].alpha + more[j - 1].alpha);
      }
    }
    const double v0 = rows[i - 1].value, v1 = rows[i].value;
    if (IsPitchfork(models[i - 1], controllers[i - 1]) && IsPitchfork(models[i], controllers[i])) {
      // Symmetric flat ground: the pair is born at alpha = 0 where G'(0) = 0. The fold system
      // is singular there (G'' = 0 too), so solve G'(0; value) = 0 in the parameter alone.
      auto slope = [&](double v) {
        Model m = model;
        Controller c = controller;
        Apply(o.parameter, v, &m, &c);
        return StationaryTaylor(Flow::Of(m, c), 0.0).first;  // dynamics.h, ERRATA.md 2.4
      };
      const double s0 = slope(v0), s1 = slope(v1);
      if ((s0 < 0) != (s1 < 0)) {
        const detail::Bracket br = detail::BracketRoot(slope, v0, v1, s0, s1);
        Fold f;
        f.parameter = br.mid();
        f.alpha = 0.0;
        f.converged = true;
        f.message = "pitchfork of the symmetric flat-ground flow";
        folds.push_back(f);
        continue;
      }
    }
    Model m = models[i - 1];
    Controller c = controllers[i - 1];
    const Fold f = SolveFold(m, c.gains, o.parameter, 0.5 * (v0 + v1), guess);
    const double span = std::fabs(v1 - v0);
    if (f.converged && f.parameter >= std::min(v0, v1) - span &&
        f.parameter <= std::max(v0, v1) + span && std::fabs(f.alpha) < M_PI) {
      folds.push_back(f);
    }
  }
  return folds;
}

}  // namespace

SweepSummary Sweep(const Model& model, const Controller& controller, const SweepOptions& o,
                   const ProgressCallback& progress) {
  o.Validate();
  controller.Validate();
  RequireIdealTorque(controller, "sweep");  // the reduced flow: no motor
  SweepSummary s;
  s.rows.resize(o.steps);
  // Validate every value before any work (a bad zeta or eps fails at once, with its name).
  std::vector<Model> models;
  std::vector<Controller> controllers;
  std::vector<DigitalController> digitals;
  for (int i = 0; i < o.steps; ++i) {
    Model m = model;
    Controller c = controller;
    DigitalController d = o.digital;
    const double v = o.from + (o.to - o.from) * i / (o.steps - 1);
    Apply(o.parameter, v, &m, &c, &d);
    c.Validate();
    if (o.quantity == SweepQuantity::kSpectralRadius) {
      d.ValidateWith(c.gains);
      if (!m.is_straight() || m.is_soft()) LinearisePlant(m, c);  // its refusal, before any work
    }
    models.push_back(m);
    controllers.push_back(c);
    digitals.push_back(d);
    s.rows[i].value = v;
  }
  DistributedFor(
      o.steps, o.threads,
      [&](size_t i) {
        SweepRow& row = s.rows[i];
        const Model& m = models[i];
        if (o.quantity == SweepQuantity::kSpectralRadius) {  // the PID loop as given
          row.loop = DigitalVerdictAt(m, controllers[i], digitals[i]);
          return;
        }
        Controller pd = controllers[i];
        pd.gains.k3 = 0.0;
        row.equilibria = FindEquilibria(m, pd).equilibria;
        if (o.quantity == SweepQuantity::kArea) {
          const SeparatrixSummary sep = TraceSeparatrix(m, pd.gains);
          row.kind = sep.kind;
          row.area = sep.area;
          row.level = sep.level;
          row.alpha_dot_max = sep.alpha_dot_max;
        }
        if (o.quantity == SweepQuantity::kThreshold) {
          row.k1_threshold = K1Threshold(m);
          const ThresholdFolds folds = FindThresholdFolds(m, pd.gains);
          if (!folds.k1.empty()) {
            row.has_k1_fold = true;
            row.k1_fold = folds.k1.front().parameter;
          }
          if (!folds.eps.empty()) {
            row.has_eps_max = true;
            row.eps_max = folds.eps.front().parameter;
          }
        }
      },
      [&](size_t i, Archive& ar) {  // a row: everything the body computed (value is set before)
        SweepRow& row = s.rows[i];
        ar.Each(row.equilibria, [&](Equilibrium& e) {
          ar(e.alpha);
          ar(e.A);
          ar(e.type);
          ar(e.eigenvalues);
          ar(e.energy);
          ar(e.beta_ddot);
          ar(e.stationary_slope);
          ar(e.enclosure);
          ar(e.certified);
          ar(e.tangent);
        });
        ar(row.kind);
        ar(row.area);
        ar(row.level);
        ar(row.alpha_dot_max);
        ar(row.k1_threshold);
        ar(row.has_k1_fold);
        ar(row.k1_fold);
        ar(row.has_eps_max);
        ar(row.eps_max);
        ar(row.loop.classified);
        ar(row.loop.in_domain);
        ar(row.loop.spectral_radius);
        ar(row.loop.radius_excess);
        ar(row.loop.growth_rate);
        ar(row.loop.stable);
      },
      progress);
  if (EntersStationaryFunction(o.parameter)) {
    s.folds = FoldsBetweenRows(model, controller, o, models, controllers, s.rows);
  }
  s.message = fmt::format("{} values of {} from {:g} to {:g}, {} folds", o.steps,
                          ToString(o.parameter), o.from, o.to, s.folds.size());
  if (o.quantity == SweepQuantity::kSpectralRadius) {
    int stable = 0;
    for (const SweepRow& row : s.rows) stable += row.loop.stable ? 1 : 0;
    s.message = fmt::format("{} values of {} from {:g} to {:g}: the digital loop stable at {}",
                            o.steps, ToString(o.parameter), o.from, o.to, stable);
  }
  return s;
}

}  // namespace wip
