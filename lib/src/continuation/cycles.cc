// The periodic orbits born at a Hopf point of the reduced flow, continued in one parameter by
// single shooting (continuation.h, issue 15 item 4a; Kuznetsov, Elements of Applied Bifurcation
// Theory, 3rd ed., section 10.3). The unknowns are z = (alpha0[, A0], T, lambda): the orbit
// through x0 = (alpha0, 0[, A0]) on the section alpha' = 0 (the phase condition), its period and
// the parameter; F(z) = phi_T(x0; lambda) - x0. Its Jacobian is exact: the flow's derivatives
// come from Jets on the templated right-hand side (dynamics.h ReducedRhs), the fundamental matrix
// Phi and the parameter sensitivity S = dphi/dlambda from the variational equations
// Phi' = J Phi, S' = J S + f_lambda integrated with the orbit by the library's one engine
// (integrate/adaptive.h), and dF/dT = f(phi_T(x0)).
#include <algorithm>
#include <cmath>
#include <memory>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "../integrate/adaptive.h"
#include "continuation_internal.h"
#include "wip/error.h"

namespace wip::detail {
namespace {

// The orbit from x0 over one period with its variational data.
struct Orbit {
  bool ok = false;
  Vec end, velocity, sensitivity;  // phi_T(x0), f(phi_T(x0)), S(T)
  Mat monodromy;                   // Phi(T)
  double alpha_lo = 0.0, alpha_hi = 0.0, beta_dot_lo = 0.0, beta_dot_hi = 0.0;
};

// The variational system of the n-dimensional reduced flow (n = 2: PD, 3: PID), with beta'
// (dynamics.h ReducedWheelAcceleration) integrated from 0 for the wheel's amplitude. The state is
// (x, Phi column-major, S, beta').
template <int n>
struct Variational {
  static constexpr int kSize = n + n * n + n + 1;
  using V = std::array<double, kSize>;
  using J = ceres::Jet<double, n + 1>;  // derivatives along x (0..n-1) and lambda (n)

  BasicFlow<J> flow;  // lambda seeded as the Jets' derivative n
  Flow plain;         // the same flow on doubles

