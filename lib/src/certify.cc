// Certified roots by interval arithmetic (certify.h): natural and centred interval forms exclude
// roots, the interval Newton operator proves and tightens single roots.
#include "wip/certify.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "interval.h"
#include "wip/error.h"
#include "wip/limits.h"

namespace wip {
namespace {

using boost::numeric::empty;
using boost::numeric::intersect;
using boost::numeric::norm;
using boost::numeric::overlap;
using boost::numeric::width;
using boost::numeric::zero_in;

// kOpenInNoise: open, and f at the cell's midpoint cannot be told from zero in double precision
// (the neighbourhood of a double root): bisecting further down to min_cell would not decide it.
// kOpenAtNoiseWidth: open, f(m)'s enclosure holds 0, and the cell is narrower than that
// enclosure's width over the slope bound: f changes over it by less than its evaluation hides, so
// bisection stops (a rule, not a proof: the cell is undecided).
// kUnevaluable: f overflowed or gave NaN on the cell: undecided at once (bisecting would not help).
enum class Outcome { kRootFree, kOneRoot, kOpen, kOpenInNoise, kOpenAtNoiseWidth, kUnevaluable };

// A cell of the search; `central` is [0, b] of an odd f, which holds the exact root 0.
struct Cell {
  Enclosure x;
  bool central = false;
};

class Certifier {
 public:
  Certifier(const EnclosedFunction& f, const CertifyOptions& o) : f_(f), o_(o) {}

  RootCertificate Run(double lo, double hi) {
    if (o_.odd && lo <= 0.0 && 0.0 <= hi) {
      RunOdd(lo, hi);
    } else {
      // A root exactly at an end is moved inside by starting a hair beyond it.
      Search(BeyondIfRoot(lo, -1.0, lo, hi), BeyondIfRoot(hi, 1.0, lo, hi), false);
    }
    Finish(lo, hi);
    return out_;
  }

 private:
  double BeyondIfRoot(double end, double direction, double lo, double hi) {
    const double margin = 1e-9 * std::max(1.0, std::max(std::fabs(lo), std::fabs(hi)));
    return MayVanishAt(end) ? end + direction * margin : end;
  }

  // An odd f: [0, R] searched, 0 decided by its own rule, every other result mirrored to [-R, 0]
  // (Finish keeps what meets [lo, hi]). The counts are those of the searched half.
  void RunOdd(double lo, double hi) {
    t0_ = Eval(Interval(0.0));
    const double r = std::max(-lo, hi);
    Search(0.0, BeyondIfRoot(r, 1.0, -r, r), true);
    const size_t roots = out_.roots.size(), undecided = out_.undecided.size();
    for (size_t i = 0; i < roots; ++i) {
      const CertifiedRoot& root = out_.roots[i];
      if (root.value == 0.0) continue;  // the exact root 0, listed once
      out_.roots.push_back({-root.value, {-root.enclosure.hi, -root.enclosure.lo}, root.isolated});
    }
    for (size_t i = 0; i < undecided; ++i) {
      const Enclosure& u = out_.undecided[i];
      if (u.lo < 0.0) continue;  // the central cell, already [-b, b]
      out_.undecided.push_back({-u.hi, -u.lo});
    }
  }

  // The cells of [a, b] (the first one central where `odd`), each with its share of max_cells.
  void Search(double a, double b, bool odd) {
    std::vector<double> points = {a};
    const double w0 = (b - a) / o_.initial_grid;
    for (int i = 1; i < o_.initial_grid; ++i) points.push_back(PartitionPoint(a + i * w0, w0));
    points.push_back(b);
    const long share = std::max(1L, o_.max_cells / o_.initial_grid);
    for (size_t i = 1; i < points.size(); ++i) {
      Refine({{points[i - 1], points[i]}, odd && i == 1}, share);
    }
  }

