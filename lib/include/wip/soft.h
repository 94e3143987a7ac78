// Soft ground (paper section 6, corrected as in SOFT.md): rolling resistance of size nu (units of
// M g r) opposes the wheel and is set-valued when it stands still, so the model is a differential
// inclusion. Modes SLIP(+1), SLIP(-1), STICK; the holding friction f is evaluated with beta'' = 0.
//   g_a = sin a - c_a h,   f = zeta a'^2 sin a + c_b h - zeta cos a g_a,   D = rho (2 + zeta sin^2 a)
//   SLIP(s): beta'' = (f - nu s)/D,  alpha'' = g_a - rho cos a beta''
//   STICK:   beta' = 0, beta frozen, alpha'' = g_a (A' = alpha still integrates)
// This header is the law at a state (the friction law itself, StickFriction and its rate, is
// dynamics.h's); its integrators are soft_simulate.h's, its analyses soft_equilibria.h's (the
// branch and blocked-wheel equilibria) and soft_cycle.h's (the stick-slip cycle and noise).
#pragma once

#include "wip/control.h"
#include "wip/model.h"
#include "wip/simulate.h"

namespace wip {

// The holding friction f and the mass-matrix determinant D at a state (SOFT.md section 1).
double HoldingFriction(const Model& model, const Controller& controller, const State& s);
double SoftDeterminant(const Model& model, double alpha);
// beta'' on the slip branch `mode` (sgn beta' = +-1) at a state: (f - nu mode) / D (SOFT.md
// section 1); the wheel's acceleration that a PD on soft ground settles into.
double SlipWheelAcceleration(const Model& model, const Controller& controller, const State& s,
                             int mode);
// The initial mode: sgn beta' if beta' != 0; else stick if |f| <= nu, else sgn f.
int InitialMode(const Model& model, const Controller& controller, const State& s);

}  // namespace wip
