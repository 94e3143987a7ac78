// Derive (symbolic.h): the library's right-hand sides, laws and PID cubic proved against Lagrange.
#include "symbolic_internal.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "wip/dynamics.h"
#include "wip/error.h"
#include "wip/invariants.h"
#include "wip/linearize.h"

namespace wip::symbolic_detail {

// A comparison at `states` random points: passes when the worst difference is within tolerance.
SymbolicCheck NumericCheck(Said name, double worst, int states, double tolerance) {
  SymbolicCheck c;
  c.name = std::move(name.text);
  c.name_latex = std::move(name.latex);
  c.numeric_difference = worst;
  c.states = states;
  c.passed = worst <= tolerance;
  c.difference = fmt::format("{:.3g}", worst);
  c.difference_latex = LatexDecimal(c.difference);
  return c;
}

SymbolicCheck ExactCheck(Said name, const ex& difference) {
  Canonical canonical;
  SymbolicCheck c;
  c.name = std::move(name.text);
  c.name_latex = std::move(name.latex);
  const ex shown = canonical.Display(difference);
  c.passed = shown.is_zero();
  c.difference = Text(shown);
  c.difference_latex = Latex(shown);
  return c;
}

namespace {

Surface NumericGround(SurfaceKind surface, double eps, double nu, double amplitude,
                      double wave) {
  switch (surface) {
    case SurfaceKind::kIncline: return Incline{eps};
    case SurfaceKind::kSoft: return Soft{nu};
    case SurfaceKind::kCurve: return BumpsCurve(amplitude, wave);
    case SurfaceKind::kFlat: break;
  }
  return Flat{};
}

}  // namespace

// Random states and parameters; the symbolic expression against the library's double code.
NumericCase RandomCase(Preset preset, SurfaceKind surface, std::mt19937_64& rng) {
  const Symbols& s = Sym();
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const double zeta = uniform(0.5, 20.0), rho = uniform(0.05, 1.0), eps = uniform(-0.6, 0.6);
  const double nu = uniform(0.01, 0.5), amplitude = uniform(0.05, 0.4), wave = uniform(0.2, 2.0);
  const Gains g{uniform(0.0, 5.0), uniform(0.0, 2.0), uniform(0.0, 1.0), uniform(-0.5, 0.5)};
  NumericCase c{Model(Params(zeta, rho), preset, NumericGround(surface, eps, nu, amplitude, wave)),
                Controller{g, {}, {}}, {}, amplitude, wave};
  c.values = {{s.zeta, zeta}, {s.rho, rho}, {s.eps, eps}, {s.nu, nu}, {s.k1, g.k1},
              {s.k2, g.k2}, {s.k3, g.k3}, {s.h0, g.h0}};
  return c;
}

namespace {

// Full and reduced right-hand sides: derived from the Lagrangian, and the library's templates
// instantiated on expressions; both the simplified difference and random states.
void CheckRightHandSides(Preset preset, SurfaceKind surface, const LagrangeSystem& L,
                         int states, std::uint64_t seed, std::vector<SymbolicCheck>* checks) {
  const Symbols& s = Sym();
  const BasicFlow<ex> flow = SymbolicFlow(preset, surface, Control::kPdH0);
  // h0 + k1 a + k2 a' + k3 A: the library's torque with every gain symbolic.
  BasicFlow<ex> pid = flow;
  pid.k3 = s.k3;
  const ex torque = s.h0 + s.k1 * s.alpha + s.k2 * s.alpha_dot + s.k3 * s.A;
  const ex phi = PhiOf(surface);
  const ex derived_alpha = L.alpha_ddot.subs(s.h == torque);
  const ex derived_beta = L.beta_ddot.subs(s.h == torque);

  ex y[kFullDim] = {s.alpha, s.alpha_dot, s.beta, s.beta_dot, s.A};
  ex dydt[kFullDim];
  FullRhs(pid, y, dydt, phi);
  const ex library_alpha = Exact(dydt[kAlphaDot]), library_beta = Exact(dydt[kBetaDot]);
  const std::string where = fmt::format("{} {}", ToString(preset), ToString(surface));
  checks->push_back(
      ExactCheck({fmt::format("FullRhs alpha'' = Lagrange ({})", where),
                  fmt::format("\\texttt{{FullRhs}} $\\ddot\\alpha$ = Lagrange ({})", where)},
                 derived_alpha - library_alpha));
  checks->push_back(
      ExactCheck({fmt::format("FullRhs beta'' = Lagrange ({})", where),
                  fmt::format("\\texttt{{FullRhs}} $\\ddot\\beta$ = Lagrange ({})", where)},
                 derived_beta - library_beta));
  ex reduced_alpha, reduced_beta;
  const bool straight = surface != SurfaceKind::kCurve;
  if (straight) {
    reduced_alpha = Exact(ReducedAlphaDdot(pid, ex(s.alpha), ex(s.alpha_dot), ex(s.A), phi));
    reduced_beta =
        Exact(ReducedWheelAcceleration(pid, ex(s.alpha), ex(s.alpha_dot), ex(s.A), phi));
    checks->push_back(
        ExactCheck({fmt::format("ReducedAlphaDdot = Lagrange ({})", where),
                    fmt::format("\\texttt{{ReducedAlphaDdot}} = Lagrange ({})", where)},
                   derived_alpha - reduced_alpha));
    checks->push_back(ExactCheck(
        {fmt::format("ReducedWheelAcceleration = Lagrange ({})", where),
         fmt::format("\\texttt{{ReducedWheelAcceleration}} = Lagrange ({})", where)},
        derived_beta - reduced_beta));
  }

  // Random states: the derived expressions evaluated in 30 digits against the library in doubles.
  std::mt19937_64 rng(seed);
  double worst_full = 0.0, worst_reduced = 0.0;
  const ScopedDigits digits(30);
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  constexpr int kCases = 10;  // parameter sets; the states are spread over them
  for (int c = 0; c < kCases && states > 0; ++c) {
    NumericCase nc = RandomCase(preset, surface, rng);
    exmap values = nc.values;
    ex alpha_expr = derived_alpha.subs(values), beta_expr = derived_beta.subs(values);
    if (surface == SurfaceKind::kCurve) {
      const ex zb = nc.amplitude * GiNaC::sin(nc.wavenumber * s.beta);
      const exmap path = {{path_z(s.beta), zb}, {path_z1(s.beta), zb.diff(s.beta)}};
      alpha_expr = alpha_expr.subs(path);
      beta_expr = beta_expr.subs(path);
    }
    const double nu = ToDouble(ex(s.nu).subs(values));
    const double phi_value = surface == SurfaceKind::kSoft ? -nu : 0.0;  // sgn = +1
    const Flow numeric_flow = Flow::Of(nc.model, nc.controller);
    const int per_case = states / kCases + (c < states % kCases ? 1 : 0);
    for (int i = 0; i < per_case; ++i) {
      const double state[kFullDim] = {uniform(-3.0, 3.0), uniform(-3.0, 3.0), uniform(-10, 10),
                                      uniform(-3.0, 3.0), uniform(-2.0, 2.0)};
      double rates[kFullDim];
      FullRhs(numeric_flow, state, rates, phi_value);
      const exmap at = {{s.alpha, state[0]}, {s.alpha_dot, state[1]}, {s.beta, state[2]},
                        {s.beta_dot, state[3]}, {s.A, state[4]}, {s.sgn, 1}};
      const double a = ToDouble(alpha_expr.subs(at)), b = ToDouble(beta_expr.subs(at));
      worst_full = std::max({worst_full, std::fabs(a - rates[kAlphaDot]) / (1 + std::fabs(a)),
                             std::fabs(b - rates[kBetaDot]) / (1 + std::fabs(b))});
      if (straight) {
        const double ra =
            ReducedAlphaDdot(numeric_flow, state[0], state[1], state[4], phi_value);
        const double rb =
            ReducedWheelAcceleration(numeric_flow, state[0], state[1], state[4], phi_value);
        worst_reduced = std::max({worst_reduced, std::fabs(a - ra) / (1 + std::fabs(a)),
                                  std::fabs(b - rb) / (1 + std::fabs(b))});
      }
    }
  }
  if (states > 0) {
    checks->push_back(NumericCheck(
        {fmt::format("FullRhs at {} random states ({}), relative 1e-13", states, where),
         fmt::format("\\texttt{{FullRhs}} at {} random states ({}), relative $10^{{-13}}$", states,
                     where)},
        worst_full, states, 1e-13));
    if (straight) {
      checks->push_back(NumericCheck(
          {fmt::format("Reduced right-hand side at {} random states ({}), relative 1e-13", states,
                       where),
           fmt::format("Reduced right-hand side at {} random states ({}), relative $10^{{-13}}$",
                       states, where)},
          worst_reduced, states, 1e-13));
    }
  }
}

// The stationary function G that equilibria, folds, the soft branches, NearestEquilibrium and the
// report call (dynamics.h StationaryFunction) is a(alpha) alpha'' at alpha' = 0 under PD with h0,
// a = 2 + zeta sin^2 theta (ERRATA.md 2.4), and the G', G'' they use (StationaryTaylor, forward
// differentiation) are its derivatives: all three exactly, on the Lagrangian's alpha''.
void CheckStationaryFunction(Preset preset, SurfaceKind surface, const LagrangeSystem& L,
                             std::vector<SymbolicCheck>* checks) {
  if (surface == SurfaceKind::kCurve) return;  // G is the straight path's
  const Symbols& s = Sym();
  const BasicFlow<ex> flow = SymbolicFlow(preset, surface, Control::kPdH0);
  const ex phi = PhiOf(surface);
  const ex theta = s.alpha - flow.sigma * flow.eps;
  const ex a = 2 + s.zeta * GiNaC::pow(GiNaC::sin(theta), 2);
  const ex torque = s.h0 + s.k1 * s.alpha + s.k2 * s.alpha_dot;
  const ex derived = L.alpha_ddot.subs(s.h == torque).subs(s.alpha_dot == 0) * a;
  const ex g = Exact(StationaryFunction(flow, ex(s.alpha), phi));
  const SecondOrder<ex> taylor = StationaryTaylor(flow, ex(s.alpha), phi);
  const std::string where = fmt::format("{} {}", ToString(preset), ToString(surface));
  checks->push_back(ExactCheck(
      {fmt::format("StationaryFunction G = a alpha'' at alpha' = 0 ({})", where),
       fmt::format("\\texttt{{StationaryFunction}} $G = a\\ddot\\alpha|_{{\\dot\\alpha=0}}$ ({})",
                   where)},
      derived - g));
  checks->push_back(ExactCheck(
      {fmt::format("StationaryTaylor G' = dG/dalpha ({})", where),
       fmt::format("\\texttt{{StationaryTaylor}} $G' = dG/d\\alpha$ ({})", where)},
      Exact(taylor.first) - g.diff(s.alpha)));
  checks->push_back(ExactCheck(
      {fmt::format("StationaryTaylor G'' = d2G/dalpha2 ({})", where),
       fmt::format("\\texttt{{StationaryTaylor}} $G'' = d^2G/d\\alpha^2$ ({})", where)},
      Exact(taylor.second) - g.diff(s.alpha, 2)));
}

// The blocked wheel that the soft ground's stick mode, its blocked-wheel equilibria and the held
// wheel on a curved path call (dynamics.h StickAlphaDdot, BlockedWheelFunction, BlockedWheelTaylor)
// is the Lagrangian's first row with beta' = beta'' = 0 (SOFT.md section 1), on every ground.
void CheckBlockedWheel(Preset preset, SurfaceKind surface, const LagrangeSystem& L,
                       std::vector<SymbolicCheck>* checks) {
  const Symbols& s = Sym();
  const BasicFlow<ex> flow = SymbolicFlow(preset, surface, Control::kPdH0);
  const ex row = L.eq_alpha.subs(lst{s.beta_ddot == 0, s.beta_dot == 0});
  const ex derived = GiNaC::lsolve(row == 0, s.alpha_ddot);  // h symbolic
  const std::string where = fmt::format("{} {}", ToString(preset), ToString(surface));
  checks->push_back(ExactCheck(
      {fmt::format("StickAlphaDdot = alpha'' with beta' = beta'' = 0 ({})", where),
       fmt::format("\\texttt{{StickAlphaDdot}} $= \\ddot\\alpha|_{{\\dot\\beta=\\ddot\\beta=0}}$ ({})",
                   where)},
      derived - Exact(StickAlphaDdot(flow, ex(s.alpha), ex(s.h)))));
  const ex at_rest = derived.subs(s.h == s.h0 + s.k1 * s.alpha).subs(s.alpha_dot == 0);
  const ex g = Exact(BlockedWheelFunction(flow, ex(s.alpha)));
  const SecondOrder<ex> taylor = BlockedWheelTaylor(flow, ex(s.alpha));
  checks->push_back(ExactCheck(
      {fmt::format("BlockedWheelFunction g = alpha'' at rest under PD + h0 ({})", where),
       fmt::format("\\texttt{{BlockedWheelFunction}} $g = \\ddot\\alpha$ at rest, PD $+\\,h_0$ ({})",
                   where)},
      at_rest - g));
  checks->push_back(ExactCheck(
      {fmt::format("BlockedWheelTaylor g' = dg/dalpha ({})", where),
       fmt::format("\\texttt{{BlockedWheelTaylor}} $g' = dg/d\\alpha$ ({})", where)},
      Exact(taylor.first) - g.diff(s.alpha)));
  checks->push_back(ExactCheck(
      {fmt::format("BlockedWheelTaylor g'' = d2g/dalpha2 ({})", where),
       fmt::format("\\texttt{{BlockedWheelTaylor}} $g'' = d^2g/d\\alpha^2$ ({})", where)},
      Exact(taylor.second) - g.diff(s.alpha, 2)));
}

void CheckLaws(Preset preset, SurfaceKind surface, const LagrangeSystem& L,
               std::vector<SymbolicCheck>* checks) {
  const Symbols& s = Sym();
  const std::string where = fmt::format("{} {}", ToString(preset), ToString(surface));
  const ex phi = PhiOf(surface);
  if (surface != SurfaceKind::kCurve) {
    // The uncontrolled law (E_0 flat, E_eps incline, calE_nu with k = 0 on soft ground).
    const BasicFlow<ex> none = SymbolicFlow(preset, surface, Control::kNone);
    const ex e_none = Exact(ConservationLaw(none, ex(s.alpha), ex(s.alpha_dot), phi));
    const bool incline = surface == SurfaceKind::kIncline;
    const bool soft = surface == SurfaceKind::kSoft;
    const std::string name0 = incline ? "E_eps" : soft ? "E_nu (k = 0)" : "E_0";
    const std::string tex0 = incline ? "dE_\\varepsilon/d\\tau = 0$"
                             : soft  ? "dE_\\nu/d\\tau = 0$ ($k = 0$)"
                                     : "dE_0/d\\tau = 0$";
    checks->push_back(ExactCheck(
        {fmt::format("d{}/dtau = 0 uncontrolled ({})", name0, where),
         fmt::format("${} uncontrolled ({})", tex0, where)},
        AlongFlow(e_none, L.alpha_ddot.subs(s.h == 0))));
    // The PD law with h0 and its rate -2 k2 f alpha'^2.
    const BasicFlow<ex> pd = SymbolicFlow(preset, surface, Control::kPdH0);
    const ex law = Exact(ConservationLaw(pd, ex(s.alpha), ex(s.alpha_dot), phi));
    const ex rate = Exact(ConservationLawRate(pd, ex(s.alpha), ex(s.alpha_dot)));
    const std::string name = incline ? "calE_eps" : soft ? "calE_nu (branch sgn)" : "calE_0";
    const std::string tex = incline ? "\\mathcal{E}_\\varepsilon"
                            : soft  ? "\\mathcal{E}_\\nu"
                                    : "\\mathcal{E}_0";
    const std::string branch = soft ? " (branch $\\operatorname{sgn}\\dot\\beta$)" : "";
    const ex along = AlongFlow(law, WithControl(L.alpha_ddot, Control::kPdH0));
    checks->push_back(ExactCheck(
        {fmt::format("d{}/dtau = ConservationLawRate, PD + h0 ({})", name, where),
         fmt::format("$d{}/d\\tau$ = \\texttt{{ConservationLawRate}}, PD $+\\,h_0${} ({})", tex,
                     branch, where)},
        along - rate));
    checks->push_back(ExactCheck({fmt::format("{} conserved for k2 = 0 ({})", name, where),
                                  fmt::format("${}${} conserved for $k_2 = 0$ ({})", tex, branch,
                                              where)},
                                 along.subs(s.k2 == 0)));
    // G(alpha) = -V'(alpha): the equilibria of the library are the stationary points of the law.
    const ex potential = Exact(Potential(pd, ex(s.alpha), phi));
    const ex a_coeff = 2 + s.zeta * GiNaC::pow(GiNaC::sin(s.alpha - pd.sigma * pd.eps), 2);
    checks->push_back(ExactCheck(
        {fmt::format("-V'(alpha) = a(alpha) alpha''|alpha'=0 ({})", where),
         fmt::format("$-V'(\\alpha) = a(\\alpha)\\,\\ddot\\alpha|_{{\\dot\\alpha=0}}$ ({})",
                     where)},
        -potential.diff(s.alpha) -
            a_coeff * WithControl(L.alpha_ddot, Control::kPdH0).subs(s.alpha_dot == 0)));
  }
  // The full-model energy H: dH/dtau = motor power (+ rho phi beta', the friction's power).
  const BasicFlow<ex> full = SymbolicFlow(preset, surface, Control::kNone);
  ex y[kFullDim] = {s.alpha, s.alpha_dot, s.beta, s.beta_dot, s.A};
  const ex height = Specialise(path_height(s.beta), surface);
  const ex H = Exact(FullEnergy(full, y, height));
  const ex dH = TimeDerivative(H).subs(lst{s.alpha_ddot == L.alpha_ddot, s.beta_ddot == L.beta_ddot});
  const ex power = Exact(MotorPower(full, ex(s.h), ex(s.alpha_dot), ex(s.beta_dot))) +
                   s.rho * phi * s.beta_dot;
  checks->push_back(ExactCheck(
      {fmt::format("dH/dtau = MotorPower + rho phi beta' ({})", where),
       fmt::format("$dH/d\\tau$ = \\texttt{{MotorPower}} $+\\,\\rho\\varphi\\dot\\beta$ ({})",
                   where)},
      dH - power));
  checks->push_back(ExactCheck({fmt::format("H = T + Pi of the Lagrangian ({})", where),
                                fmt::format("$H = T + \\Pi$ of the Lagrangian ({})", where)},
                               H - L.T - L.Pi));
}

void CheckPid(Preset preset, const LagrangeSystem& L, std::uint64_t seed,
              std::vector<SymbolicCheck>* checks) {
  const Symbols& s = Sym();
  const ex cubic = PidPolynomial(L);
  const Coupling k = CouplingOf(preset);
  const ex S = k.c_b / 2 + (s.zeta + 2) * k.c_a / 2;  // s = p + q (ERRATA.md 2.5)
  const ex closed = GiNaC::pow(s.lambda, 3) + s.k2 * S * GiNaC::pow(s.lambda, 2) +
                    (s.k1 * S - s.zeta / 2 - 1) * s.lambda + s.k3 * S;
  checks->push_back(ExactCheck(
      {fmt::format("PID cubic det(lambda I - J) = lambda^3 + k2 s lambda^2 + (k1 s - zeta/2 - 1) "
                   "lambda + k3 s ({})", ToString(preset)),
       fmt::format("PID cubic $\\det(\\lambda I - J) = \\lambda^3 + k_2 s\\lambda^2 + (k_1 s - "
                   "\\zeta/2 - 1)\\lambda + k_3 s$ ({})", ToString(preset))},
      cubic - closed));
  // Against the closed form `wip rh` uses and the Jet linearization, at random gains.
  std::mt19937_64 rng(seed + 7);
  double worst = 0.0;
  for (int i = 0; i < 50; ++i) {
    NumericCase nc = RandomCase(preset, SurfaceKind::kFlat, rng);
    nc.controller.gains.h0 = 0.0;
    const std::vector<double> closed_form = PidCharacteristicPolynomial(nc.model, nc.controller.gains);
    const Linearization lin = Linearize(nc.model, nc.controller);
    const ex c = cubic.subs(nc.values);
    for (int d = 0; d <= 3; ++d) {
      const double coefficient = ToDouble(c.coeff(s.lambda, 3 - d));
      worst = std::max(worst, std::fabs(coefficient - closed_form[d]) / (1 + std::fabs(coefficient)));
      if (lin.found && lin.coefficients.size() == 4) {
        worst = std::max(worst, std::fabs(coefficient - lin.coefficients[d]) /
                                    (1 + std::fabs(coefficient)));
      }
    }
  }
  checks->push_back(NumericCheck(
      {fmt::format("PID cubic = PidCharacteristicPolynomial and Linearize at 50 random gain sets "
                   "({}), relative 1e-12", ToString(preset)),
       fmt::format("PID cubic = \\texttt{{PidCharacteristicPolynomial}} and \\texttt{{Linearize}} "
                   "at 50 random gain sets ({}), relative $10^{{-12}}$", ToString(preset))},
      worst, 50, 1e-12));
}

}  // namespace
}  // namespace wip::symbolic_detail

