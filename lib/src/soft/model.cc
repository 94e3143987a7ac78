// The soft-ground model (soft.h): the friction f and D at a state (the law is dynamics.h's), the
// wheel's slip acceleration, the initial mode.
#include "soft_internal.h"

#include <cmath>

#include <ceres/jet.h>

#include "wip/dynamics.h"
#include "wip/soft.h"

namespace wip {

namespace soft_detail {

// df/dtau along the stick flow, exact through a Jet (dynamics.h).
double FrictionRate(const Flow& f, const Vec& y) {
  return StickFrictionRate<ceres::Jet<double, 1>>(f, y[kAlpha], y[kAlphaDot], y[kIntegral]);
}

}  // namespace soft_detail

using namespace soft_detail;  // the soft model's shared parts (soft_internal.h)

double HoldingFriction(const Model& model, const Controller& controller, const State& st) {
  return StickFriction(Flow::Of(model, controller), st.alpha, st.alpha_dot, st.A);
}

double SoftDeterminant(const Model& model, double alpha) {
  const double s = std::sin(alpha);
  return model.rho() * (2.0 + model.zeta() * s * s);
}

double SlipWheelAcceleration(const Model& model, const Controller& controller, const State& st,
                             int mode) {
  return (HoldingFriction(model, controller, st) - model.nu() * mode) / SoftDeterminant(model, st.alpha);
}

int InitialMode(const Model& model, const Controller& controller, const State& st) {
  if (st.beta_dot != 0.0) return Sgn(st.beta_dot);
  return ModeAtRest(HoldingFriction(model, controller, st), model.nu());
}

}  // namespace wip
