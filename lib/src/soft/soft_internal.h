// What the units of the soft-ground model share: private to lib/src/soft/. The stick-slip law
// itself (the friction f, its rate, the rest rule) is dynamics.h's.
#pragma once

#include <array>
#include <cmath>

#include "wip/dynamics.h"
#include "wip/simulate.h"

namespace wip::soft_detail {

using Vec = std::array<double, kFullDim>;

inline State ToState(const Vec& y) { return {y[kAlpha], y[kAlphaDot], y[kBeta], y[kBetaDot], y[kIntegral]}; }
inline Vec ToVec(const State& s) { return {s.alpha, s.alpha_dot, s.beta, s.beta_dot, s.A}; }

inline int Sgn(double v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); }

// df/dtau along the stick flow at y (dynamics.h StickFrictionRate on a Jet; model.cc).
double FrictionRate(const Flow& f, const Vec& y);

}  // namespace wip::soft_detail
