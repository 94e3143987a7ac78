#include "wip/uneven.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include "roots.h"
#include <ceres/jet.h>
#include <fmt/format.h>

#include "interval.h"
#include "wip/certify.h"
#include "wip/dynamics.h"
#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/limits.h"
#include "wip/simulate.h"

namespace wip {

void UnevenOptions::Validate() const {
  RequireMagnitude("beta", beta_lo, 1e4);
  RequireMagnitude("beta", beta_hi, 1e4);
  if (!(beta_lo < beta_hi)) throw invalid_argument("beta", "beta range is empty: allowed LO:HI with LO < HI");
  limits::RequireCount("grid", grid, 2, limits::kMaxSweepSteps);
  RequireInRange("perturbation", perturbation, 1e-12, 1e-1, true, true);
  limits::RequireRunLength("tau", tau);
}

namespace {
// What a refusal for want of a curve allows: the curve ground and its path, given together.
std::string CurveMention() {
  return Together({FieldMention("surface", {"curve"}), FieldMention("curve", {"bumps:AMP,WAVENUMBER"})});
}

template <typename T>
void Demands(const Flow& f, double alpha_s, double h, const T& beta, T* B, T* W) {
  using std::cos;
  using std::sin;
  T z, zp;
  detail::PathSlope(*f.curve, beta, &z, &zp);
  const T th = alpha_s - f.sigma * z;
  *B = (-f.gamma * sin(z) + f.c_b * h) / ((f.zeta + 2.0) * f.rho);
  *W = (StickAlphaDdot(f, alpha_s, h) - f.rho * cos(th) * *B) / (f.sigma * f.rho * zp * sin(th));
}

// A root search: certified where f has enclosures, else a sign-change scan that proves nothing.
struct Found {
  std::vector<double> roots;
  std::vector<Enclosure> enclosures;  // of certified roots, parallel to roots
  std::vector<Enclosure> undecided;
  bool certified = false;
};

// f encloses (value, slope, curvature); point gives (value, slope) in double precision.
Found Certified(const EnclosedFunction& f,
                const std::function<std::pair<double, double>(double)>& point, double lo,
                double hi, int grid) {
  CertifyOptions o;
  o.initial_grid = std::max(grid, 1);
  const RootCertificate c = CertifyRoots(f, lo, hi, o);
  Found out;
  for (const CertifiedRoot& r : c.roots) {
    out.roots.push_back(Polish(r.enclosure, r.value, point));
    out.enclosures.push_back(r.enclosure);
  }
  out.undecided = c.undecided;
  out.certified = c.certified();
  return out;
}

template <typename F>
Found Scanned(F f, double lo, double hi, int n) {
  Found out;
  double a = lo, fa = f(a);
  for (int i = 1; i <= n; ++i) {
    const double b = lo + (hi - lo) * i / n, fb = f(b);
    if (fa == 0.0) out.roots.push_back(a);
    if ((fa < 0 && fb > 0) || (fa > 0 && fb < 0)) {
      out.roots.push_back(detail::BracketRoot(f, a, b, fa, fb).mid());
    }
    a = b;
    fa = fb;
  }
  out.enclosures.assign(out.roots.size(), Enclosure{});
  return out;
}

}  // namespace

CurveConditionValue CurveCondition(const Model& model, const Gains& gains, double alpha_s,
                                   double beta) {
  if (model.curve() == nullptr) {
    throw invalid_choice("surface", "the curve condition needs a curve: allowed " + CurveMention());
  }
  using Jet = ceres::Jet<double, 1>;
  const double h = gains.h0 + gains.k1 * alpha_s;
  Jet B, W;
  Demands<Jet>(Flow::Of(model, ControllerWith(gains)), alpha_s, h, Jet(beta, 0), &B, &W);
  return {beta, B.a, W.a, W.v[0] - 2.0 * B.a};
}

namespace {

// A rest point at the tilt alpha_s and wheel angle b: its linearization in (alpha, alpha', beta,
// beta') by Jets, and the full nonlinear model's run from a small offset that confirms it.
RestPoint AnalyseRestPoint(const Model& model, const Controller& controller, double alpha_s,
                           double b, const Enclosure& enclosure, bool certified,
                           const UnevenOptions& o) {
  RestPoint r;
  r.beta = b;
  r.enclosure = enclosure;
  r.certified = certified;
  r.z = model.curve()->z(b);
  // Linearization of the full model in (alpha, alpha', beta, beta') at the rest point.
  using Jet = ceres::Jet<double, kFullDim>;
  Jet y[kFullDim] = {Jet(alpha_s, 0), Jet(0.0, 1), Jet(b, 2), Jet(0.0, 3), Jet(0.0, 4)};
  Jet f[kFullDim];
  Controller pd = controller;
  pd.gains.k3 = 0.0;
  FullRhs<Jet>(Flow::Of(model, pd), y, f);
  Eigen::Matrix4d J;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) J(i, j) = f[i].v[j];
  }
  Eigen::EigenSolver<Eigen::Matrix4d> es(J, false);
  r.stable = true;
  for (int i = 0; i < 4; ++i) {
    r.eigenvalues.push_back(es.eigenvalues()[i]);
    if (!(es.eigenvalues()[i].real() < -1e-12)) r.stable = false;
  }
  // Confirm with the full nonlinear model from a small offset: the deviation must shrink
  // (stable) or grow (unstable) between the first and the last tenth of a run long enough
  // for the linear rate to show (5 e-foldings of the fastest mode, within [tau, 25 tau]).
  double max_re = -std::numeric_limits<double>::infinity();
  for (const auto& l : r.eigenvalues) max_re = std::max(max_re, l.real());
  SimulateOptions so;
  so.method = Method::kRk78;
  so.rtol = 1e-11;
  so.atol = 1e-13;
  so.tau_end = std::clamp(5.0 / std::max(std::fabs(max_re), 1e-12), o.tau, 25 * o.tau);
  so.dt_out = so.tau_end / 1000;
  so.detect_fall = true;
  State start{alpha_s + o.perturbation, 0.0, b + o.perturbation, 0.0, 0.0};
  const SimulateSummary run = Simulate(model, pd, start, so);
  double first = 0.0, last = 0.0;
  const size_t n = run.trajectory.size();
  for (size_t i = 0; i < n; ++i) {
    const State& q = run.trajectory[i].state;
    const double d = std::fabs(q.alpha - alpha_s) + std::fabs(q.beta - b);
    r.simulated_deviation = std::max(r.simulated_deviation, d);
    if (i < n / 10) first = std::max(first, d);
    if (i >= n - n / 10) last = std::max(last, d);
  }
  if (run.termination != Termination::kReachedEnd) {
    r.simulated_deviation = std::numeric_limits<double>::infinity();
    last = r.simulated_deviation;
  }
  r.simulation_confirms = r.stable ? last < first : last > first;
  return r;
}

