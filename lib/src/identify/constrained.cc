// The constrained problem of a fit (shooting.h): the continuity defects held to zero rather
// than weighted, its Gauss-Newton polish from the penalised solution and its covariance, both on
// the linearization Ceres evaluates (shooting.cc's LinearizeProblem).
#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "identify/shooting.h"

namespace wip::identify_detail {
namespace {

// The constrained problem's KKT matrix K = [[D^T D, C^T], [C, 0]] over the columns [F, N] and the
// defects, sparse (a data row touches theta and one node), and its sparse LU: K [d; mu] =
// [-D^T r; -c] is the Gauss-Newton step, and the leading block of K^-1 is the covariance
// Z (Z^T D^T D Z)^-1 Z^T of any basis Z of C's null space. (Eliminating the later nodes through
// C_N instead, Z = [I; -C_N^-1 C_F], multiplies the flow's transition matrices along a log: an
// open-loop unstable replay overflows.)
struct Kkt {
  Eigen::SparseMatrix<double> D;  // [D_F D_N]
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  long n = 0, m = 0;
};
bool Factor(const LinearizedProblem& l, Kkt* k) {
  const long q = l.DF.cols();
  k->n = q + l.DN.cols();
  k->m = l.CN.rows();
  std::vector<Eigen::Triplet<double>> t;
  const auto add = [&t](const Eigen::SparseMatrix<double>& a, long row, long col, bool transposed) {
    for (long j = 0; j < a.outerSize(); ++j) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(a, j); it; ++it) {
        if (transposed) t.emplace_back(col + it.col(), row + it.row(), it.value());
        else t.emplace_back(row + it.row(), col + it.col(), it.value());
      }
    }
  };
  add(l.DF, 0, 0, false);
  add(l.DN, 0, q, false);
  k->D.resize(l.DF.rows(), k->n);
  k->D.setFromTriplets(t.begin(), t.end());
  t.clear();
  const Eigen::SparseMatrix<double> Dt = k->D.transpose();
  add(Eigen::SparseMatrix<double>(Dt * k->D), 0, 0, false);
  for (const auto& [C, col] : {std::pair{&l.CF, 0L}, std::pair{&l.CN, q}}) {
    add(*C, k->n, col, false);
    add(*C, k->n, col, true);
  }
  Eigen::SparseMatrix<double> K(k->n + k->m, k->n + k->m);
  K.setFromTriplets(t.begin(), t.end());
  k->lu.compute(K);
  return k->lu.info() == Eigen::Success;
}

// The largest eigenvalue of a symmetric positive semi-definite operator by 50 power iterations.
template <typename Apply>
double LargestEigenvalue(long n, const Apply& apply) {
  Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0).normalized();
  double lambda = 0.0;
  for (int i = 0; i < 50; ++i) {
    const Eigen::VectorXd w = apply(v);
    lambda = w.norm();
    if (!(lambda > 0.0) || !std::isfinite(lambda)) return lambda;
    v = w / lambda;
  }
  return lambda;
}

}  // namespace