  void operator()(const V& y, V& dy, double) const {
    J x[3] = {J(y[0], 0), J(y[1], 1), J(0.0)}, dx[3];
    if constexpr (n == 3) x[2] = J(y[2], 2);
    ReducedRhs(flow, x, dx);
    for (int r = 0; r < n; ++r) {
      dy[r] = dx[r].a;
      for (int c = 0; c < n; ++c) {  // (J Phi)_{rc}
        double sum = 0.0;
        for (int k = 0; k < n; ++k) sum += dx[r].v[k] * y[n + c * n + k];
        dy[n + c * n + r] = sum;
      }
      double sum = dx[r].v[n];  // J S + f_lambda
      for (int k = 0; k < n; ++k) sum += dx[r].v[k] * y[n + n * n + k];
      dy[n + n * n + r] = sum;
    }
    dy[kSize - 1] = ReducedWheelAcceleration(plain, y[0], y[1], n == 3 ? y[2] : 0.0);
  }
};

// z's layout: alpha0 = z[0], A0 = z[1] (PID), T = z[n - 1], lambda = z[n].
template <int n>
std::array<double, 3> SectionPoint(const Vec& z) {
  return {z[0], 0.0, n == 3 ? z[1] : 0.0};
}

template <int n>
Orbit Shoot(const Setting& s, const Vec& z, double rtol) {
  using Sys = Variational<n>;
  using V = typename Sys::V;
  using J = typename Sys::J;
  Orbit o;
  const double period = z[n - 1];
  if (!(period > 0.0) || !z.allFinite()) return o;
  const J zj[2] = {J(0.0), J(z[n], n)};
  const double zd[2] = {0.0, z[n]};
  const Sys sys{FlowAt(s, zj), FlowAt(s, zd)};
  const std::array<double, 3> x0 = SectionPoint<n>(z);
  V y{};
  for (int i = 0; i < n; ++i) {
    y[i] = x0[i];
    y[n + i * n + i] = 1.0;  // Phi(0) = I
  }
  o.alpha_lo = o.alpha_hi = y[0];
  // beta' at every step's end and three points inside it: its range about the steady drift
  // beta'(T) t / T (nonzero on an incline, where the wheel accelerates while the body wobbles).
  std::vector<std::pair<double, double>> wheel = {{0.0, 0.0}};
  // The extremes of alpha (where alpha' = 0) located on the engine's interpolant.
  const auto observe = [&](double t0, const V& a, double t1, const V& b, auto& interpolate) {
    for (const V* v : {&a, &b}) {
      o.alpha_lo = std::min(o.alpha_lo, (*v)[0]);
      o.alpha_hi = std::max(o.alpha_hi, (*v)[0]);
    }
    const double g0 = a[1], g1 = b[1];
    if (g0 * g1 < 0.0) {
      const double t = LocateEvent<V>([](const V& v) { return v[1]; }, t0, t1, g0, g1, interpolate);
      V at;
      interpolate(t, at);
      o.alpha_lo = std::min(o.alpha_lo, at[0]);
      o.alpha_hi = std::max(o.alpha_hi, at[0]);
    }
    for (int k = 1; k <= 3; ++k) {
      const double t = t0 + 0.25 * k * (t1 - t0);
      V at;
      interpolate(t, at);
      wheel.emplace_back(t, at[Sys::kSize - 1]);
    }
    wheel.emplace_back(t1, b[Sys::kSize - 1]);
    return false;
  };
  Rk78<V, Sys> stepper(1e-2 * rtol, rtol);
  StepState st;
  st.dt = period / 64.0;
  st.max_steps = 1'000'000;
  double t = 0.0;
  if (Integrate(stepper, sys, t, y, period, st, observe) != Stop::kEnd) return o;
  V dy;
  sys(y, dy, period);
  o.end.resize(n);
  o.velocity.resize(n);
  o.sensitivity.resize(n);
  o.monodromy.resize(n, n);
  for (int r = 0; r < n; ++r) {
    o.end[r] = y[r];
    o.velocity[r] = dy[r];
    o.sensitivity[r] = y[n + n * n + r];
    for (int c = 0; c < n; ++c) o.monodromy(r, c) = y[n + c * n + r];
  }
  const double drift = y[Sys::kSize - 1] / period;
  o.beta_dot_lo = INFINITY;
  o.beta_dot_hi = -INFINITY;
  for (const auto& [t, w] : wheel) {
    o.beta_dot_lo = std::min(o.beta_dot_lo, w - drift * t);
    o.beta_dot_hi = std::max(o.beta_dot_hi, w - drift * t);
  }
  o.ok = true;
  return o;
}

// The shooting equations with the last orbit kept for the test functions at the same z.
template <int n>
struct ShootingSystem {
  Setting setting;
  double rtol = 1e-11;
  std::shared_ptr<std::pair<Vec, Orbit>> last = std::make_shared<std::pair<Vec, Orbit>>();

  const Orbit& OrbitAt(const Vec& z) const {
    if (last->first.size() != z.size() || last->first != z) *last = {z, Shoot<n>(setting, z, rtol)};
    return last->second;
  }

  CurveSystem Curve() const {
    CurveSystem c;
    c.m = n;
    c.tolerance = 100.0 * rtol;
    c.evaluate = [self = *this](const Vec& z, Vec* f, Mat* j) {
      const Orbit& o = self.OrbitAt(z);
      if (!o.ok) {
        f->setConstant(NAN);
        j->setConstant(NAN);
        return;
      }
      const std::array<double, 3> x0 = SectionPoint<n>(z);
      for (int r = 0; r < n; ++r) (*f)[r] = o.end[r] - x0[r];
      j->col(0) = o.monodromy.col(0);  // d/dalpha0
      (*j)(0, 0) -= 1.0;
      if constexpr (n == 3) {
        j->col(1) = o.monodromy.col(2);  // d/dA0
        (*j)(2, 1) -= 1.0;
      }
      j->col(n - 1) = o.velocity;  // d/dT
      j->col(n) = o.sensitivity;   // d/dlambda
    };
    return c;
  }
};

std::vector<std::complex<double>> SortedByModulus(const Eigen::VectorXcd& values) {
  std::vector<std::complex<double>> out(values.data(), values.data() + values.size());
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return std::abs(a) != std::abs(b) ? std::abs(a) > std::abs(b) : a.imag() > b.imag();
  });
  return out;
}

