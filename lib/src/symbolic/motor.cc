// The DC motor (motor.h) proved against the Lagrangian: its torque mu = U (h_V - c_m omega),
// omega = beta' - alpha', as the generalised forces Q_alpha = -mu, Q_beta = +mu (ERRATA row 19);
// the library's FullRhs on a flow with a symbolic motor equal to the equations derived with those
// forces; the back-EMF compensation cancelling the damping; and the motor's power
// mu omega = U (h_V omega - c_m omega^2), of which the back-EMF dissipates U c_m omega^2 >= 0.
#include <string>
#include <vector>

#include <fmt/format.h>

#include "symbolic_internal.h"
#include "wip/dynamics.h"
#include "wip/invariants.h"

namespace wip::symbolic_detail {
namespace {

// The motor's own symbols: the voltage's torque h_V (any value within the supply: the clamp only
// chooses it), the damping c_m and the stall torque h_s.
struct MotorSymbols {
  symbol h_v{"h_V", "h_V"}, c_m{"c_m", "c_m"}, h_s{"h_s", "h_s"};
};
const MotorSymbols& MotorSym() {
  static const MotorSymbols symbols;
  return symbols;
}

// U / (M g l), the preset's torque unit in the Lagrangian's units: 2 r/l (mu = 2 M r g h) or 2
// (mu = 2 M l g h).
ex TorqueUnitRatio(Preset preset) {
  return preset == Preset::kPhysical ? ex(2 * Sym().rho) : ex(2);
}

// A symbolic flow of `preset` on `surface` whose law commands h_V, with the symbolic motor.
BasicFlow<ex> MotorFlow(Preset preset, SurfaceKind surface, bool compensated) {
  const MotorSymbols& m = MotorSym();
  BasicFlow<ex> f = SymbolicFlow(preset, surface, Control::kNone);
  f.h0 = m.h_v;
  f.motorised = true;
  f.motor_compensated = compensated;
  f.motor_damping = m.c_m;
  f.stall_torque = m.h_s;
  return f;
}

}  // namespace

void CheckMotor(Preset preset, SurfaceKind surface, const LagrangeSystem& L,
                std::vector<SymbolicCheck>* checks) {
  // The motor needs an action-reaction pair (the paper's terms are none) and the full equations
  // (soft ground's stick mode is refused with a motor): model_choice.cc's rules.
  if (preset == Preset::kPaper || surface == SurfaceKind::kSoft) return;
  const Symbols& s = Sym();
  const MotorSymbols& m = MotorSym();
  const std::string where = fmt::format("{} {}", ToString(preset), ToString(surface));
  const ex omega = s.beta_dot - s.alpha_dot;
  const ex h_motor = m.h_v - m.c_m * omega;       // motor.h: h = h_V - c_m (beta' - alpha')
  const ex mu = TorqueUnitRatio(preset) * h_motor;  // in units M g l
  // The preset's ideal forces at h = the motor's torque are -mu and +mu.
  checks->push_back(ExactCheck(
      {fmt::format("motor: Q_alpha = -mu, mu = U (h_V - c_m (beta' - alpha')) ({})", where),
       fmt::format("motor: $Q_\\alpha = -\\mu$, $\\mu = U(h_V - c_m(\\dot\\beta - "
                   "\\dot\\alpha))$ ({})", where)},
      L.Q_alpha.subs(s.h == h_motor) + mu));
  checks->push_back(ExactCheck(
      {fmt::format("motor: Q_beta = +mu ({})", where),
       fmt::format("motor: $Q_\\beta = +\\mu$ ({})", where)},
      L.Q_beta.subs(s.h == h_motor) - mu));
  // The Euler-Lagrange equations with the motor's forces, solved for the accelerations.
  const ex el_alpha = L.eq_alpha + L.Q_alpha, el_beta = L.eq_beta + L.Q_beta;
  const ex solution = GiNaC::lsolve(lst{el_alpha + mu == 0, el_beta - mu == 0},
                                    lst{s.alpha_ddot, s.beta_ddot});
  const ex derived_alpha = GiNaC::normal(solution.op(0).rhs());
  const ex derived_beta = GiNaC::normal(solution.op(1).rhs());

  ex y[kFullDim] = {s.alpha, s.alpha_dot, s.beta, s.beta_dot, s.A};
  ex dydt[kFullDim];
  FullRhs(MotorFlow(preset, surface, false), y, dydt);
  checks->push_back(ExactCheck(
      {fmt::format("FullRhs alpha'' with a motor = Lagrange with Q = -+mu ({})", where),
       fmt::format("\\texttt{{FullRhs}} $\\ddot\\alpha$ with a motor = Lagrange with $Q = "
                   "\\mp\\mu$ ({})", where)},
      derived_alpha - Exact(dydt[kAlphaDot])));
  checks->push_back(ExactCheck(
      {fmt::format("FullRhs beta'' with a motor = Lagrange with Q = -+mu ({})", where),
       fmt::format("\\texttt{{FullRhs}} $\\ddot\\beta$ with a motor = Lagrange with $Q = "
                   "\\mp\\mu$ ({})", where)},
      derived_beta - Exact(dydt[kBetaDot])));
  // With the back-EMF compensated (within the supply) the wheel gets the commanded torque.
  ex ideal[kFullDim], compensated[kFullDim];
  BasicFlow<ex> torque = SymbolicFlow(preset, surface, Control::kNone);
  torque.h0 = m.h_v;
  FullRhs(torque, y, ideal);
  FullRhs(MotorFlow(preset, surface, true), y, compensated);
  for (int row : {kAlphaDot, kBetaDot}) {
    const char* q = row == kAlphaDot ? "alpha''" : "beta''";
    const char* q_latex = row == kAlphaDot ? "$\\ddot\\alpha$" : "$\\ddot\\beta$";
    checks->push_back(ExactCheck(
        {fmt::format("motor with back-EMF compensation: {} = the ideal torque source's ({})", q,
                     where),
         fmt::format("motor with back-EMF compensation: {} = the ideal torque source's ({})",
                     q_latex, where)},
        Exact(ideal[row] - compensated[row])));
  }
  // The power: dH/dtau along the motor's equations = MotorPower of its torque = U (h_V w - c_m w^2).
  const BasicFlow<ex> full = SymbolicFlow(preset, surface, Control::kNone);
  const ex H = Exact(FullEnergy(full, y, Specialise(path_height(s.beta), surface)));
  const ex dH = TimeDerivative(H).subs(lst{s.alpha_ddot == derived_alpha,
                                           s.beta_ddot == derived_beta});
  const ex power = Exact(MotorPower(full, h_motor, ex(s.alpha_dot), ex(s.beta_dot)));
  checks->push_back(ExactCheck(
      {fmt::format("motor: dH/dtau = MotorPower(h_V - c_m (beta' - alpha')) ({})", where),
       fmt::format("motor: $dH/d\\tau$ = \\texttt{{MotorPower}}$(h_V - c_m(\\dot\\beta - "
                   "\\dot\\alpha))$ ({})", where)},
      dH - power));
  checks->push_back(ExactCheck(
      {fmt::format("motor power = U (h_V w - c_m w^2), w = beta' - alpha': the back-EMF "
                   "dissipates U c_m w^2 >= 0 ({})", where),
       fmt::format("motor power $= U(h_V\\omega - c_m\\omega^2)$, $\\omega = \\dot\\beta - "
                   "\\dot\\alpha$: the back-EMF dissipates $U c_m\\omega^2 \\ge 0$ ({})", where)},
      power - TorqueUnitRatio(preset) * (m.h_v * omega - m.c_m * omega * omega)));
}

}  // namespace wip::symbolic_detail
