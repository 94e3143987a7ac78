// Jets (ceres/jet.h, header only: the core links no Ceres) give exact Jacobians.
#include "wip/equilibria.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Dense>
#include "roots.h"
#include <ceres/jet.h>
#include <fmt/format.h>

#include "interval.h"
#include "wip/certify.h"
#include "wip/dynamics.h"
#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/limits.h"
#include "wip/invariants.h"

namespace wip {
namespace {

// G, G' and G'' in double precision (dynamics.h StationaryTaylor), counted.
struct Scalar {
  Flow flow;
  double phi;
  long* evaluations;
  SecondOrder<double> operator()(double alpha) const {
    ++*evaluations;
    return StationaryTaylor(flow, alpha, phi);
  }
};

// G, G' and G'' enclosed over an interval of alpha, for CertifyRoots: the same StationaryTaylor
// on Intervals, every coefficient the double the library evaluates with (rounded once, in
// CoefficientsOf), so the certificate is for the G the library evaluates.
EnclosedFunction EnclosedStationary(const Flow& flow, double phi) {
  return [f = FlowCast<Interval>(flow), phi](const Enclosure& x) {
    const SecondOrder<Interval> t = StationaryTaylor(f, ToInterval(x), Interval(phi));
    return TaylorEnclosure{ToEnclosure(t.value), ToEnclosure(t.first), ToEnclosure(t.second)};
  };
}

// A local extremum of G in [a, b] (a zero of G'), or the endpoint of smaller |G|.
double ExtremumOf(const Scalar& G, double a, double b, const SecondOrder<double>& ta,
                  const SecondOrder<double>& tb) {
  if ((ta.first < 0) != (tb.first < 0)) {
    return detail::BracketRoot([&](double x) { return G(x).first; }, a, b, ta.first, tb.first)
        .mid();
  }
  return std::fabs(ta.value) < std::fabs(tb.value) ? a : b;
}

// The candidate root of an undecided cell: where G changes sign strictly between its ends (an odd
// number of roots inside), a bracketed one; else G's extremum there where G may vanish (a double
// root); none where G overflows or is proved nonzero at the extremum.
std::optional<double> CandidateIn(const Scalar& G, const EnclosedFunction& enclosed,
                                  const Enclosure& u) {
  const SecondOrder<double> ta = G(u.lo), tb = G(u.hi);
  if (!std::isfinite(ta.first) || !std::isfinite(tb.first)) return std::nullopt;  // listed only
  const Enclosure ga = enclosed({u.lo, u.lo}).f, gb = enclosed({u.hi, u.hi}).f;
  if ((ga.hi < 0.0 && gb.lo > 0.0) || (ga.lo > 0.0 && gb.hi < 0.0)) {
    return detail::BracketRoot([&](double x) { return G(x).value; }, u.lo, u.hi, ta.value, tb.value)
        .mid();
  }
  const double x = ExtremumOf(G, u.lo, u.hi, ta, tb);
  const Enclosure gx = enclosed({x, x}).f;
  if (gx.lo <= 0.0 && 0.0 <= gx.hi) return x;
  return std::nullopt;
}

std::vector<std::complex<double>> Eigenvalues(const std::vector<std::vector<double>>& j) {
  const int n = static_cast<int>(j.size());
  Eigen::MatrixXd m(n, n);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) m(r, c) = j[r][c];
  }
  Eigen::EigenSolver<Eigen::MatrixXd> solver(m, false);
  std::vector<std::complex<double>> out;
  for (int i = 0; i < n; ++i) out.push_back(solver.eigenvalues()[i]);
  std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) {
    return x.real() != y.real() ? x.real() > y.real() : x.imag() > y.imag();
  });
  return out;
}

}  // namespace

void EquilibriaOptions::Validate() const {
  RequireMagnitude("range", lo, limits::kMaxAngle);  // bounded work: the scan is linear in the width
  RequireMagnitude("range", hi, limits::kMaxAngle);
  if (!(lo < hi)) {
    throw invalid_argument("range", fmt::format("range = [{:g}, {:g}] is empty: allowed LO < HI",
                                                lo, hi));
  }
  certify.Validate();
  RequireFinite("phi", phi);
}

double K1Threshold(const Model& model) {
  const Coefficients& k = model.coefficients();
  return (model.zeta() + 2.0) / (2.0 * (k.p + k.q));
}

std::vector<std::vector<double>> ReducedJacobian(const Model& model, const Controller& controller,
                                                 double alpha, double alpha_dot, double A,
                                                 double phi) {
  using Jet = ceres::Jet<double, kReducedDim>;
  const Jet y[kReducedDim] = {Jet(alpha, 0), Jet(alpha_dot, 1), Jet(A, 2)};
  Jet f[kReducedDim];
  ReducedRhs<Jet>(model, controller, y, f, phi);
  const int n = controller.is_pid() ? 3 : 2;
  std::vector<std::vector<double>> j(n, std::vector<double>(n));
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) j[r][c] = f[r].v[c];
  }
  return j;
}

