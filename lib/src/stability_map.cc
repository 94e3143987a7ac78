#include "wip/stability_map.h"

#include <cmath>

#include "roots.h"
#include <fmt/format.h>

#include "wip/digital_parameter.h"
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
                                               "in {}, 2 <= N <= {}", field, spec,
                                               AllowedNames(kMapParameterNames),
                                               limits::kMaxAxisPoints));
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
    // The first point after T = 0 is a sample period too.
    if (axis->parameter == Parameter::kSamplePeriod && axis->lo == 0.0) {
      RequireParameterValue(axis->parameter, field, axis->hi / (axis->points - 1));
    }
  }
  limits::RequireCount("x", static_cast<long>(x.points) * y.points, 4, limits::kMaxCells);
  limits::RequireMemory("x", static_cast<double>(x.points) * y.points * limits::kBytesPerRow);
  if (x.parameter == y.parameter) throw invalid_argument("y", "x and y name the same parameter: allowed two different parameters");
  if ((x.parameter == Parameter::kDelay || x.parameter == Parameter::kDelayFraction) &&
      (y.parameter == Parameter::kDelay || y.parameter == Parameter::kDelayFraction)) {
    throw invalid_argument("y", "x and y are both the delay (D = R T): allowed one of delay, "
                                "delay_fraction, with sample_period or a model parameter");
  }
  ValidateThreads(threads);
  if (metric == MapMetric::kBasinArea) basin.Validate();
  digital.Validate();
  if (Digital() && metric != MapMetric::kSpectralRadius) {
    throw invalid_argument("metric", fmt::format(
        "metric = {} is the continuous law's, but the map is the digital loop's (an axis or the "
        "controller samples, delays or filters): allowed metric = spectral_radius",
        ToString(metric)));
  }
  if (!Digital() && metric == MapMetric::kSpectralRadius) {
    throw invalid_argument("metric", "metric = spectral_radius is the digital loop's: allowed with "
                                     "an axis sample_period, delay or delay_fraction, or a sample "
                                     "period, delay or derivative filter given");
  }
}

