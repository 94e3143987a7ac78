// What the units of the soft-ground model share: private to lib/src/soft/, the friction law.
#pragma once

#include <array>
#include <cmath>

#include "wip/dynamics.h"
#include "wip/soft.h"

namespace wip::soft_detail {

using Vec = std::array<double, kFullDim>;

inline State ToState(const Vec& y) { return {y[kAlpha], y[kAlphaDot], y[kBeta], y[kBetaDot], y[kIntegral]}; }
inline Vec ToVec(const State& s) { return {s.alpha, s.alpha_dot, s.beta, s.beta_dot, s.A}; }

inline int Sgn(double v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); }

// f with beta'' = 0 (SOFT.md section 1), templated for exact df/dtau (and, on a flow of Jets, for
// its derivative in a parameter: the stick-slip return map, continuation/stick_slip_map.cc).
template <typename T, typename S = double>
T Friction(const BasicFlow<S>& f, const T& alpha, const T& alpha_dot, const T& A) {
  using std::cos;
  using std::sin;
  const T h = Torque(f, alpha, alpha_dot, A);
  const T sa = sin(alpha), ca = cos(alpha);
  const T g_a = StickAlphaDdot(f, alpha, h);
  return f.zeta * alpha_dot * alpha_dot * sa + f.c_b * h - f.zeta * ca * g_a;
}

// df/dtau along the stick flow, exact through a Jet (model.cc).
double FrictionRate(const Flow& f, const Vec& y);

}  // namespace wip::soft_detail