EquilibriaSummary FindEquilibria(const Model& model, const Controller& controller,
                                 const EquilibriaOptions& options) {
  options.Validate();
  controller.Validate();
  RequireIdealTorque(controller, "equilibria");  // the reduced flow: no motor
  if (!model.is_straight()) {
    throw invalid_choice("surface", "equilibria of the reduced flow need a straight path: "
                                    "allowed " + FieldMention("surface", {"flat", "incline", "soft"}) +
                                    " (on a curve: " + AnalysisMention("uneven") +
                                    ", the rest points of a bumpy path)");
  }
  EquilibriaSummary summary;
  const Gains& gains = controller.gains;
  const double phi = options.phi;
  const Flow flow = Flow::Of(model, controller);

  if (controller.is_pid()) {
    // alpha* = 0 (A' = alpha); the integral state balances the slope: G(0) = 0 with h0 + k3 A,
    // N(0) - 2 f(0) (h0 + k3 A*) - phi cos theta(0) = 0 (dynamics.h, ERRATA.md 2.4).
    const double c0 = std::cos(flow.sigma * flow.eps);
    const double a_star = ((GravityTerm(flow, 0.0, c0) - phi * c0) / (2.0 * TorqueWeight(flow, c0)) -
                           gains.h0) / gains.k3;
    Equilibrium e;
    e.alpha = 0.0;
    e.A = a_star;
    e.enclosure = {0.0, 0.0};  // A' = alpha forces alpha = 0; A* solves a linear equation
    e.certified = true;
    e.eigenvalues = Eigenvalues(ReducedJacobian(model, controller, 0.0, 0.0, a_star, phi));
    e.type = ClassifyByEigenvalues(e.eigenvalues, 1.0);
    Gains effective = gains;
    effective.h0 += gains.k3 * a_star;
    effective.k3 = 0.0;
    e.energy = ConservationLaw(model, effective, 0.0, 0.0, phi);
    e.beta_ddot = ReducedWheelAcceleration(model, controller, 0.0, 0.0, a_star, phi);
    e.stationary_slope = StationaryTaylor(Flow::Of(model, ControllerWith(effective)), 0.0, phi).first;
    summary.equilibria.push_back(e);
    summary.certified = true;
    summary.message = "PID: the only equilibrium is alpha = 0 with the balancing integral state";
    return summary;
  }

  Scalar G{flow, phi, &summary.function_evaluations};
  const EnclosedFunction enclosed = EnclosedStationary(flow, phi);
  CertifyOptions certification = options.certify;
  // G is odd in alpha on flat ground with h0 = 0 and no rolling resistance: N odd, f even in alpha.
  certification.odd = flow.eps == 0.0 && flow.h0 == 0.0 && phi == 0.0;
  const RootCertificate proof = CertifyRoots(enclosed, options.lo, options.hi, certification);
  summary.function_evaluations += proof.evaluations;
  summary.cells = proof.root_free_cells + proof.root_cells + proof.undecided_cells;
  summary.root_free_cells = proof.root_free_cells;
  summary.undecided = proof.undecided;
  summary.certified = proof.certified();
  struct Root {
    double alpha;
    Enclosure enclosure;
    bool proved;
  };
  std::vector<Root> roots;
  const auto value_and_slope = [&G](double a) {
    const SecondOrder<double> t = G(a);
    return std::make_pair(t.value, t.first);
  };
  for (const CertifiedRoot& r : proof.roots) {
    if (!r.isolated) {  // alpha = 0 of an odd G, a root whose multiplicity is undecided
      roots.push_back({0.0, UndecidedCellAround(proof, 0.0), false});
      continue;
    }
    roots.push_back({Polish(r.enclosure, r.value, value_and_slope), r.enclosure, true});
  }
  // An undecided cell where G may vanish at its extremum is kept as a candidate double root there:
  // flagged (tangent, not certified), never lost. Every undecided cell is in summary.undecided.
  // A cell around an exact root already listed (a pitchfork's alpha = 0) adds no candidate.
  // With an odd G a cell left of 0 takes its mirror's candidate, so the list stays symmetric.
  for (const Enclosure& u : proof.undecided) {
    if (HoldsARoot(proof, u)) continue;
    const bool mirrored = certification.odd && u.hi < 0.0;
    const Enclosure v = mirrored ? Enclosure{-u.hi, -u.lo} : u;
    if (const std::optional<double> x = CandidateIn(G, enclosed, v)) {
      roots.push_back({mirrored ? -*x : *x, u, false});
    }
  }
  std::sort(roots.begin(), roots.end(), [](const Root& x, const Root& y) { return x.alpha < y.alpha; });

  const bool conservative = gains.k2 == 0.0;
  for (const Root& r : roots) {
    Equilibrium e;
    e.alpha = r.alpha;
    e.enclosure = r.enclosure;
    e.certified = r.proved;
    const SecondOrder<double> t = G(r.alpha);
    e.stationary_slope = t.first;
    e.tangent = !r.proved;
    e.eigenvalues = Eigenvalues(ReducedJacobian(model, controller, r.alpha, 0.0, 0.0, phi));
    if (e.tangent) {
      e.type = EquilibriumType::kNonHyperbolic;
    } else if (conservative) {
      // k2 = 0: the flow conserves E, and a strict local minimum of E (G' < 0, V'' > 0) is a
      // center; decided by the conservation law, never by floating-point eigenvalues.
      e.type = t.first < 0 ? EquilibriumType::kCenter : EquilibriumType::kSaddle;
    } else {
      e.type = ClassifyByEigenvalues(e.eigenvalues, 1.0);
    }
    e.energy = ConservationLaw(model, gains, r.alpha, 0.0, phi);
    e.beta_ddot = ReducedWheelAcceleration(model, controller, r.alpha, 0.0, 0.0, phi);
    summary.equilibria.push_back(e);
  }
  summary.message = fmt::format(
      "{} equilibria in [{:.6g}, {:.6g}]: {} certified, {} undecided cell{}; {} cells, {} "
      "evaluations", summary.equilibria.size(), options.lo, options.hi,
      std::count_if(proof.roots.begin(), proof.roots.end(),
                    [](const CertifiedRoot& r) { return r.isolated; }),
      proof.undecided.size(), proof.undecided.size() == 1 ? "" : "s", summary.cells,
      summary.function_evaluations);
  return summary;
}

}  // namespace wip
