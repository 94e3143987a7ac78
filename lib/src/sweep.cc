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

std::string_view ToString(SweepParameter p) {
  switch (p) {
    case SweepParameter::kK1: return "k1";
    case SweepParameter::kK2: return "k2";
    case SweepParameter::kK3: return "k3";
    case SweepParameter::kH0: return "h0";
    case SweepParameter::kEps: return "eps";
    case SweepParameter::kZeta: return "zeta";
    case SweepParameter::kRho: return "rho";
  }
  return "?";
}

SweepParameter ParseSweepParameter(std::string_view name) {
  for (SweepParameter p : {SweepParameter::kK1, SweepParameter::kK2, SweepParameter::kK3,
                           SweepParameter::kH0,
                           SweepParameter::kEps, SweepParameter::kZeta, SweepParameter::kRho}) {
    if (name == ToString(p)) return p;
  }
  throw invalid_argument("param", fmt::format("param = '{}' is unknown: allowed k1, k2, k3, h0, "
                                              "eps, zeta, rho", name));
}

std::string_view ToString(SweepQuantity q) {
  switch (q) {
    case SweepQuantity::kEquilibria: return "equilibria";
    case SweepQuantity::kArea: return "area";
    case SweepQuantity::kThreshold: return "threshold";
  }
  return "?";
}

SweepQuantity ParseSweepQuantity(std::string_view name) {
  for (SweepQuantity q : {SweepQuantity::kEquilibria, SweepQuantity::kArea,
                          SweepQuantity::kThreshold}) {
    if (name == ToString(q)) return q;
  }
  throw invalid_argument("quantity", fmt::format("quantity = '{}' is unknown: allowed "
                                                 "equilibria, area, threshold", name));
}

void SweepOptions::Validate() const {
  RequireParameterValue(parameter, "from", from);
  RequireParameterValue(parameter, "to", to);
  limits::RequireCount("steps", steps, 2, limits::kMaxSweepSteps);
  ValidateThreads(threads);
}

void RequireParameterValue(SweepParameter p, const std::string& field, double value) {
  switch (p) {
    case SweepParameter::kK1:
    case SweepParameter::kK2:
    case SweepParameter::kK3:
    case SweepParameter::kH0: RequireMagnitude(field, value, limits::kMaxGain); break;
    case SweepParameter::kEps: RequireInRange(field, value, -M_PI / 2, M_PI / 2, false, false); break;
    case SweepParameter::kZeta:
    case SweepParameter::kRho:
      RequireInRange(field, value, limits::kMinRatio, limits::kMaxRatio, true, true);
      break;
  }
}

void ApplySweepValue(SweepParameter p, double value, Model* model, Controller* controller) {
  switch (p) {
    case SweepParameter::kK1: controller->gains.k1 = value; break;
    case SweepParameter::kK2: controller->gains.k2 = value; break;
    case SweepParameter::kK3: controller->gains.k3 = value; break;
    case SweepParameter::kH0: controller->gains.h0 = value; break;
    case SweepParameter::kEps: *model = model->WithSurface(Incline{value}); break;
    case SweepParameter::kZeta: *model = model->WithParams(Params(value, model->rho())); break;
    case SweepParameter::kRho: *model = model->WithParams(Params(model->zeta(), value)); break;
  }
}

namespace {

bool FoldParameterOf(SweepParameter p, FoldParameter* out) {
  switch (p) {
    case SweepParameter::kK1: *out = FoldParameter::kK1; return true;
    case SweepParameter::kH0: *out = FoldParameter::kH0; return true;
    case SweepParameter::kEps: *out = FoldParameter::kEps; return true;
    case SweepParameter::kZeta: *out = FoldParameter::kZeta; return true;
    case SweepParameter::kRho: *out = FoldParameter::kRho; return true;
    case SweepParameter::kK2:
    case SweepParameter::kK3: return false;  // k2 moves no equilibrium; k3 only the integral
  }
  return false;
}

// Flat ground with no constant torque: G is odd, equilibria are born in symmetric pairs at 0.
bool IsPitchfork(const Model& m, const Controller& c) {
  return m.eps() == 0.0 && c.gains.h0 == 0.0;
}

}  // namespace

SweepSummary Sweep(const Model& model, const Controller& controller, const SweepOptions& o,
                   const ProgressCallback& progress) {
  o.Validate();
  controller.Validate();
  SweepSummary s;
  s.rows.resize(o.steps);
  // Validate every value before any work (a bad zeta or eps fails at once, with its name).
  std::vector<Model> models;
  std::vector<Controller> controllers;
  for (int i = 0; i < o.steps; ++i) {
    Model m = model;
    Controller c = controller;
    const double v = o.from + (o.to - o.from) * i / (o.steps - 1);
    ApplySweepValue(o.parameter, v, &m, &c);
    c.Validate();
    models.push_back(m);
    controllers.push_back(c);
    s.rows[i].value = v;
  }
  ParallelFor(
      o.steps, o.threads,
      [&](size_t i) {
        SweepRow& row = s.rows[i];
        const Model& m = models[i];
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
          if (m.eps() != 0.0) {
            const auto f = FindFolds(m, pd.gains, FoldParameter::kK1, 0.0, 4.0 * row.k1_threshold + 1.0, 80);
            if (!f.empty()) {
              row.has_k1_fold = true;
              row.k1_fold = f.front().parameter;
            }
          }
          const auto e = FindFolds(m.WithSurface(Flat{}), pd.gains, FoldParameter::kEps, 0.0,
                                   M_PI / 2 - 1e-6, 80);
          if (!e.empty()) {
            row.has_eps_max = true;
            row.eps_max = e.front().parameter;
          }
        }
      },
      progress);
  FoldParameter fp;
  if (FoldParameterOf(o.parameter, &fp)) {
    for (int i = 1; i < o.steps; ++i) {
      const auto& a = s.rows[i - 1].equilibria;
      const auto& b = s.rows[i].equilibria;
      if (a.size() == b.size()) continue;
      const auto& more = a.size() > b.size() ? a : b;
      double guess = more.empty() ? 0.0 : more.front().alpha, best = 1e300;
      for (size_t j = 1; j < more.size(); ++j) {
        if (more[j].alpha - more[j - 1].alpha < best) {
          best = more[j].alpha - more[j - 1].alpha;
          guess = 0.5 * (more[j].alpha + more[j - 1].alpha);
        }
      }
      const double v0 = s.rows[i - 1].value, v1 = s.rows[i].value;
      if (IsPitchfork(models[i - 1], controllers[i - 1]) && IsPitchfork(models[i], controllers[i])) {
        // Symmetric flat ground: the pair is born at alpha = 0 where G'(0) = 0. The fold system
        // is singular there (G'' = 0 too), so solve G'(0; value) = 0 in the parameter alone.
        auto slope = [&](double v) {
          Model m = model;
          Controller c = controller;
          ApplySweepValue(o.parameter, v, &m, &c);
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
          s.folds.push_back(f);
          continue;
        }
      }
      Model m = models[i - 1];
      Controller c = controllers[i - 1];
      const Fold f = SolveFold(m, c.gains, fp, 0.5 * (v0 + v1), guess);
      const double span = std::fabs(v1 - v0);
      if (f.converged && f.parameter >= std::min(v0, v1) - span &&
          f.parameter <= std::max(v0, v1) + span && std::fabs(f.alpha) < M_PI) {
        s.folds.push_back(f);
      }
    }
  }
  s.message = fmt::format("{} values of {} from {:g} to {:g}, {} folds", o.steps,
                          ToString(o.parameter), o.from, o.to, s.folds.size());
  return s;
}

}  // namespace wip