// Gauss-Newton steps of the constrained problem (min |r + D d|^2 with c + C d = 0), from the
// solution of the penalised one: they remove what the defects' finite weight left, so that the
// estimates are those of the continuous trajectory however many segments. Bounds are not active
// there (the estimates are far inside them).
void ConstrainedGaussNewton(ShootingProblem* problem, const Data& data, std::vector<double>* theta,
                            Shooting* s, int steps) {
  // A step moves from the penalised optimum to the constrained one, so the penalised cost may
  // rise; a step is kept where the residuals stay finite and the data's cost |r|^2 does not grow
  // by more than 1% (a diverging step does); otherwise it is undone and the polish stops.
  std::vector<double> theta_before;
  std::vector<std::vector<Vec<double>>> nodes_before;
  double data_cost_before = HUGE_VAL;
  for (int step = 0; step <= steps; ++step) {
    if (data.cancel != nullptr && data.cancel->Stopped()) return;
    std::optional<LinearizedProblem> l = LinearizeProblem(problem, data, theta, s);
    const double data_cost = l ? l->r.squaredNorm() : HUGE_VAL;
    const bool better = l && std::isfinite(data_cost) && l->c.allFinite() &&
                        data_cost <= 1.01 * data_cost_before;
    if (!better) {
      if (step > 0) {
        *theta = theta_before;
        s->nodes = nodes_before;
      }
      return;
    }
    if (step == steps) return;
    Kkt k;
    if (!Factor(*l, &k)) return;
    Eigen::VectorXd rhs(k.n + k.m);
    rhs << -(k.D.transpose() * l->r), -l->c;
    const Eigen::VectorXd sol = k.lu.solve(rhs);
    Eigen::VectorXd d(static_cast<long>(l->place.size()));
    for (size_t i = 0; i < l->place.size(); ++i) d(static_cast<long>(i)) = sol(l->place[i]);
    if (!d.allFinite()) return;
    theta_before = *theta;
    nodes_before = s->nodes;
    data_cost_before = data_cost;
    long at = 0;
    if (!data.layout.physical.empty()) {
      for (int i = 0; i < data.layout.theta_size(); ++i) (*theta)[static_cast<size_t>(i)] += d(at++);
    }
    const int tangent = data.layout.integral ? kFullDim : kFullDim - 1;
    for (auto& nodes : s->nodes) {
      for (Vec<double>& node : nodes) {
        for (int k = 0; k < tangent; ++k) node[static_cast<size_t>(k)] += d(at++);
      }
    }
    // The estimates stay in their domains (a step outside is undone at the next evaluation).
    for (size_t i = 0; i < data.layout.physical.size(); ++i) {
      const auto [lo, hi] = DomainOf(data.layout.physical[i]);
      (*theta)[i] = std::clamp((*theta)[i], lo, hi);
    }
    const double scale = 1.0 + Eigen::Map<const Eigen::VectorXd>(theta->data(), static_cast<long>(theta->size())).norm();
    if (d.norm() < 1e-14 * scale) return;
  }
}

// The covariance of the estimates under the continuity constraints: Cov = Z (Z^T D^T D Z)^-1 Z^T
// (the Gauss-Newton covariance of the constrained least squares problem, as in Bock's multiple
// shooting), the leading block of K^-1; only its block of the free variables F is formed (fit.cc
// reads no other), by q solves with K's LU, 16 columns at a time. The defects' own weight does
// not enter, so the covariance is that of the continuous trajectory however many segments; one
// segment gives (D^T D)^-1. None when Z_o^T D^T D Z_o (Z_o orthonormal) is singular to working
// precision: its smallest eigenvalue is 1/lambda_max(Cov), its largest at most lambda_max(D^T D),
// both by power iteration.
std::optional<Eigen::MatrixXd> ConstrainedCovariance(ShootingProblem* problem, const Data& data,
                                                     std::vector<double>* theta, Shooting* s) {
  const std::optional<LinearizedProblem> l = LinearizeProblem(problem, data, theta, s);
  if (!l) return std::nullopt;
  Kkt k;
  if (!Factor(*l, &k)) return std::nullopt;
  const long q = l->DF.cols(), size = k.n + k.m;
  const double cov_max = LargestEigenvalue(k.n, [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(size);
    rhs.head(k.n) = v;
    return Eigen::VectorXd(k.lu.solve(rhs).head(k.n));
  });
  const double dtd_max = LargestEigenvalue(k.n, [&](const Eigen::VectorXd& v) {
    return Eigen::VectorXd(k.D.transpose() * (k.D * v));
  });
  if (!std::isfinite(cov_max) || !std::isfinite(dtd_max) || !(1.0 / cov_max > 1e-14 * dtd_max)) return std::nullopt;
  Eigen::MatrixXd cov(q, q);
  for (long j = 0; j < q; j += 16) {
    const long cols = std::min<long>(16, q - j);
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(size, cols);
    for (long i = 0; i < cols; ++i) rhs(j + i, i) = 1.0;
    cov.middleCols(j, cols) = Eigen::MatrixXd(k.lu.solve(rhs)).topRows(q);
  }
  if (!cov.allFinite()) return std::nullopt;
  return Eigen::MatrixXd(0.5 * (cov + cov.transpose()));
}

}  // namespace wip::identify_detail