bool MapOptions::Digital() const {
  return IsDigital(x.parameter) || IsDigital(y.parameter) || !digital.continuous() ||
         digital.Delay() != 0.0 || digital.derivative_filter != 0.0;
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

// A point between two grid points that is not classified (f is NaN: no equilibrium, or outside
// the digital loop's domain, as between T = 0 and the first period under a delay) ends the root
// finding of that crossing, which is then left out: the boundary holds only points located.
struct Unclassified {};
double Classified(double f) {
  if (std::isnan(f)) throw Unclassified{};
  return f;
}

// The boundary: where `f` changes sign between two neighbouring grid points (values row-major),
// root-found along the grid line by TOMS 748 (to full double precision), rows first; a crossing
// whose bracket meets an unclassified point is left out.
template <class F>
std::vector<std::array<double, 2>> TraceBoundary(const std::vector<double>& xs,
                                                 const std::vector<double>& ys,
                                                 const std::vector<double>& values, F&& f) {
  std::vector<std::array<double, 2>> boundary;
  const size_t nx = xs.size(), ny = ys.size();
  const auto changes = [](double fa, double fb) {
    return std::isfinite(fa) && std::isfinite(fb) && (fa < 0) != (fb < 0) && fa != 0 && fb != 0;
  };
  for (size_t iy = 0; iy < ny; ++iy) {
    for (size_t ix = 0; ix + 1 < nx; ++ix) {
      const double fa = values[iy * nx + ix], fb = values[iy * nx + ix + 1];
      if (!changes(fa, fb)) continue;
      const double yv = ys[iy];
      const auto along = [&](double xv) { return Classified(f(xv, yv)); };
      try {
        boundary.push_back({detail::BracketRoot(along, xs[ix], xs[ix + 1], fa, fb).mid(), yv});
      } catch (const Unclassified&) {
      }
    }
  }
  for (size_t ix = 0; ix < nx; ++ix) {
    for (size_t iy = 0; iy + 1 < ny; ++iy) {
      const double fa = values[iy * nx + ix], fb = values[(iy + 1) * nx + ix];
      if (!changes(fa, fb)) continue;
      const double xv = xs[ix];
      const auto along = [&](double yv) { return Classified(f(xv, yv)); };
      try {
        boundary.push_back({xv, detail::BracketRoot(along, ys[iy], ys[iy + 1], fa, fb).mid()});
      } catch (const Unclassified&) {
      }
    }
  }
  return boundary;
}

// The model, controller and digital controller at (xv, yv).
struct MapPoint {
  Model model;
  Controller controller;
  DigitalController digital;
};
MapPoint PointAt(const Model& model, const Controller& controller, const MapOptions& o, double xv,
                 double yv) {
  MapPoint p{model, controller, o.digital};
  Apply(o.x.parameter, xv, &p.model, &p.controller, &p.digital);
  Apply(o.y.parameter, yv, &p.model, &p.controller, &p.digital);
  return p;
}

DigitalVerdict EvaluateDigital(const Model& model, const Controller& controller,
                               const MapOptions& o, double xv, double yv) {
  const MapPoint p = PointAt(model, controller, o, xv, yv);
  return DigitalVerdictAt(p.model, p.controller, p.digital);
}

// The digital loop's map (MapOptions::Digital()): every point in parallel, then the boundary.
MapSummary DigitalStabilityMap(const Model& model, const Controller& controller,
                               const MapOptions& o, MapSummary s,
                               const ProgressCallback& progress) {
  // The ground and the settings are judged once, before the parallel work (each corner).
  for (double xv : {o.x.lo, o.x.hi}) {
    for (double yv : {o.y.lo, o.y.hi}) {
      const MapPoint p = PointAt(model, controller, o, xv, yv);
      p.controller.Validate();
      DigitalController d = p.digital;
      if (d.delay && !d.continuous()) {  // a point past the delay's bound is left unclassified
        d.delay = std::min(*d.delay, limits::kMaxDelaySamples * d.sample_period);
      }
      d.ValidateWith(p.controller.gains);
      if (!p.model.is_straight() || p.model.is_soft()) LinearisePlant(p.model, p.controller);
    }
  }
  const size_t nx = s.xs.size(), ny = s.ys.size();
  s.digital = true;
  s.spectral_radius.assign(nx * ny, NAN);
  s.radius_excess.assign(nx * ny, NAN);
  s.growth_rate.assign(nx * ny, NAN);
  s.schur.assign(nx * ny, 0);
  std::vector<long> outside(ny, 0);
  DistributedFor(
      ny, o.threads,
      [&](size_t iy) {
        for (size_t ix = 0; ix < nx; ++ix) {
          const DigitalVerdict r = EvaluateDigital(model, controller, o, s.xs[ix], s.ys[iy]);
          const size_t k = iy * nx + ix;
          s.spectral_radius[k] = r.spectral_radius;
          s.radius_excess[k] = r.radius_excess;
          s.growth_rate[k] = r.growth_rate;
          s.schur[k] = r.stable ? 1 : 0;
          if (!r.in_domain) ++outside[iy];
        }
      },
      [&](size_t iy, Archive& ar) {  // a row: its points' values and its count
        ar.Array(&s.spectral_radius[iy * nx], nx);
        ar.Array(&s.radius_excess[iy * nx], nx);
        ar.Array(&s.growth_rate[iy * nx], nx);
        ar.Array(&s.schur[iy * nx], nx);
        ar(outside[iy]);
      },
      progress ? ProgressCallback([&](size_t d, size_t t) { progress(d * nx, t * nx); })
               : ProgressCallback());
  long stable = 0;
  for (int v : s.schur) stable += v;
  for (long v : outside) s.outside_domain_points += v;
  const long classified = static_cast<long>(nx * ny) - s.outside_domain_points;
  s.stable_fraction = classified > 0 ? static_cast<double>(stable) / classified : 0.0;
  if (o.trace_boundary) {
    s.boundary = TraceBoundary(s.xs, s.ys, s.growth_rate, [&](double xv, double yv) {
      return EvaluateDigital(model, controller, o, xv, yv).growth_rate;
    });
  }
  s.message = fmt::format("{}x{} map of the digital loop's spectral radius over ({}, {}): stable "
                          "fraction {:.4f}, {} boundary points", nx, ny, ToString(o.x.parameter),
                          ToString(o.y.parameter), s.stable_fraction, s.boundary.size());
  if (s.outside_domain_points > 0) {
    s.message += fmt::format(", {} points with a delay over {:g} sample periods not classified",
                             s.outside_domain_points, limits::kMaxDelaySamples);
  }
  return s;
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
  if (o.Digital()) return DigitalStabilityMap(model, controller, o, std::move(s), progress);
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
    s.boundary = TraceBoundary(s.xs, s.ys, s.spectral_abscissa, [&](double xv, double yv) {
      return Evaluate(model, controller, o, xv, yv).abscissa;
    });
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
