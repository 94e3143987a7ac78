// A closed interval of doubles: what a certified search proves a root lies in (certify.h), and how
// a curve encloses its height and slopes over an interval of beta (model.h). A ground header:
// it includes nothing, so the model does not receive the root certification.
#pragma once

namespace wip {

// A closed interval [lo, hi] of doubles.
struct Enclosure {
  double lo = 0.0;
  double hi = 0.0;
  double width() const { return hi - lo; }
  double mid() const { return 0.5 * (lo + hi); }
  bool contains(double x) const { return lo <= x && x <= hi; }
};

}  // namespace wip
