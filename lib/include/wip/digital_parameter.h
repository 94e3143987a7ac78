// The digital controller's parameters (parameter.h's sample_period, delay, delay_fraction) read
// from and written into a DigitalController beside the Model and the Controller: the one place the
// maps and sweeps of the digital loop set them.
#pragma once

#include <cmath>

#include "wip/digital.h"
#include "wip/parameter.h"

namespace wip {

// p's value: sample_period T; delay D (R T where a fraction R is given); delay_fraction R (D / T
// where a delay is given, 0 at T = 0); any other parameter as parameter.h's Get.
double Get(Parameter p, const Model& model, const Controller& controller,
           const DigitalController& digital);
// p set to `value`: sample_period sets T; delay sets D and drops a fraction; delay_fraction sets R
// and drops a delay (the delay is one setting); any other parameter as parameter.h's Apply.
void Apply(Parameter p, double value, Model* model, Controller* controller,
           DigitalController* digital);

// The digital loop's verdict at the equilibrium near upright, the function of a map's point and a
// sweep's row: T > 0, the deciding multipliers of the one-period map (DiscretiseLoop's, without
// its characteristic polynomial); T = 0, the continuous loop (with its filter) under the delay D,
// stable iff its roots lie in Re < 0 and D is below its delay margin (AnalyseDigital's verdict).
struct DigitalVerdict {
  bool classified = false;  // false: no equilibrium near upright, or outside the domain
  // false: D > kMaxDelaySamples T or 0 < T < kMinSamplePeriod (digital.h's domain), not classified
  bool in_domain = true;
  double spectral_radius = NAN;  // max |mu| (1 at T = 0)
  double radius_excess = NAN;    // max |mu| - 1 without cancellation (0 at T = 0)
  // Its sign is the verdict: (max|mu| - 1) / T, tending to the spectral abscissa as T -> 0; at
  // T = 0, max(spectral abscissa, D - delay margin).
  double growth_rate = NAN;
  bool stable = false;
};
// The ground must be straight and rigid (LinearisePlant's refusal is the caller's to judge first);
// `digital` is validated with the gains except for the delay's bound in sample periods.
DigitalVerdict DigitalVerdictAt(const Model& model, const Controller& controller,
                                const DigitalController& digital);

}  // namespace wip
