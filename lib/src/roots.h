// Private to lib/: the library's one bracketing root finder, Boost's TOMS 748 algorithm, with one
// tolerance for every caller (equilibria's extrema, turning points, event times, folds, boundaries):
// the bracket shrinks to full double precision or the evaluation budget ends.
#pragma once

#include <cstdint>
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

}  // namespace wip::detail