  // Depth-first bisection of one cell of the first partition within its budget.
  void Refine(const Cell& first, long budget) {
    std::vector<Cell> stack = {first};
    long examined = 0;
    while (!stack.empty()) {
      const Cell cell = stack.back();
      stack.pop_back();
      if (++examined > budget || ++examined_ > o_.max_cells) {
        Undecided(cell);
        continue;
      }
      CertifiedRoot root;
      const Outcome outcome = cell.central ? DecideCentral(cell.x) : Decide(cell.x, &root);
      switch (outcome) {
        case Outcome::kRootFree: ++out_.root_free_cells; break;
        case Outcome::kOneRoot:
          ++out_.root_cells;
          out_.roots.push_back(cell.central ? CertifiedRoot{0.0, {0.0, 0.0}, true} : root);
          break;
        case Outcome::kUnevaluable:
        case Outcome::kOpenAtNoiseWidth: Undecided(cell); break;
        case Outcome::kOpen:
        case Outcome::kOpenInNoise: Split(cell, outcome, &stack); break;
      }
    }
  }

  void Split(const Cell& cell, Outcome outcome, std::vector<Cell>* stack) {
    const Enclosure& x = cell.x;
    if (x.width() < o_.min_cell || (outcome == Outcome::kOpenInNoise && x.width() < o_.noise_cell)) {
      Undecided(cell);
      return;
    }
    const double m = PartitionPoint(x.mid(), x.width());
    if (!(m > x.lo && m < x.hi)) {  // a cell of a few ulps: it cannot be split
      Undecided(cell);
      return;
    }
    stack->push_back({{m, x.hi}, false});
    stack->push_back({{x.lo, m}, cell.central});
  }

  TaylorEnclosure Eval(const Interval& x) {
    ++out_.evaluations;
    return f_(ToEnclosure(x));
  }
  static bool Finite(const Enclosure& e) {
    return std::isfinite(e.lo) && std::isfinite(e.hi) && e.lo <= e.hi;
  }
  static bool Finite(const TaylorEnclosure& t) { return Finite(t.f) && Finite(t.df) && Finite(t.ddf); }
  // Whether f may vanish at x (or cannot be evaluated there).
  bool MayVanishAt(double x) {
    const Enclosure e = Eval(Interval(x)).f;
    return !Finite(e) || (e.lo <= 0.0 && 0.0 <= e.hi);
  }

  // p, or a point near it where f is proved nonzero, so that no root sits on a cell boundary.
  double PartitionPoint(double p, double width) {
    for (int k = 0; k < 6; ++k) {
      const double shift = (k % 2 ? -1.0 : 1.0) * ((k + 1) / 2) * 0.0618 * width;
      if (!MayVanishAt(p + shift)) return p + shift;
    }
    return p;
  }

  // The cell [0, b] of an odd f. f(0) = 0 exactly, and by the mean value theorem
  // f(x) = f'(0) x + f''(xi) x^2 / 2 with xi in [0, x]: f(x) / x lies in f'(0) + f''(X) X / 2, and
  // where that excludes 0 the only root of [0, b] is 0, a simple one. Where it holds 0 only because
  // f'(0)'s own enclosure does (a pitchfork, f'(0) = 0 to rounding), no narrower cell decides.
  Outcome DecideCentral(const Enclosure& cell) {
    const Interval X = ToInterval(cell);
    const TaylorEnclosure tx = Eval(X), &t0 = t0_;
    if (!Finite(tx) || !Finite(t0)) return Outcome::kUnevaluable;
    const Interval curvature = 0.5 * ToInterval(tx.ddf) * X;
    const Interval quotient = ToInterval(t0.df) + curvature;
    if (!zero_in(quotient)) return Outcome::kOneRoot;
    if (zero_in(ToInterval(t0.df)) && norm(curvature) <= width(ToInterval(t0.df))) {
      return Outcome::kOpenAtNoiseWidth;
    }
    return Outcome::kOpen;
  }

