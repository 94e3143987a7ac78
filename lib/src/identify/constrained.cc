// The constrained problem of a fit (shooting.h): the continuity defects held to zero rather
// than weighted, its Gauss-Newton polish from the penalised solution and its covariance, both on
// the linearisation Ceres evaluates (shooting.cc's Linearise).
#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "identify/shooting.h"

namespace wip::identify_detail {
namespace {

// A basis Z of C's null space and the least-norm solution p of C p = -c (QR of C^T).
std::pair<Eigen::MatrixXd, Eigen::VectorXd> NullSpace(const Linearised& l) {
  const long n = l.D.cols();
  if (l.C.rows() == 0) return {Eigen::MatrixXd::Identity(n, n), Eigen::VectorXd::Zero(n)};
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(l.C.transpose());
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(n, n);
  const long rank = qr.rank();
  // C^T P = Q R: C = P R^T Q^T, so C p = -c with p = Q_1 y, R_1^T y = -(P^T c)_1.
  const Eigen::VectorXd pc = qr.colsPermutation().transpose() * (-l.c);
  const Eigen::MatrixXd R1 = qr.matrixR().topLeftCorner(rank, rank).template triangularView<Eigen::Upper>();
  const Eigen::VectorXd y = R1.transpose().triangularView<Eigen::Lower>().solve(pc.head(rank));
  return {Q.rightCols(n - rank), Q.leftCols(rank) * y};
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
    const auto [Z, p] = NullSpace(*l);
    const Eigen::MatrixXd DZ = l->D * Z;
    const Eigen::VectorXd y = DZ.colPivHouseholderQr().solve(-(l->r + l->D * p));
    const Eigen::VectorXd d = p + Z * y;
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
// shooting). The defects' own weight does not enter, so the covariance is that of the continuous
// trajectory however many segments; one segment gives (D^T D)^-1. None when Z^T D^T D Z is
// singular to working precision.
std::optional<Eigen::MatrixXd> ConstrainedCovariance(ShootingProblem* problem, const Data& data,
                                                     std::vector<double>* theta, Shooting* s) {
  const std::optional<Linearised> l = Linearise(problem, data, theta, s);
  if (!l) return std::nullopt;
  const Eigen::MatrixXd Z = NullSpace(*l).first;
  const Eigen::MatrixXd DZ = l->D * Z;
  const Eigen::MatrixXd M = DZ.transpose() * DZ;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd& sv = svd.singularValues();
  if (sv.size() == 0 || !(sv(sv.size() - 1) > 1e-14 * sv(0))) return std::nullopt;
  return Eigen::MatrixXd(Z * svd.solve(Eigen::MatrixXd::Identity(M.rows(), M.cols())) * Z.transpose());
}

}  // namespace wip::identify_detail
