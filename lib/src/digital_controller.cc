// The digital controller's validation, and the sampled law of the hybrid simulation
// (digital_controller.h).
#include "wip/digital_controller.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/limits.h"

namespace wip {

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

SampledLaw::SampledLaw(const Controller& controller, const DigitalController& digital,
                       double alpha, double alpha_dot, double A)
    : controller_(controller), digital_(digital), T_(digital.sample_period),
      D_(digital.Delay()), held_(Torque(controller, alpha, alpha_dot, A)), A_(A) {}

double SampledLaw::Next() const {
  const double sample = static_cast<double>(k_) * T_;
  return in_flight_.empty() ? sample : std::min(sample, in_flight_.front().first);
}

void SampledLaw::At(double t, double alpha, double alpha_dot) {
  const double due = t + 1e-12 * std::max(1.0, std::fabs(t));
  const Gains& g = controller_.gains;
  while (static_cast<double>(k_) * T_ <= due) {
    // d_k: the gyro's alpha'_k, or the difference with alpha_{-1} = alpha_0 - T alpha'_0.
    if (k_ == 0) previous_alpha_ = alpha - T_ * alpha_dot;
    const double d = digital_.derivative == DerivativeSource::kGyro
                         ? alpha_dot : (alpha - previous_alpha_) / T_;
    // D_k = (TF D_{k-1} + T d_k) / (TF + T), D_{-1} = d_0.
    const double TF = digital_.derivative_filter;
    if (k_ == 0) filtered_ = d;
    filtered_ = TF > 0.0 ? (TF * filtered_ + T_ * d) / (TF + T_) : d;
    // u_k = h0 + k1 alpha_k + k2 D_k + k3 A_k, saturated; A_{k+1} = A_k + T alpha_k (clamp: kept
    // while u_k saturates).
    const double h = g.h0 + g.k1 * alpha + g.k2 * filtered_ + g.k3 * A_;
    const double u = controller_.torque_limit ? Saturate(h, *controller_.torque_limit) : h;
    const bool saturated = u != h;
    if (!(saturated && digital_.anti_windup == AntiWindup::kClamp)) A_ += T_ * alpha;
    previous_alpha_ = alpha;
    in_flight_.emplace_back(static_cast<double>(k_) * T_ + D_, u);
    ++k_;
  }
  while (!in_flight_.empty() && in_flight_.front().first <= due) {
    held_ = in_flight_.front().second;
    in_flight_.pop_front();
    ++landed_;
  }
}

}  // namespace wip