  Outcome Decide(const Enclosure& cell, CertifiedRoot* root) {
    const Interval X = ToInterval(cell);
    const double m = cell.mid();
    const TaylorEnclosure tx = Eval(X), tm = Eval(Interval(m));
    // An evaluation that overflowed or produced NaN proves nothing: the cell stays open.
    if (!Finite(tx) || !Finite(tm)) return Outcome::kUnevaluable;
    // f(X) by the natural and the centred (mean-value) forms.
    const Interval value = intersect(ToInterval(tx.f), ToInterval(tm.f) + ToInterval(tx.df) * (X - m));
    if (!zero_in(value)) return Outcome::kRootFree;
    const Interval slope =
        intersect(ToInterval(tx.df), ToInterval(tm.df) + ToInterval(tx.ddf) * (X - m));
    if (zero_in(slope)) {
      // A stopping rule, not a proof: f changes over the cell by at most width |f'|, so where that
      // is below the width of f(m)'s own enclosure, which holds 0, halves would not decide either.
      if (zero_in(ToInterval(tm.f)) && cell.width() * norm(slope) <= width(ToInterval(tm.f))) {
        return Outcome::kOpenAtNoiseWidth;
      }
      return zero_in(ToInterval(tm.f)) ? Outcome::kOpenInNoise : Outcome::kOpen;
    }
    // f is strictly monotone on X: the Newton operator holds every root of X.
    const Interval newton = m - ToInterval(tm.f) / slope;
    if (!overlap(newton, X)) return Outcome::kRootFree;
    const bool inside = newton.lower() > cell.lo && newton.upper() < cell.hi;
    if (!inside) {
      const Enclosure ea = Eval(Interval(cell.lo)).f, eb = Eval(Interval(cell.hi)).f;
      if (!Finite(ea) || !Finite(eb)) return Outcome::kUnevaluable;
      const Interval fa = ToInterval(ea), fb = ToInterval(eb);
      const bool same_sign = (fa.lower() > 0 && fb.lower() > 0) || (fa.upper() < 0 && fb.upper() < 0);
      if (same_sign) return Outcome::kRootFree;
      const bool opposite = (fa.upper() < 0 && fb.lower() > 0) || (fa.lower() > 0 && fb.upper() < 0);
      if (!opposite) return Outcome::kOpen;
    }
    *root = Tighten(intersect(newton, X), slope);
    return Outcome::kOneRoot;
  }

  // Interval Newton iterations on an enclosure of the single root until they stop shrinking it.
  CertifiedRoot Tighten(Interval y, const Interval& slope) {
    for (int i = 0; i < 64; ++i) {
      const double c = boost::numeric::median(y);
      const TaylorEnclosure ty = Eval(y), tc = Eval(Interval(c));
      if (!Finite(ty) || !Finite(tc)) break;
      const Interval d = intersect(intersect(ToInterval(ty.df), slope),
                                   ToInterval(tc.df) + ToInterval(ty.ddf) * (y - c));
      const Interval next = intersect(c - ToInterval(tc.f) / d, y);
      if (empty(next) || boost::numeric::width(next) >= boost::numeric::width(y)) break;
      y = next;
    }
    return {boost::numeric::median(y), ToEnclosure(y)};
  }

  // An undecided central cell [0, b] is [-b, b] around the exact root 0, which is listed.
  void Undecided(const Cell& cell) {
    if (!cell.central) return Undecided(cell.x);
    Undecided(Enclosure{-cell.x.hi, cell.x.hi});
    out_.roots.push_back({0.0, {0.0, 0.0}, false});
  }
  void Undecided(const Enclosure& cell) {
    ++out_.undecided_cells;
    out_.undecided.push_back(cell);
  }

  bool RootBetween(double a, double b) const {
    for (const CertifiedRoot& r : out_.roots) {
      if (r.enclosure.hi >= a && r.enclosure.lo <= b) return true;
    }
    return false;
  }

