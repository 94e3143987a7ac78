// What the units of the symbolic layer share: private to lib/src/symbolic/, the files with GiNaC.
#pragma once

#include <ginac/ginac.h>

#include <array>
#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wip/dynamics.h"
#include "wip/model.h"
#include "wip/symbolic.h"

// The path z(beta) of the wheel centre and its height Y(beta), Y' = rho sin z, as functions GiNaC
// differentiates by the chain rule (registered in symbols.cc).
namespace wip::path_functions {
DECLARE_FUNCTION_1P(path_z)
DECLARE_FUNCTION_1P(path_z1)
DECLARE_FUNCTION_1P(path_z2)
DECLARE_FUNCTION_1P(path_height)
}  // namespace wip::path_functions

// The library's right-hand sides read a curved path through detail::PathSlope; for expressions the
// path is the symbolic z(beta) and z'(beta) (symbols.cc). Declared here, before any unit
// instantiates the right-hand sides on expressions.
namespace wip::detail {
template <>
void PathSlope<GiNaC::ex>(const Curve&, const GiNaC::ex& beta, GiNaC::ex* z, GiNaC::ex* z_prime);
}  // namespace wip::detail

namespace wip::symbolic_detail {

using GiNaC::ex;
using GiNaC::exmap;
using GiNaC::lst;
using GiNaC::numeric;
using GiNaC::symbol;
using path_functions::path_height;
using path_functions::path_z;
using path_functions::path_z1;
using path_functions::path_z2;

// ---------------------------------------------------------------------------------------------
// The symbols, parsing and evaluation (symbols.cc).

struct Symbols {
  symbol alpha{"alpha", "\\alpha"}, alpha_dot{"alpha_dot", "\\dot\\alpha"},
      alpha_ddot{"alpha_ddot", "\\ddot\\alpha"};
  symbol beta{"beta", "\\beta"}, beta_dot{"beta_dot", "\\dot\\beta"},
      beta_ddot{"beta_ddot", "\\ddot\\beta"};
  symbol A{"A", "A"};
  symbol zeta{"zeta", "\\zeta"}, rho{"rho", "\\rho"}, eps{"eps", "\\varepsilon"};
  symbol h{"h", "h"}, k1{"k1", "k_1"}, k2{"k2", "k_2"}, k3{"k3", "k_3"}, h0{"h0", "h_0"};
  symbol nu{"nu", "\\nu"}, sgn{"sgn", "\\operatorname{sgn}\\dot\\beta"},
      lambda{"lambda", "\\lambda"};
  symbol z{"z", "z"}, z1{"z1", "z'"};
  symbol a{"a", "a"}, a_dot{"a_dot", "\\dot a"}, a_ddot{"a_ddot", "\\ddot a"},
      I{"int_a", "\\textstyle\\int a"};
  // The ground's friction torque on the wheel left unknown (stick.cc solves for the one that holds
  // it); not a name of the printed equations, so not in Table().
  symbol phi{"phi", "\\varphi"};

  GiNaC::symtab Table() const {
    GiNaC::symtab t;
    for (const symbol* s : {&alpha, &alpha_dot, &alpha_ddot, &beta, &beta_dot, &beta_ddot, &A,
                            &zeta, &rho, &eps, &h, &k1, &k2, &k3, &h0, &nu, &sgn, &lambda, &z, &z1,
                            &a, &a_dot, &a_ddot, &I}) {
      t[s->get_name()] = *s;
    }
    return t;
  }
};

const Symbols& Sym();

ex Parse(const std::string& text, const GiNaC::symtab& table, const std::string& where);
ex Parse(std::string_view text, const std::string& where);
ex ParseEquation(const std::string& text, const GiNaC::symtab& table, const std::string& where);

// GiNaC's working precision for evalf, restored on every exit path.
class ScopedDigits {
 public:
  explicit ScopedDigits(long digits) : saved_(GiNaC::Digits) { GiNaC::Digits = digits; }
  ~ScopedDigits() { GiNaC::Digits = saved_; }
  ScopedDigits(const ScopedDigits&) = delete;
  ScopedDigits& operator=(const ScopedDigits&) = delete;

 private:
  long saved_;
};

double ToDouble(const ex& e);

// ---------------------------------------------------------------------------------------------
// Simplification (printer.cc). Expressions are rational in polynomial symbols and in sines and
// cosines of linear combinations of base angles. Sines and cosines of sums and integer multiples
// are expanded into s_x = sin x, c_x = cos x of the bases; the numerator is then reduced modulo
// c_x^2 = 1 - s_x^2, which leaves a canonical form of degree <= 1 in every c_x. The difference of
// two expressions is zero exactly when that reduced numerator is.

class Canonical {
 public:
  // Returns the canonical numerator and denominator of e.
  std::pair<ex, ex> Reduce(const ex& e);
  bool IsZero(const ex& e) { return Reduce(e).first.is_zero(); }
  // The canonical form with sines and cosines written back, for display.
  ex Display(const ex& e);

  // z(beta), z'(beta), z''(beta) to the plain symbols z, z1 of printed equations.
  static ex ToSymbols(const ex& e);

 private:
  std::pair<ex, ex> Base(const ex& x);
  std::pair<ex, ex> SinCos(const ex& argument);
  ex Replace(const ex& e);
  ex ReducePolynomial(ex p);

