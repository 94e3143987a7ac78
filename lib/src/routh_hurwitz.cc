#include "wip/routh_hurwitz.h"

#include <algorithm>
#include <cmath>

#include "wip/error.h"

namespace wip {

RouthResult RouthHurwitz(const std::vector<double>& coefficients) {
  if (coefficients.empty() || coefficients[0] == 0.0) {
    throw invalid_argument("coefficients", "the leading coefficient must be non-zero");
  }
  for (double c : coefficients) RequireFinite("coefficients", c);
  std::vector<double> a = coefficients;
  if (a[0] < 0) {
    for (double& c : a) c = -c;
  }
  RouthResult r;
  const int n = static_cast<int>(a.size()) - 1;
  if (n == 0) {
    r.array = {{a[0]}};
    r.hurwitz = true;
    return r;
  }
  const int width = n / 2 + 1;
  double scale = 0.0;
  for (double c : a) scale = std::max(scale, std::fabs(c));
  const double tiny = 1e-12 * scale;  // a computed entry this small is a zero
  const double eps = 1e-9 * scale;    // the eps of the eps-method
  std::vector<std::vector<double>> rows(n + 1, std::vector<double>(width, 0.0));
  for (int j = 0; j <= n; ++j) rows[j % 2][j / 2] = a[j];
  for (int i = 0; i <= n; ++i) {
    if (i >= 2) {
      for (int j = 0; j + 1 < width; ++j) {
        const double pivot = rows[i - 1][0];
        rows[i][j] = (pivot * rows[i - 2][j + 1] - rows[i - 2][0] * rows[i - 1][j + 1]) / pivot;
      }
    }
    for (double& v : rows[i]) {
      if (std::fabs(v) < tiny) v = 0.0;
    }
    const bool all_zero =
        std::all_of(rows[i].begin(), rows[i].end(), [](double v) { return v == 0.0; });
    if (all_zero && i >= 1) {
      // Auxiliary polynomial from the row above (powers s^{n-i+1}, s^{n-i-1}, ...); its
      // derivative's coefficients replace the zero row.
      r.zero_row = true;
      const int degree = n - i + 1;
      for (int j = 0; j < width; ++j) {
        const int power = degree - 2 * j;
        rows[i][j] = power > 0 ? rows[i - 1][j] * power : 0.0;
      }
    }
    if (rows[i][0] == 0.0) {
      r.zero_first_element = true;
      rows[i][0] = eps;
    }
  }
  r.array = rows;
  for (int i = 1; i <= n; ++i) {
    if ((rows[i][0] > 0) != (rows[i - 1][0] > 0)) ++r.sign_changes;
  }
  // A zero row means roots symmetric about the origin: never strictly Hurwitz. An eps entry
  // means a root on or across the axis as eps -> 0+: not Hurwitz either.
  r.hurwitz = r.sign_changes == 0 && !r.zero_row && !r.zero_first_element;
  if (r.zero_row) r.note = "a row vanished: roots symmetric about the origin (on the axis or in "
                           "+- pairs)";
  else if (r.zero_first_element) r.note = "a first-column entry vanished: replaced by eps -> 0+";
  return r;
}

PidConditions PidStabilityConditions(const Model& model, const Gains& g) {
  g.Validate();
  const Coefficients& k = model.coefficients();
  PidConditions c;
  c.s = k.p + k.q;
  const double zeta = model.zeta();
  c.k1_min = (zeta / 2 + 1) / c.s;
  c.k3_max = g.k2 * (g.k1 * c.s - zeta / 2 - 1);
  c.k2_positive = g.k2 > 0;
  c.k1_above_min = g.k1 > c.k1_min;
  c.k3_positive = g.k3 > 0;
  c.k3_below_max = g.k3 < c.k3_max;
  c.hurwitz = c.k2_positive && c.k1_above_min && c.k3_positive && c.k3_below_max;
  c.paper_k3_max = g.k2 * c.s;
  c.paper_condition = c.s * g.k1 > zeta / 2 + 1 && g.k3 > 0 && g.k3 < c.paper_k3_max;
  c.paper_agrees = c.paper_condition == c.hurwitz;
  return c;
}

std::vector<double> PaperPidPolynomial(const PidConditions& c, const Gains& g, double zeta) {
  return {1.0, g.k2 * c.s, c.s - zeta / 2 - 1, g.k3 * c.s};
}

}  // namespace wip