// The rolling motion at constant tilt alpha_s: the largest |C(beta)| over the grid, away from the
// points where z' sin th = 0 and W is singular (within 1e-3 of its largest size on the grid);
// `evaluated` counts the finite values.
double MovingConditionMax(const Model& model, const Gains& g, double alpha_s,
                          const UnevenOptions& o, int* evaluated) {
  const Coefficients& k = model.coefficients();
  const Curve& curve = *model.curve();
  double worst = 0.0;
  auto denominator = [&](double b) {
    return std::fabs(curve.z_prime(b) * std::sin(alpha_s - k.sigma * curve.z(b)));
  };
  double largest = 0.0;
  for (int i = 0; i <= o.grid; ++i) {
    largest = std::max(largest, denominator(o.beta_lo + (o.beta_hi - o.beta_lo) * i / o.grid));
  }
  for (int i = 0; i <= o.grid && largest > 0.0; ++i) {
    const double b = o.beta_lo + (o.beta_hi - o.beta_lo) * i / o.grid;
    if (denominator(b) < 1e-3 * largest) continue;
    const CurveConditionValue c = CurveCondition(model, g, alpha_s, b);
    if (std::isfinite(c.condition)) {
      worst = std::max(worst, std::fabs(c.condition));
      ++*evaluated;
    }
  }
  return worst;
}

}  // namespace

