// The digital controller (issue 27): the PID law sampled every T, its command landing a delay D
// after its sample and held (zero-order hold), the derivative from a gyro or a difference, an
// optional low-pass on the derivative; and the exact linear stability of that sampled, delayed
// loop at the equilibrium near upright, with its longest sample period and largest delay, and the
// continuous loop's exact delay margin. The Jury (Schur-Cohn) test is the discrete twin of
// routh_hurwitz.h. Everything is dimensionless (tau = sqrt(g/l) t, ERRATA.md 2.1).
//
// Semantics. Samples at t_k = k T; the command
//   u_k = h0 + k1 alpha_k + k2 D_k + k3 A_k                      (saturated as control.h's law)
// takes effect at t_k + D and is held until u_{k+1} takes effect; A_{k+1} = A_k + T alpha_k.
// D_k is the raw derivative d_k (gyro: alpha'_k; difference: (alpha_k - alpha_{k-1}) / T, with
// alpha_{-1} = alpha_0 - T alpha'_0), filtered where TF > 0 by the backward-Euler low-pass
// TF dD/dt = d - D: D_k = (TF D_{k-1} + T d_k) / (TF + T). As T -> 0 with D = 0 the law tends
// to the continuous h = h0 + k1 alpha + k2 alpha' + k3 A (with TF: a first-order filter on alpha').
//
// The linear loop. The reduced (alpha, alpha') equations (dynamics.h ReducedAlphaDdot) are
// linearised at the equilibrium in the state and, separately, in the torque u (the open loop,
// exact Jets): x' = Ac x + Bc u. Over one period the state is sampled and the plant is integrated
// exactly (the matrix exponential of [[Ac, Bc], [0, 0]]) across the instant the delayed command
// lands: for D = m T + delta, u_{k-m-1} acts on [t_k, t_k + delta) and u_{k-m} on the rest. The
// loop's state is (alpha, alpha', A, D_{k-1} (filter), alpha_{k-1} (difference), u_{k-1}, ...,
// u_{k-L}) with L = m + (delta > 0): the commands in flight are states. The wheel (beta, beta') is
// cyclic and not fed back: the full equations add two multipliers 1 that decide nothing, and are
// not built. Under PD (k3 = 0) the integral A is fed back nowhere: its column of the one-period map
// is a unit vector, so it adds exactly the multiplier 1; that state is removed from the matrix whose
// multipliers decide stability (and whose characteristic polynomial the Jury test reads) and is
// reported in `excluded`. The multipliers are those of M = I + T Delta, Delta built without
// cancellation (Phi(T) - I = Ac times the integral of e^{Ac s}), so that a very slow mode
// (mu within rounding of 1) keeps its sign of |mu| - 1. The derivative states exist only where k2 != 0.
#pragma once

#include <complex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wip/control.h"
#include "wip/digital_controller.h"
#include "wip/enum_names.h"
#include "wip/model.h"

