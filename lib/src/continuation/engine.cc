// The pseudo-arclength engine: Euler predictor along the unit tangent, Newton corrector on the
// bordered system [F(z); t . (z - z0) - sigma] = 0, step-size control by the corrector's work,
// and the test functions' zeros located on the arclength (Keller; Kuznetsov, Elements of Applied
// Bifurcation Theory, section 10.2).
#include <algorithm>
#include <cmath>

#include "../roots.h"
#include "continuation_internal.h"

namespace wip::detail {
namespace {

inline constexpr int kCorrectorIterations = 12;
// Consecutive tangents further apart than this (cosine) mean a jump: the step is halved.
inline constexpr double kMinTangentCosine = 0.95;

bool Inside(const Vec& z, const TraceOptions& o) {
  for (int i = 0; i < z.size(); ++i) {
    if (!(z[i] >= o.lo[i] && z[i] <= o.hi[i])) return false;
  }
  return true;
}

// The signed distance of z to the box's nearest violated face (negative outside), and which face.
double BoxMargin(const Vec& z, const TraceOptions& o) {
  double margin = INFINITY;
  for (int i = 0; i < z.size(); ++i) margin = std::min({margin, z[i] - o.lo[i], o.hi[i] - z[i]});
  return margin;
}

std::vector<double> Evaluate(const std::vector<TestFunction>& tests, const Vec& z, const Vec& t) {
  std::vector<double> v;
  v.reserve(tests.size());
  for (const TestFunction& f : tests) v.push_back(f.value(z, t));
  return v;
}

// The point of the curve at arclength sigma from `from` along its tangent, with its tangent.
std::optional<CurveSample> PointAt(const CurveSystem& system, const CurveSample& from,
                                   double sigma) {
  const std::optional<Corrected> c = Correct(system, from.z, from.t, sigma);
  if (!c) return std::nullopt;
  const std::optional<Vec> t = Tangent(system, c->z, from.t);
  if (!t) return std::nullopt;
  return CurveSample{c->z, *t, {}, std::nullopt};
}

// The zero in (0, h] of a function of the arclength that changes sign there, by TOMS 748.
template <class F>
double LocateOnArc(F&& f, double h, double f0, double fh) {
  return BracketRoot(f, 0.0, h, f0, fh).mid();
}

}  // namespace

std::optional<Vec> Tangent(const CurveSystem& system, const Vec& z, const Vec& orient) {
  const int m = system.m;
  Vec f(m);
  Mat j(m, m + 1);
  system.evaluate(z, &f, &j);
  Mat a(m + 1, m + 1);
  a.topRows(m) = j;
  a.row(m) = orient.transpose();
  Vec rhs = Vec::Zero(m + 1);
  rhs[m] = 1.0;
  const Vec t = a.fullPivLu().solve(rhs);
  const double norm = t.norm();
  if (!std::isfinite(norm) || norm == 0.0) return std::nullopt;
  return t / norm;
}

std::optional<Corrected> Correct(const CurveSystem& system, const Vec& base, const Vec& t,
                                 double sigma) {
  const int m = system.m;
  Vec z = base + sigma * t;
  Vec f(m);
  Mat j(m, m + 1);
  for (int it = 1; it <= kCorrectorIterations; ++it) {
    system.evaluate(z, &f, &j);
    Mat a(m + 1, m + 1);
    a.topRows(m) = j;
    a.row(m) = t.transpose();
    Vec r(m + 1);
    r.head(m) = f;
    r[m] = t.dot(z - base) - sigma;
    const Vec dz = a.fullPivLu().solve(-r);
    if (!dz.allFinite()) return std::nullopt;
    z += dz;
    // Quadratic convergence: after a step of 1e-10 the error is of order 1e-20.
    if (dz.norm() <= 1e-10 * (1.0 + z.norm())) {
      system.evaluate(z, &f, &j);
      if (f.norm() <= system.tolerance * (1.0 + z.norm())) return Corrected{z, it};
    }
  }
  system.evaluate(z, &f, &j);
  if (f.allFinite() && f.norm() <= system.tolerance * (1.0 + z.norm())) {
    return Corrected{z, kCorrectorIterations};  // converged, if slowly (near a branch point)
  }
  return std::nullopt;
}

Trace TraceCurve(const CurveSystem& system, const Vec& z0, const Vec& orient,
                 const std::vector<TestFunction>& tests, const TraceOptions& o) {
  Trace trace;
  const std::optional<Vec> t0 = Tangent(system, z0, orient);
  if (!t0) {
    trace.message = "no tangent at the starting point (a singular point)";
    return trace;
  }
  CurveSample cur{z0, *t0, Evaluate(tests, z0, *t0), std::nullopt};
  trace.samples.push_back(cur);
  double h = std::min(o.initial_step, o.max_step);
  double travelled = 0.0;
  while (static_cast<int>(trace.samples.size()) < o.max_points) {
    const std::optional<Corrected> c = Correct(system, cur.z, cur.t, h);
    std::optional<Vec> t1;
    if (c) t1 = Tangent(system, c->z, cur.t);
    if (!c || !t1 || t1->dot(cur.t) < kMinTangentCosine) {
      h *= 0.5;
      if (h < o.min_step) {
        trace.message = "the step fell below min_step (a singular point or a sharp turn)";
        return trace;
      }
      continue;
    }
    CurveSample next{c->z, *t1, Evaluate(tests, c->z, *t1), std::nullopt};
    // Leaving the box: the end point is where the curve crosses the face (the step's end where
    // the corrector cannot reach the face).
    if (!Inside(next.z, o)) {
      const double m0 = BoxMargin(cur.z, o), m1 = BoxMargin(next.z, o);
      const double s = LocateOnArc(
          [&](double sg) {
            const auto p = PointAt(system, cur, sg);
            return p ? BoxMargin(p->z, o) : m1;
          },
          h, m0, m1);
      if (auto end = PointAt(system, cur, s)) {
        end->tests = Evaluate(tests, end->z, end->t);
        next = *end;
      }
      h = s;
      next.special = SpecialKind::kEnd;
    }
    // Special points between cur and next, in arclength order.
    std::vector<std::pair<double, CurveSample>> found;
    for (size_t i = 0; i < tests.size(); ++i) {
      const double a = cur.tests[i], b = next.tests[i];
      if (!(a * b < 0.0)) continue;  // a strict change of sign: an identically zero test is none
      const double s = LocateOnArc(
          [&](double sg) {
            const auto p = PointAt(system, cur, sg);
            return p ? tests[i].value(p->z, p->t) : b;
          },
          h, a, b);
      if (auto p = PointAt(system, cur, s)) {
        p->tests = Evaluate(tests, p->z, p->t);
        p->special = tests[i].kind;
        found.emplace_back(s, *p);
      }
    }
    std::sort(found.begin(), found.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    for (auto& [s, p] : found) trace.samples.push_back(p);
    trace.samples.push_back(next);
    travelled += h;
    if (next.special == SpecialKind::kEnd) {
      trace.message = "the branch left the range";
      return trace;
    }
    if (o.stop_when_closed && travelled > 4.0 * o.max_step &&
        (next.z - z0).norm() < 0.5 * h && next.t.dot(*t0) > 0.0) {
      trace.message = "the curve closed on itself";
      return trace;
    }
    cur = next;
    if (c->iterations <= 3) {
      h = std::min(1.5 * h, o.max_step);
    } else if (c->iterations > 6) {
      h *= 0.6;
    }
  }
  trace.message = "max_points reached";
  return trace;
}

}  // namespace wip::detail