UnevenSummary AnalyseUnevenGround(const Model& model, const Controller& controller,
                                  const UnevenOptions& o) {
  o.Validate();
  controller.Validate();
  RequireIdealTorque(controller, "uneven");  // the reduced flow: no motor
  if (model.curve() == nullptr) {
    throw invalid_choice("surface", "uneven-ground analysis needs a curve: allowed " + CurveMention());
  }
  // Bounded work: every period holds rest points, each confirmed by a run.
  const double periods = std::fabs(model.curve()->wavenumber) * (o.beta_hi - o.beta_lo) / (2 * M_PI);
  if (periods > limits::kMaxCurvePeriods) {
    throw invalid_argument("beta", fmt::format("beta = {:g}:{:g} spans {:.4g} periods of {}: allowed at "
                                               "most {:g}, a window of width <= {:.6g}", o.beta_lo,
                                               o.beta_hi, periods, model.curve()->description,
                                               limits::kMaxCurvePeriods,
                                               limits::kMaxCurvePeriods * 2 * M_PI /
                                                   std::fabs(model.curve()->wavenumber)));
  }
  const Coefficients& k = model.coefficients();
  const Gains& g = controller.gains;
  UnevenSummary s;
  // Tilts that balance the body with the wheel at rest: the zeros of the blocked wheel's
  // g(a) = sin a - c_a (h0 + k1 a).
  const Flow flow = Flow::Of(model, controller);
  const Found tilts = Certified(
      [flow](const Enclosure& e) {
        const SecondOrder<Interval> t = BlockedWheelTaylor(flow, ToInterval(e));
        return TaylorEnclosure{ToEnclosure(t.value), ToEnclosure(t.first), ToEnclosure(t.second)};
      },
      [&flow](double a) {
        const SecondOrder<double> t = BlockedWheelTaylor(flow, a);
        return std::make_pair(t.value, t.first);
      },
      -M_PI / 2 + 1e-9, M_PI / 2 - 1e-9, 64);
  s.tilts = tilts.roots;
  s.tilt_enclosures = tilts.enclosures;
  s.undecided = tilts.undecided;
  if (s.tilts.empty()) {
    s.certified = tilts.certified;
    if (!tilts.certified) {
      s.message = "no tilt proved to balance the body with the wheel at rest; the search left "
                  "undecided cells";
      return s;
    }
    s.message = "no tilt balances the body with the wheel at rest";
    return s;
  }
  s.alpha_s = *std::min_element(s.tilts.begin(), s.tilts.end(),
                                [](double x, double y) { return std::fabs(x) < std::fabs(y); });
  s.holding_torque = g.h0 + g.k1 * s.alpha_s;
  const Curve& curve = *model.curve();
  const double target = k.c_b * s.holding_torque / k.gamma;  // sin z(beta*) must equal this
  // ... enclosed over the tilt's enclosure, so that the rest points' proofs hold for the exact tilt.
  const size_t tilt = static_cast<size_t>(
      std::find(s.tilts.begin(), s.tilts.end(), s.alpha_s) - s.tilts.begin());
  const Interval tilt_range = ToInterval(s.tilt_enclosures[tilt]);
  const Interval target_range =
      Interval(k.c_b) * (Interval(g.h0) + Interval(g.k1) * tilt_range) / Interval(k.gamma);
  // Rest points: S(beta) = sin z(beta) - target, S' = cos z z', S'' = cos z z'' - sin z z'^2.
  const bool enclosed = curve.z_enclosure && curve.z_prime_enclosure && curve.z_second_enclosure;
  // |target| > 1 for every tilt in its enclosure: no rest point, proved.
  const bool no_rest_point = target_range.lower() > 1.0 || target_range.upper() < -1.0;
  bool rest_certified = enclosed || no_rest_point;
  if (!no_rest_point) {
    const Interval t = target_range;
    const Found found =
        enclosed ? Certified(
                       [&curve, t](const Enclosure& e) {
                         const Interval z = ToInterval(curve.z_enclosure(e));
                         const Interval z1 = ToInterval(curve.z_prime_enclosure(e));
                         const Interval z2 = ToInterval(curve.z_second_enclosure(e));
                         return TaylorEnclosure{ToEnclosure(sin(z) - t), ToEnclosure(cos(z) * z1),
                                                ToEnclosure(cos(z) * z2 - sin(z) * z1 * z1)};
                       },
                       [&](double b) {
                         return std::make_pair(std::sin(curve.z(b)) - target,
                                               std::cos(curve.z(b)) * curve.z_prime(b));
                       },
                       o.beta_lo, o.beta_hi, o.grid)
                 : Scanned([&](double b) { return std::sin(curve.z(b)) - target; }, o.beta_lo,
                           o.beta_hi, o.grid);
    rest_certified = rest_certified && found.certified;
    s.undecided.insert(s.undecided.end(), found.undecided.begin(), found.undecided.end());
    for (size_t i = 0; i < found.roots.size(); ++i) {
      const double b = found.roots[i];
      s.rest_points.push_back(AnalyseRestPoint(model, controller, s.alpha_s, b, found.enclosures[i], enclosed, o));
    }
  }
  int evaluated = 0;
  s.moving_condition_max = MovingConditionMax(model, g, s.alpha_s, o, &evaluated);
  s.certified = tilts.certified && rest_certified;
  s.moving_condition_holds = evaluated > 0 && s.moving_condition_max < 1e-9;
  const long stable = std::count_if(s.rest_points.begin(), s.rest_points.end(),
                                    [](const RestPoint& r) { return r.stable; });
  s.message = fmt::format("tilt {:.10g}: {} rest points in [{:g}, {:g}], {} stable; rolling at "
                          "constant tilt {} (max |C| = {:.3g})", s.alpha_s, s.rest_points.size(),
                          o.beta_lo, o.beta_hi, stable,
                          s.moving_condition_holds ? "possible" : "impossible",
                          s.moving_condition_max);
  return s;
}

}  // namespace wip
