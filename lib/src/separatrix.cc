#include "wip/separatrix.h"

#include <algorithm>
#include <cmath>

#include <boost/math/quadrature/tanh_sinh.hpp>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/minima.hpp>

#include "roots.h"
#include <fmt/format.h>

#include "wip/equilibria.h"
#include "wip/error.h"
#include "wip/limits.h"
#include "wip/invariants.h"
#include "wip/simulate.h"

namespace wip {

std::string_view ToString(SeparatrixKind kind) { return NameIn(kSeparatrixKindNames, kind); }

void SeparatrixOptions::Validate() const {
  RequireMagnitude("range", lo, limits::kMaxAngle);  // bounded work: the scan is linear in the width
  RequireMagnitude("range", hi, limits::kMaxAngle);
  if (!(lo < hi)) throw invalid_argument("range", "range is empty: allowed LO < HI");
  // Bounded work: the turning point is sought in steps of 1e-2 up to search_limit.
  RequireInRange("search_limit", search_limit, 0.0, limits::kMaxAngle, false, true);
  limits::RequireCount("curve_points", curve_points, 4, limits::kMaxCurvePoints);
  RequireInRange("manifold_offset", manifold_offset, 0.0, 1e-2, false, true);
  RequireInRange("rtol", rtol, 1e-15, 1.0, true, false);
  RequireInRange("atol", atol, 1e-300, 1.0, true, true);
  RequirePositive("sample_spacing", sample_spacing);
}

namespace {

double Kinetic(const Model& m, double alpha) {  // 1 + (zeta/2) sin^2 th
  const double s = std::sin(alpha - m.coefficients().sigma * m.eps());
  return 1.0 + 0.5 * m.zeta() * s * s;
}

// The w(alpha) = (level - V)/K whose square root is alpha' on the level set.
struct LevelSet {
  const Model& m;
  const Gains& g;
  double level;
  double w(double alpha) const { return (level - Potential(m, g, alpha)) / Kinetic(m, alpha); }
};

// The first alpha beyond `from` (in direction dir) where V(alpha) = level, scanning up to `limit`.
bool FindTurningPoint(const Model& m, const Gains& g, double level, double from, double dir,
                      double limit, double* turning) {
  const double step = 1e-2;
  double a = from, va = Potential(m, g, a) - level;
  for (double travelled = 0.0; travelled < limit; travelled += step) {
    const double b = a + dir * step;
    const double vb = Potential(m, g, b) - level;
    if (va < 0 && vb >= 0) {
      auto f = [&](double x) { return Potential(m, g, x) - level; };
      *turning = detail::BracketRoot(f, a, b, va, vb).mid();
      return true;
    }
    a = b;
    va = vb;
  }
  return false;
}

SeparatrixLoop MakeLoop(const Model& m, const Gains& g, double saddle, double center,
                        double other, double other_level, const SeparatrixOptions& o) {
  SeparatrixLoop loop;
  loop.saddle = saddle;
  loop.level = Potential(m, g, saddle);
  const double dir = center > saddle ? 1.0 : -1.0;
  const double scale = std::max(1.0, std::fabs(loop.level));
  if (std::fabs(other_level - loop.level) <= 1e-12 * scale) {
    loop.closes = true;  // heteroclinic: the curve ends at the other saddle
    loop.turning_point = other;
  } else if (other_level > loop.level) {
    loop.closes = FindTurningPoint(m, g, loop.level, center, dir, std::fabs(other - center),
                                   &loop.turning_point);
  } else {
    loop.closes = FindTurningPoint(m, g, loop.level, other, dir, o.search_limit,
                                   &loop.turning_point);
  }
  if (!loop.closes) return loop;
  loop.closes_in_range = loop.turning_point >= o.lo && loop.turning_point <= o.hi;
  const LevelSet ls{m, g, loop.level};
  const double a = std::min(saddle, loop.turning_point), b = std::max(saddle, loop.turning_point);
  boost::math::quadrature::tanh_sinh<double> quad(12);
  auto speed = [&](double x) { return std::sqrt(std::max(0.0, ls.w(x))); };
  loop.area = 2.0 * quad.integrate(speed, a, b);
  // Largest |alpha'|: maximise w on the loop's alpha-range (Brent, then a fine check).
  auto neg = [&](double x) { return -ls.w(x); };
  double best_x = 0.5 * (a + b), best_w = ls.w(best_x);
  const int n = 200;
  for (int i = 1; i < n; ++i) {
    const double x = a + (b - a) * i / n;
    if (ls.w(x) > best_w) {
      best_w = ls.w(x);
      best_x = x;
    }
  }
  const double h = (b - a) / n;
  const auto r = boost::math::tools::brent_find_minima(neg, std::max(a, best_x - h),
                                                       std::min(b, best_x + h), 52);
  loop.alpha_dot_max = std::sqrt(std::max(0.0, -r.second));
  return loop;
}

}  // namespace

double LevelSetSpeed(const Model& model, const Gains& gains, double level, double alpha) {
  const double w = LevelSet{model, gains, level}.w(alpha);
  return w < 0 ? -1.0 : std::sqrt(w);
}

StableBranch TraceStableBranch(const Model& model, const Controller& controller, double saddle,
                               const std::array<double, 2>& direction,
                               const std::array<double, 2>& escape, double tau_max,
                               const SeparatrixOptions& o) {
  o.Validate();
  // Backward in time: x(tau) = alpha(-tau) solves the reduced equation with k2 -> -k2, because the
  // equation is even in alpha' but for the k2 alpha' of h (ERRATA.md 2.3); its x' = -alpha'.
  Controller reversed = controller;
  reversed.gains.k2 = -controller.gains.k2;
  reversed.wheel_speed_limit.reset();
  State start;
  start.alpha = saddle + o.manifold_offset * direction[0];
  start.alpha_dot = -o.manifold_offset * direction[1];
  SimulateOptions so;
  so.method = Method::kDopri5;  // dense output: the samples cost no extra steps
  so.equations = Equations::kReduced;
  so.rtol = o.rtol;
  so.atol = o.atol;
  so.detect_fall = false;  // the escape interval's ends stop it instead
  so.thresholds = {{kAlpha, escape[0], -1, true}, {kAlpha, escape[1], +1, true}};
  so.tau_end = tau_max;
  so.target_alpha = saddle;
  so.caught_radius = 1e-300;
  // Traced once for the escape time, then sampled on a grid that ends there (bounded memory).
  const SimulateSummary first = Simulate(model, reversed, start, so);
  StableBranch b;
  b.escaped = first.termination == Termination::kThreshold;
  b.tau = first.tau_final;
  so.tau_end = std::max(first.tau_final, 1e-3);
  // At most 2e5 samples (a long trace on a side without a saddle is sampled more coarsely).
  so.dt_out = std::max(std::min(o.sample_spacing, so.tau_end / 4), so.tau_end / 2e5);
  const SimulateSummary traced = Simulate(model, reversed, start, so);
  b.points.push_back({saddle, 0.0});
  for (const Sample& p : traced.trajectory) b.points.push_back({p.state.alpha, -p.state.alpha_dot});
  b.points.push_back({traced.final.alpha, -traced.final.alpha_dot});
  return b;
}

SeparatrixSummary TraceSeparatrix(const Model& model, const Gains& gains_in,
                                  const SeparatrixOptions& o) {
  o.Validate();
  gains_in.Validate();
  if (!model.is_straight()) {
    throw invalid_argument("surface", "separatrices need a straight path: allowed --surface flat or incline");
  }
  Gains gains = gains_in;
  gains.k2 = 0.0;
  gains.k3 = 0.0;
  Controller conservative;
  conservative.gains = gains;
  SeparatrixSummary s;
  EquilibriaOptions eo;
  eo.lo = o.lo;
  eo.hi = o.hi;
  const auto eqs = FindEquilibria(model, conservative, eo).equilibria;
  // The center nearest upright, and the saddles on either side of it.
  int ci = -1;
  for (int i = 0; i < static_cast<int>(eqs.size()); ++i) {
    if (eqs[i].type == EquilibriumType::kCenter &&
        (ci < 0 || std::fabs(eqs[i].alpha) < std::fabs(eqs[ci].alpha))) {
      ci = i;
    }
  }
  if (ci < 0 || ci == 0 || ci + 1 == static_cast<int>(eqs.size()) ||
      eqs[ci - 1].type != EquilibriumType::kSaddle || eqs[ci + 1].type != EquilibriumType::kSaddle) {
    s.message = "no center between two saddles: the controller catches no region (k1 below the "
                "threshold, or past the fold)";
    return s;
  }
  s.center = eqs[ci].alpha;
  const double left = eqs[ci - 1].alpha, right = eqs[ci + 1].alpha;
  const double e_left = Potential(model, gains, left), e_right = Potential(model, gains, right);
  s.loops.push_back(MakeLoop(model, gains, left, s.center, right, e_right, o));
  s.loops.push_back(MakeLoop(model, gains, right, s.center, left, e_left, o));
  const bool heteroclinic =
      std::fabs(e_left - e_right) <= 1e-12 * std::max(1.0, std::fabs(e_left));
  // The bounding curve: the loop of the saddle with the lower level (Theorem 2).
  const int bi = e_left <= e_right ? 0 : 1;
  SeparatrixLoop& bound = s.loops[bi];
  bound.bounds_region = true;
  s.kind = heteroclinic ? SeparatrixKind::kHeteroclinic : SeparatrixKind::kHomoclinic;
  s.saddles = heteroclinic ? std::vector<double>{left, right} : std::vector<double>{bound.saddle};
  s.level = bound.level;
  s.area = bound.area;
  s.alpha_dot_max = bound.alpha_dot_max;
  s.alpha_range = {std::min(bound.saddle, bound.turning_point),
                   std::max(bound.saddle, bound.turning_point)};

  // (a) The level set as a closed curve: upper branch left to right, lower branch back.
  const LevelSet ls{model, gains, s.level};
  const double a = s.alpha_range[0], b = s.alpha_range[1];
  for (int i = 0; i <= o.curve_points; ++i) {
    const double x = a + (b - a) * 0.5 * (1 - std::cos(M_PI * i / o.curve_points));
    // alpha' = 0 at the saddle and the turning point by definition (the level's root, not a
    // rounding-level w there).
    const bool end = i == 0 || i == o.curve_points;
    s.curve.push_back({x, end ? 0.0 : std::sqrt(std::max(0.0, ls.w(x)))});
  }
  for (int i = o.curve_points - 1; i >= 1; --i) s.curve.push_back({s.curve[i][0], -s.curve[i][1]});
  s.curve.push_back(s.curve.front());

  // (b) The unstable manifold of the bounding saddle, towards the center, to the turning point.
  const auto jac = ReducedJacobian(model, conservative, bound.saddle, 0.0, 0.0);
  const double lambda = std::sqrt(std::max(0.0, jac[1][0]));  // [[0, 1], [G'/a, 0]]
  const double dir = s.center > bound.saddle ? 1.0 : -1.0;
  const double norm = std::hypot(1.0, lambda);
  State start;
  start.alpha = bound.saddle + dir * o.manifold_offset / norm;
  start.alpha_dot = dir * o.manifold_offset * lambda / norm;
  SimulateOptions so;
  so.method = Method::kRk78;
  so.equations = Equations::kReduced;
  so.rtol = o.rtol;
  so.atol = o.atol;
  so.detect_fall = false;  // manifold tracing does not stop at the fall threshold
  so.dt_out = o.sample_spacing;
  so.tau_end = 1e3;
  so.target_alpha = s.center;
  so.caught_radius = 1e-300;
  so.thresholds.push_back({kAlphaDot, 0.0, dir > 0 ? -1 : +1, true});
  if (heteroclinic) so.thresholds.push_back({kAlpha, bound.turning_point, dir > 0 ? +1 : -1, true});
  // Trace once to find when the manifold reaches alpha' = 0, then again on a grid that ends
  // exactly there, so that Simpson's rule covers the whole half loop.
  SimulateSummary traced = Simulate(model, conservative, start, so);
  const double tau_turn = traced.tau_final;
  const int intervals = 2 * std::max(50, static_cast<int>(std::ceil(tau_turn / o.sample_spacing / 2)));
  so.dt_out = tau_turn / intervals;
  so.tau_end = tau_turn;
  so.thresholds.clear();
  traced = Simulate(model, conservative, start, so);
  // Green's theorem: the enclosed area is 2 |int alpha' dalpha| = 2 int alpha'^2 dtau over the
  // half loop (the k2 = 0 flow is reversible).
  const auto& tr = traced.trajectory;
  double integral = 0.0;
  auto f = [&](size_t i) { return tr[i].state.alpha_dot * tr[i].state.alpha_dot; };
  const size_t n = std::min(tr.size() - 1, static_cast<size_t>(intervals)) & ~size_t{1};
  for (size_t i = 0; i + 2 <= n; i += 2) {
    const double h = tr[i + 1].tau - tr[i].tau;
    integral += h / 3.0 * (f(i) + 4 * f(i + 1) + f(i + 2));
  }
  for (size_t i = n; i + 1 < tr.size(); ++i) {
    integral += 0.5 * (tr[i + 1].tau - tr[i].tau) * (f(i) + f(i + 1));
  }
  s.area_trajectory = 2.0 * integral;
  for (const Sample& p : tr) {
    const double e = ConservationLaw(model, gains, p.state.alpha, p.state.alpha_dot);
    const double dv = -StationaryFunction(model, gains, p.state.alpha);
    const double grad = std::hypot(dv, 2.0 * Kinetic(model, p.state.alpha) * p.state.alpha_dot);
    s.level_drift = std::max(s.level_drift, std::fabs(e - s.level));
    if (grad > 1e-3) s.agreement = std::max(s.agreement, std::fabs(e - s.level) / grad);
    s.trajectory.push_back({p.state.alpha, p.state.alpha_dot});
  }
  s.message = fmt::format("{} separatrix at level {:.12g}, area {:.12g} (quadrature) / {:.12g} "
                          "(trajectory)", ToString(s.kind), s.level, s.area, s.area_trajectory);
  return s;
}

}  // namespace wip
