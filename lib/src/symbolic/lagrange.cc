// The model as symbolic data: the presets' couplings, the section-2 Lagrangian, the control laws.
#include "symbolic_internal.h"

#include <array>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "wip/error.h"

namespace wip::symbolic_detail {

// The presets' (sigma, gamma, c_a, c_b): the library's own table, model.h CoefficientsOf, with
// zeta and rho as symbols.
Coupling CouplingOf(Preset preset) {
  const Symbols& s = Sym();
  const BasicCoefficients<ex> k = CoefficientsOf<ex>(preset, s.zeta, s.rho);
  return {k.sigma, k.gamma, k.c_a, k.c_b, std::string(ToString(preset))};
}

// The section-2 Lagrangian in the cos(alpha - z) look of the paper's printed equations (z -> -z of
// the S-convention), with one motor torque mu = 2 M r g h acting on the wheel and -mu on the body:
// the reference the paper's displays are checked against for physics.
Coupling PhysicsInPaperLook() {
  const Symbols& s = Sym();
  return {1, -(1 + s.zeta), 2 * s.rho / s.zeta, 2, "physics"};
}

// d/dtau along the full state (alpha, alpha', beta, beta', A), A' = alpha.
ex TimeDerivative(const ex& f) {
  const Symbols& s = Sym();
  return f.diff(s.alpha) * s.alpha_dot + f.diff(s.alpha_dot) * s.alpha_ddot +
         f.diff(s.beta) * s.beta_dot + f.diff(s.beta_dot) * s.beta_ddot + f.diff(s.A) * s.alpha;
}

// The rolling resistance torque of the ground: on a soft slip branch phi = -nu sgn(beta')
// (SOFT.md section 1), elsewhere 0.
ex PhiOf(SurfaceKind surface) {
  return surface == SurfaceKind::kSoft ? ex(-Sym().nu * Sym().sgn) : ex(0);
}

// z(beta) of the surface: the path function on a curve, eps on an incline, 0 on flat ground.
ex Specialise(const ex& e, SurfaceKind surface) {
  const Symbols& s = Sym();
  if (surface == SurfaceKind::kCurve) return e;
  const ex eps = surface == SurfaceKind::kIncline ? ex(s.eps) : ex(0);
  return e.subs(lst{path_z2(s.beta) == 0, path_z1(s.beta) == 0, path_z(s.beta) == eps,
                    path_height(s.beta) == s.rho * GiNaC::sin(eps) * s.beta},
                GiNaC::subs_options::no_pattern);
}

LagrangeSystem DeriveLagrange(const Coupling& k, SurfaceKind surface) {
  return DeriveLagrange(k, surface, PhiOf(surface));
}

LagrangeSystem DeriveLagrange(const Coupling& k, SurfaceKind surface, const ex& phi) {
  const Symbols& s = Sym();
  const ex z = path_z(s.beta);
  // Kinematics of section 2 in units of l: x = u + sin a, y = v + cos a (ERRATA rows 1, 4, 5).
  const ex u_dot = s.rho * s.beta_dot * GiNaC::cos(z);
  const ex v_dot = -k.sigma * s.rho * s.beta_dot * GiNaC::sin(z);
  const ex x_dot = u_dot + GiNaC::cos(s.alpha) * s.alpha_dot;
  const ex y_dot = v_dot - GiNaC::sin(s.alpha) * s.alpha_dot;
  LagrangeSystem L;
  // T = (m/2)(x'^2 + y'^2) + (M/2)(r^2 beta'^2 + u'^2 + v'^2), in units of M g l (rim wheel).
  L.T = s.zeta / 2 * (x_dot * x_dot + y_dot * y_dot) +
        (s.rho * s.rho * s.beta_dot * s.beta_dot + u_dot * u_dot + v_dot * v_dot) / 2;
  // Pi = g v M + g m y: zeta cos a for the pendulum, gamma Y(beta) for the path.
  L.Pi = s.zeta * GiNaC::cos(s.alpha) + k.gamma * path_height(s.beta);
  L.Q_alpha = -s.zeta * k.c_a * s.h;
  L.Q_beta = s.rho * (k.c_b * s.h + phi);
  const ex lagrangian = L.T - L.Pi;
  L.eq_alpha = Specialise(TimeDerivative(lagrangian.diff(s.alpha_dot)) - lagrangian.diff(s.alpha) -
                              L.Q_alpha,
                          surface);
  L.eq_beta = Specialise(TimeDerivative(lagrangian.diff(s.beta_dot)) - lagrangian.diff(s.beta) -
                             L.Q_beta,
                         surface);
  const ex solution = GiNaC::lsolve(lst{L.eq_alpha == 0, L.eq_beta == 0},
                                    lst{s.alpha_ddot, s.beta_ddot});
  L.alpha_ddot = GiNaC::normal(solution.op(0).rhs());
  L.beta_ddot = GiNaC::normal(solution.op(1).rhs());
  L.T = Specialise(L.T, surface);
  L.Pi = Specialise(L.Pi, surface);
  return L;
}

Control ParseControl(const std::string& name, const std::string& where) {
  for (const EnumName<Control>& c : kControlNames) {
    if (c.name == name) return c.value;
  }
  throw invalid_argument("control", fmt::format("{}: control = '{}' is unknown: allowed {}", where,
                                                name, AllowedNames(kControlNames)));
}
ex TorqueOf(Control c) {
  const Symbols& s = Sym();
  switch (c) {
    case Control::kNone: return 0;
    case Control::kTorque: return s.h;
    case Control::kPd: return s.k1 * s.alpha + s.k2 * s.alpha_dot;
    case Control::kPdH0: return s.h0 + s.k1 * s.alpha + s.k2 * s.alpha_dot;
    case Control::kPid: return s.k1 * s.alpha + s.k2 * s.alpha_dot + s.k3 * s.A;
  }
  return 0;
}
ex WithControl(const ex& e, Control c) { return e.subs(Sym().h == TorqueOf(c)); }

// zeta -> 0 of an uncontrolled acceleration (ERRATA row 8). The common factor zeta of numerator
// and denominator cancels only once the torque is gone, so simplify before the limit.
ex PendulumLimit(const ex& alpha_ddot) {
  return GiNaC::normal(GiNaC::normal(alpha_ddot).subs(Sym().zeta == 0));
}

namespace {

// The curve of a symbolic flow on a curved path: PathSlope<ex> reads z(beta) itself, not the curve.
const Curve& SymbolicCurve() {
  static const Curve curve{};
  return curve;
}

}  // namespace

// A BasicFlow of expressions: the library's right-hand sides and laws instantiated on it are the
// library's own code, in symbols.
BasicFlow<ex> SymbolicFlow(Preset preset, SurfaceKind surface, Control control) {
  const Symbols& s = Sym();
  const ex eps = surface == SurfaceKind::kIncline ? ex(s.eps) : ex(0);
  const bool pid = control == Control::kPid;
  const bool none = control == Control::kNone;
  // dynamics.h FlowOf: the coefficients are model.h CoefficientsOf on symbols.
  BasicFlow<ex> f = FlowOf<ex>(preset, s.zeta, s.rho, eps,
                               control == Control::kPdH0 ? ex(s.h0) : ex(0),
                               none ? ex(0) : ex(s.k1), none ? ex(0) : ex(s.k2),
                               pid ? ex(s.k3) : ex(0));
  f.curve = surface == SurfaceKind::kCurve ? &SymbolicCurve() : nullptr;
  return f;
}

// dE/dtau of a law E(alpha, alpha') along a reduced alpha''.
ex AlongFlow(const ex& law, const ex& alpha_ddot) {
  const Symbols& s = Sym();
  return law.diff(s.alpha) * s.alpha_dot + law.diff(s.alpha_dot) * alpha_ddot +
         law.diff(s.A) * s.alpha;
}

// d alpha''/d(alpha, alpha', A) under PID at the upright, A = 0: the middle row of the Jacobian
// of the (alpha, alpha', A) flow.
std::array<ex, 3> PidJacobianRow(const LagrangeSystem& L) {
  const Symbols& s = Sym();
  const ex f = WithControl(L.alpha_ddot, Control::kPid);
  const exmap origin = {{s.alpha, 0}, {s.alpha_dot, 0}, {s.A, 0}};
  return {GiNaC::normal(f.diff(s.alpha).subs(origin)),
          GiNaC::normal(f.diff(s.alpha_dot).subs(origin)), GiNaC::normal(f.diff(s.A).subs(origin))};
}

// The PID cubic on flat ground: det(lambda I - J) of the (alpha, alpha', A) flow at 0.
ex PidPolynomial(const LagrangeSystem& L) {
  const Symbols& s = Sym();
  const auto [j10, j11, j12] = PidJacobianRow(L);
  const GiNaC::matrix J = {{0, 1, 0}, {j10, j11, j12}, {1, 0, 0}};
  GiNaC::matrix M = J.mul_scalar(-1);
  for (unsigned i = 0; i < 3; ++i) M(i, i) += s.lambda;
  return GiNaC::normal(M.determinant()).expand();
}

}  // namespace wip::symbolic_detail

namespace wip {

std::string_view ToString(PaperReference reference) { return NameIn(kPaperReferenceNames, reference); }

}  // namespace wip
