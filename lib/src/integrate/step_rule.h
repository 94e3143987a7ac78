// Private to lib/: the adaptive step's error norm and step-size rule, written once on any lane type:
// double (the scalar engine, adaptive.h) or a SIMD pack of trajectories (ensemble/), where every
// lane accepts or rejects its own step under a mask. The rule is Odeint's (default_error_checker
// and default_step_adjuster of controlled_runge_kutta, Boost 1.74), term for term in the same
// order, so that the scalar engine takes exactly the steps Odeint's controller took; Odeint's
// controller itself cannot be used on lanes (it branches on one error for the whole state).
//
// A lane type L provides arithmetic with doubles, comparisons < and > giving a mask type, and the
// free functions Abs, IfThenElse, Pow, And, Or, Not and AnyTrue; for double (mask bool) they are
// defined here; a SIMD pack defines its own beside it, found by argument-dependent lookup. MaxOf,
// MinOf, the step rule and the underflow rule are written on them.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace wip::detail {

inline double Abs(double x) { return std::fabs(x); }
inline double IfThenElse(bool m, double a, double b) { return m ? a : b; }
inline double Pow(double x, double p) { return std::pow(x, p); }

// std::max(a, b) and std::min(a, b) on lanes, with their treatment of NaN: max keeps a unless
// a < b, min keeps a unless b < a (a NaN error component is passed over, as Odeint's norm does).
template <typename L>
L MaxOf(const L& a, const L& b) { return IfThenElse(a < b, b, a); }
template <typename L>
L MinOf(const L& a, const L& b) { return IfThenElse(b < a, b, a); }

// The error of a step relative to its tolerance (Odeint's default_error_checker, a_x = a_dxdt = 1):
//   max_i |err_i| / (atol + rtol (|x_i| + |dt| |dxdt_i|)); the step is accepted where it is <= 1.
template <typename L, size_t N>
L RelativeError(const std::array<L, N>& x_old, const std::array<L, N>& dxdt_old,
                const std::array<L, N>& x_err, const L& dt, double atol, double rtol) {
  const L a_dxdt = 1.0 * Abs(dt);
  L norm = L(0.0);
  for (size_t i = 0; i < N; ++i) {
    const L e = Abs(x_err[i]) / (atol + rtol * (1.0 * Abs(x_old[i]) + a_dxdt * Abs(dxdt_old[i])));
    norm = MaxOf(norm, Abs(e));
  }
  return norm;
}

// The next step size (Odeint's step adjuster), from the step dt just tried and its error:
//   rejected (err > 1): dt max(0.9 err^(-1/(q - 1)), 1/5), q the error estimate's order;
//   accepted, err < 1/2: dt 0.9 max(err, 5^-p)^(-1/p), p the stepper's order (growth at most 5x);
//   accepted otherwise: dt.
// One power for both cases, so that a lane type evaluates one exp and one log.
template <typename L>
L NextStepSize(const L& dt, const L& error, int error_order, int stepper_order) {
  const auto rejected = error > 1.0;
  const L floor = L(std::pow(5.0, -static_cast<double>(stepper_order)));
  const L base = IfThenElse(rejected, error, MaxOf(floor, error));
  const L exponent = IfThenElse(rejected, L(-1.0 / (error_order - 1)), L(-1.0 / stepper_order));
  const L factor = 9.0 / 10.0 * Pow(base, exponent);
  return IfThenElse(rejected, dt * MaxOf(factor, L(1.0 / 5.0)), IfThenElse(error < 0.5, dt * factor, dt));
}

// The one step-size underflow rule: a step below 1e-14 max(1, |t|) cannot advance t meaningfully
// (50 ulp of t).
template <typename L>
auto StepUnderflows(const L& dt, const L& t) { return dt < 1e-14 * MaxOf(L(1.0), Abs(t)); }
// Within rounding of the interval's end: a t at or past this is at t_end.
inline double EndThreshold(double t_end) { return t_end * (1 - 1e-15); }

// Mask operations on lanes; for double the mask is a bool.
inline bool And(bool a, bool b) { return a && b; }
inline bool Or(bool a, bool b) { return a || b; }
inline bool Not(bool a) { return !a; }
inline bool AnyTrue(bool a) { return a; }

}  // namespace wip::detail
