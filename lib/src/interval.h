// Outward-rounded interval arithmetic on doubles (Boost.Interval), for the certifying root
// searches (certify.h). A private header of the library and its tests: it includes Boost.
//
// Rounding: every operation is computed in the default round-to-nearest mode and its bounds are
// moved one ulp outward, so no FPU mode is ever switched (nothing for the optimiser to reorder).
// A round-to-nearest result is within half an ulp of the exact one, so the widened interval
// contains it. libm's sin and cos are within one ulp, and are widened by two (relative to the
// value: see interval_detail::sin below).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include <boost/numeric/interval.hpp>

#include "wip/certify.h"

namespace wip {
namespace interval_detail {

inline double Down(double x) { return std::nextafter(x, -std::numeric_limits<double>::infinity()); }
inline double Up(double x) { return std::nextafter(x, std::numeric_limits<double>::infinity()); }

struct OutwardRounding : boost::numeric::interval_lib::rounded_arith_exact<double> {
  double add_down(double x, double y) { return Down(x + y); }
  double add_up(double x, double y) { return Up(x + y); }
  double sub_down(double x, double y) { return Down(x - y); }
  double sub_up(double x, double y) { return Up(x - y); }
  double mul_down(double x, double y) { return Down(x * y); }
  double mul_up(double x, double y) { return Up(x * y); }
  double div_down(double x, double y) { return Down(x / y); }
  double div_up(double x, double y) { return Up(x / y); }
  double sqrt_down(double x) { return Down(std::sqrt(x)); }
  double sqrt_up(double x) { return Up(std::sqrt(x)); }
  double cos_down(double x) { return std::max(-1.0, Down(Down(std::cos(x)))); }
  double cos_up(double x) { return std::min(1.0, Up(Up(std::cos(x)))); }
};

using Policies = boost::numeric::interval_lib::policies<
    boost::numeric::interval_lib::save_state_nothing<OutwardRounding>,
    boost::numeric::interval_lib::checking_base<double>>;

}  // namespace interval_detail

using Interval = boost::numeric::interval<double, interval_detail::Policies>;

namespace interval_detail {

// sin and cos of an interval with a relative width: the value at each end, libm's within one ulp,
// widened by two ulps, and +-1 where an extremum may lie inside. Boost's own sin is cos(x - pi/2),
// about 7e-15 wide for every argument, so near 0 an enclosure of sin alpha held 0 over
// |alpha| < 2.5e-5 and a pitchfork's roots could not be told apart (issue 30 item 1). Found by
// argument-dependent lookup (OutwardRounding is a template argument of Interval) and preferred
// over Boost's templates as non-templates.
//
// Whether a point c + k period lies in [lo, hi] is decided with a margin of 1e-9 + 1e-13 |k|
// periods, above the rounding of pi, of the subtraction and of the division (about 5e-16 |k|), so
// that an extremum is never missed, at any argument: near one the enclosure takes +-1 a little
// early, which is safe.
inline bool MayHold(double lo, double hi, double c, double period) {
  const double k_lo = (lo - c) / period, k_hi = (hi - c) / period;
  const double margin = 1e-9 + 1e-13 * std::max(std::fabs(k_lo), std::fabs(k_hi));
  return std::ceil(k_lo - margin) <= std::floor(k_hi + margin);
}
template <typename F>
Interval TrigonometricEnclosure(const Interval& x, F f, double maximum_at, double minimum_at) {
  const double lo = x.lower(), hi = x.upper();
  const double two_pi = 2.0 * M_PI;
  // An empty or NaN argument stays so (certify.h's Finite then calls the cell unevaluable).
  if (std::isnan(lo) || std::isnan(hi)) return Interval::empty();
  if (!std::isfinite(lo) || !std::isfinite(hi) || hi - lo >= two_pi) return Interval(-1.0, 1.0);
  const double f_lo = f(lo), f_hi = f(hi);
  double down = Down(Down(std::min(f_lo, f_hi))), up = Up(Up(std::max(f_lo, f_hi)));
  if (MayHold(lo, hi, maximum_at, two_pi)) up = 1.0;
  if (MayHold(lo, hi, minimum_at, two_pi)) down = -1.0;
  return Interval(std::max(-1.0, down), std::min(1.0, up));
}

inline Interval sin(const Interval& x) {
  return TrigonometricEnclosure(x, [](double v) { return std::sin(v); }, M_PI / 2, -M_PI / 2);
}
inline Interval cos(const Interval& x) {
  return TrigonometricEnclosure(x, [](double v) { return std::cos(v); }, 0.0, M_PI);
}

}  // namespace interval_detail

inline Enclosure ToEnclosure(const Interval& x) { return {x.lower(), x.upper()}; }
inline Interval ToInterval(const Enclosure& x) { return Interval(x.lo, x.hi); }

}  // namespace wip
