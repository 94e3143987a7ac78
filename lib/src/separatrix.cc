#include "wip/separatrix.h"

#include <algorithm>
#include <tuple>
#include <cmath>
#include <utility>
#include <vector>

#include <boost/math/quadrature/tanh_sinh.hpp>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/minima.hpp>

#include "integrate/adaptive.h"
#include "roots.h"
#include <fmt/format.h>

#include "wip/equilibria.h"
#include "wip/error.h"
#include "wip/field_mention.h"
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
  for (double v : sample_alpha) RequireFinite("sample_alpha", v);
  for (double v : sample_alpha_dot) RequireFinite("sample_alpha_dot", v);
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

namespace {

// The reduced PD flow backward in time with the Green integral as a third state. x(tau) =
// alpha(-tau) solves the reduced equation with k2 -> -k2, because the equation is even in alpha'
// but for the k2 alpha' of h (ERRATA.md 2.3); its x' = -alpha'. In the original plane the point
// is (x, -x'), and G = 1/2 int (alpha dalpha' - alpha' dalpha) outward along the branch has
// G' = -1/2 (x x'' - x'^2): the integrand of the area, integrated with the state by the same
// steps and tolerances, so that the area is as accurate as the curve.
using GreenState = std::array<double, 3>;
struct GreenSystem {
  Flow flow;  // of the reversed controller
  WIP_ALWAYS_INLINE void operator()(const GreenState& y, GreenState& dydt, double /*tau*/) const {
    dydt[0] = y[1];
    dydt[1] = ReducedAlphaDdot(flow, y[0], y[1], 0.0);
    dydt[2] = -0.5 * (y[0] * dydt[1] - y[1] * y[1]);
  }
};

// A line x[index] = value that a branch gets a sample on, and whether the branch stops there
// (direction: +1 rising through it, -1 falling, 0 either).
struct Line {
  int index;
  double value;
  int direction;
  bool stop;
};

// The branch's samples: every spacing in tau (at most kMaxSamples of them, the spacing doubled as
// often as needed) and one on each line it crosses, at the crossing located on the interpolant
// (at most kMaxSamples crossings).
class BranchSampler {
 public:
  BranchSampler(double spacing, std::vector<Line> lines, StableBranch* b)
      : spacing_(spacing), lines_(std::move(lines)), b_(b) {}

  // Samples from the saddle: the saddle and the start are no regular samples.
  void Add(const std::array<double, 2>& point, double green) { Add({point[0], -point[1], green}, -1); }

  template <typename Interpolate>
  bool AfterStep(double t0, const GreenState& x0, double t1, const GreenState& x1,
                 Interpolate&& interpolate) {
    std::vector<std::tuple<double, GreenState, bool>> found;  // crossings in this step: time, state, stop
    double t_stop = t1;
    for (const Line& l : lines_) {
      const double g0 = x0[l.index] - l.value, g1 = x1[l.index] - l.value;
      const bool up = g0 < 0.0 && g1 >= 0.0, down = g0 > 0.0 && g1 <= 0.0;
      if (!(l.direction >= 0 && up) && !(l.direction <= 0 && down)) continue;
      const double t = detail::LocateEvent<GreenState>(
          [&l](const GreenState& y) { return y[l.index] - l.value; }, t0, t1, g0, g1, interpolate);
      GreenState y;
      interpolate(t, y);
      y[l.index] = l.value;  // on the line exactly: a window's clipping then cuts at this sample
      if (l.stop && t <= t_stop) {
        t_stop = t;
        b_->escaped = true;
      }
      found.push_back({t, y, l.stop});
    }
    std::sort(found.begin(), found.end(),
              [](const auto& a, const auto& c) { return std::get<0>(a) < std::get<0>(c); });
    auto next = found.begin();
    for (double t = next_ * spacing_; t <= t_stop; t = ++next_ * spacing_) {
      for (; next != found.end() && std::get<0>(*next) < t; ++next) Add(std::get<1>(*next), -1, std::get<2>(*next));
      GreenState y;
      interpolate(t, y);
      Add(y, next_);
    }
    for (; next != found.end() && std::get<0>(*next) <= t_stop; ++next) {
      Add(std::get<1>(*next), -1, std::get<2>(*next));
    }
    b_->tau = t_stop;
    return b_->escaped;
  }

