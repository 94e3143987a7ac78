// The stick-slip law of soft ground (dynamics.h StickFriction, StickFrictionRate, ModeAtRest,
// SOFT.md section 1) proved against the Lagrangian: the friction that holds the wheel, its rate
// along the stick flow, and the rest rule's choice of mode.
#include "symbolic_internal.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <ceres/jet.h>
#include <fmt/format.h>

#include "wip/dynamics.h"
#include "wip/error.h"

namespace wip::symbolic_detail {
namespace {

// A dual number of expressions with the interface of ceres::Jet<T, 1> that dynamics.h
// StickFrictionRate uses (a, v[0], Jet(value, k)): the rate proved is the library's own code, its
// seeding of the stick flow's direction included, on expressions instead of doubles.
struct ExDual {
  ex a;
  std::array<ex, 1> v{{ex(0)}};
  ExDual(const ex& value) : a(value) {}  // NOLINT(runtime/explicit): a constant
  ExDual(const ex& value, int k) : a(value) { v.at(k) = 1; }  // Jet's k-th variable
  static ExDual Of(const ex& value, const ex& derivative) {
    ExDual x(value);
    x.v[0] = derivative;
    return x;
  }
};
ExDual operator+(const ExDual& x, const ExDual& y) {
  return ExDual::Of(x.a + y.a, x.v[0] + y.v[0]);
}
ExDual operator-(const ExDual& x, const ExDual& y) {
  return ExDual::Of(x.a - y.a, x.v[0] - y.v[0]);
}
ExDual operator*(const ExDual& x, const ExDual& y) {
  return ExDual::Of(x.a * y.a, x.v[0] * y.a + x.a * y.v[0]);
}
ExDual sin(const ExDual& x) { return ExDual::Of(GiNaC::sin(x.a), GiNaC::cos(x.a) * x.v[0]); }
ExDual cos(const ExDual& x) { return ExDual::Of(GiNaC::cos(x.a), -GiNaC::sin(x.a) * x.v[0]); }
// Saturate's comparisons: compiled with the control law, never taken (the proofs' torque is the
// unsaturated h0 + k1 alpha + k2 alpha' + k3 A).
bool operator>(const ExDual& x, const ex& y) { return static_cast<bool>(x.a > y); }
bool operator<(const ExDual& x, const ex& y) { return static_cast<bool>(x.a < y); }

// StickFriction reads sin(alpha) and cos(alpha), not those of theta = alpha - sigma z, and no slope
// term: it is the friction of a path z = 0, which soft ground is (SOFT.md section 1).
bool FlatPath(SurfaceKind surface) {
  return surface == SurfaceKind::kFlat || surface == SurfaceKind::kSoft;
}

void RequireFlatPath(SurfaceKind surface) {
  if (!FlatPath(surface)) {
    throw invalid_argument("surface", fmt::format("surface = '{}': the stick friction is that of "
                                                  "a path z = 0: allowed flat, soft",
                                                  ToString(surface)));
  }
}

// The wheel held: the Lagrange equations with the ground's friction torque phi on the wheel left
// unknown (Q_beta = rho (c_b h + phi)) and beta' = beta'' = 0, solved for the body's alpha'' and
// the phi that holds the wheel. Torque h symbolic.
struct HeldWheel {
  ex alpha_ddot, phi;
};
HeldWheel DeriveHeldWheel(Preset preset, SurfaceKind surface) {
  const Symbols& s = Sym();
  const LagrangeSystem L = DeriveLagrange(CouplingOf(preset), surface, s.phi);
  const lst held{s.beta_ddot == 0, s.beta_dot == 0};
  const ex solution = GiNaC::lsolve(lst{L.eq_alpha.subs(held) == 0, L.eq_beta.subs(held) == 0},
                                    lst{s.alpha_ddot, s.phi});
  return {GiNaC::normal(solution.op(0).rhs()), GiNaC::normal(solution.op(1).rhs())};
}

ex PidTorque() {
  const Symbols& s = Sym();
  return s.h0 + s.k1 * s.alpha + s.k2 * s.alpha_dot + s.k3 * s.A;
}

// df/dtau of the derived friction along the derived stick flow: alpha'' the held body's, beta' =
// beta'' = 0, A' = alpha (TimeDerivative), under the PID law with h0.
ex DerivedFrictionRate(const HeldWheel& held) {
  const Symbols& s = Sym();
  const ex torque = PidTorque();
  const ex f = -held.phi.subs(s.h == torque);
  return TimeDerivative(f).subs(lst{s.alpha_ddot == held.alpha_ddot.subs(s.h == torque),
                                    s.beta_ddot == 0, s.beta_dot == 0});
}

// The largest relative difference between StickFrictionRate on ceres::Jet<double, 1>, as the
// soft-ground integrators and the stick-slip return map call it, and the derived rate (30 digits)
// at `states` random states.
double JetRateWorst(Preset preset, SurfaceKind surface, const ex& rate, int states,
                    std::uint64_t seed) {
  const Symbols& s = Sym();
  std::mt19937_64 rng(seed + 13);
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const ScopedDigits digits(30);
  constexpr int kCases = 10;  // parameter sets; the states are spread over them
  double worst = 0.0;
  for (int c = 0; c < kCases; ++c) {
    const NumericCase nc = RandomCase(preset, surface, rng);
    const ex derived = rate.subs(nc.values);
    const Flow flow = Flow::Of(nc.model, nc.controller);
    const int per_case = states / kCases + (c < states % kCases ? 1 : 0);
    for (int i = 0; i < per_case; ++i) {
      const double alpha = uniform(-3.0, 3.0), alpha_dot = uniform(-3.0, 3.0),
                   A = uniform(-2.0, 2.0);
      const double library = StickFrictionRate<ceres::Jet<double, 1>>(flow, alpha, alpha_dot, A);
      const double d =
          ToDouble(derived.subs(exmap{{s.alpha, alpha}, {s.alpha_dot, alpha_dot}, {s.A, A}}));
      worst = std::max(worst, std::fabs(d - library) / (1 + std::fabs(d)));
    }
  }
  return worst;
}

// The rest rule at `states` random states with beta' = 0: ModeAtRest(f, nu) with the library's f
// against the branch that the derived accelerations make consistent. SLIP(s) is consistent where
// s beta''(SLIP s) > 0 (the wheel leaves beta' = 0 on side s); where neither is, the wheel sticks
// (Filippov). nu = u |f|, u uniform in (0, 2), so that both outcomes occur. Returns the number of
// states at which the rule chose another mode.
int RestRuleMismatches(Preset preset, const LagrangeSystem& L, int states, std::uint64_t seed) {
  const Symbols& s = Sym();
  std::mt19937_64 rng(seed + 11);
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const ScopedDigits digits(30);
  const ex beta_ddot = L.beta_ddot.subs(s.beta_dot == 0).subs(s.h == PidTorque());
  constexpr int kCases = 10;  // parameter sets; the states are spread over them
  int mismatches = 0;
  for (int c = 0; c < kCases; ++c) {
    NumericCase nc = RandomCase(preset, SurfaceKind::kSoft, rng);
    nc.values.erase(s.nu);  // nu is drawn per state below
    const ex branch = beta_ddot.subs(nc.values);  // sgn and nu left
    const Flow flow = Flow::Of(nc.model, nc.controller);
    const int per_case = states / kCases + (c < states % kCases ? 1 : 0);
    for (int i = 0; i < per_case; ++i) {
      const double alpha = uniform(-3.0, 3.0), alpha_dot = uniform(-3.0, 3.0),
                   A = uniform(-2.0, 2.0);
      const double f = StickFriction(flow, alpha, alpha_dot, A);
      const double nu = std::fabs(f) * uniform(0.0, 2.0);
      int consistent = 0;
      for (int side : {1, -1}) {
        const exmap at = {{s.alpha, alpha}, {s.alpha_dot, alpha_dot}, {s.A, A}, {s.nu, nu},
                          {s.sgn, side}};
        if (side * ToDouble(branch.subs(at)) > 0) consistent = side;
      }
      mismatches += ModeAtRest(f, nu) != consistent ? 1 : 0;
    }
  }
  return mismatches;
}

}  // namespace

// The holding friction f on every ground of a path z = 0 (flat and soft): dynamics.h StickFriction,
// instantiated on expressions, is -phi of the held wheel; StickFrictionRate, on the dual of
// expressions, is df/dtau along the stick flow. On soft ground the rest rule: the friction the
// ground has at rest, phi = -nu sgn with sgn in Sgn(0) = [-1, 1] (the Lagrangian's own, PhiOf),
// holds the wheel with sgn = f/nu, so the wheel sticks exactly when |f| <= nu; on a slip branch
// s beta'' = (s f - nu)/D with D = rho (2 + zeta sin^2 alpha) > 0, so with ModeAtRest's s = sgn f,
// s f = |f| and the wheel starts to slip on side s exactly when |f| > nu (and SLIP(-s) would have
// s beta'' = (|f| + nu)/D > 0: it would leave on the other side). ModeAtRest itself is checked
// against the derived accelerations at random states.
void CheckStickSlip(Preset preset, SurfaceKind surface, const LagrangeSystem& L, int states,
                    std::uint64_t seed, std::vector<SymbolicCheck>* checks) {
  if (!FlatPath(surface)) return;
  const Symbols& s = Sym();
  BasicFlow<ex> pid = SymbolicFlow(preset, surface, Control::kPdH0);
  pid.k3 = s.k3;  // h0 + k1 a + k2 a' + k3 A: the library's torque with every gain symbolic
  const ex torque = PidTorque();
  const HeldWheel held = DeriveHeldWheel(preset, surface);
  const ex f = Exact(StickFriction(pid, ex(s.alpha), ex(s.alpha_dot), ex(s.A)));
  const std::string where = fmt::format("{} {}", ToString(preset), ToString(surface));
  checks->push_back(ExactCheck(
      {fmt::format("StickFriction f = -phi holding beta' = beta'' = 0 ({})", where),
       fmt::format("\\texttt{{StickFriction}} $f = -\\varphi|_{{\\dot\\beta=\\ddot\\beta=0}}$ ({})",
                   where)},
      -held.phi.subs(s.h == torque) - f));
  const ex rate = Exact(StickFrictionRate<ExDual>(pid, ex(s.alpha), ex(s.alpha_dot), ex(s.A)));
  checks->push_back(ExactCheck(
      {fmt::format("StickFrictionRate = df/dtau along the stick flow ({})", where),
       fmt::format("\\texttt{{StickFrictionRate}} $= df/d\\tau$ along the stick flow ({})", where)},
      DerivedFrictionRate(held) - rate));
  if (states > 0) {
    checks->push_back(NumericCheck(
        {fmt::format("StickFrictionRate on ceres::Jet at {} random states ({}), relative 1e-13",
                     states, where),
         fmt::format("\\texttt{{StickFrictionRate}} on \\texttt{{ceres::Jet}} at {} random states "
                     "({}), relative $10^{{-13}}$", states, where)},
        JetRateWorst(preset, surface, DerivedFrictionRate(held), states, seed), states, 1e-13));
  }
  if (surface != SurfaceKind::kSoft) return;

  const lst at_rest{s.beta_ddot == 0, s.beta_dot == 0};
  const ex rest = GiNaC::lsolve(lst{L.eq_alpha.subs(at_rest) == 0, L.eq_beta.subs(at_rest) == 0},
                                lst{s.alpha_ddot, s.sgn});
  checks->push_back(ExactCheck(
      {fmt::format("rest: the sgn in Sgn(0) that holds the wheel = StickFriction/nu, so stick "
                   "iff |f| <= nu ({})", where),
       fmt::format("rest: the $\\operatorname{{sgn}} \\in [-1, 1]$ that holds the wheel "
                   "$= f/\\nu$, so stick iff $|f| \\le \\nu$ ({})", where)},
      rest.op(1).rhs().subs(s.h == torque) - f / s.nu));
  const ex D = s.rho * (2 + s.zeta * GiNaC::pow(GiNaC::sin(s.alpha), 2));
  for (int side : {1, -1}) {
    const ex beta_ddot =
        L.beta_ddot.subs(lst{s.sgn == side, s.beta_dot == 0}).subs(s.h == torque);
    const char* sign = side > 0 ? "+" : "-";
    checks->push_back(ExactCheck(
        {fmt::format("SLIP({0}1) at rest: {0}beta'' = ({0}f - nu)/D, D = rho(2 + zeta sin^2 "
                     "alpha) > 0: starts on side {0} iff {0}f > nu ({1})", sign, where),
         fmt::format("SLIP(${0}1$) at rest: ${0}\\ddot\\beta = ({0}f - \\nu)/D$, $D = \\rho(2 + "
                     "\\zeta\\sin^2\\alpha) > 0$: starts on side ${0}$ iff ${0}f > \\nu$ ({1})",
                     sign, where)},
        side * beta_ddot - (side * f - s.nu) / D));
  }
  if (states > 0) {
    checks->push_back(NumericCheck(
        {fmt::format("ModeAtRest = the slip that leaves beta' = 0, else stick, at {} random states "
                     "({}), mismatches 0", states, where),
         fmt::format("\\texttt{{ModeAtRest}} = the slip that leaves $\\dot\\beta = 0$, else stick, "
                     "at {} random states ({}), mismatches 0", states, where)},
        RestRuleMismatches(preset, L, states, seed), states, 0.0));
  }
}

}  // namespace wip::symbolic_detail

namespace wip {

using namespace symbolic_detail;  // the layer's shared parts (symbolic_internal.h)

std::string HoldingFrictionDifference(Preset preset, SurfaceKind surface,
                                      std::string_view friction) {
  RequireFlatPath(surface);
  const HeldWheel held = DeriveHeldWheel(preset, surface);
  Canonical canonical;
  return Text(canonical.Display(-held.phi - Parse(friction, "friction")));
}

std::string StickFrictionRateDifference(Preset preset, SurfaceKind surface,
                                        std::string_view rate) {
  RequireFlatPath(surface);
  Canonical canonical;
  return Text(canonical.Display(DerivedFrictionRate(DeriveHeldWheel(preset, surface)) -
                                Parse(rate, "rate")));
}

}  // namespace wip
