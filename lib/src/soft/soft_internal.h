// What the units of the soft-ground model share: private to lib/src/soft/. The stick-slip law
// itself (the friction f, its rate, the rest rule) is dynamics.h's.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "wip/dynamics.h"
#include "wip/simulate.h"
#include "wip/soft_simulate.h"

namespace wip::soft_detail {

using Vec = std::array<double, kFullDim>;

inline State ToState(const Vec& y) { return {y[kAlpha], y[kAlphaDot], y[kBeta], y[kBetaDot], y[kIntegral]}; }
inline Vec ToVec(const State& s) { return {s.alpha, s.alpha_dot, s.beta, s.beta_dot, s.A}; }

inline int Sgn(double v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); }

// df/dtau along the stick flow at y (dynamics.h StickFrictionRate on a Jet; model.cc).
double FrictionRate(const Flow& f, const Vec& y);

// The sampled loop's held command u (digital_controller.h): the flow's torque is u from now on,
// a law with k1 = k2 = k3 = 0 and h0 = u, unsaturated (u is).
inline void HoldCommand(Flow* f, double u) {
  f->k1 = f->k2 = f->k3 = 0.0;
  f->h0 = u;
  f->saturated = false;
}

// The stick-mode flow: beta frozen, alpha'' = g_a.
struct StickSystem {
  Flow flow;
  long* evaluations;
  WIP_ALWAYS_INLINE void operator()(const Vec& y, Vec& d, double) const {
    ++*evaluations;
    const double h = Torque(flow, y[kAlpha], y[kAlphaDot], y[kIntegral]);
    d[kAlpha] = y[kAlphaDot];
    d[kAlphaDot] = StickAlphaDdot(flow, y[kAlpha], h);
    d[kBeta] = 0.0;
    d[kBetaDot] = 0.0;
    d[kIntegral] = y[kAlpha];
  }
};

// A slip branch (phi = -nu s), or a smooth regularisation phi = -nu tanh(beta'/delta).
struct SlipSystem {
  Flow flow;
  double nu;
  int mode;        // +1 / -1; 0 selects the tanh regularisation
  double delta;
  long* evaluations;
  WIP_ALWAYS_INLINE void operator()(const Vec& y, Vec& d, double) const {
    ++*evaluations;
    const double phi = mode != 0 ? -nu * mode : -nu * std::tanh(y[kBetaDot] / delta);
    FullRhs(flow, y.data(), d.data(), phi);
  }
};

// Hysteresis switches: beta' crossing +-theta in a new direction.
struct Hysteresis {
  double theta;
  int direction = 0;
  // The direction beta' already has at the start, if it is past the threshold.
  static Hysteresis From(double theta, double beta_dot0) {
    return {theta, std::fabs(beta_dot0) > theta ? (beta_dot0 > 0 ? 1 : -1) : 0};
  }
  void Update(double t, double beta_dot, std::vector<std::pair<double, int>>* out) {
    if (beta_dot > theta && direction != 1) {
      direction = 1;
      out->push_back({t, 1});
    } else if (beta_dot < -theta && direction != -1) {
      direction = -1;
      out->push_back({t, -1});
    }
  }
};

class KickSource {
 public:
  explicit KickSource(const std::optional<Kicks>& k)
      : kicks_(k), rng_(k ? k->seed : 0), next_(k ? k->start : std::numeric_limits<double>::infinity()) {
    if (k && k->amplitude == 0.0) next_ = std::numeric_limits<double>::infinity();
  }
  double next() const { return next_; }
  void Apply(Vec* y) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double a = u(rng_), b = u(rng_);
    if (kicks_->on_alpha_dot) (*y)[kAlphaDot] += kicks_->amplitude * a;
    if (kicks_->on_beta_dot) (*y)[kBetaDot] += kicks_->amplitude * b;
    ++count_;
    next_ = kicks_->start + count_ * kicks_->interval;
  }

 private:
  std::optional<Kicks> kicks_;
  std::mt19937_64 rng_;
  double next_;
  long count_ = 0;
};

}  // namespace wip::soft_detail
