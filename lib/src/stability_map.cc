#include "wip/stability_map.h"

#include <cmath>

#include "roots.h"
#include <fmt/format.h>

#include "wip/error.h"
#include "wip/limits.h"
#include "wip/parallel.h"
#include "wip/parse.h"
#include "wip/linearize.h"
#include "wip/routh_hurwitz.h"

namespace wip {

std::string_view ToString(MapMetric m) { return NameIn(kMapMetricNames, m); }

MapMetric ParseMapMetric(std::string_view name) {
  return ValueIn(kMapMetricNames, "metric", name);
}

MapAxis ParseMapAxis(const std::string& field, const std::string& spec) {
  // NAME:LO:HI:N
  const std::vector<std::string> parts = SplitAt(spec, ':');
  auto fail = [&]() {
    return invalid_argument(field, fmt::format("{} = '{}' is malformed: allowed NAME:LO:HI:N, NAME "
                                               "in k1, k2, k3, h0, eps, zeta, rho, 2 <= N <= {}",
                                               field, spec, limits::kMaxAxisPoints));
  };
  if (parts.size() != 4) throw fail();
  MapAxis a;
  try {
    a.parameter = ParseParameter("param", parts[0]);
  } catch (const invalid_argument& e) {
    throw invalid_argument(field, fmt::format("{} = '{}': {}", field, spec, e.what()));
  }
  RequireSmoothParameter(field, a.parameter);
  a.lo = ParseReal(field, parts[1]);
  a.hi = ParseReal(field, parts[2]);
  const long points = ParseInteger(field, parts[3]);
  limits::RequireCount(field, points, 2, limits::kMaxAxisPoints);
  a.points = static_cast<int>(points);
  RequireParameterValue(a.parameter, field, a.lo);
  RequireParameterValue(a.parameter, field, a.hi);
  if (!(a.lo < a.hi)) throw fail();
  return a;
}

void MapOptions::Validate() const {
  for (const auto& [field, axis] : {std::pair{"x", &x}, std::pair{"y", &y}}) {
    limits::RequireCount(field, axis->points, 2, limits::kMaxAxisPoints);
    RequireSmoothParameter(field, axis->parameter);
    RequireParameterValue(axis->parameter, field, axis->lo);
    RequireParameterValue(axis->parameter, field, axis->hi);
    limits::RequireAxis(field, fmt::format("{} axis", field), axis->lo, axis->hi, axis->points);
  }
  limits::RequireCount("x", static_cast<long>(x.points) * y.points, 4, limits::kMaxCells);
  limits::RequireMemory("x", static_cast<double>(x.points) * y.points * limits::kBytesPerRow);
  if (x.parameter == y.parameter) throw invalid_argument("y", "x and y name the same parameter: allowed two different parameters");
  ValidateThreads(threads);
  if (metric == MapMetric::kBasinArea) basin.Validate();
}

namespace {

struct PointResult {
  double abscissa = NAN;
  int hurwitz = 0;
};

PointResult Evaluate(const Model& base_model, const Controller& base, const MapOptions& o,
                     double xv, double yv, Model* model_out = nullptr,
                     Controller* controller_out = nullptr) {
  Model m = base_model;
  Controller c = base;
  Apply(o.x.parameter, xv, &m, &c);
  Apply(o.y.parameter, yv, &m, &c);
  PointResult r;
  const Linearization l = Linearize(m, c);
  if (l.found) {
    r.abscissa = l.spectral_abscissa;
    r.hurwitz = RouthHurwitz(l.coefficients).hurwitz ? 1 : 0;
  }
  if (model_out) *model_out = m;
  if (controller_out) *controller_out = c;
  return r;
}

}  // namespace

MapSummary StabilityMap(const Model& model, const Controller& controller, const MapOptions& o,
                        const ProgressCallback& progress) {
  o.Validate();
  controller.Validate();
  RequireIdealTorque(controller, "map");  // the reduced flow: no motor
  MapSummary s;
  for (int i = 0; i < o.x.points; ++i) s.xs.push_back(o.x.lo + (o.x.hi - o.x.lo) * i / (o.x.points - 1));
  for (int j = 0; j < o.y.points; ++j) s.ys.push_back(o.y.lo + (o.y.hi - o.y.lo) * j / (o.y.points - 1));
  // Validate every axis value once, before the parallel work.
  {
    Model m = model;
    Controller c = controller;
    for (double v : {o.x.lo, o.x.hi}) Apply(o.x.parameter, v, &m, &c);
    for (double v : {o.y.lo, o.y.hi}) Apply(o.y.parameter, v, &m, &c);
    c.Validate();
  }
  const size_t nx = s.xs.size(), ny = s.ys.size();
  s.spectral_abscissa.assign(nx * ny, NAN);
  s.hurwitz.assign(nx * ny, 0);
  if (o.metric == MapMetric::kBasinArea) s.basin_area.assign(nx * ny, 0.0);
  std::vector<long> evaluations(ny, 0), exact_points(ny, 0);
  DistributedFor(
      ny, o.threads,
      [&](size_t iy) {
        for (size_t ix = 0; ix < nx; ++ix) {
          Model m = model;
          Controller c = controller;
          const PointResult r = Evaluate(model, controller, o, s.xs[ix], s.ys[iy], &m, &c);
          s.spectral_abscissa[iy * nx + ix] = r.abscissa;
          s.hurwitz[iy * nx + ix] = r.hurwitz;
          if (o.metric == MapMetric::kBasinArea) {
            BasinOptions bo = o.basin;
            bo.threads = 1;  // the map is already parallel
            bo.exact = false;
            bo.exact_error = false;  // the area alone: its error estimate would trace it twice
            // The exact basin where it applies (PD, k2 > 0, straight rigid ground), else the grid.
            const ExactBasinSummary e = ExactBasin(m, c, bo);
            if (e.closed) {
              s.basin_area[iy * nx + ix] = e.area;
              ++exact_points[iy];
            } else {
              const BasinSummary b = Basin(m, c, bo);
              s.basin_area[iy * nx + ix] = b.caught_area;
              evaluations[iy] += b.rhs_evaluations;
            }
          }
        }
      },
      [&](size_t iy, Archive& ar) {  // a row: its points' values and counts
        ar.Array(&s.spectral_abscissa[iy * nx], nx);
        ar.Array(&s.hurwitz[iy * nx], nx);
        if (o.metric == MapMetric::kBasinArea) ar.Array(&s.basin_area[iy * nx], nx);
        ar(evaluations[iy]);
        ar(exact_points[iy]);
      },
      progress ? ProgressCallback([&](size_t d, size_t t) { progress(d * nx, t * nx); })
               : ProgressCallback());
  long stable = 0;
  for (int h : s.hurwitz) stable += h;
  s.stable_fraction = static_cast<double>(stable) / static_cast<double>(s.hurwitz.size());
  for (long e : evaluations) s.rhs_evaluations += e;
  for (long e : exact_points) s.basin_exact_points += e;
  if (o.trace_boundary) {
    auto abscissa = [&](double xv, double yv) { return Evaluate(model, controller, o, xv, yv).abscissa; };
    auto crossing = [&](auto f, double a, double b, double fa, double fb) {
      return detail::BracketRoot(f, a, b, fa, fb).mid();
    };
    for (size_t iy = 0; iy < ny; ++iy) {
      for (size_t ix = 0; ix + 1 < nx; ++ix) {
        const double fa = s.spectral_abscissa[iy * nx + ix], fb = s.spectral_abscissa[iy * nx + ix + 1];
        if (std::isfinite(fa) && std::isfinite(fb) && (fa < 0) != (fb < 0) && fa != 0 && fb != 0) {
          const double yv = s.ys[iy];
          s.boundary.push_back(
              {crossing([&](double xv) { return abscissa(xv, yv); }, s.xs[ix], s.xs[ix + 1], fa, fb), yv});
        }
      }
    }
    for (size_t ix = 0; ix < nx; ++ix) {
      for (size_t iy = 0; iy + 1 < ny; ++iy) {
        const double fa = s.spectral_abscissa[iy * nx + ix], fb = s.spectral_abscissa[(iy + 1) * nx + ix];
        if (std::isfinite(fa) && std::isfinite(fb) && (fa < 0) != (fb < 0) && fa != 0 && fb != 0) {
          const double xv = s.xs[ix];
          s.boundary.push_back(
              {xv, crossing([&](double yv) { return abscissa(xv, yv); }, s.ys[iy], s.ys[iy + 1], fa, fb)});
        }
      }
    }
  }
  s.message = fmt::format("{}x{} map of {} over ({}, {}): stable fraction {:.4f}, {} boundary "
                          "points", nx, ny, ToString(o.metric), ToString(o.x.parameter),
                          ToString(o.y.parameter), s.stable_fraction, s.boundary.size());
  if (o.metric == MapMetric::kBasinArea) {
    s.message += fmt::format(", basin area exact at {} of {} points (the grid's elsewhere)",
                             s.basin_exact_points, nx * ny);
  }
  return s;
}

}  // namespace wip
