// The first Lyapunov coefficient at a Hopf point (Kuznetsov, Elements of Applied Bifurcation
// Theory, 3rd ed., eq. 3.20, as MATCONT's nf_H computes it): the multilinear forms B and C of the
// reduced flow come exactly from third-order Taylor numbers (second_order.h ThirdOrder) seeded
// along real directions, complexified by polarisation.
#include <cmath>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "continuation_internal.h"
#include "wip/error.h"

namespace wip::detail {
namespace {

using CVec = Eigen::VectorXcd;
using CMat = Eigen::MatrixXcd;

// The reduced flow at x0 + t u to third order in t: D^k F(x0)[u, ..., u], k = 1..3.
struct Directional {
  const Flow& flow;
  const std::array<double, 3>& x0;
  int n;
  // D^order F(x0)[u]^order for order 1, 2 or 3.
  Vec Along(const Vec& u, int order) const {
    ThirdOrder y[3], dy[3];
    for (int i = 0; i < 3; ++i) y[i] = ThirdOrder(x0[i], i < n ? u[i] : 0.0, 0.0, 0.0);
    ReducedRhs(flow, y, dy);
    Vec out(n);
    for (int i = 0; i < n; ++i) {
      out[i] = order == 1 ? dy[i].first : order == 2 ? dy[i].second : dy[i].third;
    }
    return out;
  }
  // B(a, b) = (D^2[a + b] - D^2[a - b]) / 4 for real a, b.
  Vec B(const Vec& a, const Vec& b) const { return 0.25 * (Along(a + b, 2) - Along(a - b, 2)); }
  // B(u, v) for complex u, v, bilinear (no conjugation).
  CVec B(const CVec& u, const CVec& v) const {
    const Vec ur = u.real(), ui = u.imag(), vr = v.real(), vi = v.imag();
    const Vec re = B(ur, vr) - B(ui, vi), im = B(ur, vi) + B(ui, vr);
    return re.cast<std::complex<double>>() + std::complex<double>(0, 1) * im.cast<std::complex<double>>();
  }
  // C(q, q, qbar) for q = a + i b: C(a,a,a) + C(a,b,b) + i (C(a,a,b) + C(b,b,b)), the mixed terms
  // from D^3[a + b] + D^3[a - b] = 2 C(a,a,a) + 6 C(a,b,b) and their difference 6 C(a,a,b) +
  // 2 C(b,b,b).
  CVec CqqQbar(const CVec& q) const {
    const Vec a = q.real(), b = q.imag();
    const Vec aaa = Along(a, 3), bbb = Along(b, 3);
    const Vec plus = Along(a + b, 3), minus = Along(a - b, 3);
    const Vec abb = (plus + minus - 2.0 * aaa) / 6.0;
    const Vec aab = (plus - minus - 2.0 * bbb) / 6.0;
    const Vec re = aaa + abb, im = aab + bbb;
    return re.cast<std::complex<double>>() + std::complex<double>(0, 1) * im.cast<std::complex<double>>();
  }
};

// The eigenvector of m for the eigenvalue nearest `target`.
CVec EigenvectorNear(const CMat& m, std::complex<double> target, std::complex<double>* value) {
  Eigen::ComplexEigenSolver<CMat> solver(m, true);
  int best = 0;
  for (int i = 1; i < m.rows(); ++i) {
    if (std::abs(solver.eigenvalues()[i] - target) < std::abs(solver.eigenvalues()[best] - target)) {
      best = i;
    }
  }
  *value = solver.eigenvalues()[best];
  return solver.eigenvectors().col(best);
}

}  // namespace

HopfNormalForm HopfNormalFormOf(const Flow& flow, const std::array<double, 3>& x, int n) {
  const Directional d{flow, x, n};
  Mat a(n, n);
  for (int c = 0; c < n; ++c) a.col(c) = d.Along(Vec::Unit(n, c), 1);
  const CMat ac = a.cast<std::complex<double>>();
  // omega from the eigenvalue of largest imaginary part.
  Eigen::ComplexEigenSolver<CMat> solver(ac, false);
  double omega = 0.0;
  for (int i = 0; i < n; ++i) omega = std::max(omega, solver.eigenvalues()[i].imag());
  if (!(omega > 0.0)) {
    throw invalid_argument("hopf", "no pair of complex eigenvalues at this equilibrium: the first "
                                   "Lyapunov coefficient needs a Hopf point");
  }
  const std::complex<double> i1(0.0, 1.0);
  std::complex<double> lq, lp;
  CVec q = EigenvectorNear(ac, i1 * omega, &lq);
  CVec p = EigenvectorNear(ac.transpose(), -i1 * omega, &lp);
  q /= q.norm();                 // <q, q> = 1
  p /= std::conj(p.dot(q));      // <p, q> = conj(p)^T q = 1 (Eigen's dot conjugates p)
  const CVec bqq = d.B(q, q), bqqbar = d.B(q, CVec(q.conjugate()));
  const CVec s = ac.fullPivLu().solve(bqqbar);                                    // A^-1 B(q, qbar)
  const CVec r = (2.0 * i1 * omega * CMat::Identity(n, n) - ac).fullPivLu().solve(bqq);
  const std::complex<double> sum =
      p.dot(d.CqqQbar(q)) - 2.0 * p.dot(d.B(q, s)) + p.dot(d.B(CVec(q.conjugate()), r));
  HopfNormalForm nf;
  nf.omega = omega;
  nf.lyapunov_coefficient = sum.real() / (2.0 * omega);
  for (int k = 0; k < n; ++k) {
    nf.q.push_back(q[k]);
    nf.p.push_back(p[k]);
  }
  return nf;
}

}  // namespace wip::detail

namespace wip {

HopfNormalForm HopfCoefficients(const Model& model, const Gains& gains, double alpha, double A) {
  RequireFinite("alpha", alpha);
  RequireFinite("A", A);
  if (!model.is_straight() || model.is_soft()) {
    throw invalid_argument("surface", fmt::format("surface = {}: the Hopf normal form needs the "
                                                  "smooth flow of a straight rigid path: allowed "
                                                  "flat, incline", SurfaceName(model.surface())));
  }
  const bool pid = gains.k3 != 0.0;
  const Flow flow = Flow::Of(model, ControllerWith(gains));
  return detail::HopfNormalFormOf(flow, {alpha, 0.0, pid ? A : 0.0}, pid ? 3 : 2);
}

}  // namespace wip