namespace wip {

// DigitalController, the controller as data, is digital_controller.h's (the core's: the hybrid
// simulation reads it).

// The open loop linearised at the equilibrium near upright, in the state and in the torque:
// alpha'' = a21 alpha + a22 alpha' + b u (u the torque's deviation from `torque`).
struct LinearPlant {
  double alpha = 0.0;   // the equilibrium
  double A = 0.0;       // its integral state (PID)
  double torque = 0.0;  // h at the equilibrium, h0 + k1 alpha + k3 A
  double a21 = 0.0, a22 = 0.0, b = 0.0;
};
// Throws wip::invalid_argument (surface) off straight paths and on soft ground, and (k1) where
// there is no equilibrium near upright to linearise about.
LinearPlant LinearisePlant(const Model& model, const Controller& controller);

// The one-period map of the sampled loop (T > 0), z_{k+1} = M z_k, and its multipliers.
struct DigitalLoop {
  std::vector<std::string> states;          // the deciding states, in the matrix's order
  std::vector<std::vector<double>> matrix;  // M on the deciding states
  std::vector<std::complex<double>> multipliers;  // eigenvalues of M, largest modulus first
  double spectral_radius = 0.0;                   // max |mu| over the deciding multipliers
  // max |mu| - 1, computed without cancellation (M = I + T Delta, mu = 1 + T eig(Delta),
  // |mu| - 1 = T (2 Re nu + T |nu|^2) / (|mu| + 1)): it decides stability where |mu| rounds to 1.
  double radius_excess = -1.0;
  // The states the law does not feed back (A under PD) and the multiplier each adds (1).
  std::vector<std::string> excluded_states;
  std::vector<std::complex<double>> excluded_multipliers;
  std::vector<double> characteristic_polynomial;  // det(mu I - M), monic, highest degree first
};
DigitalLoop DiscretiseLoop(const LinearPlant& plant, const Gains& gains,
                           const DigitalController& digital);
// max |mu| alone (the scans' function).
double SpectralRadius(const LinearPlant& plant, const Gains& gains,
                      const DigitalController& digital);

// The Jury (Schur-Cohn) test of a real polynomial (highest degree first, a_n != 0): the number
// of roots outside the unit circle |z| > 1, exactly, by the Schur-Cohn recursion
//   p_{j+1}(z) = a_0 p_j(z) - a_n p_j*(z),  p*(z) = z^n p(1/z),  delta_j = a_0^2 - a_n^2,
// where delta_j > 0 keeps the count of roots inside and delta_j < 0 replaces it by n_j minus it.
// A delta_j that vanishes (|a_0| = |a_n| to 1e-12 of their size: Jury's zero leading entry of the
// table, where a root lies on the circle, or none does and the product of that row's root moduli
// is 1, as for a pair mu, 1/mu or (z - 4)(z - 1/2)^2) makes the test singular; the count is then
// taken from the roots (linearize.h PolynomialRoots) and `singular` says why.
enum class JurySingularity { kNone, kRootOnCircle, kZeroLeadingEntry };
inline constexpr EnumName<JurySingularity> kJurySingularityNames[] = {
    {JurySingularity::kNone, "none"},
    {JurySingularity::kRootOnCircle, "root_on_circle"},
    {JurySingularity::kZeroLeadingEntry, "zero_leading_entry"},
};
std::string_view ToString(JurySingularity s);
struct JuryResult {
  std::vector<std::vector<double>> table;  // p_0, p_1, ... (each highest degree first, scaled)
  std::vector<double> deltas;              // delta_j of each row
  int outside_unit_circle = 0;             // roots with |z| > 1
  bool schur_stable = false;               // every root inside: |z| < 1
  bool singular = false;
  JurySingularity singularity = JurySingularity::kNone;
  std::string note;
};
JuryResult Jury(const std::vector<double>& coefficients);

// How the loop loses stability where a parameter crosses its bound: a multiplier through +1, -1
// or a complex pair (its argument, and the frequency argument / T in rad per tau); a continuous
// loop's roots cross at s = +-i frequency.
enum class StabilityLoss { kNone, kPlusOne, kMinusOne, kComplex };
inline constexpr EnumName<StabilityLoss> kStabilityLossNames[] = {
    {StabilityLoss::kNone, "none"},
    {StabilityLoss::kPlusOne, "+1"},
    {StabilityLoss::kMinusOne, "-1"},
    {StabilityLoss::kComplex, "complex"},
};
std::string_view ToString(StabilityLoss c);
struct StabilityBound {
  std::optional<double> value;  // none: stable over the whole scan; 0: unstable where it starts
  StabilityLoss crossing = StabilityLoss::kNone;
  double argument = 0.0;   // |arg mu| of the crossing multiplier (complex)
  double frequency = 0.0;  // argument / T (digital) or omega (continuous), rad per tau
  double scanned_to = 0.0;  // where the scan stopped: its first point where that is unstable
  std::string note;
};

// The first T on the scan at which the loop loses stability, at the controller's fixed delay D
// (its `delay`, 0 where neither is given) or fixed fraction R (its `delay_fraction`): a geometric
// scan of max|mu| - 1 (600 points) from T_lo (1e-3 of the loop's time scale 1 / max(|roots|,
// sqrt|a21|), or 2 D / kMaxDelaySamples if larger) to kMaxSamplePeriod, then TOMS 748 on the first
// sign change (to full double precision). The scan's resolution is its step, a factor
// (kMaxSamplePeriod / T_lo)^(1/600) (about 2 % for a ratio 1e5): an unstable window of T narrower
// than a step can lie between two stable samples and is then not seen.
StabilityBound SamplePeriodMax(const LinearPlant& plant, const Gains& gains,
                               const DigitalController& digital);
// The first delay D on the scan at which the loop at the controller's T (> 0) loses stability: a
// scan of D from 0 in steps of T / 8 (200 to 400 of them) up to twice the continuous margin and
// 4 T (at most kMaxDelay and kMaxDelaySamples T), then TOMS 748. The resolution is that step: an
// unstable window of D narrower than a step can be missed. With T = 0, the continuous delay margin.
StabilityBound DelayMax(const LinearPlant& plant, const Gains& gains,
                        const DigitalController& digital);

// The continuous loop (with the derivative filter TF, if any) under a pure delay D: its
// characteristic equation p(s) + q(s) e^{-s D} = 0. Every crossing frequency solves
// |p(i w)|^2 = |q(i w)|^2, a polynomial in w^2 (all its positive roots, polished by Newton), each
// with its smallest delay D = (-arg(-p/q) mod 2 pi) / w; the margin is the least of them.
struct DelayCrossing {
  double frequency = 0.0;
  double delay = 0.0;
};
struct DelayMargin {
  std::optional<double> value;  // none: no crossing (stable for every delay); 0: unstable at D = 0
  double frequency = 0.0;       // of the crossing that sets it
  std::vector<DelayCrossing> crossings;
  std::vector<double> p, q;     // highest degree first
  std::vector<std::complex<double>> roots;  // of p + q (D = 0), largest real part first
  bool stable_without_delay = false;
  std::string note;
};
DelayMargin ContinuousDelayMargin(const LinearPlant& plant, const Gains& gains,
                                  const DigitalController& digital);

// `wip digital`: all of the above at the equilibrium near upright.
struct DigitalSummary {
  DigitalController controller;
  LinearPlant plant;
  std::optional<DigitalLoop> loop;  // T > 0
  std::optional<JuryResult> jury;   // T > 0
  // Digital: every deciding |mu| < 1. Continuous (T = 0): the roots of p + q in Re < 0 and the
  // delay below the continuous margin.
  bool stable = false;
  // T > 0: the Jury test (of M's characteristic polynomial, whose roots near 1 are M's rounding)
  // gives the same verdict as the multipliers; where it does not, `message` says so and the
  // multipliers decide.
  bool jury_agrees = true;
  StabilityBound sample_period_max, delay_max;
  DelayMargin continuous_delay_margin;
  // |h| at the equilibrium reaches the torque limit: the verdict is the unsaturated law's.
  bool saturated_at_equilibrium = false;
  std::string message;
};
DigitalSummary AnalyseDigital(const Model& model, const Controller& controller,
                              const DigitalController& digital);

}  // namespace wip
