// Right-hand sides, each written once and templated on the scalar (STYLE.md practice 7): double for
// Odeint, ceres::Jet for exact Jacobians. Dimensionless time tau = sqrt(g/l) t; ' = d/dtau.
#pragma once

#include <array>
#include <cmath>
#include <type_traits>
#include <utility>

#include "wip/control.h"
#include "wip/model.h"
#include "wip/second_order.h"

namespace wip {

// Full 2-DOF state: alpha, alpha', beta, beta', A = int alpha.
enum FullIndex { kAlpha = 0, kAlphaDot = 1, kBeta = 2, kBetaDot = 3, kIntegral = 4 };
inline constexpr int kFullDim = 5;
// Reduced state (beta'' eliminated, beta and beta' cyclic): alpha, alpha', A.
inline constexpr int kReducedDim = 3;

// Everything a right-hand side reads, copied by value out of the Model and the Controller. An
// integrator keeps one in its system functor: values held there stay in registers, where fields
// read through a Model& must be reloaded after every store into the state arrays (doubles may
// alias), which measured 1.4x slower on a basin grid.
template <typename S>
struct BasicFlow {
  using Scalar = S;
  S zeta, rho, inv_rho;
  S sigma, gamma, c_a, c_b, p, q;
  S eps, sin_eps;
  S k1, k2, k3, h0;
  bool saturated;
  S torque_limit;
  const Curve* curve;  // null on straight paths
  // The DC motor (motor.h), where `motorised`: FullRhs applies MotorTorque to the law's torque.
  // Appended with defaults: a flow without one is brace-initialised as before.
  bool motorised = false;
  bool motor_compensated = false;
  S motor_damping = S(0), stall_torque = S(0);  // c_m, h_s

