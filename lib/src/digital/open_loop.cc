// The loop broken at the torque (margins.h): the plant's and the law's transfer functions, the
// continuous L(s) = -C(s) P(s), the sampled L(z) from the one-period matrices, their values and
// slopes on the axis, and the axis polynomials in x = omega^2 or x = cos theta.
#include <cmath>
#include <limits>

#include "digital/digital_internal.h"
#include "digital/polynomial_internal.h"
#include "wip/margins.h"

namespace wip {
namespace detail {
namespace {

// Re a(i w) = R(x), Im a(i w) = w I(x), x = w^2 (i^j = sign or sign i).
void SplitImaginary(const Poly& a, Poly* re, Poly* im) {
  *re = {0.0};
  *im = {0.0};
  for (size_t j = 0; j < a.size(); ++j) {
    const double sign = (j / 2) % 2 == 0 ? 1.0 : -1.0;
    Poly& part = j % 2 == 0 ? *re : *im;
    if (part.size() <= j / 2) part.resize(j / 2 + 1, 0.0);
    part[j / 2] += sign * a[j];
  }
}

// r_m = sum_{j - k = m} a_j b_k, m from -(|b| - 1) to |a| - 1: a conj b = sum r_m e^{i m theta}.
std::vector<double> Correlation(const Poly& a, const Poly& b, int* offset) {
  *offset = static_cast<int>(b.size()) - 1;
  std::vector<double> r(a.size() + b.size() - 1, 0.0);
  for (size_t j = 0; j < a.size(); ++j) {
    for (size_t k = 0; k < b.size(); ++k) r[j + *offset - k] += a[j] * b[k];
  }
  return r;
}
// sum_m c_m T_m(x) (the first kind) or sum_{m >= 1} c_m U_{m-1}(x) (the second kind), by the
// recurrence K_{j+1} = 2 x K_j - K_{j-1} from T_0 = U_0 = 1, T_1 = x, U_1 = 2 x.
Poly FromChebyshev(const std::vector<double>& c, bool second_kind) {
  std::vector<Poly> k = {{1.0}, second_kind ? Poly{0.0, 2.0} : Poly{0.0, 1.0}};
  while (k.size() < c.size()) {
    k.push_back(Add(Mul(Poly{0.0, 2.0}, k.back()), k[k.size() - 2], -1.0));
  }
  Poly out = {0.0};
  for (size_t m = second_kind ? 1 : 0; m < c.size(); ++m) {
    out = Add(out, k[second_kind ? m - 1 : m], c[m]);
  }
  return out;
}

}  // namespace

Poly ReConj(const Poly& a, const Poly& b, bool digital) {
  if (!digital) {  // Ar Br + x Ai Bi
    Poly ar, ai, br, bi;
    SplitImaginary(a, &ar, &ai);
    SplitImaginary(b, &br, &bi);
    return Trimmed(Add(Mul(ar, br), Mul(Poly{0.0, 1.0}, Mul(ai, bi))));
  }
  int o = 0;
  const std::vector<double> r = Correlation(a, b, &o);
  const int top = std::max<int>(o, static_cast<int>(r.size()) - 1 - o);
  std::vector<double> c(top + 1, 0.0);  // r_0 + sum_{m > 0} (r_m + r_{-m}) cos(m theta)
  for (int i = 0; i < static_cast<int>(r.size()); ++i) c[std::abs(i - o)] += r[i];
  return Trimmed(FromChebyshev(c, false));
}

Poly ImConj(const Poly& a, const Poly& b, bool digital) {
  if (!digital) {  // Ai Br - Ar Bi
    Poly ar, ai, br, bi;
    SplitImaginary(a, &ar, &ai);
    SplitImaginary(b, &br, &bi);
    return Trimmed(Add(Mul(ai, br), Mul(ar, bi), -1.0));
  }
  int o = 0;
  const std::vector<double> r = Correlation(a, b, &o);
  const int top = std::max<int>(o, static_cast<int>(r.size()) - 1 - o);
  std::vector<double> c(top + 1, 0.0);  // sum_{m > 0} (r_m - r_{-m}) sin(m theta)
  for (int i = 0; i < static_cast<int>(r.size()); ++i) {
    const int m = i - o;
    if (m != 0) c[std::abs(m)] += m > 0 ? r[i] : -r[i];
  }
  return Trimmed(FromChebyshev(c, true));
}

}  // namespace detail

using detail::Add;
using detail::Mul;
using detail::Poly;
using detail::Reversed;
using detail::Scaled;

namespace {

struct Rational {
  Poly num, den;  // lowest first
};
Rational Plus(const Rational& a, const Rational& b) {
  return {Add(Mul(a.num, b.den), Mul(b.num, a.den)), Mul(a.den, b.den)};
}

// sum_k c_k ((z - 1) / T)^k: a polynomial in w = (z - 1) / T as one in z (lowest first).
Poly InZ(const Poly& c, double T) {
  Poly out = {0.0}, power = {1.0};
  for (double ck : c) {
    out = Add(out, power, ck);
    power = Mul(power, Poly{-1.0 / T, 1.0 / T});
  }
  return out;
}

// The sampled loop, built in the delta variable w = (z - 1) / T (z = 1 + T w; Phi = I + T Rate with
// Rate without cancellation), so that L keeps its digits near z = 1 at a short period:
// L = -(C_alpha G_alpha + C_d G_d), G = adj(z I - Phi) (Gamma_late z + Gamma_early) / (det(z I -
// Phi) z^{m+1}), the law's C_alpha = k1 + k3 T / (z - 1) [+ the difference k2 F (z - 1) / (T z)]
// and C_d = k2 F (gyro), F = T z / ((TF + T) z - TF) or 1. In w: z I - Phi = T (w I - Rate),
// z - 1 = T w, (TF + T) z - TF = T (1 + (TF + T) w). Without a fractional delay (Gamma_early = 0)
// the factor z of Gamma_late z cancels one of z^{m+1}.
OpenLoop DigitalLoopOf(const LinearPlant& plant, const Gains& g, const DigitalController& d) {
  const detail::SampledPlant sp = detail::SamplePlant(plant, d);
  const double T = d.sample_period, tf = d.derivative_filter;
  const auto& r = sp.rate;
  const Poly one_plus_tw = {1.0, T};  // z
  const Poly det = Scaled(Poly{r[0][0] * r[1][1] - r[0][1] * r[1][0], -(r[0][0] + r[1][1]), 1.0},
                          T * T);
  const bool fractional = sp.early[0] != 0.0 || sp.early[1] != 0.0;
  const Poly g1 = fractional ? Add(Scaled(one_plus_tw, sp.late[0]), Poly{sp.early[0]})
                             : Poly{sp.late[0]};
  const Poly g2 = fractional ? Add(Scaled(one_plus_tw, sp.late[1]), Poly{sp.early[1]})
                             : Poly{sp.late[1]};
  const Poly n_alpha = Add(Mul(Poly{-T * r[1][1], T}, g1), g2, T * r[0][1]);
  const Poly n_rate = Add(Mul(Poly{-T * r[0][0], T}, g2), g1, T * r[1][0]);
  Poly shift = {1.0};  // z^{m+1}, or z^m
  for (int i = 0; i < sp.m + (fractional ? 1 : 0); ++i) shift = Mul(shift, one_plus_tw);

  const bool derivative = g.k2 != 0.0, filter = derivative && tf > 0.0;
  const bool difference = derivative && d.derivative == DerivativeSource::kDifference;
  const Poly filter_den = {1.0, filter ? tf + T : T};  // 1 + (TF + T) w, or z = 1 + T w
  Rational c_alpha{{g.k1}, {1.0}};
  if (difference) c_alpha = Plus(c_alpha, Rational{{0.0, g.k2}, filter_den});  // k2 w / (...)
  const Poly c_alpha_den_reduced = c_alpha.den;  // before the integral's k3 / w
  if (g.k3 != 0.0) c_alpha = Plus(c_alpha, Rational{{g.k3}, {0.0, 1.0}});
  const Rational c_rate = !derivative || difference ? Rational{{0.0}, {1.0}}
                          : filter ? Rational{Scaled(one_plus_tw, g.k2), filter_den}
                                   : Rational{{g.k2}, {1.0}};
  OpenLoop out;
  out.digital = true;
  out.sample_period = T;
  const Poly num = Scaled(Add(Mul(Mul(c_alpha.num, c_rate.den), n_alpha),
                              Mul(Mul(c_rate.num, c_alpha.den), n_rate)), -1.0);
  const Poly plant_den = Mul(det, shift);
  const Poly den = Mul(Mul(c_alpha.den, c_rate.den), plant_den);
  out.boundary_order = g.k3 != 0.0 ? 1 : 0;  // den = w den_reduced: Plus multiplied by w exactly
  out.L_v = {Reversed(detail::Trimmed(num)), Reversed(den)};
  out.den_reduced = Reversed(Mul(Mul(c_alpha_den_reduced, c_rate.den), plant_den));
  out.L = {Reversed(detail::Trimmed(InZ(num, T))), Reversed(InZ(den, T))};
  return out;
}

OpenLoop ContinuousLoopOf(const LinearPlant& plant, const Gains& g, const DigitalController& d) {
  const TransferFunction P = PlantTransfer(plant), C = ControllerTransfer(g, d);
  OpenLoop out;
  const Poly num = Scaled(Mul(Reversed(P.num), Reversed(C.num)), -1.0);
  Poly den = Mul(Reversed(P.den), Reversed(C.den));
  out.L = {Reversed(detail::Trimmed(num)), Reversed(den)};
  out.L_v = out.L;
  while (den.size() > 1 && den.front() == 0.0) {  // the poles at s = 0
    den.erase(den.begin());
    ++out.boundary_order;
  }
  out.den_reduced = Reversed(den);
  return out;
}

}  // namespace

TransferFunction PlantTransfer(const LinearPlant& plant) {
  return {{plant.b}, {1.0, -plant.a22, -plant.a21}};
}

TransferFunction ControllerTransfer(const Gains& g, const DigitalController& d) {
  const double tf = g.k2 != 0.0 ? d.derivative_filter : 0.0;
  const Poly filter = tf > 0.0 ? Poly{1.0, tf} : Poly{1.0};  // TF s + 1
  Rational c{{g.k1}, {1.0}};
  if (g.k2 != 0.0) c = Plus(c, Rational{{0.0, g.k2}, filter});
  if (g.k3 != 0.0) c = Plus(c, Rational{{g.k3}, {0.0, 1.0}});
  return {Reversed(detail::Trimmed(c.num)), Reversed(c.den)};
}

OpenLoop BreakLoop(const LinearPlant& plant, const Gains& gains, const DigitalController& digital) {
  digital.ValidateWith(gains);
  return digital.continuous() ? ContinuousLoopOf(plant, gains, digital)
                              : DigitalLoopOf(plant, gains, digital);
}

std::complex<double> OpenLoop::Variable(double omega) const {
  if (!digital) return {0.0, omega};
  const double theta = omega * sample_period, h = std::sin(0.5 * theta);
  return std::complex<double>(-2.0 * h * h, std::sin(theta)) / sample_period;  // (e^{i theta} - 1) / T
}

std::complex<double> OpenLoop::At(double omega) const {
  const std::complex<double> v = Variable(omega);
  return detail::Horner(Reversed(L_v.num), v) / detail::Horner(Reversed(L_v.den), v);
}

std::complex<double> OpenLoop::Slope(double omega) const {
  const std::complex<double> v = Variable(omega);
  const Poly n = Reversed(L_v.num), dd = Reversed(L_v.den);
  const std::complex<double> nv = detail::Horner(n, v), dv = detail::Horner(dd, v);
  const std::complex<double> dl =
      (detail::Horner(detail::Derivative(n), v) * dv - nv * detail::Horner(detail::Derivative(dd), v)) /
      (dv * dv);
  const std::complex<double> i(0.0, 1.0);  // dv / d omega: i, or i e^{i omega T}
  return dl * (digital ? i * std::polar(1.0, omega * sample_period) : i);
}

double OpenLoop::NyquistFrequency() const {
  return digital ? M_PI / sample_period : std::numeric_limits<double>::infinity();
}

}  // namespace wip
