// Fixed points of the soft model (soft_equilibria.h): branch and blocked-wheel equilibria, the inclusion check.
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "interval.h"
#include "wip/certify.h"
#include "wip/dynamics.h"
#include "wip/equilibria.h"
#include "wip/error.h"
#include "wip/simulate.h"
#include "wip/soft.h"
#include "wip/soft_equilibria.h"

namespace wip {

// ---- analysis -------------------------------------------------------------------------------

std::vector<BranchEquilibrium> BranchEquilibria(const Model& model, const Controller& controller,
                                                int branch) {
  if (branch != 1 && branch != -1) {
    throw invalid_argument("branch", fmt::format("branch = {} is out of range: allowed +1, -1",
                                                 branch));
  }
  EquilibriaOptions o;
  o.phi = -model.nu() * branch;
  o.lo = -M_PI / 2;
  o.hi = M_PI / 2;
  const Model flat = model.WithSurface(Flat{});
  std::vector<BranchEquilibrium> out;
  for (const Equilibrium& e : FindEquilibria(flat, controller, o).equilibria) {
    BranchEquilibrium b;
    b.equilibrium = e;
    b.is_virtual = e.beta_ddot * branch < 0;
    out.push_back(b);
  }
  return out;
}

std::vector<std::complex<double>> BlockedWheelEigenvalues(const Model& model,
                                                          const Controller& controller,
                                                          double alpha) {
  const Flow f = Flow::Of(model, controller);
  // The (alpha, alpha') flow of the blocked wheel: [[0, 1], [g'(alpha), -c_a k2]].
  const std::array<double, 3> row = BlockedWheelJacobianRow(f, alpha);
  const std::complex<double> disc = std::sqrt(std::complex<double>(row[1] * row[1] + 4 * row[0]));
  return {(row[1] + disc) / 2.0, (row[1] - disc) / 2.0};
}

std::vector<BlockedEquilibrium> BlockedWheelEquilibria(const Model& model,
                                                       const Controller& controller) {
  const Flow f = Flow::Of(model, controller);
  // g(a) = sin a - c_a (h0 + k1 a), enclosed with g' and g'' for the certified search.
  const EnclosedFunction g = [f](const Enclosure& e) {
    const SecondOrder<Interval> t = BlockedWheelTaylor(f, ToInterval(e));
    return TaylorEnclosure{ToEnclosure(t.value), ToEnclosure(t.first), ToEnclosure(t.second)};
  };
  CertifyOptions certification;
  certification.odd = f.h0 == 0.0;  // sin a - c_a k1 a is odd: a = 0 is an exact root
  const RootCertificate proof = CertifyRoots(g, -M_PI, M_PI, certification);
  std::vector<BlockedEquilibrium> out;
  auto add = [&](double root, const Enclosure& enclosure, bool certified) {
    BlockedEquilibrium b;
    b.alpha = root;
    b.enclosure = enclosure;
    b.certified = certified;
    b.required_friction = std::fabs(f.c_b * (f.h0 + f.k1 * root));  // |c_b h| at rest, g_a = 0
    b.sticks = b.required_friction <= model.nu();
    b.eigenvalues = BlockedWheelEigenvalues(model, controller, root);
    out.push_back(b);
  };
  const auto point = [&](double a) {
    const SecondOrder<double> t = BlockedWheelTaylor(f, a);
    return std::make_pair(t.value, t.first);
  };
  for (const CertifiedRoot& r : proof.roots) {
    if (!r.isolated) {  // a = 0 where g'(0) may vanish (k1 = 1/c_a): listed, not certified
      add(0.0, UndecidedCellAround(proof, 0.0), false);
      continue;
    }
    add(Polish(r.enclosure, r.value, point), r.enclosure, true);
  }
  for (const Enclosure& u : proof.undecided) {  // a double root where g may vanish: kept, flagged
    if (HoldsARoot(proof, u)) continue;  // the cell around a listed a = 0
    const Enclosure gm = g({u.mid(), u.mid()}).f;
    if (gm.lo <= 0.0 && 0.0 <= gm.hi) add(u.mid(), u, false);
  }
  std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) { return x.alpha < y.alpha; });
  return out;
}

InclusionCheck CheckBranchFixedPoint(const Model& model, const Controller& controller) {
  InclusionCheck r;
  const Flow f = Flow::Of(model, controller);
  const double nu = model.nu();
  const double s = f.p + f.q;
  r.A_branch = controller.gains.k3 != 0.0 ? nu / (2 * s * controller.gains.k3) : 0.0;  // A^+
  const State st{0.0, 0.0, 0.0, 0.0, r.A_branch};
  const double fr = HoldingFriction(model, controller, st);
  r.f_over_nu = nu > 0 ? fr / nu : NAN;
  r.slip_beta_ddot = (fr - nu) / SoftDeterminant(model, 0.0);
  const double h = Torque(f, 0.0, 0.0, r.A_branch);
  r.stick_alpha_ddot = StickAlphaDdot(f, 0.0, h);
  r.equilibrium_of_inclusion = std::fabs(r.slip_beta_ddot) < 1e-14 && std::fabs(r.stick_alpha_ddot) < 1e-14;
  // Blocked-wheel dynamics (alpha, alpha', A) linearized at the upright.
  const std::array<double, 3> row = BlockedWheelJacobianRow(f, 0.0);
  Eigen::Matrix3d J;
  J << 0, 1, 0, row[0], row[1], row[2], 1, 0, 0;
  Eigen::EigenSolver<Eigen::Matrix3d> es(J, false);
  for (int i = 0; i < 3; ++i) r.stick_roots.push_back(es.eigenvalues()[i]);
  std::sort(r.stick_roots.begin(), r.stick_roots.end(),
            [](const auto& a, const auto& b) { return a.real() > b.real(); });
  return r;
}

SoftEquilibriaSummary SoftEquilibria(const Model& model, const Controller& controller, int branch) {
  if (branch < -1 || branch > 1) {
    throw invalid_argument("branch", fmt::format("branch = {} is out of range: allowed -1 or +1 (0 or "
                                                 "none: both)", branch));
  }
  SoftEquilibriaSummary s;
  for (int b : branch != 0 ? std::vector<int>{branch} : std::vector<int>{1, -1}) {
    for (const BranchEquilibrium& e : BranchEquilibria(model, controller, b)) {
      s.certified = s.certified && e.equilibrium.certified;
      s.branches.emplace_back(b, e);
    }
  }
  s.blocked_wheel = BlockedWheelEquilibria(model, controller);
  for (const BlockedEquilibrium& e : s.blocked_wheel) s.certified = s.certified && e.certified;
  s.branch_fixed_point = CheckBranchFixedPoint(model, controller);
  return s;
}

}  // namespace wip
