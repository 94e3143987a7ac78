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

// The common factor z^k (s^k) of num and den, removed: exact zeros, from a Gamma_early = 0.
void RemoveCommonZeros(Poly* num, Poly* den, Poly* reduced) {
  while (num->size() > 1 && den->size() > 1 && reduced->size() > 1 && num->front() == 0.0 &&
         den->front() == 0.0 && reduced->front() == 0.0) {
    num->erase(num->begin());
    den->erase(den->begin());
    reduced->erase(reduced->begin());
  }
}

// The sampled loop: L(z) = -(C_alpha(z) G_alpha(z) + C_d(z) G_d(z)), G = adj(z I - Phi) (Gamma_late z
// + Gamma_early) / (det(z I - Phi) z^{m+1}), the law's C_alpha = k1 + k3 T / (z - 1) [+ the
// difference k2 F (z - 1) / (T z)] and C_d = k2 F (gyro), F = T z / ((TF + T) z - TF) or 1.
OpenLoop DigitalLoopOf(const LinearPlant& plant, const Gains& g, const DigitalController& d) {
  const detail::SampledPlant sp = detail::SamplePlant(plant, d);
  const double T = d.sample_period, tf = d.derivative_filter;
  const auto& p = sp.phi;
  const Poly det = {p[0][0] * p[1][1] - p[0][1] * p[1][0], -(p[0][0] + p[1][1]), 1.0};
  const Poly g1 = {sp.early[0], sp.late[0]}, g2 = {sp.early[1], sp.late[1]};
  const Poly n_alpha = Add(Mul(Poly{-p[1][1], 1.0}, g1), g2, p[0][1]);
  const Poly n_rate = Add(Mul(Poly{-p[0][0], 1.0}, g2), g1, p[1][0]);
  Poly shift(sp.m + 2, 0.0);  // z^{m+1}
  shift.back() = 1.0;

  const bool derivative = g.k2 != 0.0, filter = derivative && tf > 0.0;
  const bool difference = derivative && d.derivative == DerivativeSource::kDifference;
  const Poly filter_den = filter ? Poly{-tf, tf + T} : Poly{1.0};
  const Poly filter_num = filter ? Poly{0.0, T} : Poly{1.0};  // F = filter_num / filter_den
  Rational c_alpha{{g.k1}, {1.0}};
  if (difference) {  // k2 F (z - 1) / (T z): with the filter, k2 (z - 1) / filter_den
    const Rational term = filter ? Rational{Scaled(Poly{-1.0, 1.0}, g.k2), filter_den}
                                 : Rational{Scaled(Poly{-1.0, 1.0}, g.k2 / T), Poly{0.0, 1.0}};
    c_alpha = Plus(c_alpha, term);
  }
  const Poly c_alpha_den_reduced = c_alpha.den;  // before the integral's 1 / (z - 1)
  if (g.k3 != 0.0) c_alpha = Plus(c_alpha, Rational{{g.k3 * T}, {-1.0, 1.0}});
  const Rational c_rate = derivative && !difference
                              ? Rational{Scaled(filter_num, g.k2), filter_den}
                              : Rational{{0.0}, {1.0}};
  OpenLoop out;
  out.digital = true;
  out.sample_period = T;
  Poly num = Scaled(Add(Mul(Mul(c_alpha.num, c_rate.den), n_alpha),
                        Mul(Mul(c_rate.num, c_alpha.den), n_rate)), -1.0);
  const Poly plant_den = Mul(det, shift);
  Poly den = Mul(Mul(c_alpha.den, c_rate.den), plant_den);
  // den = (z - 1) reduced under PID: Plus multiplies c_alpha's denominator by z - 1 exactly.
  Poly reduced = Mul(Mul(c_alpha_den_reduced, c_rate.den), plant_den);
  out.boundary_order = g.k3 != 0.0 ? 1 : 0;
  RemoveCommonZeros(&num, &den, &reduced);
  out.L = {Reversed(detail::Trimmed(num)), Reversed(den)};
  out.den_reduced = Reversed(reduced);
  return out;
}

OpenLoop ContinuousLoopOf(const LinearPlant& plant, const Gains& g, const DigitalController& d) {
  const TransferFunction P = PlantTransfer(plant), C = ControllerTransfer(g, d);
  OpenLoop out;
  const Poly num = Scaled(Mul(Reversed(P.num), Reversed(C.num)), -1.0);
  Poly den = Mul(Reversed(P.den), Reversed(C.den));
  out.L = {Reversed(detail::Trimmed(num)), Reversed(den)};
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

namespace {
std::complex<double> Point(const OpenLoop& l, double omega) {
  return l.digital ? std::polar(1.0, omega * l.sample_period) : std::complex<double>(0.0, omega);
}
}  // namespace

std::complex<double> OpenLoop::At(double omega) const {
  const std::complex<double> s = Point(*this, omega);
  return detail::Horner(Reversed(L.num), s) / detail::Horner(Reversed(L.den), s);
}

std::complex<double> OpenLoop::Slope(double omega) const {
  const std::complex<double> s = Point(*this, omega);
  const Poly n = Reversed(L.num), dd = Reversed(L.den);
  const std::complex<double> nv = detail::Horner(n, s), dv = detail::Horner(dd, s);
  const std::complex<double> dl =
      (detail::Horner(detail::Derivative(n), s) * dv - nv * detail::Horner(detail::Derivative(dd), s)) /
      (dv * dv);
  const std::complex<double> ds = digital ? std::complex<double>(0.0, sample_period) * s
                                          : std::complex<double>(0.0, 1.0);
  return dl * ds;
}

double OpenLoop::NyquistFrequency() const {
  return digital ? M_PI / sample_period : std::numeric_limits<double>::infinity();
}

}  // namespace wip
