// Private to lib/src/continuation/: the continued equations on any scalar, the pseudo-arclength
// engine and the Hopf normal form.
#pragma once

#include <array>
#include <cmath>
#include <complex>
#include <functional>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>
#include <ceres/jet.h>

#include "wip/continuation.h"
#include "wip/dynamics.h"

namespace wip::detail {

inline constexpr int kParameterCount = static_cast<int>(std::size(kParameterNames));
using ParameterValues = std::array<double, kParameterCount>;  // indexed by Parameter

// A continuation's fixed data: the preset, every parameter's value, the free ones, PD or PID.
// The unknowns are z = (u, lambda1[, lambda2]): u = alpha (PD) or A (PID).
struct Setting {
  Preset preset = Preset::kPaper;
  ParameterValues base{};
  Parameter p1 = Parameter::kK1;
  std::optional<Parameter> p2;
  bool pid = false;
  int dim() const { return pid ? 3 : 2; }        // of the flow
  int unknowns() const { return p2 ? 3 : 2; }    // of z
};
Setting SettingOf(const Model& model, const Gains& gains, Parameter p1,
                  std::optional<Parameter> p2);

// The flow of the preset at z (dynamics.h FlowOf), the free parameters carried as T.
template <typename T>
BasicFlow<T> FlowAt(const Setting& s, const T* z) {
  std::array<T, kParameterCount> v;
  for (int i = 0; i < kParameterCount; ++i) v[i] = T(s.base[i]);
  v[static_cast<int>(s.p1)] = z[1];
  if (s.p2) v[static_cast<int>(*s.p2)] = z[2];
  const auto at = [&](Parameter p) { return v[static_cast<int>(p)]; };
  return FlowOf<T>(s.preset, at(Parameter::kZeta), at(Parameter::kRho), at(Parameter::kEps),
                   at(Parameter::kH0), at(Parameter::kK1), at(Parameter::kK2), at(Parameter::kK3));
}

// The equilibrium (alpha, alpha', A) that z names: (u, 0, 0) for PD, (0, 0, u) for PID.
template <typename T>
std::array<T, 3> StateAt(const Setting& s, const T* z) {
  if (s.pid) return {T(0.0), T(0.0), z[0]};
  return {z[0], T(0.0), T(0.0)};
}

// The equilibrium condition (ERRATA.md 2.4): PD G(alpha) = N - 2 f (h0 + k1 alpha) = 0;
// PID G(0) with h0 + k3 A, i.e. N(0) - 2 f(0) (h0 + k3 A) = 0. Returned as G, G_u, G_uu in u.
template <typename T>
SecondOrder<T> EquilibriumTaylor(const Setting& s, const T* z) {
  using std::cos;
  BasicFlow<T> flow = FlowAt(s, z);
  if (!s.pid) return StationaryTaylor(flow, z[0]);
  // h0 + k3 A with A = u + t: G(0) is linear in t.
  const SecondOrder<T> h = SecondOrder<T>(flow.h0) + flow.k3 * SecondOrder<T>::Variable(z[0]);
  const T co = cos(flow.sigma * flow.eps);
  const SecondOrder<T> n(GravityTerm(flow, T(0.0), co));
  return n - 2.0 * SecondOrder<T>(TorqueWeight(flow, co)) * h;
}

// The Jacobian of the reduced flow (dynamics.h ReducedRhs) at state x, each entry on T: column c
// is the derivative along e_c, by SecondOrder numbers over T.
template <typename T>
Eigen::Matrix<T, 3, 3> FlowJacobian(const BasicFlow<T>& flow, const std::array<T, 3>& x) {
  Eigen::Matrix<T, 3, 3> j;
  for (int c = 0; c < 3; ++c) {
    SecondOrder<T> y[3], dy[3];
    for (int i = 0; i < 3; ++i) y[i] = SecondOrder<T>(x[i], T(i == c ? 1.0 : 0.0), T(0.0));
    ReducedRhs(flow, y, dy);
    for (int r = 0; r < 3; ++r) j(r, c) = dy[r].first;
  }
  return j;
}

// The coefficients of the characteristic polynomial lambda^n + a_{n-1} lambda^{n-1} + ... + a0
// of the flow's n x n Jacobian (n = 2: PD, 3: PID), and its Hopf test (Hurwitz determinant):
// n = 2: H = -a1 (the trace), omega^2 = a0 (the determinant); n = 3: H = a2 a1 - a0, omega^2 = a1.
// A pair +-i omega exists where H = 0 and omega^2 > 0; where H = 0 and omega^2 < 0 the pair is
// real, +-lambda (a neutral saddle, not a Hopf point).
template <typename T>
struct HopfTest {
  T h, omega_squared, trace, det;
};
template <typename T>
HopfTest<T> HopfTestOf(const Eigen::Matrix<T, 3, 3>& j, int n) {
  if (n == 2) {
    const T tr = j(0, 0) + j(1, 1), det = j(0, 0) * j(1, 1) - j(0, 1) * j(1, 0);
    return {tr, det, tr, det};
  }
  const T tr = j(0, 0) + j(1, 1) + j(2, 2);
  const T m2 = (j(0, 0) * j(1, 1) - j(0, 1) * j(1, 0)) + (j(0, 0) * j(2, 2) - j(0, 2) * j(2, 0)) +
               (j(1, 1) * j(2, 2) - j(1, 2) * j(2, 1));
  const T det = j.determinant();
  const T a2 = -tr, a1 = m2, a0 = -det;
  return {a2 * a1 - a0, a1, tr, det};
}

// The Hopf test at z on T.
template <typename T>
HopfTest<T> HopfTestAt(const Setting& s, const T* z) {
  return HopfTestOf(FlowJacobian(FlowAt(s, z), StateAt(s, z)), s.dim());
}

// ---- the pseudo-arclength engine (engine.cc) -----------------------------------------------

using Vec = Eigen::VectorXd;
using Mat = Eigen::MatrixXd;

// F: R^{m+1} -> R^m with its exact Jacobian.
struct CurveSystem {
  int m = 1;
  std::function<void(const Vec& z, Vec* f, Mat* jacobian)> evaluate;
  // The corrector's residual bound |F| <= tolerance (1 + |z|): exact equations reach 1e-12; a
  // shooting residual only the integration's accuracy.
  double tolerance = 1e-12;
};

// The unit tangent: the kernel of the Jacobian, oriented along `orient` (solves [J; orient^T] t =
// [0; 1]); empty where that system is singular.
std::optional<Vec> Tangent(const CurveSystem& system, const Vec& z, const Vec& orient);

// Newton's method on F(z) = 0, t . (z - base) = sigma from base + sigma t (the corrector).
struct Corrected {
  Vec z;
  int iterations = 0;
};
std::optional<Corrected> Correct(const CurveSystem& system, const Vec& base, const Vec& t,
                                 double sigma);

// A test function along the curve (zero at a special point) and what a zero of it is.
struct TestFunction {
  SpecialKind kind;
  std::function<double(const Vec& z, const Vec& t)> value;
};

struct CurveSample {
  Vec z, t;
  std::vector<double> tests;
  std::optional<SpecialKind> special;
};

struct TraceOptions {
  double initial_step = 1e-3, max_step = 0.02, min_step = 1e-9;
  int max_points = 20000;
  // The box of the curve: z[i] in [lo[i], hi[i]]; leaving it ends the curve with an end point.
  Vec lo, hi;
  bool stop_when_closed = false;  // two-parameter curves may close on themselves
};

struct Trace {
  std::vector<CurveSample> samples;  // from the start, special points and the end inserted
  std::string message;
};

// Follows the curve from z0 (on it) along the tangent oriented by `orient`, detecting the zeros of
// the tests and locating each (TOMS 748 on the arclength, the corrector at every evaluation).
Trace TraceCurve(const CurveSystem& system, const Vec& z0, const Vec& orient,
                 const std::vector<TestFunction>& tests, const TraceOptions& options);

// ---- the branches (continuation.cc, cycles.cc, stick_slip.cc) -----------------------------

// The equilibrium branch in s.p1 from the equilibrium nearest o.alpha at o.from (continuation.cc).
Branch EquilibriumBranch(const Setting& s, const ContinuationOptions& o);
// The first special point of `wanted` on `branch`; throws invalid_argument("start") naming the
// range (and `at`, the fixed parameter's value) where there is none.
const SpecialPoint& RequireSpecialPoint(const Branch& branch, SpecialKind wanted,
                                        const ContinuationOptions& o, std::string_view at = {});

// The periodic orbits born at the first Hopf point of the branch in o.parameter (cycles.cc).
Branch CycleBranch(const Model& model, const Gains& gains, const ContinuationOptions& o);
// The soft ground's stick-slip cycle at o.from, continued in o.parameter (stick_slip.cc).
Branch StickSlipBranch(const Model& model, const Gains& gains, const ContinuationOptions& o);

// ---- the stick-slip return map (stick_slip_map.cc) ---------------------------------------

// The return map of the soft ground's stick-slip cycle on the section "stick entry" (beta' = 0,
// |f| <= nu): x = (alpha, alpha', A) -> the state at the stick_phases-th stick entry after x, for
// s.p1 = p. `structure`: the modes of the phases in order (0 STICK, +-1 SLIP(+-1)), starting with
// the stick phase at x; empty: the physical transitions decide (and are recorded). `events` >= 0
// stops the map at that event instead (its derivative with the same event-time correction), for
// tests. Derivatives from the variational equations and the saltation matrices (stick_slip_map.cc).
struct StickSlipReturn {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();   // the image, (alpha, alpha', A)
  Eigen::Matrix3d dx = Eigen::Matrix3d::Zero();  // dP/dx
  Eigen::Vector3d dp = Eigen::Vector3d::Zero();  // dP/dparameter
  double beta_dot = 0.0;                         // at the end (0 at a stick entry)
  double period = 0.0;                           // the time to the end
  Eigen::Vector3d dperiod_dx = Eigen::Vector3d::Zero();
  double dperiod_dp = 0.0;
  std::vector<int> modes;                        // the phases' modes, in order
  std::vector<double> durations;                 // of each phase
  double margin = INFINITY;                      // > 0 while the physical structure is `modes`
  std::string margin_what;                       // which condition sets the margin
  CycleAmplitude amplitude;
  std::string failure;                           // not empty: no image (fall, no event, engine)
};
StickSlipReturn StickSlipMap(const Setting& s, const Eigen::Vector3d& x, double p,
                             const std::vector<int>& structure, int stick_phases,
                             double rtol, int events = -1);

// ---- the Hopf normal form (normal_form.cc) ------------------------------------------------

// At state x of `flow` (dimension n = 2 or 3) with a pair +-i omega.
HopfNormalForm HopfNormalFormOf(const Flow& flow, const std::array<double, 3>& x, int n);

}  // namespace wip::detail
