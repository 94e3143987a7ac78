// The Jury (Schur-Cohn) test (digital.h): the roots of a real polynomial outside the unit circle,
// counted by the Schur-Cohn recursion, with its singular cases.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "wip/digital.h"
#include "wip/error.h"
#include "wip/linearize.h"

namespace wip {
namespace {

// |delta_j| below this fraction of a_0^2 + a_n^2 is a zero leading entry of the table: the
// recursion's rounding (a few ulps a row) is far below it, a root within ~1e-12 of the circle is not.
constexpr double kSingularDelta = 1e-12;
// A root this close to |z| = 1 is on the circle (a singular table's diagnosis).
constexpr double kOnCircle = 1e-7;

double MaxAbs(const std::vector<double>& a) {
  double m = 0.0;
  for (double x : a) m = std::max(m, std::fabs(x));
  return m;
}

}  // namespace

JuryResult Jury(const std::vector<double>& coefficients) {
  if (coefficients.empty() || coefficients.front() == 0.0) {
    throw invalid_argument("coefficients", "the leading coefficient must be non-zero");
  }
  for (double c : coefficients) RequireFinite("coefficients", c);
  JuryResult r;
  const int n = static_cast<int>(coefficients.size()) - 1;
  // a[i]: the coefficient of z^i of p_j, nominal degree n_j = n - j (a leading 0 is a root at
  // infinity, outside: the recursion counts it so).
  std::vector<double> a(coefficients.rbegin(), coefficients.rend());
  std::vector<double> deltas;  // delta_j
  bool singular = false;
  for (int nj = n; nj >= 1; --nj) {
    const double scale = MaxAbs(a);
    for (double& x : a) x /= scale;
    r.table.emplace_back(a.rbegin(), a.rend());
    const double a0 = a.front(), an = a.back();
    const double delta = a0 * a0 - an * an;
    deltas.push_back(delta);
    if (std::fabs(delta) <= kSingularDelta * (a0 * a0 + an * an) || (a0 == 0.0 && an == 0.0)) {
      singular = true;
      break;
    }
    // a0 p(z) - an p*(z): the z^n term cancels, the constant term is delta.
    std::vector<double> next(nj);
    for (int i = 0; i < nj; ++i) next[i] = a0 * a[i] - an * a[nj - i];
    a = std::move(next);
  }
  r.deltas = deltas;
  if (!singular) {
    // Back from p_n (degree 0: no roots inside): delta_j > 0 keeps the count inside, delta_j < 0
    // makes it n_j minus the next one's.
    int inside = 0;
    for (int j = static_cast<int>(deltas.size()) - 1; j >= 0; --j) {
      if (deltas[j] < 0.0) inside = (n - j) - inside;
    }
    r.outside_unit_circle = n - inside;
    r.schur_stable = r.outside_unit_circle == 0;
    return r;
  }
  r.singular = true;
  const auto roots = PolynomialRoots(coefficients);
  bool on_circle = false;
  for (const auto& z : roots) {
    if (std::abs(z) > 1.0 + kOnCircle) ++r.outside_unit_circle;
    if (std::fabs(std::abs(z) - 1.0) <= kOnCircle) on_circle = true;
  }
  r.singularity = on_circle ? JurySingularity::kRootOnCircle : JurySingularity::kZeroLeadingEntry;
  r.schur_stable = false;
  if (!on_circle) r.schur_stable = r.outside_unit_circle == 0;
  r.note = fmt::format("row {} of the table has a zero leading entry (|a0| = |an|): {}; the count "
                       "is taken from the computed roots", deltas.size() - 1,
                       on_circle ? "a root lies on the unit circle"
                                 : "no root lies on the circle, the product of that row's "
                                   "root moduli is 1");
  return r;
}

}  // namespace wip