// Stable: every multiplier but the trivial one (the nearest to +1) inside the unit circle.
bool StableCycle(const std::vector<std::complex<double>>& multipliers) {
  if (multipliers.empty()) return false;
  std::size_t trivial = 0;
  for (std::size_t i = 1; i < multipliers.size(); ++i) {
    if (std::abs(multipliers[i] - 1.0) < std::abs(multipliers[trivial] - 1.0)) trivial = i;
  }
  for (std::size_t i = 0; i < multipliers.size(); ++i) {
    if (i != trivial && !(std::abs(multipliers[i]) < 1.0)) return false;
  }
  return true;
}

template <int n>
ContinuationPoint CyclePoint(const Orbit& o, const Vec& z) {
  ContinuationPoint p;
  p.parameter = z[n];
  p.alpha = z[0];
  p.A = n == 3 ? z[1] : 0.0;
  p.period = z[n - 1];
  p.amplitude = CycleAmplitude{0.5 * (o.alpha_hi - o.alpha_lo),
                               0.5 * (o.beta_dot_hi - o.beta_dot_lo)};
  p.multipliers = SortedByModulus(Eigen::EigenSolver<Mat>(o.monodromy, false).eigenvalues());
  p.stable = StableCycle(p.multipliers);
  return p;
}

// The orbit of amplitude `a` in alpha0 - alpha* near the Hopf point: Newton on F = 0 with
// alpha0 = alpha* + a held, from the linear cycle x* + a Re(e^{i theta} q) / |q_alpha| (theta
// makes its alpha' vanish: q_alpha' = i omega q_alpha), T = 2 pi / omega, lambda = lambda_H.
template <int n>
std::optional<Vec> SmallCycle(const ShootingSystem<n>& shooting, const SpecialPoint& hopf,
                              const HopfNormalForm& nf, double a) {
  const std::complex<double> rotate = std::polar(1.0, -std::arg(nf.q[0]));
  Vec z(n + 1);
  z[0] = hopf.point.alpha + a;
  if constexpr (n == 3) z[1] = hopf.point.A + a * (rotate * nf.q[2]).real() / std::abs(nf.q[0]);
  z[n - 1] = 2.0 * M_PI / nf.omega;
  z[n] = hopf.point.parameter;
  const CurveSystem c = shooting.Curve();
  Vec f(n);
  Mat j(n, n + 1);
  for (int it = 0; it < 40; ++it) {
    c.evaluate(z, &f, &j);
    if (!f.allFinite()) return std::nullopt;
    const Vec dy = j.rightCols(n).fullPivLu().solve(-f);
    if (!dy.allFinite()) return std::nullopt;
    z.tail(n) += dy;
    if (dy.norm() <= 1e-10 * (1.0 + z.norm())) {
      c.evaluate(z, &f, &j);
      if (f.norm() <= c.tolerance * (1.0 + z.norm())) return z;
    }
  }
  return std::nullopt;
}

template <int n>
std::vector<TestFunction> CycleTests(const ShootingSystem<n>& shooting) {
  return {
      // Fold of cycles: dlambda/ds = 0 (a second multiplier passes +1).
      {SpecialKind::kFoldOfCycles, [](const Vec&, const Vec& t) { return t[n]; }},
      // Period doubling: a multiplier passes -1, det(Phi(T) + I) = 0.
      {SpecialKind::kPeriodDoubling,
       [shooting](const Vec& z, const Vec&) {
         const Orbit& o = shooting.OrbitAt(z);
         return o.ok ? (o.monodromy + Mat::Identity(n, n)).determinant() : NAN;
       }},
      // The cycle reaches the fall angle |alpha| = pi/2: the branch ends there.
      {SpecialKind::kEnd,
       [shooting](const Vec& z, const Vec&) {
         const Orbit& o = shooting.OrbitAt(z);
         return o.ok ? M_PI / 2 - std::max(std::fabs(o.alpha_lo), std::fabs(o.alpha_hi)) : NAN;
       }},
  };
}

std::string_view CycleNote(SpecialKind kind, bool fall) {
  switch (kind) {
    case SpecialKind::kFoldOfCycles:
      return "fold of cycles: two cycles meet and vanish (a multiplier +1), the branch turns back";
    case SpecialKind::kPeriodDoubling:
      return "period doubling: a multiplier -1, a cycle of twice the period branches off";
    case SpecialKind::kEnd:
      return fall ? "the cycle reaches the fall angle |alpha| = pi/2: the robot falls"
                  : "the branch left the range";
    default:
      return "";
  }
}

