// The bounds of the digital loop (digital.h): the longest sample period and the largest delay,
// located on a scan of max|mu| - 1 by TOMS 748, how stability is lost there, the continuous loop's
// exact delay margin from its crossing frequencies, and `wip digital`'s summary.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "digital/digital_internal.h"
#include "roots.h"
#include "wip/digital.h"
#include "wip/error.h"
#include "wip/limits.h"
#include "wip/linearize.h"

namespace wip {
namespace {

using Poly = std::vector<double>;  // lowest degree first

Poly Mul(const Poly& a, const Poly& b) {
  Poly c(a.size() + b.size() - 1, 0.0);
  for (size_t i = 0; i < a.size(); ++i) {
    for (size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  }
  return c;
}
Poly Add(Poly a, const Poly& b, double w = 1.0) {
  if (a.size() < b.size()) a.resize(b.size(), 0.0);
  for (size_t i = 0; i < b.size(); ++i) a[i] += w * b[i];
  return a;
}
Poly Trimmed(Poly a) {
  while (a.size() > 1 && a.back() == 0.0) a.pop_back();
  return a;
}
Poly HighestFirst(const Poly& a) { return Poly(a.rbegin(), a.rend()); }

std::complex<double> AtImaginary(const Poly& a, double w) {  // a(i w), Horner
  std::complex<double> s(0.0, w), v = 0.0;
  for (size_t i = a.size(); i-- > 0;) v = v * s + a[i];
  return v;
}
double Horner(const Poly& a, double x) {
  double v = 0.0;
  for (size_t i = a.size(); i-- > 0;) v = v * x + a[i];
  return v;
}

// |a(i w)|^2 as a polynomial in x = w^2: Re a(i w) = R(x), Im a(i w) = w I(x), |a|^2 = R^2 + x I^2.
Poly SquaredModulus(const Poly& a) {
  Poly re, im;
  for (size_t j = 0; j < a.size(); ++j) {
    const double sign = (j / 2) % 2 == 0 ? 1.0 : -1.0;  // i^j = sign (j even) or sign i (j odd)
    Poly& part = j % 2 == 0 ? re : im;
    if (part.size() <= j / 2) part.resize(j / 2 + 1, 0.0);
    part[j / 2] += sign * a[j];
  }
  if (re.empty()) re = {0.0};
  if (im.empty()) im = {0.0};
  return Add(Mul(re, re), Mul(Poly{0.0, 1.0}, Mul(im, im)));
}

// The crossing multiplier's kind: the largest |mu| at the unstable end of the bracket.
void Classify(const std::vector<detail::Multiplier>& mu, double period, StabilityBound* b) {
  if (mu.empty()) return;
  const std::complex<double> z = mu.front().mu;
  if (std::fabs(z.imag()) <= 1e-7 * std::abs(z)) {
    b->crossing = z.real() > 0.0 ? StabilityLoss::kPlusOne : StabilityLoss::kMinusOne;
    b->argument = z.real() > 0.0 ? 0.0 : M_PI;
  } else {
    b->crossing = StabilityLoss::kComplex;
    b->argument = std::fabs(std::arg(z));
  }
  b->frequency = b->argument / period;
}

// The first root of f = max|mu| - 1 on the increasing grid, f(grid[0]) < 0: value, crossing.
template <class Excess, class Multipliers>
StabilityBound FirstLoss(const std::vector<double>& grid, Excess&& f, Multipliers&& multipliers,
                         const char* name) {
  StabilityBound b;
  b.scanned_to = grid.back();
  double x0 = grid.front(), f0 = f(x0);
  if (!(f0 < 0.0)) {
    b.value = 0.0;
    b.scanned_to = x0;  // the scan stopped where it started
    b.note = fmt::format("unstable already at {} = {:.6g}, where the scan starts (max|mu| = {:.10g})",
                         name, x0, f0 + 1.0);
    return b;
  }
  for (size_t i = 1; i < grid.size(); ++i) {
    const double x1 = grid[i], f1 = f(x1);
    if (f1 >= 0.0) {
      const detail::Bracket br = detail::BracketRoot(f, x0, x1, f0, f1);
      b.value = br.mid();
      b.scanned_to = x1;
      multipliers(br.hi, &b);
      return b;
    }
    x0 = x1;
    f0 = f1;
  }
  b.note = fmt::format("stable over the whole scan, up to {} = {:.6g}", name, grid.back());
  return b;
}

double LoopScale(const LinearPlant& plant, const DelayMargin& margin) {
  double scale = std::sqrt(std::fabs(plant.a21));
  for (const auto& z : margin.roots) scale = std::max(scale, std::abs(z));
  return std::max(scale, 1e-6);
}

}  // namespace

DelayMargin ContinuousDelayMargin(const LinearPlant& plant, const Gains& g,
                                  const DigitalController& d) {
  d.ValidateWith(g);
  DelayMargin out;
  const Poly plant_den = {-plant.a21, -plant.a22, 1.0};  // s^2 - a22 s - a21
  const Poly filter = d.derivative_filter > 0.0 ? Poly{1.0, d.derivative_filter} : Poly{1.0};
  const Poly s = {0.0, 1.0};
  Poly den = filter, num = Add(Mul(Poly{g.k1}, filter), s, g.k2);  // k1 + k2 s / (TF s + 1)
  if (g.k3 != 0.0) {  // ... + k3 / s
    den = Mul(s, filter);
    num = Add(Add(Mul(Poly{g.k1}, den), Poly{0.0, 0.0, g.k2}), filter, g.k3);
  }
  const Poly p = Trimmed(Mul(plant_den, den));
  const Poly q = Trimmed(Mul(Poly{-plant.b}, num));
  out.p = HighestFirst(p);
  out.q = HighestFirst(q);
  out.roots = PolynomialRoots(HighestFirst(Trimmed(Add(p, q))));
  out.stable_without_delay = !out.roots.empty() && out.roots.front().real() < 0.0;
  if (!out.stable_without_delay) {
    out.value = 0.0;
    out.note = "the loop is unstable without delay";
    return out;
  }
  const Poly w = Trimmed(Add(SquaredModulus(p), SquaredModulus(q), -1.0));
  const Poly dw = [&] {
    Poly r(w.size() > 1 ? w.size() - 1 : 1, 0.0);
    for (size_t i = 1; i < w.size(); ++i) r[i - 1] = i * w[i];
    return r;
  }();
  for (const auto& x : w.size() > 1 ? PolynomialRoots(HighestFirst(w))
                                    : std::vector<std::complex<double>>{}) {
    if (!(x.real() > 0.0) || std::fabs(x.imag()) > 1e-8 * std::abs(x)) continue;
    double xr = x.real();
    for (int it = 0; it < 4; ++it) {  // Newton's polish of the double root finder's value
      const double slope = Horner(dw, xr);
      if (slope == 0.0) break;
      const double next = xr - Horner(w, xr) / slope;
      if (!(next > 0.0) || std::fabs(next - xr) > 1e-6 * xr) break;
      xr = next;
    }
    const double omega = std::sqrt(xr);
    const std::complex<double> pw = AtImaginary(p, omega), qw = AtImaginary(q, omega);
    if (std::abs(qw) == 0.0) continue;
    double theta = -std::arg(-pw / qw);  // e^{-i w D} = -p / q
    if (theta < 0.0) theta += 2.0 * M_PI;
    out.crossings.push_back({omega, theta / omega});
  }
  std::sort(out.crossings.begin(), out.crossings.end(),
            [](const DelayCrossing& a, const DelayCrossing& b) { return a.delay < b.delay; });
  if (out.crossings.empty()) {
    out.note = "no crossing frequency (|p(iw)| > |q(iw)| for every w): stable for every delay";
    return out;
  }
  out.value = out.crossings.front().delay;
  out.frequency = out.crossings.front().frequency;
  return out;
}

StabilityBound SamplePeriodMax(const LinearPlant& plant, const Gains& g,
                               const DigitalController& d) {
  d.ValidateWith(g);
  const DelayMargin margin = ContinuousDelayMargin(plant, g, d);
  const double fixed_delay = d.delay.value_or(0.0);
  const double lo = std::max(1e-3 / LoopScale(plant, margin),
                             fixed_delay / (0.5 * limits::kMaxDelaySamples));
  const double hi = std::max(limits::kMaxSamplePeriod, lo);
  constexpr int kPoints = 600;  // ratio (hi / lo)^(1 / 600): under 2 % a step for 1e5
  std::vector<double> grid;
  for (int i = 0; i <= kPoints; ++i) grid.push_back(lo * std::pow(hi / lo, double(i) / kPoints));
  const auto at = [&](double period) {
    DigitalController c = d;
    c.sample_period = period;
    return c;
  };
  return FirstLoss(
      grid, [&](double T) { return detail::RadiusExcessUnchecked(plant, g, at(T)); },
      [&](double T, StabilityBound* b) {
        Classify(detail::MultipliersUnchecked(plant, g, at(T)), T, b);
      },
      "sample_period");
}

StabilityBound DelayMax(const LinearPlant& plant, const Gains& g, const DigitalController& d) {
  d.ValidateWith(g);
  const DelayMargin margin = ContinuousDelayMargin(plant, g, d);
  if (d.continuous()) {
    StabilityBound b;
    b.value = margin.value;
    b.note = margin.note;
    if (margin.value && *margin.value > 0.0) {
      b.crossing = StabilityLoss::kComplex;
      b.frequency = margin.frequency;
    }
    return b;
  }
  const double T = d.sample_period;
  const double top = std::min(limits::kMaxDelay, limits::kMaxDelaySamples * T);
  const double span = margin.value && *margin.value > 0.0
                          ? std::min(top, 2.0 * *margin.value + 4.0 * T) : top;
  // T / 8 a step (the map has kinks at multiples of T), 200 to 400 steps.
  const double step = std::max(std::min(T / 8.0, span / 200.0), span / 400.0);
  std::vector<double> grid;
  for (int i = 0; i * step <= span; ++i) grid.push_back(i * step);
  const auto at = [&](double delay) {
    DigitalController c = d;
    c.delay = delay;
    c.delay_fraction.reset();
    return c;
  };
  return FirstLoss(
      grid, [&](double D) { return detail::RadiusExcessUnchecked(plant, g, at(D)); },
      [&](double D, StabilityBound* b) {
        Classify(detail::MultipliersUnchecked(plant, g, at(D)), T, b);
      },
      "delay");
}

DigitalSummary AnalyseDigital(const Model& model, const Controller& controller,
                              const DigitalController& digital) {
  controller.Validate();
  RequireIdealTorque(controller, "digital");  // the reduced flow: no motor
  digital.ValidateWith(controller.gains);
  DigitalSummary s;
  s.controller = digital;
  s.plant = LinearisePlant(model, controller);
  const Gains& g = controller.gains;
  s.continuous_delay_margin = ContinuousDelayMargin(s.plant, g, digital);
  const double D = digital.Delay();
  if (!digital.continuous()) {
    s.loop = DiscretiseLoop(s.plant, g, digital);
    s.jury = Jury(s.loop->characteristic_polynomial);
    s.stable = s.loop->radius_excess < 0.0;
  } else {
    const DelayMargin& m = s.continuous_delay_margin;
    s.stable = m.stable_without_delay && (D == 0.0 || !m.value || D < *m.value);
  }
  s.sample_period_max = SamplePeriodMax(s.plant, g, digital);
  s.delay_max = DelayMax(s.plant, g, digital);
  s.message = s.loop ? fmt::format("spectral radius {:.10g} (max|mu| - 1 = {:.6g}): {}",
                                   s.loop->spectral_radius, s.loop->radius_excess,
                                   s.stable ? "stable" : "unstable")
                     : std::string(s.stable ? "continuous loop: stable" : "continuous loop: unstable");
  if (s.jury) {
    s.jury_agrees = s.jury->schur_stable == s.stable;
    if (!s.jury_agrees) {
      s.message += fmt::format(
          "; the Jury test disagrees ({} root(s) outside the unit circle{}{}): it reads M's "
          "characteristic polynomial, where a multiplier within rounding of 1 is not resolved; "
          "the multipliers, from M = I + T Delta, decide",
          s.jury->outside_unit_circle, s.jury->singular ? ", singular: " : "",
          s.jury->singular ? ToString(s.jury->singularity) : std::string_view());
    }
  }
  s.saturated_at_equilibrium =
      controller.torque_limit && std::fabs(s.plant.torque) >= *controller.torque_limit;
  if (s.saturated_at_equilibrium) {
    s.message += fmt::format("; the torque {:.6g} at the equilibrium is saturated (limit {:.6g}): "
                             "the linear verdict is that of the unsaturated law",
                             s.plant.torque, *controller.torque_limit);
  }
  return s;
}

}  // namespace wip
