// Private to lib/src/digital's margins (open_loop.cc, loop_margins.cc): real polynomials, lowest
// degree first, and their values on the loop's axis, s = i omega or z = e^{i theta}, as real
// polynomials in one variable x: x = omega^2 (continuous) or x = cos theta (digital).
#pragma once

#include <complex>
#include <vector>

namespace wip::detail {

using Poly = std::vector<double>;  // lowest degree first

inline Poly Mul(const Poly& a, const Poly& b) {
  Poly c(a.size() + b.size() - 1, 0.0);
  for (size_t i = 0; i < a.size(); ++i) {
    for (size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  }
  return c;
}
inline Poly Add(Poly a, const Poly& b, double w = 1.0) {
  if (a.size() < b.size()) a.resize(b.size(), 0.0);
  for (size_t i = 0; i < b.size(); ++i) a[i] += w * b[i];
  return a;
}
inline Poly Scaled(Poly a, double w) {
  for (double& x : a) x *= w;
  return a;
}
inline Poly Trimmed(Poly a) {
  while (a.size() > 1 && a.back() == 0.0) a.pop_back();
  return a;
}
inline Poly Derivative(const Poly& a) {
  Poly d(a.size() > 1 ? a.size() - 1 : 1, 0.0);
  for (size_t i = 1; i < a.size(); ++i) d[i - 1] = static_cast<double>(i) * a[i];
  return d;
}
inline Poly Reversed(const Poly& a) { return Poly(a.rbegin(), a.rend()); }  // <-> highest first
template <class X>
X Horner(const Poly& a, X x) {
  X v = 0.0;
  for (size_t i = a.size(); i-- > 0;) v = v * x + a[i];
  return v;
}

// The axis variable: Re(a conj b) = ReConj(a, b)(x) and Im(a conj b) = w(x) ImConj(a, b)(x) on
// the axis, with w = omega (continuous) or sin theta (digital), a polynomial in x.
Poly ReConj(const Poly& a, const Poly& b, bool digital);
Poly ImConj(const Poly& a, const Poly& b, bool digital);

}  // namespace wip::detail
