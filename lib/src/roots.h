// Private to lib/: the library's root finders. One bracketing finder, Boost's TOMS 748 algorithm,
// with one tolerance for every caller (equilibria's extrema, turning points, event times, folds,
// boundaries): the bracket shrinks to full double precision or the evaluation budget ends. One
// Newton iteration on an exact derivative (a SecondOrder or Jet evaluation), with a convergence
// test.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include <boost/math/tools/roots.hpp>

namespace wip::detail {

inline constexpr int kRootBits = 52;                     // bracket width ~ 2^-52 of the root
inline constexpr std::uintmax_t kRootEvaluations = 200;  // the most evaluations of f

struct Bracket {
  double lo, hi;  // lo <= root <= hi
  double mid() const { return 0.5 * (lo + hi); }
};

// The root of f between a and b, where fa = f(a) and fb = f(b) differ in sign (either may be 0);
// a and b may come in either order.
template <class F>
Bracket BracketRoot(F&& f, double a, double b, double fa, double fb) {
  if (b < a) {
    std::swap(a, b);
    std::swap(fa, fb);
  }
  boost::math::tools::eps_tolerance<double> tolerance(kRootBits);
  std::uintmax_t evaluations = kRootEvaluations;
  const auto br = boost::math::tools::toms748_solve(f, a, b, fa, fb, tolerance, evaluations);
  return {br.first, br.second};
}

inline constexpr int kNewtonIterations = 50;

struct NewtonResult {
  double x;
  bool converged;  // the last step was within 4 ulp of x and f(x) finite
  int iterations;
};

// Newton's method from x0 on `value_and_slope(x) -> {f(x), f'(x)}` (any pair-like with .first
// and .second). Stops when a step is within 4 ulp of x (converged), the slope vanishes or is not
// finite, x leaves [lo, hi], or after kNewtonIterations steps.
template <class F>
NewtonResult NewtonRoot(F&& value_and_slope, double x0, double lo, double hi) {
  double x = x0;
  for (int i = 1; i <= kNewtonIterations; ++i) {
    const auto [g, dg] = value_and_slope(x);
    if (!std::isfinite(g) || !std::isfinite(dg) || dg == 0.0) return {x, false, i};
    const double step = g / dg;
    x -= step;
    if (!(x >= lo && x <= hi)) return {x, false, i};
    if (std::fabs(step) <= 4.0 * std::numeric_limits<double>::epsilon() * std::fmax(1.0, std::fabs(x))) {
      return {x, true, i};
    }
  }
  return {x, false, kNewtonIterations};
}

}  // namespace wip::detail
