// Certified roots by interval arithmetic (certify.h): natural and centred interval forms exclude
// roots, the interval Newton operator proves and tightens single roots.
#include "wip/certify.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "wip/error.h"
#include "wip/limits.h"
#include "wip/interval.h"

namespace wip {
namespace {

using boost::numeric::empty;
using boost::numeric::intersect;
using boost::numeric::overlap;
using boost::numeric::zero_in;

// kOpenInNoise: open, and f at the cell's midpoint cannot be told from zero in double precision
// (the neighbourhood of a double root): bisecting further down to min_cell would not decide it.
// kUnevaluable: f overflowed or gave NaN on the cell: undecided at once (bisecting would not help).
enum class Outcome { kRootFree, kOneRoot, kOpen, kOpenInNoise, kUnevaluable };

class Certifier {
 public:
  Certifier(const EnclosedFunction& f, const CertifyOptions& o) : f_(f), o_(o) {}

  RootCertificate Run(double lo, double hi) {
    // A root exactly at an end is moved inside by starting a hair beyond it.
    const double margin = 1e-9 * std::max(1.0, std::max(std::fabs(lo), std::fabs(hi)));
    const double a = MayVanishAt(lo) ? lo - margin : lo;
    const double b = MayVanishAt(hi) ? hi + margin : hi;
    std::vector<double> points = {a};
    const double w0 = (b - a) / o_.initial_grid;
    for (int i = 1; i < o_.initial_grid; ++i) points.push_back(PartitionPoint(a + i * w0, w0));
    points.push_back(b);
    std::vector<Enclosure> stack;
    for (size_t i = points.size() - 1; i > 0; --i) stack.push_back({points[i - 1], points[i]});
    long examined = 0;
    while (!stack.empty()) {
      const Enclosure cell = stack.back();
      stack.pop_back();
      if (++examined > o_.max_cells) {
        Undecided(cell);
        continue;
      }
      CertifiedRoot root;
      const Outcome outcome = Decide(cell, &root);
      switch (outcome) {
        case Outcome::kRootFree: ++out_.root_free_cells; break;
        case Outcome::kOneRoot:
          ++out_.root_cells;
          if (root.enclosure.hi >= lo && root.enclosure.lo <= hi) out_.roots.push_back(root);
          break;
        case Outcome::kUnevaluable: Undecided(cell); break;
        case Outcome::kOpen:
        case Outcome::kOpenInNoise:
          if (cell.width() < o_.min_cell ||
              (outcome == Outcome::kOpenInNoise && cell.width() < o_.noise_cell)) {
            Undecided(cell);
            break;
          }
          const double m = PartitionPoint(cell.mid(), cell.width());
          if (!(m > cell.lo && m < cell.hi)) {  // a cell of a few ulps: it cannot be split
            Undecided(cell);
            break;
          }
          stack.push_back({m, cell.hi});
          stack.push_back({cell.lo, m});
          break;
      }
    }
    Finish(lo, hi);
    return out_;
  }

 private:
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
    if (zero_in(slope)) return zero_in(ToInterval(tm.f)) ? Outcome::kOpenInNoise : Outcome::kOpen;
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

  void Finish(double lo, double hi) {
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