template <int n>
Branch TraceCycles(const Setting& s, const ContinuationOptions& o, const SpecialPoint& hopf) {
  const ShootingSystem<n> shooting{s, o.rtol};
  const double zh[2] = {n == 3 ? hopf.point.A : hopf.point.alpha, hopf.point.parameter};
  const std::array<double, 3> xh = StateAt(s, zh);
  const HopfNormalForm nf = HopfNormalFormOf(FlowAt(s, zh), xh, n);
  std::optional<Vec> z0;
  for (double a = 1e-2; !z0 && a > 1e-4; a *= 0.5) z0 = SmallCycle<n>(shooting, hopf, nf, a);
  if (!z0) {
    throw invalid_argument("start", fmt::format("no cycle found near the Hopf point at {} = {:.12g}"
                                                " (shooting did not converge): allowed a Hopf "
                                                "point with l1 != 0", ToString(o.parameter),
                                                hopf.point.parameter));
  }
  TraceOptions box;
  box.max_step = o.max_step;
  box.initial_step = std::min(1e-3, o.max_step);
  box.min_step = o.min_step;
  box.max_points = o.max_points;
  box.lo = Vec::Constant(n + 1, -M_PI / 2);
  box.hi = Vec::Constant(n + 1, M_PI / 2);
  if constexpr (n == 3) {
    box.lo[1] = -1e6;
    box.hi[1] = 1e6;
  }
  box.lo[n - 1] = 0.0;
  box.hi[n - 1] = 1e3 * (*z0)[n - 1];  // a period 1000 times the Hopf period: near a homoclinic
  box.lo[n] = std::min(o.from, o.to);
  box.hi[n] = std::max(o.from, o.to);
  Vec orient = Vec::Zero(n + 1);
  orient[0] = 1.0;  // away from the Hopf point: the amplitude grows
  const Trace trace = TraceCurve(shooting.Curve(), *z0, orient, CycleTests(shooting), box);

  Branch b;
  b.curve = CurveKind::kCycles;
  b.parameter = o.parameter;
  b.pid = s.pid;
  b.message = trace.message;
  // The branch's origin: the Hopf point, a cycle of amplitude 0 with period 2 pi / omega.
  ContinuationPoint origin = hopf.point;
  origin.period = 2.0 * M_PI / nf.omega;
  origin.amplitude = CycleAmplitude{0.0, 0.0};
  for (const auto& e : hopf.point.eigenvalues) origin.multipliers.push_back(std::exp(e * *origin.period));
  origin.multipliers = SortedByModulus(Eigen::Map<const Eigen::VectorXcd>(
      origin.multipliers.data(), static_cast<Eigen::Index>(origin.multipliers.size())));
  // Amplitude 0: the multipliers e^{+-i omega T} are both 1, so the first Lyapunov coefficient
  // decides, as for the small cycles beside it (supercritical: stable).
  origin.stable = hopf.lyapunov_coefficient && *hopf.lyapunov_coefficient < 0.0;
  origin.special = SpecialKind::kHopf;
  b.points.push_back(origin);
  SpecialPoint born = hopf;
  born.point = origin;
  b.special_points.push_back(born);
  for (const CurveSample& c : trace.samples) {
    const Orbit& orbit = shooting.OrbitAt(c.z);
    if (!orbit.ok) continue;
    ContinuationPoint p = CyclePoint<n>(orbit, c.z);
    p.special = c.special;
    b.points.push_back(p);
    if (!c.special) continue;
    // The fall test's kEnd lies inside the box; the box's own lies on its face.
    const bool fall = c.special == SpecialKind::kEnd && c.tests.size() == 3 &&
                      std::fabs(c.tests[2]) < 1e-6;
    SpecialPoint sp;
    sp.kind = *c.special;
    sp.point = p;
    sp.note = CycleNote(sp.kind, fall);
    b.special_points.push_back(sp);
    if (fall) {
      b.message = "the cycle reached the fall angle";
      break;
    }
  }
  return b;
}

}  // namespace

Branch CycleBranch(const Model& model, const Gains& gains, const ContinuationOptions& o) {
  const Setting s = SettingOf(model, gains, o.parameter, std::nullopt);
  const Branch equilibria = EquilibriumBranch(s, o);
  const SpecialPoint& hopf = RequireSpecialPoint(equilibria, SpecialKind::kHopf, o);
  return s.dim() == 3 ? TraceCycles<3>(s, o, hopf) : TraceCycles<2>(s, o, hopf);
}

}  // namespace wip::detail
