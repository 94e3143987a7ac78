// The digital controller as data (issue 27), and the sampled law the hybrid simulation runs: the
// core's part of digital.h, so that the integrators (simulation.h) read it without the analysis
// layer. Everything is dimensionless (tau = sqrt(g/l) t, ERRATA.md 2.1).
//
// Semantics. Samples at t_k = k T; the command
//   u_k = h0 + k1 alpha_k + k2 D_k + k3 A_k                      (saturated as control.h's law)
// takes effect at t_k + D and is held until u_{k+1} takes effect (zero-order hold; D may exceed T,
// so that several commands are in flight); A_{k+1} = A_k + T alpha_k, and with anti_windup = clamp
// A_{k+1} = A_k while u_k is saturated. D_k is the raw derivative d_k (gyro: alpha'_k; difference:
// (alpha_k - alpha_{k-1}) / T, with alpha_{-1} = alpha_0 - T alpha'_0), filtered where TF > 0 by
// the backward-Euler low-pass TF dD/dt = d - D: D_k = (TF D_{k-1} + T d_k) / (TF + T), D_{-1} =
// d_0. Before the first command takes effect the torque is the continuous law's at the initial
// state. As T -> 0 with D = 0 the law tends to the continuous h = h0 + k1 alpha + k2 alpha' + k3 A.
#pragma once

#include <deque>
#include <optional>
#include <utility>

#include "wip/control.h"

namespace wip {

// DerivativeSource and AntiWindup, the law's options, are control.h's (a robot file names them).

// The controller as data. Validate() (and ValidateWith, which also reads the gains) throw
// wip::invalid_argument naming the field and its range (limits.h kMaxSamplePeriod, kMaxDelay,
// kMaxDelaySamples).
struct DigitalController {
  double sample_period = 0.0;  // T, tau units, 0 (continuous) or [kMinSamplePeriod, kMaxSamplePeriod]
  std::optional<double> delay;            // D >= 0, <= kMaxDelay and <= kMaxDelaySamples T
  std::optional<double> delay_fraction;   // R, D = R T, [0, kMaxDelaySamples]; not with delay
  DerivativeSource derivative = DerivativeSource::kGyro;
  double derivative_filter = 0.0;         // TF, tau units, [0, kMaxSamplePeriod]; 0: none
  // Clamp: the integral stops while the command is saturated. It acts only on a saturated loop,
  // so the linear analysis (at an unsaturated equilibrium) does not depend on it.
  AntiWindup anti_windup = AntiWindup::kNone;

  // The settings given (model_choice.h: the command line's over a robot file's), the defaults
  // above elsewhere.
  static DigitalController Of(const DigitalChoice& choice);
  void Validate() const;
  // Validate(), and a derivative filter needs a derivative gain: TF > 0 with k2 = 0 is refused.
  void ValidateWith(const Gains& gains) const;
  // D: the delay given, or R T, or 0.
  double Delay() const;
  bool continuous() const { return sample_period == 0.0; }
};

// The sampled law of the semantics above as the hybrid simulation runs it: its memory between
// samples (A_k, D_{k-1}, alpha_{k-1}) and the commands in flight. The integrator stops at every
// instant Next() names (a sampling instant t_k = k T or a landing instant t_k + D, whichever is
// first), calls At() there with the state, and integrates the next interval under held().
class SampledLaw {
 public:
  // Samples nothing yet: held() is the continuous law's torque at `alpha`, `alpha_dot`, `A` (the
  // initial state); Next() is 0, the first sampling instant.
  SampledLaw(const Controller& controller, const DigitalController& digital, double alpha,
             double alpha_dot, double A);
  // The next instant at which the law samples or a command lands.
  double Next() const;
  // At t = Next(): the samples due (computing their commands from alpha, alpha_dot), then the
  // commands due to land; the instants within 1e-12 of t (relative, at least 1e-12 absolute: a
  // landing (k + m) T against k T + m T) count as at t.
  void At(double t, double alpha, double alpha_dot);
  double held() const { return held_; }   // the torque acting now
  double integral() const { return A_; }  // A_k of the next sample
  long samples() const { return k_; }     // samples taken
  long landings() const { return landed_; }

 private:
  Controller controller_;
  DigitalController digital_;
  double T_, D_;
  double held_;
  double A_;
  double previous_alpha_ = 0.0, filtered_ = 0.0;
  long k_ = 0, landed_ = 0;
  std::deque<std::pair<double, double>> in_flight_;  // (landing instant, command), in order
};

}  // namespace wip
