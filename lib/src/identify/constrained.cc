// The constrained problem of a fit (shooting.h): the continuity defects held to zero rather
// than weighted, its Gauss-Newton polish from the penalised solution and its covariance, both on
// the linearisation Ceres evaluates (shooting.cc's Linearise).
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

// The constraints c + C_F d_F + C_N d_N = 0 solved for the later nodes: d_N = -(X d_F + x) with
// X = C_N^-1 C_F and x = C_N^-1 c (a sparse LU of C_N), so that a basis of C's null space is
// Z = [I; -X]; and D Z = D_F - D_N X, sparse (a data row touches theta and one log's nodes).
struct Reduced {
  Eigen::SparseMatrix<double> X, DZ;
  Eigen::VectorXd x;
};
std::optional<Reduced> Reduce(const Linearised& l) {
  Reduced z;
  if (l.CN.rows() == 0) {
    z.X.resize(0, l.DF.cols());
    z.x.resize(0);
    z.DZ = l.DF;
    return z;
  }
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  lu.compute(l.CN);
  if (lu.info() != Eigen::Success) return std::nullopt;
  z.X = lu.solve(l.CF);
  z.x = lu.solve(l.c);
  if (lu.info() != Eigen::Success) return std::nullopt;
  z.DZ = l.DF - l.DN * z.X;
  return z;
}

// The reduced normal matrix M = Z^T D^T D Z = (D Z)^T (D Z), q x q.
Eigen::MatrixXd NormalMatrix(const Reduced& z) {
  const Eigen::SparseMatrix<double> DZt = z.DZ.transpose();
  return Eigen::MatrixXd(DZt * z.DZ);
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
    std::optional<Linearised> l = Linearise(problem, data, theta, s);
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
    const std::optional<Reduced> z = Reduce(*l);
    if (!z) return;
    // d_F = argmin |b + D Z d_F| with b = r - D_N x, by its normal equations M d_F = -(D Z)^T b
    // (an LDLT of the q x q M) and one step of refinement; then d_N = -(X d_F + x).
    const Eigen::VectorXd b = l->r - l->DN * z->x;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(NormalMatrix(*z));
    Eigen::VectorXd dF = ldlt.solve(-(z->DZ.transpose() * b));
    dF -= ldlt.solve(z->DZ.transpose() * (b + z->DZ * dF));
    const Eigen::VectorXd dN = -(z->X * dF + z->x);
    Eigen::VectorXd d(static_cast<long>(l->place.size()));
    for (size_t i = 0; i < l->place.size(); ++i) {
      const long at = l->place[i];
      d(static_cast<long>(i)) = at < dF.size() ? dF(at) : dN(at - dF.size());
    }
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
// shooting), which does not depend on the basis Z of C's null space. With Z = [I; -X] its block of
// the free variables F is M^-1 exactly, M = (D Z)^T (D Z): only that block is formed (fit.cc reads
// no other). The defects' own weight does not enter, so the covariance is that of the continuous
// trajectory however many segments; one segment gives (D^T D)^-1. None when M is singular to
// working precision, tested as with an orthonormal basis Z_o = Z T: the eigenvalues of Z_o^T D^T D
// Z_o are those of M v = lambda (Z^T Z) v, Z^T Z = I + X^T X, and M^-1 = V diag(1/lambda) V^T.
std::optional<Eigen::MatrixXd> ConstrainedCovariance(ShootingProblem* problem, const Data& data,
                                                     std::vector<double>* theta, Shooting* s) {
  const std::optional<Linearised> l = Linearise(problem, data, theta, s);
  if (!l) return std::nullopt;
  const std::optional<Reduced> z = Reduce(*l);
  if (!z) return std::nullopt;
  const Eigen::MatrixXd M = NormalMatrix(*z);
  const Eigen::SparseMatrix<double> Xt = z->X.transpose();
  const Eigen::MatrixXd G = Eigen::MatrixXd(Xt * z->X) + Eigen::MatrixXd::Identity(M.rows(), M.cols());
  if (M.size() == 0 || !M.allFinite() || !G.allFinite()) return std::nullopt;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(M, G);
  if (es.info() != Eigen::Success) return std::nullopt;
  const Eigen::VectorXd& ev = es.eigenvalues();  // ascending
  if (!(ev(0) > 1e-14 * ev(ev.size() - 1))) return std::nullopt;
  const Eigen::MatrixXd& V = es.eigenvectors();
  return Eigen::MatrixXd(V * ev.cwiseInverse().asDiagonal() * V.transpose());
}

}  // namespace wip::identify_detail