  struct Less {
    bool operator()(const ex& a, const ex& b) const { return GiNaC::ex_is_less()(a, b); }
  };
  std::map<ex, std::pair<ex, ex>, Less> bases_;
  std::vector<ex> order_;
};

// ---------------------------------------------------------------------------------------------
// Printing (printer.cc): canonical text in GiNaC syntax and LaTeX, the same in every process.

std::string Text(const ex& e);
std::string Latex(const ex& e);
std::string LatexDecimal(const std::string& s);
ex Exact(const ex& e);

// ---------------------------------------------------------------------------------------------
// The model as symbolic data (lagrange.cc).

struct Coupling {
  ex sigma, gamma, c_a, c_b;
  std::string name;
};

Coupling CouplingOf(Preset preset);
Coupling PhysicsInPaperLook();

struct LagrangeSystem {
  ex T, Pi, Q_alpha, Q_beta;
  ex eq_alpha, eq_beta;      // d/dtau dL/dq' - dL/dq - Q_q, linear in alpha'', beta''
  ex alpha_ddot, beta_ddot;  // solved, torque h symbolic
};

ex TimeDerivative(const ex& f);
ex PhiOf(SurfaceKind surface);
ex Specialise(const ex& e, SurfaceKind surface);
LagrangeSystem DeriveLagrange(const Coupling& k, SurfaceKind surface);
// The same with the friction torque phi of the wheel's generalised force Q_beta = rho (c_b h + phi)
// given (PhiOf(surface) above).
LagrangeSystem DeriveLagrange(const Coupling& k, SurfaceKind surface, const ex& phi);

// The control laws of the paper: none, a free torque h, PD, PID (with h0 where it is kept).
enum class Control { kNone, kTorque, kPd, kPid, kPdH0 };
inline constexpr EnumName<Control> kControlNames[] = {
    {Control::kNone, "none"}, {Control::kTorque, "h"}, {Control::kPd, "pd"},
    {Control::kPdH0, "pd+h0"}, {Control::kPid, "pid"},
};
Control ParseControl(const std::string& name, const std::string& where);
ex TorqueOf(Control c);
ex WithControl(const ex& e, Control c);
ex PendulumLimit(const ex& alpha_ddot);
BasicFlow<ex> SymbolicFlow(Preset preset, SurfaceKind surface, Control control);

ex AlongFlow(const ex& law, const ex& alpha_ddot);
std::array<ex, 3> PidJacobianRow(const LagrangeSystem& L);
ex PidPolynomial(const LagrangeSystem& L);

// ---------------------------------------------------------------------------------------------
// What the checks say (derive.cc, paper_checker.cc).

// A name or what the checker says, as plain text and as LaTeX text (mathematics in $...$).
struct Said {
  std::string text, latex;
  bool empty() const { return text.empty(); }
};

// ---------------------------------------------------------------------------------------------
// The proofs (derive.cc): an exact check passes when the difference simplifies to 0, a numeric one
// when the worst difference at `states` random states is within tolerance.

SymbolicCheck ExactCheck(Said name, const ex& difference);
SymbolicCheck NumericCheck(Said name, double worst, int states, double tolerance);

// Random parameters and gains for a preset on a ground: the model, the controller and the
// parameter symbols' values (derive.cc).
struct NumericCase {
  Model model;
  Controller controller;
  exmap values;  // parameter symbols to the model's values
  double amplitude = 0.0, wavenumber = 0.0;
};
NumericCase RandomCase(Preset preset, SurfaceKind surface, std::mt19937_64& rng);

// The stick-slip law of dynamics.h (StickFriction, StickFrictionRate, ModeAtRest) proved against
// the Lagrangian on the grounds of a path z = 0, flat and soft (stick.cc).
void CheckStickSlip(Preset preset, SurfaceKind surface, const LagrangeSystem& L, int states,
                    std::uint64_t seed, std::vector<SymbolicCheck>* checks);

// The DC motor (motor.h) proved against the Lagrangian with Q_alpha = -mu, Q_beta = +mu, and its
// power, on the physical presets off soft ground (motor.cc).
void CheckMotor(Preset preset, SurfaceKind surface, const LagrangeSystem& L,
                std::vector<SymbolicCheck>* checks);

// ---------------------------------------------------------------------------------------------
// The paper's printed equations (entries.cc) and their grounds (paper_checker.cc).

// What an entry prints: an equation of motion, a conservation law, the PID characteristic
// polynomial, a linearization's row, a derived quantity, or the pair of torque terms of the rows.
enum class EntryKind { kEquation, kLaw, kPolynomial, kLinearization, kQuantity, kTorquePair };
inline constexpr EnumName<EntryKind> kEntryKindNames[] = {
    {EntryKind::kEquation, "equation"},
    {EntryKind::kLaw, "law"},
    {EntryKind::kPolynomial, "polynomial"},
    {EntryKind::kLinearization, "linearization"},
    {EntryKind::kQuantity, "quantity"},
    {EntryKind::kTorquePair, "torque_pair"},
};

struct Entry {
  EntryKind kind = EntryKind::kEquation;
  PaperReference reference = PaperReference::kPaper;
  std::string label, part, section, errata, surface, control, printed, rate, follows, quantity,
      alpha_torque, beta_torque, note;
  std::string label_latex, part_latex, note_latex;  // LaTeX where the plain text has mathematics
  std::vector<std::string> readings;  // other readings of an unbalanced bracket
  GiNaC::symtab table;                // the symbols, with the entry's abbreviations (where)
  std::string where;                  // source:line for messages
};

std::vector<Entry> ParseEntries(std::string_view text, std::string_view source);

// Ground of an entry: flat, incline, soft, curve; stick (soft ground, wheel held: beta' = beta'' =
// 0) and pendulum (flat, zeta -> 0) are the paper's special cases.
struct Ground {
  SurfaceKind surface = SurfaceKind::kFlat;
  bool stick = false, pendulum = false;
};
Ground ParseGround(const std::string& name, const std::string& where);

}  // namespace wip::symbolic_detail