  static BasicFlow Of(const Model& m, const Controller& c) {
    const Coefficients& k = m.coefficients();
    BasicFlow f{m.zeta(), m.rho(), m.inv_rho(), k.sigma, k.gamma, k.c_a, k.c_b, k.p, k.q, m.eps(),
                m.sin_eps(), c.gains.k1, c.gains.k2, c.gains.k3, c.gains.h0,
                c.torque_limit.has_value(), c.torque_limit.value_or(0.0), m.curve()};
    if (c.motor.has_value()) {
      f.motorised = true;
      f.motor_compensated = c.motor->compensated;
      f.motor_damping = c.motor->damping;
      f.stall_torque = c.motor->stall_torque;
    }
    return f;
  }
};
// The flow of numeric work. The symbolic layer (symbolic.h) instantiates the same right-hand sides
// with a BasicFlow of computer-algebra expressions, which is how it proves them equal to the
// equations it derives from the Lagrangian.
using Flow = BasicFlow<double>;

namespace detail {
template <typename S>
struct Identity {
  using type = S;
};
// A parameter of the flow's scalar type that takes no part in template argument deduction.
template <typename S>
using Param = typename Identity<S>::type;

template <typename S, typename = void>
struct HasGradient : std::false_type {};
template <typename S>
struct HasGradient<S, std::void_t<decltype(std::declval<const S&>().v)>> : std::true_type {};
// Whether the slope is exactly zero, for the flat-ground shortcut theta = alpha: a Jet that
// carries a derivative along eps is not (continuation.h differentiates in eps at eps = 0).
template <typename S>
bool IsFlatSlope(const S& eps) {
  if constexpr (HasGradient<S>::value) {
    return eps.a == 0.0 && eps.v.isZero();
  } else {
    return eps == 0.0;
  }
}
}  // namespace detail

// h = h0 + k1 alpha + k2 alpha' + k3 A, saturated to the torque limit (control.h ControlLaw).
template <typename T, typename S>
WIP_ALWAYS_INLINE T Torque(const BasicFlow<S>& f, const T& alpha, const T& alpha_dot, const T& A) {
  return ControlLaw(f.h0, f.k1, f.k2, f.k3, f.saturated, f.torque_limit, alpha, alpha_dot, A);
}

// The flow of a preset at (zeta, rho) on a straight path of slope eps under the gains, on any
// scalar: how a fold carries its free parameter (zeta, rho, eps, k1 or h0) as a Jet.
template <typename S>
BasicFlow<S> FlowOf(Preset preset, const S& zeta, const S& rho, const S& eps, const S& h0,
                    const S& k1, const S& k2, const S& k3) {
  using std::sin;
  const BasicCoefficients<S> k = CoefficientsOf<S>(preset, zeta, rho);
  return {zeta, rho, S(1) / rho, k.sigma, k.gamma, k.c_a, k.c_b, k.p, k.q, eps, sin(eps),
          k1, k2, k3, h0, false, S(0), nullptr};
}

// A numeric flow with every value carried as S (an Interval encloses the double values exactly).
template <typename S>
BasicFlow<S> FlowCast(const Flow& f) {
  return {S(f.zeta), S(f.rho), S(f.inv_rho), S(f.sigma), S(f.gamma), S(f.c_a), S(f.c_b), S(f.p),
          S(f.q), S(f.eps), S(f.sin_eps), S(f.k1), S(f.k2), S(f.k3), S(f.h0), f.saturated,
          S(f.torque_limit), f.curve, f.motorised, f.motor_compensated, S(f.motor_damping),
          S(f.stall_torque)};
}

// The terms of the reduced equation on a straight path (ERRATA.md 2.3), from sin(alpha) and
// cos(theta), theta = alpha - sigma eps:
//   N(alpha) = (zeta + 2) sin alpha + gamma sin eps cos theta, the gravity torque;
template <typename T, typename S>
WIP_ALWAYS_INLINE T GravityTerm(const BasicFlow<S>& f, const T& sin_alpha, const T& cos_theta) {
  return (f.zeta + 2.0) * sin_alpha + f.gamma * f.sin_eps * cos_theta;
}
//   f(alpha) = p cos theta + q, the weight of the torque h.
template <typename T, typename S>
WIP_ALWAYS_INLINE T TorqueWeight(const BasicFlow<S>& f, const T& cos_theta) {
  return f.p * cos_theta + f.q;
}

namespace detail {
// z(beta) and z'(beta) of a curved path for a double or a Jet-like scalar (value .a, gradient .v).
template <typename T>
void PathSlope(const Curve& curve, const T& beta, T* z, T* z_prime) {
  if constexpr (std::is_same_v<T, double>) {
    *z = curve.z(beta);
    *z_prime = curve.z_prime(beta);
  } else {
    *z = T(curve.z(beta.a));
    z->v = curve.z_prime(beta.a) * beta.v;
    *z_prime = T(curve.z_prime(beta.a));
    z_prime->v = curve.z_second(beta.a) * beta.v;
  }
}
}  // namespace detail

// Full controlled system on a path of slope z(beta), ERRATA.md section 2.2 in the generic form:
//   [ 1            rho cos th ] [alpha'']   [ sin a - sigma rho z' sin th beta'^2 - c_a h        ]
//   [ zeta cos th  (zeta+2)rho] [beta'' ] = [ -gamma sin z + zeta sin th alpha'^2 + c_b h + phi ]
// th = alpha - sigma z; det = rho (2 + zeta sin^2 th) > 0. phi is the rolling-resistance torque
// (SOFT.md section 1, units M g r), zero off soft ground. With a motor, h is motor.h's
// MotorTorque of the law's torque (the reduced equations below cannot carry it: they have no beta').
template <typename T, typename S>
WIP_ALWAYS_INLINE void FullRhs(const BasicFlow<S>& f, const T* y, T* dydt, const T& phi = T(0.0)) {
  using std::cos;
  using std::sin;
  const T& alpha = y[kAlpha];
  const T& alpha_dot = y[kAlphaDot];
  const T& beta_dot = y[kBetaDot];
  const T sin_alpha = sin(alpha), cos_alpha = cos(alpha);  // one sincos call
  T s, co, sin_z, z_prime;
  if (f.curve != nullptr) {
    T z;
    detail::PathSlope(*f.curve, y[kBeta], &z, &z_prime);
    const T theta = alpha - f.sigma * z;
    s = sin(theta);
    co = cos(theta);
    sin_z = sin(z);
  } else if (detail::IsFlatSlope(f.eps)) {  // flat: theta = alpha, two trigonometric calls in all
    s = sin_alpha;
    co = cos_alpha;
    sin_z = T(0.0);
    z_prime = T(0.0);
  } else {
    const T theta = alpha - f.sigma * f.eps;
    s = sin(theta);
    co = cos(theta);
    sin_z = T(f.sin_eps);
    z_prime = T(0.0);
  }
  const T h_c = Torque(f, alpha, alpha_dot, y[kIntegral]);
  // With a motor the wheel gets motor.h's torque at the relative speed beta' - alpha'.
  const T h = f.motorised ? MotorTorque(h_c, T(beta_dot - alpha_dot), f.motor_damping,
                                        f.stall_torque, f.motor_compensated)
                          : h_c;
  const T r1 = sin_alpha - f.sigma * f.rho * z_prime * s * beta_dot * beta_dot - f.c_a * h;
  const T r2 = -f.gamma * sin_z + f.zeta * s * alpha_dot * alpha_dot + f.c_b * h + phi;
  const T inv_a = 1.0 / (2.0 + f.zeta * s * s);  // rho / det: one division for both rows
  dydt[kAlpha] = alpha_dot;
  dydt[kAlphaDot] = ((f.zeta + 2.0) * r1 - co * r2) * inv_a;
  dydt[kBeta] = beta_dot;
  dydt[kBetaDot] = (r2 - f.zeta * co * r1) * (inv_a * f.inv_rho);
  dydt[kIntegral] = alpha;
}

// Reduced equation on a straight path z = eps (ERRATA.md 2.3, generic form; the paper's
// EqPendulumOnWheel0WithStab and EqPendulumOnWheel1WithStab for the paper preset):
//   a alpha'' = N - (zeta/2) alpha'^2 sin 2th - 2 f h - phi cos th,
//   th = alpha - sigma eps, a = 2 + zeta sin^2 th, N = (zeta+2) sin alpha + gamma sin eps cos th,
//   f = p cos th + q. phi is the rolling resistance on a soft slip branch (SOFT.md section 1).
template <typename T, typename S>
WIP_ALWAYS_INLINE T ReducedAlphaDdot(const BasicFlow<S>& f, const T& alpha, const T& alpha_dot,
                                     const T& A, const detail::Param<S>& phi = S(0.0)) {
  using std::cos;
  using std::sin;
  const T sin_alpha = sin(alpha), cos_alpha = cos(alpha);  // one sincos call
  T s, co;
  if (detail::IsFlatSlope(f.eps)) {
    s = sin_alpha;
    co = cos_alpha;
  } else {
    const T theta = alpha - f.sigma * f.eps;
    s = sin(theta);
    co = cos(theta);
  }
  const T n = GravityTerm(f, sin_alpha, co);
  const T weight = TorqueWeight(f, co);
  const T h = Torque(f, alpha, alpha_dot, A);
  return (n - f.zeta * alpha_dot * alpha_dot * s * co - 2.0 * weight * h - phi * co) /
         (2.0 + f.zeta * s * s);
}

template <typename T, typename S>
WIP_ALWAYS_INLINE void ReducedRhs(const BasicFlow<S>& f, const T* y, T* dydt,
                                  const detail::Param<S>& phi = S(0.0)) {
  dydt[0] = y[1];
  dydt[1] = ReducedAlphaDdot(f, y[0], y[1], y[2], phi);
  dydt[2] = y[0];
}

// Wheel acceleration on a straight path from the second row (ERRATA.md 2.3):
//   beta'' = (-gamma sin eps + 2 p h - zeta (alpha'' cos th - alpha'^2 sin th) + phi) / ((zeta+2) rho)
template <typename T, typename S>
WIP_ALWAYS_INLINE T ReducedWheelAcceleration(const BasicFlow<S>& f, const T& alpha,
                                             const T& alpha_dot, const T& A,
                                             const detail::Param<S>& phi = S(0.0)) {
  using std::cos;
  using std::sin;
  const T alpha_ddot = ReducedAlphaDdot(f, alpha, alpha_dot, A, phi);
  const T theta = alpha - f.sigma * f.eps;
  const T h = Torque(f, alpha, alpha_dot, A);
  return (-f.gamma * f.sin_eps + 2.0 * f.p * h -
          f.zeta * (alpha_ddot * cos(theta) - alpha_dot * alpha_dot * sin(theta)) + phi) /
         ((f.zeta + 2.0) * f.rho);
}

// The same right-hand sides for a Model and a Controller (tests, one-off evaluations).
template <typename T>
void FullRhs(const Model& m, const Controller& c, const T* y, T* dydt, const T& phi = T(0.0)) {
  FullRhs(Flow::Of(m, c), y, dydt, phi);
}
template <typename T>
T ReducedAlphaDdot(const Model& m, const Controller& c, const T& alpha, const T& alpha_dot,
                   const T& A, double phi = 0.0) {
  return ReducedAlphaDdot(Flow::Of(m, c), alpha, alpha_dot, A, phi);
}
template <typename T>
void ReducedRhs(const Model& m, const Controller& c, const T* y, T* dydt, double phi = 0.0) {
  ReducedRhs(Flow::Of(m, c), y, dydt, phi);
}
template <typename T>
T ReducedWheelAcceleration(const Model& m, const Controller& c, const T& alpha, const T& alpha_dot,
                           const T& A, double phi = 0.0) {
  return ReducedWheelAcceleration(Flow::Of(m, c), alpha, alpha_dot, A, phi);
}

// Stationary-point function G(alpha) = -V'(alpha) = N - 2 f (h0 + k1 alpha) - phi cos th
// (ERRATA.md 2.4; the paper's EqForEquilibriumPointsOnSlanetedLine up to the factor -rho zeta):
// a alpha'' at alpha' = 0 under PD with h0. The equilibria of the PD flow are its zeros; A is
// absorbed into h0 for PID (A* = 0 or A^+-). Written once: its G' and G'' are this function on
// SecondOrder numbers (StationaryTaylor), its Interval form certifies the roots, its Jet form
// locates folds, and `wip derive` proves its expression form.
template <typename T, typename S>
T StationaryFunction(const BasicFlow<S>& f, const T& alpha, const detail::Param<S>& phi = S(0.0)) {
  using std::cos;
  using std::sin;
  const T theta = alpha - f.sigma * f.eps;
  const T co = cos(theta), sin_alpha = sin(alpha);
  return GravityTerm(f, sin_alpha, co) - 2.0 * TorqueWeight(f, co) * (f.h0 + f.k1 * alpha) -
         phi * co;
}

// G = 0 at h0 = 0 solved for the line: k1 alpha = (N - phi cos th) / (2 f) (ERRATA.md 2.4; the
// paper's EqForStabPointsOnSlantedLine). The stationary points at a gain k1 are the crossings of
// this curve with the line k1 alpha: the report's graphical solution and soft branch curves.
template <typename T, typename S>
T StationaryCurve(const BasicFlow<S>& f, const T& alpha, const detail::Param<S>& phi = S(0.0)) {
  using std::cos;
  using std::sin;
  const T co = cos(alpha - f.sigma * f.eps);
  return (GravityTerm(f, sin(alpha), co) - phi * co) / (2.0 * TorqueWeight(f, co));
}

// G, G' and G'' at alpha (ERRATA.md 2.4), from StationaryFunction by second-order forward
// differentiation.
template <typename T, typename S>
SecondOrder<T> StationaryTaylor(const BasicFlow<S>& f, const T& alpha,
                                const detail::Param<S>& phi = S(0.0)) {
  return StationaryFunction(f, SecondOrder<T>::Variable(alpha), phi);
}

// The blocked wheel (the stick mode on soft ground, a wheel held at rest on any path): the first
// row of the full system with beta' = beta'' = 0 (SOFT.md section 1): alpha'' = g_a = sin a - c_a h.
template <typename T, typename S>
WIP_ALWAYS_INLINE T StickAlphaDdot(const BasicFlow<S>& f, const T& alpha, const T& h) {
  using std::sin;
  return sin(alpha) - f.c_a * h;
}

// The stick-slip law on soft ground (SOFT.md section 1), written once for every soft-ground
// integrator (the simulation, the variational return map, identification's Jet flow). f, the
// friction torque that holds the wheel: beta'' = 0 in the full system, with alpha'' = g_a. The
// wheel sticks while |f| <= nu and slips with phi = -nu s otherwise. Templated for exact df/dtau
// (StickFrictionRate) and, on a flow of Jets, for its derivative in a parameter.
template <typename T, typename S = double>
T StickFriction(const BasicFlow<S>& f, const T& alpha, const T& alpha_dot, const T& A) {
  using std::cos;
  using std::sin;
  const T h = Torque(f, alpha, alpha_dot, A);
  const T sa = sin(alpha), ca = cos(alpha);
  const T g_a = StickAlphaDdot(f, alpha, h);
  return f.zeta * alpha_dot * alpha_dot * sa + f.c_b * h - f.zeta * ca * g_a;
}

// df/dtau along the stick flow (alpha'' = g_a, A' = alpha), exact: f on a dual number `Dual`
// (ceres::Jet<double, 1>; this header includes no Ceres) seeded with the flow's direction. A stick
// exit at |f| = nu is taken where s f' > 0; a grazing touch stays stuck. S is the flow's scalar
// (double; a GiNaC expression with a dual of expressions in `wip derive`'s proof).
template <typename Dual, typename S>
S StickFrictionRate(const BasicFlow<S>& f, const detail::Param<S>& alpha,
                    const detail::Param<S>& alpha_dot, const detail::Param<S>& A) {
  const S h = Torque(f, alpha, alpha_dot, A);
  const S alpha_ddot = StickAlphaDdot(f, alpha, h);
  Dual a(alpha, 0), ad(alpha_dot, 0), integral(A, 0);
  a.v[0] = alpha_dot;
  ad.v[0] = alpha_ddot;
  integral.v[0] = alpha;
  return StickFriction<Dual>(f, a, ad, integral).v[0];
}

// The rest rule: at beta' = 0 the wheel sticks (mode 0) while |f| <= nu, and otherwise slips
// along f (mode sgn f; a friction that is no number gives 0).
inline int ModeAtRest(double f, double nu) {
  if (std::fabs(f) <= nu) return 0;
  return f > 0 ? 1 : (f < 0 ? -1 : 0);
}

// The blocked wheel's rest function g(alpha) = alpha'' at alpha' = A = 0 under PD with h0,
// sin a - c_a (h0 + k1 a) (SOFT.md D3): its zeros are the blocked-wheel equilibria and the tilts at
// which a wheel held on a curved path balances the body (uneven.h). Written once, like G: its g'
// and g'' come from BlockedWheelTaylor, and `wip derive` proves all three.
template <typename T, typename S>
T BlockedWheelFunction(const BasicFlow<S>& f, const T& alpha) {
  return StickAlphaDdot(f, alpha, f.h0 + f.k1 * alpha);
}

// g, g' and g'' at alpha, from BlockedWheelFunction by second-order forward differentiation.
template <typename T, typename S>
SecondOrder<T> BlockedWheelTaylor(const BasicFlow<S>& f, const T& alpha) {
  return BlockedWheelFunction(f, SecondOrder<T>::Variable(alpha));
}

// The blocked wheel's Jacobian row d alpha''/d(alpha, alpha', A) under the unsaturated PID law:
// (g'(alpha), -c_a k2, -c_a k3), the torque entering StickAlphaDdot through -c_a h.
template <typename S>
std::array<S, 3> BlockedWheelJacobianRow(const BasicFlow<S>& f, const S& alpha) {
  return {BlockedWheelTaylor(f, alpha).first, -f.c_a * f.k2, -f.c_a * f.k3};
}

// G for a Model and gains (h0 and k1 are read; k2 and k3 do not enter).
template <typename T>
T StationaryFunction(const Model& m, const Gains& g, const T& alpha, double phi = 0.0) {
  return StationaryFunction(Flow::Of(m, ControllerWith(g)), alpha, phi);
}

}  // namespace wip
