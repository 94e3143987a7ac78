// Right-hand sides, each written once and templated on the scalar (STYLE.md practice 7): double for
// Odeint, ceres::Jet for exact Jacobians. Dimensionless time tau = sqrt(g/l) t; ' = d/dtau.
#pragma once

#include <cmath>
#include <type_traits>

#include "wip/control.h"
#include "wip/model.h"

// The right-hand sides are small and called six times per Dormand-Prince step: inlining them into
// the stepper lets the compiler overlap their trigonometric calls with the stage arithmetic (a
// measured 1.6x on a whole trajectory, bench/trajectory_benchmark).
#if defined(__GNUC__)
#define WIP_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define WIP_ALWAYS_INLINE inline
#endif

namespace wip {

// Full 2-DOF state: alpha, alpha', beta, beta', A = int alpha.
enum FullIndex { kAlpha = 0, kAlphaDot = 1, kBeta = 2, kBetaDot = 3, kIntegral = 4 };
inline constexpr int kFullDim = 5;
// Reduced state (beta'' eliminated, beta and beta' cyclic): alpha, alpha', A.
inline constexpr int kReducedDim = 3;

namespace detail {
using std::cos;
using std::sin;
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
// (SOFT.md section 1, units M g r), zero off soft ground.
template <typename T>
WIP_ALWAYS_INLINE void FullRhs(const Model& m, const Controller& c, const T* y, T* dydt, const T& phi = T(0.0)) {
  using std::cos;
  using std::sin;
  const Coefficients& k = m.coefficients();
  const double zeta = m.zeta(), rho = m.rho();
  const T& alpha = y[kAlpha];
  const T& alpha_dot = y[kAlphaDot];
  const T& beta_dot = y[kBetaDot];
  const T sin_alpha = sin(alpha), cos_alpha = cos(alpha);  // one sincos call
  T s, co, sin_z, z_prime;
  if (const Curve* curve = m.curve()) {
    T z;
    detail::PathSlope(*curve, y[kBeta], &z, &z_prime);
    const T theta = alpha - k.sigma * z;
    s = sin(theta);
    co = cos(theta);
    sin_z = sin(z);
  } else if (m.eps() == 0.0) {  // flat ground: theta = alpha, two trigonometric calls in all
    s = sin_alpha;
    co = cos_alpha;
    sin_z = T(0.0);
    z_prime = T(0.0);
  } else {
    const T theta = alpha - k.sigma * m.eps();
    s = sin(theta);
    co = cos(theta);
    sin_z = T(m.sin_eps());
    z_prime = T(0.0);
  }
  const T h = Torque(c, alpha, alpha_dot, y[kIntegral]);
  const T r1 = sin_alpha - k.sigma * rho * z_prime * s * beta_dot * beta_dot - k.c_a * h;
  const T r2 = -k.gamma * sin_z + zeta * s * alpha_dot * alpha_dot + k.c_b * h + phi;
  const T inv_a = 1.0 / (2.0 + zeta * s * s);  // rho / det: one division for both rows
  dydt[kAlpha] = alpha_dot;
  dydt[kAlphaDot] = ((zeta + 2.0) * r1 - co * r2) * inv_a;
  dydt[kBeta] = beta_dot;
  dydt[kBetaDot] = (r2 - zeta * co * r1) * (inv_a * m.inv_rho());
  dydt[kIntegral] = alpha;
}

// Reduced equation on a straight path z = eps (ERRATA.md 2.3, generic form; the paper's
// EqPendulumOnWheel0WithStab and EqPendulumOnWheel1WithStab for the paper preset):
//   a alpha'' = N - (zeta/2) alpha'^2 sin 2th - 2 f h - phi cos th,
//   th = alpha - sigma eps, a = 2 + zeta sin^2 th, N = (zeta+2) sin alpha + gamma sin eps cos th,
//   f = p cos th + q. phi is the rolling resistance on a soft slip branch (SOFT.md section 1).
template <typename T>
WIP_ALWAYS_INLINE T ReducedAlphaDdot(const Model& m, const Controller& c, const T& alpha, const T& alpha_dot,
                   const T& A, double phi = 0.0) {
  using std::cos;
  using std::sin;
  const Coefficients& k = m.coefficients();
  const double zeta = m.zeta(), eps = m.eps();
  const T sin_alpha = sin(alpha), cos_alpha = cos(alpha);  // one sincos call
  T s, co;
  if (eps == 0.0) {
    s = sin_alpha;
    co = cos_alpha;
  } else {
    const T theta = alpha - k.sigma * eps;
    s = sin(theta);
    co = cos(theta);
  }
  const T n = (zeta + 2.0) * sin_alpha + k.gamma * m.sin_eps() * co;
  const T f = k.p * co + k.q;
  const T h = Torque(c, alpha, alpha_dot, A);
  return (n - zeta * alpha_dot * alpha_dot * s * co - 2.0 * f * h - phi * co) / (2.0 + zeta * s * s);
}

template <typename T>
WIP_ALWAYS_INLINE void ReducedRhs(const Model& m, const Controller& c, const T* y, T* dydt, double phi = 0.0) {
  dydt[0] = y[1];
  dydt[1] = ReducedAlphaDdot(m, c, y[0], y[1], y[2], phi);
  dydt[2] = y[0];
}

// Wheel acceleration on a straight path from the second row (ERRATA.md 2.3):
//   beta'' = (-gamma sin eps + 2 p h - zeta (alpha'' cos th - alpha'^2 sin th) + phi) / ((zeta+2) rho)
template <typename T>
T ReducedWheelAcceleration(const Model& m, const Controller& c, const T& alpha, const T& alpha_dot,
                           const T& A, double phi = 0.0) {
  using std::cos;
  using std::sin;
  const Coefficients& k = m.coefficients();
  const double zeta = m.zeta(), eps = m.eps();
  const T alpha_ddot = ReducedAlphaDdot(m, c, alpha, alpha_dot, A, phi);
  const T theta = alpha - k.sigma * eps;
  const T h = Torque(c, alpha, alpha_dot, A);
  return (-k.gamma * std::sin(eps) + 2.0 * k.p * h -
          zeta * (alpha_ddot * cos(theta) - alpha_dot * alpha_dot * sin(theta)) + phi) /
         ((zeta + 2.0) * m.rho());
}

// Stationary-point function G(alpha) = -V'(alpha) = N - 2 f (h0 + k1 alpha) - phi cos th
// (ERRATA.md 2.4; the paper's EqForEquilibriumPointsOnSlanetedLine up to the factor -rho zeta).
// The equilibria of the PD flow are its zeros; A is absorbed into h0 for PID (A* = 0 or A^+-).
template <typename T>
T StationaryFunction(const Model& m, const Gains& g, const T& alpha, double phi = 0.0) {
  using std::cos;
  using std::sin;
  const Coefficients& k = m.coefficients();
  const double zeta = m.zeta(), eps = m.eps();
  const T theta = alpha - k.sigma * eps;
  const T co = cos(theta);
  return (zeta + 2.0) * sin(alpha) + k.gamma * std::sin(eps) * co -
         2.0 * (k.p * co + k.q) * (g.h0 + g.k1 * alpha) - phi * co;
}

}  // namespace wip
