// The digital controller's parameters in a DigitalController (digital_parameter.h).
#include "wip/digital_parameter.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "digital_internal.h"
#include "wip/error.h"
#include "wip/limits.h"

namespace wip {

double Get(Parameter p, const Model& model, const Controller& controller,
           const DigitalController& digital) {
  switch (p) {
    case Parameter::kSamplePeriod: return digital.sample_period;
    case Parameter::kDelay: return digital.Delay();
    case Parameter::kDelayFraction:
      if (digital.delay_fraction) return *digital.delay_fraction;
      return digital.continuous() ? 0.0 : digital.Delay() / digital.sample_period;
    default: return Get(p, model, controller);
  }
}

void Apply(Parameter p, double value, Model* model, Controller* controller,
           DigitalController* digital) {
  switch (p) {
    case Parameter::kSamplePeriod: digital->sample_period = value; break;
    case Parameter::kDelay:
      digital->delay = value;
      digital->delay_fraction.reset();
      break;
    case Parameter::kDelayFraction:
      digital->delay_fraction = value;
      digital->delay.reset();
      break;
    default: Apply(p, value, model, controller);
  }
}

DigitalVerdict DigitalVerdictAt(const Model& model, const Controller& controller,
                                const DigitalController& d) {
  const Gains& g = controller.gains;
  DigitalVerdict r;
  // T in (0, kMinSamplePeriod) (a root finder's point between T = 0 and the first sample
  // period), or a delay over kMaxDelaySamples periods: outside digital.h's domain.
  if (!d.continuous() && (!(d.sample_period >= limits::kMinSamplePeriod) ||
                          d.Delay() > limits::kMaxDelaySamples * d.sample_period)) {
    r.in_domain = false;
    return r;
  }
  LinearPlant plant;
  try {
    plant = LinearisePlant(model, controller);
  } catch (const invalid_argument&) {
    return r;  // no equilibrium near upright (k1)
  }
  if (d.continuous()) {
    const DelayMargin m = ContinuousDelayMargin(plant, g, d);
    if (m.roots.empty()) return r;
    const double abscissa = m.roots.front().real(), D = d.Delay();
    r.growth_rate = m.stable_without_delay && m.value && D > 0.0
                        ? std::max(abscissa, D - *m.value) : abscissa;
    r.spectral_radius = 1.0;
    r.radius_excess = 0.0;
  } else {
    const std::vector<detail::Multiplier> mu = detail::MultipliersUnchecked(plant, g, d);
    r.spectral_radius = mu.empty() ? 0.0 : std::abs(mu.front().mu);
    r.radius_excess = mu.empty() ? -1.0 : mu.front().excess;
    r.growth_rate = r.radius_excess / d.sample_period;
  }
  r.classified = true;
  r.stable = r.growth_rate < 0.0;
  return r;
}

}  // namespace wip