 private:
  static constexpr long kMaxSamples = 200000;
  // index: the regular sample's multiple of the spacing, -1 for the others.
  void Add(const GreenState& y, long index, bool stop = false) {
    // Crossings are bounded too: a branch that winds many times through a sample line keeps its
    // first kMaxSamples crossings, and the regular samples give the curve past them; the crossing
    // that ends the branch on a window line is always kept (the window's clipping cuts there).
    if (index < 0 && !stop && ++crossings_ > kMaxSamples) return;
    b_->points.push_back({y[0], -y[1]});
    b_->green.push_back(y[2]);
    index_.push_back(index);
    if (index >= 0 && ++count_ > kMaxSamples) Thin();
  }
  // Drops the regular samples at odd multiples of the spacing and doubles it (right after the
  // regular sample next_ was added: the next one is then next_ / 2 + 1 of the new spacing).
  void Thin() {
    size_t kept = 0;
    count_ = 0;
    for (size_t i = 0; i < index_.size(); ++i) {
      const long k = index_[i];
      if (k >= 0 && k % 2 != 0) continue;
      b_->points[kept] = b_->points[i];
      b_->green[kept] = b_->green[i];
      index_[kept++] = k < 0 ? -1 : k / 2;
      if (k >= 0) ++count_;
    }
    b_->points.resize(kept);
    b_->green.resize(kept);
    index_.resize(kept);
    spacing_ *= 2.0;
    next_ /= 2;
  }
  double spacing_;
  std::vector<Line> lines_;
  StableBranch* b_;
  long next_ = 1;  // the next regular sample is at next_ * spacing_
  long count_ = 0;
  long crossings_ = 0;
  std::vector<long> index_;
};

}  // namespace

StableBranch TraceStableBranch(const Model& model, const Controller& controller, double saddle,
                               const std::array<double, 2>& direction,
                               const std::array<double, 2>& escape, double tau_max,
                               const SeparatrixOptions& o) {
  o.Validate();
  Controller reversed = controller;
  reversed.gains.k2 = -controller.gains.k2;
  const GreenSystem system{Flow::Of(model, reversed)};
  // From the saddle to the start, the chord: its Green term 1/2 (alpha_s b0 - a0 0) is the arc's
  // to O(offset^3).
  const double b0 = o.manifold_offset * direction[1];
  GreenState x{saddle + o.manifold_offset * direction[0], -b0, 0.5 * saddle * b0};
  StableBranch b;
  std::vector<Line> lines{{0, escape[0], -1, true}, {0, escape[1], +1, true}};
  for (double v : o.sample_alpha) lines.push_back({0, v, 0, false});
  for (double v : o.sample_alpha_dot) lines.push_back({1, -v, 0, false});  // x' = -alpha'
  BranchSampler sampler(o.sample_spacing, std::move(lines), &b);
  sampler.Add({saddle, 0.0}, 0.0);
  sampler.Add({x[0], b0}, x[2]);
  detail::Dopri5<GreenState> stepper(o.atol, o.rtol);
  detail::StepState st;
  st.dt = 1e-3;
  st.max_steps = 50'000'000;
  double t = 0.0;
  detail::Integrate(stepper, system, t, x, tau_max, st,
                    [&sampler](double t0, const GreenState& x0, double t1, const GreenState& x1,
                               auto&& interpolate) { return sampler.AfterStep(t0, x0, t1, x1, interpolate); });
  if (!b.escaped) b.tau = t;
  return b;
}

namespace {
// The index of the center nearest upright among the equilibria (-1 when none): the one whose
// neighbours, if saddles, bound the caught region.
int CenterNearestUpright(const std::vector<Equilibrium>& eqs) {
  int ci = -1;
  for (int i = 0; i < static_cast<int>(eqs.size()); ++i) {
    if (eqs[i].type == EquilibriumType::kCenter &&
        (ci < 0 || std::fabs(eqs[i].alpha) < std::fabs(eqs[ci].alpha))) {
      ci = i;
    }
  }
  return ci;
}
}  // namespace

SeparatrixSummary TraceSeparatrix(const Model& model, const Gains& gains_in,
                                  const SeparatrixOptions& o) {
  o.Validate();
  gains_in.Validate();
  if (!model.is_straight()) {
    throw invalid_choice("surface", "separatrices need a straight path: allowed " +
                                    FieldMention("surface", {"flat", "incline"}));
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
  const int ci = CenterNearestUpright(eqs);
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
