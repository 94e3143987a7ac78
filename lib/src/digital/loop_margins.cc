// The margins of the loop broken at the torque (margins.h). Every crossing is a root of a
// polynomial in the axis variable x (x = omega^2, continuous; x = cos(omega T), digital: the
// unit-circle variable): |N|^2 - |D|^2 for the gain crossovers, Im(N conj D) / w for the phase
// crossovers, the derivative's numerator of |D|^2 / |D + N|^2 (|N|^2 / |D + N|^2) for the
// sensitivity peaks; each root is polished by Newton on L itself, in omega. Because x = cos(omega
// T) is ill-conditioned in omega where omega T is small (a short period), a fine scan of the same
// conditions, evaluated on L directly, is run beside the roots, each sign change located by TOMS
// 748 (Crossings): a root the polynomial's finder loses is still found.
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "digital/digital_internal.h"
#include "digital/polynomial_internal.h"
#include "roots.h"
#include "wip/field_mention.h"
#include "wip/linearize.h"
#include "wip/margins.h"

namespace wip {
namespace {

using detail::Poly;
using detail::Reversed;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Axis {
  const OpenLoop& loop;
  Poly n, d;  // lowest first
  explicit Axis(const OpenLoop& l) : loop(l), n(Reversed(l.L.num)), d(Reversed(l.L.den)) {}
  bool digital() const { return loop.digital; }
  double Omega(double x) const {  // the frequency of an axis value x
    return digital() ? std::acos(std::clamp(x, -1.0, 1.0)) / loop.sample_period : std::sqrt(x);
  }
  // 1 / (1 + L) = D / (D + N) and L / (1 + L) = N / (D + N), from the polynomials in v (finite at
  // a pole).
  std::pair<std::complex<double>, std::complex<double>> Values(double omega) const {
    const auto v = loop.Variable(omega);
    return {detail::Horner(Reversed(loop.L_v.num), v), detail::Horner(Reversed(loop.L_v.den), v)};
  }
  std::complex<double> Sensitivity(double omega) const {
    const auto [nv, dv] = Values(omega);
    return dv / (dv + nv);
  }
  std::complex<double> Complementary(double omega) const {
    const auto [nv, dv] = Values(omega);
    return nv / (dv + nv);
  }
};

// The real roots of q(x) inside the axis's open range (x > 0; -1 < x < 1), as frequencies.
std::vector<double> AxisRoots(const Axis& a, const Poly& q) {
  std::vector<double> out;
  const Poly t = detail::Trimmed(q);
  if (t.size() < 2) return out;
  const Poly dq = detail::Derivative(t);
  for (const auto& r : PolynomialRoots(Reversed(t))) {
    if (std::fabs(r.imag()) > 1e-6 * (1.0 + std::abs(r))) continue;
    double x = r.real();
    for (int it = 0; it < 3; ++it) {  // Newton on q (long double): the root finder's rounding
      const long double v = detail::Horner(t, static_cast<long double>(x));
      const long double s = detail::Horner(dq, static_cast<long double>(x));
      if (s == 0.0L) break;
      const double next = static_cast<double>(x - v / s);
      if (std::fabs(next - x) > 1e-6 * (1.0 + std::fabs(x))) break;
      x = next;
    }
    const bool inside = a.digital() ? (x > -1.0 && x < 1.0) : x > 0.0;
    if (inside) out.push_back(a.Omega(x));
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Newton on f(omega) (value and slope), kept only where it converges near the start.
template <class F>
double Polish(double omega, F&& f) {
  double w = omega;
  for (int it = 0; it < 8; ++it) {
    const auto [v, s] = f(w);
    if (s == 0.0 || !std::isfinite(v / s)) break;
    const double next = w - v / s;
    if (!(next > 0.0) || std::fabs(next - omega) > 1e-4 * omega) return w;
    if (next == w) break;
    w = next;
  }
  return w;
}

void Dedupe(std::vector<double>* w) {
  std::sort(w->begin(), w->end());
  w->erase(std::unique(w->begin(), w->end(),
                       [](double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max(1.0, b); }),
           w->end());
}

// The scan's frequencies: 600 geometric ones over the loop's range (continuous: 1e-5 to 1e5 times
// the largest candidate or pole modulus; digital: 1e-6 pi / T to pi / T), and each candidate with
// neighbours 1e-6 and 1e-3 apart, so that a feature narrower than the scan's step is bracketed.
std::vector<double> FrequencyGrid(const Axis& a, const std::vector<double>& candidates) {
  const double top = a.digital() ? a.loop.NyquistFrequency() : kInf;
  double scale = 1e-3;
  std::vector<double> ws;
  for (double w : candidates) {
    scale = std::max(scale, w);
    for (double f : {1.0, 1.0 - 1e-3, 1.0 - 1e-6, 1.0 + 1e-6, 1.0 + 1e-3}) {
      if (w * f < top) ws.push_back(w * f);
    }
  }
  if (!a.digital()) {
    for (const auto& z : PolynomialRoots(a.loop.L.den)) scale = std::max(scale, std::abs(z));
    for (const auto& z : PolynomialRoots(a.loop.L.num)) scale = std::max(scale, std::abs(z));
  }
  const double lo = a.digital() ? 1e-6 * top : 1e-5 * scale;
  const double hi = a.digital() ? top * (1.0 - 1e-9) : 1e5 * scale;
  for (int i = 0; i <= 600; ++i) ws.push_back(lo * std::pow(hi / lo, i / 600.0));
  std::sort(ws.begin(), ws.end());
  return ws;
}

// The crossings f(omega) = 0: the polynomial's roots (`candidates`, exact in x but ill-conditioned
// in omega where x = cos(omega T) is near 1) polished by Newton on (f, f'), and every sign change
// of f on FrequencyGrid located by TOMS 748 to full precision (a root the polynomial's finder
// misses is still found); a candidate or sign change where |f| is not small (a candidate the
// polynomial's rounding moved off L's root, a jump of f) is no crossing.
template <class F>
std::vector<double> Crossings(const Axis& a, const std::vector<double>& candidates, F&& f) {
  std::vector<double> ws;
  const auto value = [&](double w) { return f(w).first; };
  for (double w : candidates) {
    const double polished = Polish(w, f);
    if (std::fabs(value(polished)) < 1e-8) ws.push_back(polished);  // else not a root of L's
  }
  const std::vector<double> grid = FrequencyGrid(a, candidates);
  double w0 = grid.front(), f0 = value(w0);
  for (size_t i = 1; i < grid.size(); ++i) {
    const double w1 = grid[i], f1 = value(w1);
    if ((f0 < 0.0) != (f1 < 0.0) && std::isfinite(f0) && std::isfinite(f1)) {
      const double w = detail::BracketRoot(value, w0, w1, f0, f1).mid();
      if (std::fabs(value(w)) < 1e-8) ws.push_back(w);
    }
    w0 = w1;
    f0 = f1;
  }
  Dedupe(&ws);
  return ws;
}

// The gain crossovers |L| = 1 with their phase margins.
std::vector<PhaseMargin> GainCrossovers(const Axis& a) {
  const std::vector<double> ws = Crossings(
      a, AxisRoots(a, detail::Add(detail::ReConj(a.n, a.n, a.digital()),
                                  detail::ReConj(a.d, a.d, a.digital()), -1.0)),
      [&](double x) {  // log|L| and its slope Re(L' / L)
        const auto l = a.loop.At(x);
        return std::pair<double, double>(std::log(std::abs(l)), (a.loop.Slope(x) / l).real());
      });
  std::vector<PhaseMargin> out;
  for (double w : ws) {
    double pm = std::fmod(std::arg(a.loop.At(w)) + M_PI, 2.0 * M_PI);  // arg L + pi in (0, 2 pi]
    if (pm <= 0.0) pm += 2.0 * M_PI;
    out.push_back({pm * 180.0 / M_PI, w, pm / w});
  }
  return out;
}

GainMargin MarginAt(double re, double omega) {
  const double factor = -1.0 / re;
  return {factor, 20.0 * std::log10(factor), omega, factor < 1.0};
}

// The phase crossovers Im L = 0, Re L < 0, with the real points omega = 0 (where L is finite) and
// z = -1 (omega = pi / T); also the crossings' directions for the Nyquist count.
struct RealCrossing {
  double omega, re;
  double slope;  // d Im L / d omega
  bool endpoint;
};
std::vector<RealCrossing> RealAxisCrossings(const Axis& a) {
  const std::vector<double> ws = Crossings(
      a, AxisRoots(a, detail::ImConj(a.n, a.d, a.digital())), [&](double x) {
        const auto l = a.loop.At(x);  // Im L / |L| = sin(arg L), and its slope (|L| held)
        return std::pair<double, double>(l.imag() / std::abs(l),
                                         a.loop.Slope(x).imag() / std::abs(l));
      });
  std::vector<RealCrossing> out;
  if (a.loop.boundary_order == 0) out.push_back({0.0, a.loop.At(0.0).real(), 0.0, true});
  for (double w : ws) out.push_back({w, a.loop.At(w).real(), 0.0, false});
  if (a.digital()) out.push_back({a.loop.NyquistFrequency(), 0.0, 0.0, true});
  for (auto& c : out) {
    c.slope = a.loop.Slope(c.omega).imag();
    if (c.endpoint) c.re = a.loop.At(c.omega).real();
  }
  return out;
}

// The sensitivity peaks. d|S|^2/d omega = -2 |S|^2 Re(S L') and d|T|^2/d omega = 2 |S|^2
// Re(conj(L) S L'): each maximum is a sign change (+ to -) of g = -Re(S L') (Re(conj L S L')),
// located by TOMS 748 to full precision on FrequencyGrid with the roots of the critical polynomial
// A' B - A B' = 0 (|F|^2 = A / B in x) as its candidates; the axis's ends (omega = 0, pi / T; the
// limit omega -> inf) are candidates too.
Peak PeakOf(const Axis& a, const Poly& num, const Poly& den, bool sensitivity) {
  const Poly A = detail::ReConj(num, num, a.digital()), B = detail::ReConj(den, den, a.digital());
  const Poly crit = detail::Add(detail::Mul(detail::Derivative(A), B),
                                detail::Mul(A, detail::Derivative(B)), -1.0);
  const double top = a.digital() ? a.loop.NyquistFrequency() : kInf;
  const std::vector<double> ws = FrequencyGrid(a, AxisRoots(a, crit));
  const auto g = [&](double w) {
    const std::complex<double> sw = a.Sensitivity(w), slope = a.loop.Slope(w);
    return sensitivity ? -(sw * slope).real() : (std::conj(a.loop.At(w)) * sw * slope).real();
  };
  const auto value = [&](double w) {
    return std::abs(sensitivity ? a.Sensitivity(w) : a.Complementary(w));
  };
  Peak best{sensitivity && !a.digital() ? 1.0 : -1.0, kInf};  // |S| -> 1 as omega -> inf
  for (double w : {0.0, top}) {
    if (std::isfinite(w) && value(w) > best.value) best = {value(w), w};
  }
  double w0 = ws.front(), g0 = g(w0);
  for (size_t i = 1; i < ws.size(); ++i) {
    const double w1 = ws[i], g1 = g(w1);
    if (g0 > 0.0 && g1 <= 0.0) {
      const double w = detail::BracketRoot(g, w0, w1, g0, g1).mid();
      if (value(w) > best.value) best = {value(w), w};
    }
    w0 = w1;
    g0 = g1;
  }
  return best;
}

// N, the clockwise encirclements of -1: the signed crossings of the ray L < -1 (arg(1 + L) through
// pi). A crossing at omega > 0 (0 < theta < pi) counts twice (its mirror at -omega crosses the same
// way); omega = 0 and z = -1 once; the indentation around a pole of order r at s = 0 (z = 1),
// L ~ c / s^r on s = eps e^{i phi}, phi from -pi/2 to pi/2, crosses the ray where arg c - r phi =
// pi (mod 2 pi), each time upward (clockwise).
void CountNyquist(const Axis& a, const std::vector<RealCrossing>& crossings, NyquistCount* n) {
  int ccw = 0;  // counterclockwise windings of 1 + L about 0 along the contour
  for (const RealCrossing& c : crossings) {
    if (!(c.re < -1.0)) continue;
    if (c.slope == 0.0) {
      n->note = fmt::format("L touches the ray L < -1 at omega = {:.10g} without crossing it: "
                            "the count there is not decided", c.omega);
      continue;
    }
    ccw += (c.slope < 0.0 ? 1 : -1) * (c.endpoint ? 1 : 2);
  }
  const int r = a.loop.boundary_order;
  if (r > 0) {
    const double c = a.loop.L_v.num.back() / a.loop.den_reduced.back();  // at v = 0
    const double arg_c = c < 0.0 ? M_PI : 0.0;
    for (int k = -r - 1; k <= r + 1; ++k) {  // phi = (arg c - pi - 2 pi k) / r in (-pi/2, pi/2)
      const double phi = (arg_c - M_PI - 2.0 * M_PI * k) / r;
      if (phi > -M_PI / 2 && phi < M_PI / 2) --ccw;
      if (std::fabs(std::fabs(phi) - M_PI / 2) < 1e-12) {
        n->note = "the indentation's image is asymptotic to the ray L < -1: the count there is "
                  "not decided";
      }
    }
  }
  n->encirclements = -ccw;
  n->closed_loop_unstable = n->encirclements + n->open_loop_unstable;
}

int UnstablePoles(const OpenLoop& l) {
  int count = 0;
  for (const auto& z : PolynomialRoots(l.den_reduced)) {
    // |z| = |1 + T v| > 1: Re v + T |v|^2 / 2 > 0
    if (l.digital ? z.real() + 0.5 * l.sample_period * std::norm(z) > 0.0 : z.real() > 0.0) ++count;
  }
  return count;
}

int ClosedLoopUnstable(const LinearPlant& plant, const Gains& g, const DigitalController& d) {
  int count = 0;
  if (d.continuous()) {
    for (const auto& s : ContinuousDelayMargin(plant, g, d).roots) count += s.real() > 0.0;
  } else {
    for (const auto& mu : detail::MultipliersUnchecked(plant, g, d)) count += mu.excess > 0.0;
  }
  return count;
}

}  // namespace

LoopMargins MarginsOf(const LinearPlant& plant, const Gains& gains,
                      const DigitalController& digital) {
  LoopMargins m;
  m.controller = digital;
  m.plant = plant;
  m.loop = BreakLoop(plant, gains, digital);
  const Axis a(m.loop);
  m.open_loop_unstable_poles = UnstablePoles(m.loop);
  const std::vector<RealCrossing> crossings = RealAxisCrossings(a);
  for (const RealCrossing& c : crossings) {
    if (c.re < 0.0 && std::isfinite(c.re)) m.gain_margins.push_back(MarginAt(c.re, c.omega));
  }
  m.phase_margins = GainCrossovers(a);
  m.sensitivity = PeakOf(a, a.d, detail::Add(a.d, a.n), true);
  m.complementary = PeakOf(a, a.n, detail::Add(a.d, a.n), false);
  m.nyquist.open_loop_unstable = m.open_loop_unstable_poles;
  CountNyquist(a, crossings, &m.nyquist);
  m.nyquist.closed_loop_unstable_roots = ClosedLoopUnstable(plant, gains, digital);
  m.nyquist.consistent = m.nyquist.closed_loop_unstable == m.nyquist.closed_loop_unstable_roots;
  if (!m.nyquist.consistent && m.nyquist.note.empty()) {
    m.nyquist.note = fmt::format("Z = N + P = {} but the closed loop has {} unstable root(s)",
                                 m.nyquist.closed_loop_unstable,
                                 m.nyquist.closed_loop_unstable_roots);
  }
  for (const PhaseMargin& p : m.phase_margins) {
    if (!m.delay_margin || p.delay_margin < *m.delay_margin) m.delay_margin = p.delay_margin;
  }
  if (m.nyquist.closed_loop_unstable_roots > 0) {
    m.delay_margin = 0.0;
    m.delay_margin_note = "the closed loop is unstable without an extra delay";
  } else if (!m.delay_margin) {
    m.delay_margin_note = "no gain crossover (|L| != 1 at every frequency): no delay destabilises";
  }
  if (!digital.continuous()) {
    const StabilityBound dmax = DelayMax(plant, gains, digital);
    if (dmax.value) m.exact_delay_margin = *dmax.value - digital.Delay();
    if (m.delay_margin_note.empty()) {
      m.delay_margin_note =
          "PM / omega_c is exact only for an extra delay of whole sample periods (L z^-k); for any "
          "extra delay the exact margin is exact_delay_margin = D_max - D of the one-period map";
      if (!dmax.value) m.delay_margin_note += " (none here: " + dmax.note + ")";
    }
  }
  return m;
}

LoopMargins AnalyseMargins(const Model& model, const Controller& controller,
                           const DigitalController& digital) {
  controller.Validate();
  digital.ValidateWith(controller.gains);
  if (digital.continuous() && digital.Delay() > 0.0) {  // the continuous L has no e^{-s D}
    throw invalid_choice("delay", fmt::format(
        "delay = {:g} is given but the continuous loop's margins are those of the loop without "
        "delay (its delay margin is the delay it can take): allowed only with {} > 0",
        digital.Delay(), FieldMention("sample_period")));
  }
  return MarginsOf(LinearisePlant(model, controller), controller.gains, digital);
}

std::vector<ResponsePoint> FrequencyResponse(const LoopMargins& m, int points) {
  const OpenLoop& l = m.loop;
  double scale = std::sqrt(std::fabs(m.plant.a21)) + std::fabs(m.plant.a22);
  for (const PhaseMargin& p : m.phase_margins) scale = std::max(scale, p.frequency);
  scale = std::max(scale, 1e-6);
  const double lo = 1e-3 * scale;
  const double hi = l.digital ? 0.999 * l.NyquistFrequency() : 1e3 * scale;
  std::vector<ResponsePoint> out;
  double previous = 0.0;
  for (int i = 0; i < points; ++i) {
    const double w = lo * std::pow(hi / lo, points > 1 ? double(i) / (points - 1) : 0.0);
    const std::complex<double> v = l.At(w);
    double phase = std::arg(v) * 180.0 / M_PI;
    if (i > 0) phase += 360.0 * std::round((previous - phase) / 360.0);  // unwrapped
    previous = phase;
    out.push_back({w, std::abs(v), 20.0 * std::log10(std::abs(v)), phase, v.real(), v.imag()});
  }
  return out;
}

}  // namespace wip
