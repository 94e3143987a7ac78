// The loop's margins (issue 28): the loop broken at the torque (the plant's input), continuous or
// sampled, with every gain crossover (its phase margin and the delay margin it gives), every phase
// crossover (its gain margin, in both directions: an open-loop-unstable pendulum falls when its
// gains shrink as well as when they grow), the sensitivity peaks and the Nyquist count.
// Everything is dimensionless (tau = sqrt(g/l) t, ERRATA.md 2.1); frequencies in rad per tau.
//
// The sign. The law adds its command to the torque, u = +C alpha, and b < 0 at upright: the
// closed loop is 1 - C P = 0. The loop's transfer function is taken with that sign,
//   L = -C P,  1 + L = 0 the closed loop's characteristic equation,
// so that a gain factor k (every gain times k) gives 1 + k L = 0, and the margins read as usual:
// a phase crossover (Im L = 0, Re L < 0) gives the factor 1 / |L|, a gain crossover (|L| = 1) the
// phase margin PM = arg L + pi in (0, 2 pi] and the delay margin PM / omega_c.
//
// Continuous: P(s) = b / (s^2 - a22 s - a21) (PlantTransfer), C(s) = k1 + k2 s F(s) + k3 / s with
// F(s) = 1 / (TF s + 1) (ControllerTransfer; the gyro and the difference are the same there).
// Digital (T > 0): L(z) on z = e^{i omega T}, omega in [0, pi / T], from the one-period matrices
// of DiscretiseLoop (the zero-order hold and the delay D = m T + delta, x_{k+1} = Phi x_k +
// Gamma_late u_{k-m} + Gamma_early u_{k-m-1}), broken at the command u_k, times the discrete law
// (digital.h's semantics: the rectangle integral T / (z - 1), the difference (1 - 1/z) / T, the
// backward-Euler filter T z / ((TF + T) z - TF)), built and evaluated in the delta variable
// (z - 1) / T. The crossings and peaks: the roots of polynomials in omega^2 (continuous) or
// cos(omega T) (digital), polished by Newton on L, with a scan of L itself beside them whose sign
// changes TOMS 748 locates (the polynomial in cos(omega T) is ill-conditioned at a short period).
#pragma once

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "wip/control.h"
#include "wip/digital.h"
#include "wip/model.h"

namespace wip {

// A real rational function num / den, coefficients highest degree first.
struct TransferFunction {
  std::vector<double> num, den;
};
// The plant, torque to alpha: P(s) = b / (s^2 - a22 s - a21). The only place the plant's transfer
// function is written (a motor model changes it here).
TransferFunction PlantTransfer(const LinearPlant& plant);
// The continuous law: C(s) = k1 + k2 s / (TF s + 1) + k3 / s.
TransferFunction ControllerTransfer(const Gains& gains, const DigitalController& digital);

// The loop broken at the torque, L = -C P as num / den (in s, or in z for a sampled loop).
struct OpenLoop {
  bool digital = false;
  double sample_period = 0.0;  // T (digital)
  TransferFunction L;
  // L in the variable it is evaluated in: v = s (continuous), or the delta variable v = (z - 1) / T
  // (digital: z's coefficients lose their digits near z = 1 at a short period, v's do not).
  TransferFunction L_v;
  // Poles on the stability boundary, known from the construction: at v = 0 (s = 0, z = 1), of this
  // order (the integrator's, k3 != 0); L_v.den = v^order den_reduced (highest first).
  int boundary_order = 0;
  std::vector<double> den_reduced;
  // v at the frequency omega: i omega, or (e^{i omega T} - 1) / T.
  std::complex<double> Variable(double omega) const;
  // L at the frequency omega: L(i omega), or L(e^{i omega T}).
  std::complex<double> At(double omega) const;
  // dL/d omega there.
  std::complex<double> Slope(double omega) const;
  // The highest frequency on the loop's axis: pi / T, or infinity.
  double NyquistFrequency() const;
};
// Throws wip::invalid_argument (as DiscretiseLoop, ContinuousDelayMargin) for a bad controller.
OpenLoop BreakLoop(const LinearPlant& plant, const Gains& gains, const DigitalController& digital);

struct GainMargin {
  double factor = 0.0;     // 1 / |L| at the phase crossover: the gains times it close the loop
  double db = 0.0;         // 20 log10(factor)
  double frequency = 0.0;  // 0, or pi / T at z = -1, included
  bool lower = false;      // factor < 1: the loop falls when its gains shrink by it
};
struct PhaseMargin {
  double degrees = 0.0;      // PM in (0, 360]
  double frequency = 0.0;    // omega_c, |L(i omega_c)| = 1
  double delay_margin = 0.0; // PM (radians) / omega_c
};
struct Peak {
  double value = 0.0;
  double frequency = 0.0;  // infinity where the supremum is the limit omega -> infinity
};
// The Nyquist count along the imaginary axis (unit circle), indented around the boundary poles
// (into the unstable side, so that they count as stable): N clockwise encirclements of -1 from
// the signed crossings of arg(1 + L) through pi (the ray L < -1), Z = N + P against the closed
// loop's own roots (ContinuousDelayMargin's roots of p + q; DiscretiseLoop's multipliers).
struct NyquistCount {
  int encirclements = 0;                // N, clockwise
  int open_loop_unstable = 0;           // P
  int closed_loop_unstable = 0;         // Z = N + P
  int closed_loop_unstable_roots = 0;   // from the closed loop's roots
  bool consistent = false;              // Z = N + P equals the roots' count
  std::string note;
};

struct LoopMargins {
  DigitalController controller;
  LinearPlant plant;
  OpenLoop loop;
  int open_loop_unstable_poles = 0;  // den's roots with Re s > 0 (|z| > 1), boundary excluded
  std::vector<GainMargin> gain_margins;    // every phase crossover, by frequency
  std::vector<PhaseMargin> phase_margins;  // every gain crossover, by frequency
  // The least delay margin over the gain crossovers (none: no crossover; 0: unstable closed
  // loop). Digital: exact only for extra delays of whole sample periods (delay_margin_note).
  std::optional<double> delay_margin;
  std::string delay_margin_note;
  std::optional<double> exact_delay_margin;  // digital: DelayMax(...) - D (digital.h)
  Peak sensitivity;     // max |1 / (1 + L)|
  Peak complementary;   // max |L / (1 + L)|
  NyquistCount nyquist;
};
// At the equilibrium near upright (LinearisePlant: refuses soft ground and curves).
LoopMargins AnalyseMargins(const Model& model, const Controller& controller,
                           const DigitalController& digital);
// The margins of a plant already linearised.
LoopMargins MarginsOf(const LinearPlant& plant, const Gains& gains,
                      const DigitalController& digital);

// The frequency response for Bode and Nyquist plots: `points` frequencies geometric over
// [1e-3, 1e3] times the loop's scale (continuous) or up to 0.999 pi / T (digital), the phase
// unwrapped along them.
struct ResponsePoint {
  double omega, magnitude, magnitude_db, phase_deg, re, im;
};
std::vector<ResponsePoint> FrequencyResponse(const LoopMargins& m, int points = 1000);

}  // namespace wip