  // The roots whose enclosure meets [lo, hi] (the search reached a hair beyond it), sorted.
  void Finish(double lo, double hi) {
    out_.roots.erase(std::remove_if(out_.roots.begin(), out_.roots.end(),
                                    [&](const CertifiedRoot& r) {
                                      return r.enclosure.hi < lo || r.enclosure.lo > hi;
                                    }),
                     out_.roots.end());
    std::sort(out_.roots.begin(), out_.roots.end(),
              [](const CertifiedRoot& x, const CertifiedRoot& y) { return x.value < y.value; });
    std::sort(out_.undecided.begin(), out_.undecided.end(),
              [](const Enclosure& x, const Enclosure& y) { return x.lo < y.lo; });
    std::vector<Enclosure> merged;
    for (const Enclosure& e : out_.undecided) {
      if (e.hi < lo || e.lo > hi) continue;
      // Undecided cells of one cluster (a double root's neighbourhood, cut by root-free cells)
      // are reported as one enclosure; never across a proved root.
      if (!merged.empty() && e.lo - merged.back().hi <= std::max(merged.back().width(), e.width()) &&
          !RootBetween(merged.back().hi, e.lo)) {
        merged.back().hi = std::max(merged.back().hi, e.hi);
      } else {
        merged.push_back(e);
      }
    }
    out_.undecided = std::move(merged);
  }

  const EnclosedFunction& f_;
  const CertifyOptions& o_;
  RootCertificate out_;
  long examined_ = 0;
  TaylorEnclosure t0_;  // f at 0, for the central cells of an odd f
};

}  // namespace

void CertifyOptions::Validate() const {
  if (initial_grid < 1 || initial_grid > 1000000) {
    throw invalid_argument("initial_grid", fmt::format("initial_grid = {} is out of range: "
                                                       "allowed 1 to 1000000", initial_grid));
  }
  if (!(min_cell > 0.0) || !std::isfinite(min_cell)) {
    throw invalid_argument("min_cell", fmt::format("min_cell = {:g} is out of range: allowed a "
                                                   "finite number > 0", min_cell));
  }
  if (!(noise_cell > 0.0) || !std::isfinite(noise_cell)) {
    throw invalid_argument("noise_cell", fmt::format("noise_cell = {:g} is out of range: allowed "
                                                     "a finite number > 0", noise_cell));
  }
  limits::RequireCount("max_cells", max_cells, 1, limits::kMaxRootCells);  // bounded work
}

Enclosure UndecidedCellAround(const RootCertificate& c, double x) {
  for (const Enclosure& u : c.undecided) {
    if (u.contains(x)) return u;
  }
  return {x, x};
}

bool HoldsARoot(const RootCertificate& c, const Enclosure& cell) {
  return std::any_of(c.roots.begin(), c.roots.end(),
                     [&](const CertifiedRoot& r) { return cell.contains(r.value); });
}

double Polish(const Enclosure& enclosure, double start,
              const std::function<std::pair<double, double>(double)>& value_and_slope) {
  // Not roots.h NewtonRoot: this Newton keeps the iterate of smallest |f| and stops when an
  // iterate repeats, so that a root at 0 polishes to 0 exactly, not to within 4 ulp of 1.
  double best = start, best_value = std::fabs(value_and_slope(start).first), x = start;
  for (int i = 0; i < 8 && best_value > 0.0; ++i) {
    const auto [f, df] = value_and_slope(x);
    const double next = x - f / df;
    if (!(next >= enclosure.lo && next <= enclosure.hi) || next == x) break;
    x = next;
    const double v = std::fabs(value_and_slope(x).first);
    if (v < best_value) {
      best = x;
      best_value = v;
    }
  }
  return best;
}

RootCertificate CertifyRoots(const EnclosedFunction& f, double lo, double hi,
                             const CertifyOptions& options) {
  options.Validate();
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi) || !std::isfinite(hi - lo)) {
    throw invalid_argument("range", fmt::format("range = [{:g}, {:g}] is out of range: allowed "
                                                "finite LO < HI with a finite width", lo, hi));
  }
  return Certifier(f, options).Run(lo, hi);
}

}  // namespace wip
