// Outward-rounded interval arithmetic on doubles (Boost.Interval), for the certifying root
// searches (certify.h). Internal to the library and its tests: it includes Boost.
//
// Rounding: every operation is computed in the default round-to-nearest mode and its bounds are
// moved one ulp outward, so no FPU mode is ever switched (nothing for the optimiser to reorder).
// A round-to-nearest result is within half an ulp of the exact one, so the widened interval
// contains it. libm's sin and cos are within one ulp, and are widened by two.
#pragma once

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

inline Enclosure ToEnclosure(const Interval& x) { return {x.lower(), x.upper()}; }
inline Interval ToInterval(const Enclosure& x) { return Interval(x.lo, x.hi); }

}  // namespace wip
