// Certified roots of a smooth scalar function on an interval, by interval arithmetic: every cell
// of the search range is proved root-free, proved to hold exactly one root (interval Newton, or
// a strict sign change of a strictly monotone function), or reported undecided with its interval
// (a tangency at a fold, a double root, roots closer than the finest cell). No cell is dropped.
#pragma once

#include <functional>
#include <utility>
#include <vector>

#include "wip/enclosure.h"

namespace wip {

// Enclosures of f, f' and f'' over an interval x: the function a certification needs.
struct TaylorEnclosure {
  Enclosure f, df, ddf;
};
using EnclosedFunction = std::function<TaylorEnclosure(const Enclosure& x)>;

// A cell is open while neither proof applies: f may vanish on it and f' may vanish on it.
struct CertifyOptions {
  int initial_grid = 64;       // cells of the first partition of [lo, hi]
  double min_cell = 1e-12;     // a cell narrower than this that is still open is undecided
  double noise_cell = 1e-6;    // ... and one narrower than this where f(mid) may be zero
  long max_cells = 2000000;    // cells examined at most; the rest are reported undecided
  // f(-x) = -f(x) exactly (G on flat ground with h0 = 0; the blocked wheel with h0 = 0): 0 is an
  // exact root, whatever the enclosures say. The search then covers [0, max(-lo, hi)] and mirrors
  // it, and decides 0's isolation from f'(0) and f'' near 0 (a pitchfork's triple root is listed,
  // not lost in the enclosures' width).
  bool odd = false;
  void Validate() const;       // throws wip::invalid_argument naming the field
};

struct CertifiedRoot {
  double value = 0.0;      // the enclosure's midpoint (Polish gives the double-precision root)
  Enclosure enclosure;     // exactly one root of f lies in it
  // false only for the exact root 0 of an odd f whose neighbourhood stayed undecided (f'(0) may
  // vanish: a triple root at a pitchfork); that neighbourhood is in RootCertificate::undecided.
  bool isolated = true;
};

struct RootCertificate {
  std::vector<CertifiedRoot> roots;   // sorted, pairwise disjoint
  std::vector<Enclosure> undecided;   // sorted, adjacent undecided cells merged
  long root_free_cells = 0;
  long root_cells = 0;
  long undecided_cells = 0;
  long evaluations = 0;
  bool certified() const { return undecided.empty(); }
};

// All roots of f in [lo, hi], each proved unique in its enclosure, and the cells where no proof was
// found. A root exactly at lo or hi is found (the search starts a hair outside the range and keeps
// the roots whose enclosure meets it). A cell is not bisected below the width at which f's own
// enclosure, over its slope bound, hides any change of f (a stopping rule: it is undecided there),
// and each cell of the first partition has its share of max_cells, so one cell cannot swallow the
// range. With `odd` the counts are those of the half searched.
RootCertificate CertifyRoots(const EnclosedFunction& f, double lo, double hi,
                             const CertifyOptions& options = {});

// The undecided cell of c that holds x (the neighbourhood of a non-isolated root), or [x, x].
Enclosure UndecidedCellAround(const RootCertificate& c, double x);
// Whether `cell` holds one of c's roots (an undecided cell around the exact root 0 of an odd f).
bool HoldsARoot(const RootCertificate& c, const Enclosure& cell);

// The double-precision root in a certified enclosure: Newton on the function's double evaluation
// (value, slope) from `start`, kept inside the enclosure, the iterate of smallest |f| returned.
double Polish(const Enclosure& enclosure, double start,
              const std::function<std::pair<double, double>(double)>& value_and_slope);

}  // namespace wip
