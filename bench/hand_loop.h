// The yardstick: a minimal hand-written Dormand-Prince 5(4) loop for the paper preset's full 2-DOF
// equations on flat ground, with Odeint's error norm and step-size rule, so that the library's
// adaptive trajectory is measured against the least a careful programmer would write.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

namespace wip::bench {

template <int N>
struct HandLoopResult {
  std::array<double, N> y;
  long steps = 0;
  long evaluations = 0;
};

// alpha, alpha', beta, beta', A on flat ground; c_a = 2 rho / zeta, c_b = 2 / rho (paper preset).
inline void HandRhs(double zeta, double rho, double k1, double k2, const double* y, double* f) {
  const double s = std::sin(y[0]), c = std::cos(y[0]);
  const double h = k1 * y[0] + k2 * y[1];
  const double r1 = s - 2.0 * rho / zeta * h;
  const double r2 = zeta * s * y[1] * y[1] + 2.0 / rho * h;
  const double a = 2.0 + zeta * s * s;
  f[0] = y[1];
  f[1] = ((zeta + 2.0) * r1 - c * r2) / a;
  f[2] = y[3];
  f[3] = (r2 - zeta * c * r1) / (rho * a);
  f[4] = y[0];
}

// Reduced flat-ground PD equation (alpha, alpha') of the paper preset, for the basin workload.
inline void HandReducedRhs(double zeta, double rho, double k1, double k2, const double* y,
                           double* f) {
  const double s = std::sin(y[0]), c = std::cos(y[0]);
  const double h = k1 * y[0] + k2 * y[1];
  const double fa = c / rho + rho * (1.0 + 2.0 / zeta);
  f[0] = y[1];
  f[1] = ((zeta + 2.0) * s - zeta * y[1] * y[1] * s * c - 2.0 * fa * h) / (2.0 + zeta * s * s);
}

struct NeverStop {
  template <typename Y>
  bool operator()(const Y&) const { return false; }
};

// Returns when t_end is reached or stop(y) holds at an accepted step end.
template <int N, typename Rhs, typename Stop = NeverStop>
HandLoopResult<N> HandDopri5(Rhs rhs, std::array<double, N> y, double t_end, double rtol,
                          double atol, double dt = 1e-3, Stop stop = Stop()) {
  constexpr double c2 = 1. / 5, c3 = 3. / 10, c4 = 4. / 5, c5 = 8. / 9;
  constexpr double a21 = 1. / 5, a31 = 3. / 40, a32 = 9. / 40, a41 = 44. / 45, a42 = -56. / 15,
                   a43 = 32. / 9, a51 = 19372. / 6561, a52 = -25360. / 2187,
                   a53 = 64448. / 6561, a54 = -212. / 729, a61 = 9017. / 3168,
                   a62 = -355. / 33, a63 = 46732. / 5247, a64 = 49. / 176,
                   a65 = -5103. / 18656, b1 = 35. / 384, b3 = 500. / 1113, b4 = 125. / 192,
                   b5 = -2187. / 6784, b6 = 11. / 84;
  constexpr double e1 = 35. / 384 - 5179. / 57600, e3 = 500. / 1113 - 7571. / 16695,
                   e4 = 125. / 192 - 393. / 640, e5 = -2187. / 6784 + 92097. / 339200,
                   e6 = 11. / 84 - 187. / 2100, e7 = -1. / 40;
  (void)c2, (void)c3, (void)c4, (void)c5;
  HandLoopResult<N> r;
  std::array<double, N> k1, k2, k3, k4, k5, k6, k7, tmp, ynew;
  rhs(y.data(), k1.data());
  ++r.evaluations;
  double t = 0.0;
  while (t < t_end) {
    const double h = std::min(dt, t_end - t);
    for (int i = 0; i < N; ++i) tmp[i] = y[i] + h * a21 * k1[i];
    rhs(tmp.data(), k2.data());
    for (int i = 0; i < N; ++i) tmp[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
    rhs(tmp.data(), k3.data());
    for (int i = 0; i < N; ++i) tmp[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
    rhs(tmp.data(), k4.data());
    for (int i = 0; i < N; ++i)
      tmp[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
    rhs(tmp.data(), k5.data());
    for (int i = 0; i < N; ++i)
      tmp[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
    rhs(tmp.data(), k6.data());
    for (int i = 0; i < N; ++i)
      ynew[i] = y[i] + h * (b1 * k1[i] + b3 * k3[i] + b4 * k4[i] + b5 * k5[i] + b6 * k6[i]);
    rhs(ynew.data(), k7.data());
    r.evaluations += 6;
    double err = 0.0;
    for (int i = 0; i < N; ++i) {
      const double e = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] +
                            e7 * k7[i]);
      err = std::max(err, std::fabs(e) / (atol + rtol * (std::fabs(y[i]) + h * std::fabs(k1[i]))));
    }
    if (err > 1.0) {
      dt = h * std::max(0.9 * std::pow(err, -1.0 / 3.0), 0.2);
      continue;
    }
    t += h;
    y = ynew;
    k1 = k7;
    ++r.steps;
    if (err < 0.5) {
      err = std::max(std::pow(5.0, -5.0), err);
      dt = h * 0.9 * std::pow(err, -1.0 / 5.0);
    } else {
      dt = h;
    }
    if (stop(y)) break;
  }
  r.y = y;
  return r;
}

}  // namespace wip::bench
