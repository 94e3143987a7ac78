// The digital controller's validation and names, and the open loop linearised in the state and in
// the torque (digital.h).
#include <cmath>

#include <ceres/jet.h>
#include <fmt/format.h>

#include "wip/digital.h"
#include "wip/dynamics.h"
#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/limits.h"
#include "wip/linearize.h"

namespace wip {

std::string_view ToString(JurySingularity s) { return NameIn(kJurySingularityNames, s); }
std::string_view ToString(StabilityLoss c) { return NameIn(kStabilityLossNames, c); }

DigitalController DigitalController::Of(const DigitalChoice& choice) {
  DigitalController c;
  c.sample_period = choice.sample_period.value_or(0.0);
  c.delay = choice.delay;
  c.delay_fraction = choice.delay_fraction;
  c.derivative = choice.derivative.value_or(DerivativeSource::kGyro);
  c.derivative_filter = choice.derivative_filter.value_or(0.0);
  c.anti_windup = choice.anti_windup.value_or(AntiWindup::kNone);
  return c;
}

void DigitalController::Validate() const {
  RequireFinite("sample_period", sample_period);
  if (sample_period != 0.0 &&
      !(sample_period >= limits::kMinSamplePeriod && sample_period <= limits::kMaxSamplePeriod)) {
    throw invalid_argument("sample_period", fmt::format(
        "sample_period = {:g} is out of range: allowed 0 (continuous) or [{:g}, {:g}]",
        sample_period, limits::kMinSamplePeriod, limits::kMaxSamplePeriod));
  }
  RequireInRange("derivative_filter", derivative_filter, 0.0, limits::kMaxSamplePeriod, true, true);
  if (delay && delay_fraction) {
    throw invalid_choice("delay_fraction", fmt::format(
        "delay_fraction = {:g} is given with {}: allowed one of them (D = R T)",
        *delay_fraction, NumberMention("delay", fmt::format("{:g}", *delay))));
  }
  if (delay_fraction) {
    RequireInRange("delay_fraction", *delay_fraction, 0.0, limits::kMaxDelaySamples, true, true);
  }
  if (delay) {
    RequireInRange("delay", *delay, 0.0, limits::kMaxDelay, true, true);
    if (sample_period > 0.0 && *delay > limits::kMaxDelaySamples * sample_period) {
      throw invalid_argument("delay", fmt::format(
          "delay = {:g} is out of range: allowed [0, {:g}] ({:g} sample periods of {:g} at most)",
          *delay, limits::kMaxDelaySamples * sample_period, limits::kMaxDelaySamples,
          sample_period));
    }
  }
}

void DigitalController::ValidateWith(const Gains& gains) const {
  Validate();
  if (derivative_filter > 0.0 && gains.k2 == 0.0) {
    throw invalid_choice("derivative_filter", fmt::format(
        "derivative_filter = {:g} is given but k2 = 0 has no derivative to filter: allowed 0, or "
        "a non-zero {}", derivative_filter, FieldMention("k2")));
  }
}

double DigitalController::Delay() const {
  if (delay) return *delay;
  if (delay_fraction) return *delay_fraction * sample_period;
  return 0.0;
}

LinearPlant LinearisePlant(const Model& model, const Controller& controller) {
  // The digital loop with a motor needs beta' as a third state: not built (issue 27 item 4).
  RequireIdealTorque(controller, "the digital loop's linearisation");
  if (!model.is_straight() || model.is_soft()) {
    throw invalid_choice("surface", "the digital loop is linearised on a straight rigid path: "
                                    "allowed " + FieldMention("surface") + " flat or incline");
  }
  const Linearization l = Linearize(model, controller);
  if (!l.found) throw invalid_argument("k1", "no equilibrium to linearise about: " + l.message);
  LinearPlant plant;
  plant.alpha = l.alpha;
  plant.A = l.A;
  const Gains& g = controller.gains;
  plant.torque = g.h0 + g.k1 * l.alpha + g.k3 * l.A;
  // The open loop: no feedback, the torque a constant input h0 = u carried as the third variable.
  using Jet = ceres::Jet<double, 3>;
  BasicFlow<Jet> f = FlowCast<Jet>(Flow::Of(model, ControllerWith(Gains{0.0, 0.0, 0.0, 0.0})));
  f.h0 = Jet(plant.torque, 2);
  const Jet alpha_ddot = ReducedAlphaDdot(f, Jet(plant.alpha, 0), Jet(0.0, 1), Jet(0.0));
  plant.a21 = alpha_ddot.v[0];
  plant.a22 = alpha_ddot.v[1];
  plant.b = alpha_ddot.v[2];
  return plant;
}

}  // namespace wip