namespace wip {

using namespace symbolic_detail;  // the layer's shared parts (symbolic_internal.h)

bool Derivation::all_passed() const {
  return std::all_of(checks.begin(), checks.end(), [](const SymbolicCheck& c) { return c.passed; });
}

Derivation Derive(const DeriveOptions& o) {
  if (o.random_states < 0 || o.random_states > 1000000) {
    throw invalid_argument("states", fmt::format("states = {} is out of range: allowed [0, 1e6]",
                                                 o.random_states));
  }
  const Symbols& s = Sym();
  Derivation d;
  d.preset = o.preset;
  d.surface = o.surface;
  const Coupling k = CouplingOf(o.preset);
  const LagrangeSystem L = DeriveLagrange(k, o.surface);
  auto add = [&](std::string name, const ex& e) {
    const ex shown = Canonical::ToSymbols(e);
    d.equations.push_back({std::move(name), Text(shown), Latex(shown)});
  };
  add("T", L.T);
  add("Pi", L.Pi);
  add("Q_alpha", L.Q_alpha);
  add("Q_beta", L.Q_beta);
  Canonical simplify;
  add("lagrange_alpha", GiNaC::collect(simplify.Display(L.eq_alpha).expand(),
                                       lst{s.alpha_ddot, s.beta_ddot}));
  add("lagrange_beta", GiNaC::collect(simplify.Display(L.eq_beta).expand(),
                                      lst{s.beta_ddot, s.alpha_ddot}));
  add("alpha_ddot", GiNaC::collect(simplify.Display(L.alpha_ddot), lst{s.h, s.alpha_dot}));
  add("beta_ddot", GiNaC::collect(simplify.Display(L.beta_ddot), lst{s.h, s.alpha_dot}));
  {
    // The same accelerations in the library's compact form (proved equal below), torque h.
    BasicFlow<ex> torque = SymbolicFlow(o.preset, o.surface, Control::kNone);
    torque.h0 = s.h;
    const ex phi = PhiOf(o.surface);
    ex y[kFullDim] = {s.alpha, s.alpha_dot, s.beta, s.beta_dot, s.A};
    ex dydt[kFullDim];
    FullRhs(torque, y, dydt, phi);
    add("alpha_ddot_library_form", Exact(dydt[kAlphaDot]));
    add("beta_ddot_library_form", Exact(dydt[kBetaDot]));
  }
  if (o.surface != SurfaceKind::kCurve) {
    const ex phi = PhiOf(o.surface);
    const BasicFlow<ex> pd = SymbolicFlow(o.preset, o.surface, Control::kPdH0);
    add("conservation_law", Exact(ConservationLaw(pd, ex(s.alpha), ex(s.alpha_dot), phi)));
    add("conservation_law_rate", Exact(ConservationLawRate(pd, ex(s.alpha), ex(s.alpha_dot))));
  }
  if (o.surface == SurfaceKind::kFlat) {
    add("pid_characteristic_polynomial", GiNaC::collect(PidPolynomial(L), s.lambda));
  }

  // The Lagrangian is the section-2 one only if the potential's path is the kinetic path and
  // carries both masses (gamma = -sigma (1 + zeta)); the paper's own model fails this (row 7).
  {
    d.properties.push_back(ExactCheck(
        {"potential path = kinetic path, both masses (gamma = -sigma(1+zeta))",
         "potential path = kinetic path, both masses ($\\gamma = -\\sigma(1+\\zeta)$)"},
        k.gamma + k.sigma * (1 + s.zeta)));
  }
  {
    // An internal motor torque does no work on the whole robot: Q_alpha + Q_beta = 0 (row 19).
    d.properties.push_back(ExactCheck(
        {"action-reaction: Q_alpha + Q_beta = 0 for phi = 0",
         "action--reaction: $Q_\\alpha + Q_\\beta = 0$ for $\\varphi = 0$"},
        (L.Q_alpha + L.Q_beta).subs(s.nu == 0)));
  }
  CheckRightHandSides(o.preset, o.surface, L, o.random_states, o.seed, &d.checks);
  CheckStationaryFunction(o.preset, o.surface, L, &d.checks);
  CheckBlockedWheel(o.preset, o.surface, L, &d.checks);
  CheckStickSlip(o.preset, o.surface, L, o.random_states, o.seed, &d.checks);
  CheckMotor(o.preset, o.surface, L, &d.checks);
  CheckLaws(o.preset, o.surface, L, &d.checks);
  if (o.surface == SurfaceKind::kFlat) {
    // The pendulum limit zeta -> 0 (ERRATA row 8): alpha'' = sin alpha, E = alpha'^2/2 + cos alpha.
    const ex pendulum = PendulumLimit(L.alpha_ddot.subs(s.h == 0));
    d.checks.push_back(ExactCheck({"zeta -> 0: alpha'' = sin(alpha) (EqPendulum)",
                                   "$\\zeta \\to 0$: $\\ddot\\alpha = \\sin\\alpha$ (EqPendulum)"},
                                  pendulum - GiNaC::sin(s.alpha)));
    d.checks.push_back(ExactCheck(
        {"dE/dtau = 0 for E = alpha'^2/2 + cos(alpha) along EqPendulum",
         "$dE/d\\tau = 0$ for $E = \\dot\\alpha^2/2 + \\cos\\alpha$ along EqPendulum"},
        AlongFlow(s.alpha_dot * s.alpha_dot / 2 + GiNaC::cos(s.alpha), pendulum)));
    CheckPid(o.preset, L, o.seed, &d.checks);
  }
  if (o.check_paper) d.paper = CheckPaper();
  return d;
}

std::string SimplifiedDifference(std::string_view a, std::string_view b) {
  Canonical canonical;
  return Text(canonical.Display(Parse(a, "a") - Parse(b, "b")));
}

std::string DerivedDifference(Preset preset, SurfaceKind surface, std::string_view quantity,
                              std::string_view expected) {
  const LagrangeSystem L = DeriveLagrange(CouplingOf(preset), surface);
  ex derived;
  if (quantity == "alpha_ddot") {
    derived = L.alpha_ddot;
  } else if (quantity == "beta_ddot") {
    derived = L.beta_ddot;
  } else {
    throw invalid_argument("quantity", fmt::format("quantity = '{}' is unknown: allowed "
                                                   "alpha_ddot, beta_ddot", quantity));
  }
  Canonical canonical;
  return Text(canonical.Display(derived - Parse(expected, "expected")));
}

std::string ConservationLawDifference(Preset preset, SurfaceKind surface,
                                      std::string_view law, std::string_view rate) {
  if (surface == SurfaceKind::kCurve) {
    throw invalid_argument("surface", "a conservation law of the reduced flow needs a straight "
                                      "path: allowed flat, incline, soft");
  }
  const LagrangeSystem L = DeriveLagrange(CouplingOf(preset), surface);
  const ex along = AlongFlow(Parse(law, "law"), WithControl(L.alpha_ddot, Control::kPdH0));
  Canonical canonical;
  return Text(canonical.Display(along - Parse(rate, "rate")));
}

}  // namespace wip
