#include "wip/invariants.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <ceres/jet.h>

#include "test_utilities/controllers.h"
#include "test_utilities/matchers.h"
#include "test_utilities/reference.h"
#include "wip/dynamics.h"
#include "wip/simulate.h"

namespace wip {
namespace {

using testing::Pd;

const Params kParams(reference::kZeta, reference::kRho);


// dE/dtau along the reduced flow, by exact (Jet) differentiation of E(alpha, alpha').
double RateAlongFlow(const Model& m, const Controller& c, double a, double ad) {
  using Jet = ceres::Jet<double, 2>;
  const Jet e = ConservationLaw<Jet>(m, c.gains, Jet(a, 0), Jet(ad, 1));
  const double add = ReducedAlphaDdot(m, c, a, ad, 0.0);
  return e.v[0] * ad + e.v[1] * add;
}

TEST(ConservationLaw, ClosedFormRateEqualsTheDerivativeAlongTheFlow) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-1.4, 1.4), rate(-2.0, 2.0);
  for (Preset p : {Preset::kPaper, Preset::kPhysical, Preset::kPhysicalL}) {
    for (double eps : {0.0, 0.2}) {
      const Model m(kParams, p, Incline{eps});
      const Controller c = Pd(1.5, 0.05, 0.1);
      for (int i = 0; i < 300; ++i) {
        const double a = angle(rng), ad = rate(rng);
        EXPECT_NEAR(ConservationLawRate(m, c.gains, a, ad), RateAlongFlow(m, c, a, ad), 1e-10)
            << ToString(p) << " eps " << eps;
      }
    }
  }
}

TEST(ConservationLaw, PotentialGradientIsMinusTheStationaryFunction) {
  using Jet = ceres::Jet<double, 1>;
  const Model m(kParams, Preset::kPhysicalL, Incline{0.15});
  const Gains g{1.5, 0.0, 0.0, 0.05};
  for (double a = -1.5; a <= 1.5; a += 0.1) {
    const Jet v = Potential<Jet>(m, g, Jet(a, 0));
    EXPECT_NEAR(-v.v[0], StationaryFunction(m, g, a), 1e-12);
  }
}

TEST(ConservationLaw, UncontrolledFlatLawIsThePapersE0) {
  // E_0 = alpha'^2 + (zeta+2) cos alpha + (1/2) alpha'^2 zeta sin^2 alpha (ERRATA row 12).
  const Model m(kParams, Preset::kPaper);
  const Gains none{0.0, 0.0, 0.0, 0.0};
  for (double a : {-1.0, 0.3, 2.0}) {
    for (double ad : {-0.7, 0.0, 1.1}) {
      const double e0 = ad * ad + 12 * std::cos(a) + 0.5 * ad * ad * 10 * std::sin(a) * std::sin(a);
      EXPECT_NEAR(ConservationLaw(m, none, a, ad), e0, 1e-13);
    }
  }
}

// Largest |E(tau) - E(0)| along a reduced-equation run with k2 = 0.
double Drift(const Model& m, const Controller& c, double alpha0, Method method, double rtol,
             double atol) {
  SimulateOptions o;
  o.method = method;
  o.equations = Equations::kReduced;
  o.tau_end = 200.0;
  o.rtol = rtol;
  o.atol = atol;
  o.dt_out = 0.05;
  State s0;
  s0.alpha = alpha0;
  const SimulateSummary s = Simulate(m, c, s0, o);
  EXPECT_EQ(s.termination, Termination::kReachedEnd);
  const double e0 = ConservationLaw(m, c.gains, alpha0, 0.0);
  double drift = 0.0;
  for (const Sample& p : s.trajectory) {
    drift = std::max(drift,
                     std::fabs(ConservationLaw(m, c.gains, p.state.alpha, p.state.alpha_dot) - e0));
  }
  return drift;
}

TEST(ConservationLaw, DriftBelow1e9OverTau200OnFlatGroundWithTheHighOrderStepper) {
  const Model m(kParams, Preset::kPaper);
  const Controller c = Pd(1.5, 0.0);
  const double rk78 = Drift(m, c, 0.5, Method::kRk78, 1e-12, 1e-14);
  const double dopri5 = Drift(m, c, 0.5, Method::kDopri5, 1e-10, 1e-12);
  RecordProperty("drift_rk78_rtol_1e-12", std::to_string(rk78));
  RecordProperty("drift_dopri5_rtol_1e-10", std::to_string(dopri5));
  std::printf("flat drift over tau = 200: rk78 (rtol 1e-12) %.3e, dopri5 (rtol 1e-10) %.3e\n",
              rk78, dopri5);
  EXPECT_LT(rk78, 1e-9);
  EXPECT_LT(dopri5, 1e-6);
}

TEST(ConservationLaw, DriftBelow1e9OverTau200OnTheInclineWithTheHighOrderStepper) {
  for (Preset p : {Preset::kPaper, Preset::kPhysicalL}) {
    const Model m(kParams, p, Incline{0.2});
    const Controller c = Pd(1.5, 0.0);
    // Inside the smaller homoclinic loop of each preset (golden_smooth.json eps_table_k1_1p5).
    const double alpha0 = p == Preset::kPaper ? 0.2 : 0.5;
    const double rk78 = Drift(m, c, alpha0, Method::kRk78, 1e-12, 1e-14);
    const double dopri5 = Drift(m, c, alpha0, Method::kDopri5, 1e-10, 1e-12);
    std::printf("%s incline drift over tau = 200: rk78 %.3e, dopri5 %.3e\n",
                std::string(ToString(p)).c_str(), rk78, dopri5);
    EXPECT_LT(rk78, 1e-9) << ToString(p);
    EXPECT_LT(dopri5, 1e-6) << ToString(p);
  }
}

TEST(FullEnergy, ConservedOnACurvedPathWithoutControl) {
  for (Preset p : {Preset::kPhysical, Preset::kPaper}) {
    const Model m(kParams, p, BumpsCurve(0.1, 0.5));
    const Controller c = Pd(0.0, 0.0);
    SimulateOptions o;
    o.method = Method::kRk78;
    o.rtol = 1e-12;
    o.atol = 1e-14;
    o.tau_end = 30.0;
    o.dt_out = 0.5;
    o.detect_fall = false;  // uncontrolled: the pendulum swings through the bottom
    const State s0{0.3, 0.0, 0.0, 0.5, 0.0};
    const SimulateSummary s = Simulate(m, c, s0, o);
    ASSERT_EQ(s.termination, Termination::kReachedEnd);
    const std::array<double, kFullDim> y0{0.3, 0.0, 0.0, 0.5, 0.0};
    const double h0 = FullEnergy(m, y0.data());
    double drift = 0.0;
    for (const Sample& q : s.trajectory) {
      const std::array<double, kFullDim> y{q.state.alpha, q.state.alpha_dot, q.state.beta,
                                           q.state.beta_dot, q.state.A};
      drift = std::max(drift, std::fabs(FullEnergy(m, y.data()) - h0));
    }
    EXPECT_LT(drift, 1e-9) << ToString(p);
  }
}

TEST(FullEnergy, RateEqualsTheMotorPower) {
  // dH/dtau = h (rho c_b beta' - zeta c_a alpha'); physical: 2 rho h (beta' - alpha').
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-1.2, 1.2), rate(-1.5, 1.5);
  const Model m(kParams, Preset::kPhysical, BumpsCurve(0.1, 0.5));
  const Controller c = Pd(6.0, 0.5);
  for (int i = 0; i < 100; ++i) {
    const std::array<double, kFullDim> y{angle(rng), rate(rng), 5 * angle(rng), rate(rng), 0.0};
    std::array<double, kFullDim> f{};
    FullRhs(m, c, y.data(), f.data());
    const double d = 1e-5;  // directional central difference along the vector field
    std::array<double, kFullDim> yp = y, ym = y;
    for (int j = 0; j < kFullDim; ++j) {
      yp[j] += d * f[j];
      ym[j] -= d * f[j];
    }
    const double rate_fd = (FullEnergy(m, yp.data()) - FullEnergy(m, ym.data())) / (2 * d);
    const double h = Torque(c, y[0], y[1], y[4]);
    const double power = MotorPower(m, h, y[1], y[3]);
    EXPECT_NEAR(power, 2 * m.rho() * h * (y[3] - y[1]), 1e-14);
    EXPECT_NEAR(rate_fd, power, 1e-7 * (1 + std::fabs(power)));
  }
}

TEST(PathHeight, ClosedFormOnTheInclineAndQuadratureOnACurve) {
  const Model inc(kParams, Preset::kPhysical, Incline{0.2});
  EXPECT_NEAR(PathHeight(inc, 3.0), 0.2 * std::sin(0.2) * 3.0, 1e-15);
  // z = a sin(u), u = k b: sin z = a sin u - a^3 sin^3 u / 6 + O(a^5), and
  // int_0^U sin^3 = 2/3 - cos U + cos^3 U / 3, so Y is known to O(a^5) = 1e-20 here.
  const double a = 1e-4, k = 0.5, u = k * 2.0;
  const Model curve(kParams, Preset::kPhysical, BumpsCurve(a, k));
  const double cube = 2.0 / 3.0 - std::cos(u) + std::pow(std::cos(u), 3) / 3.0;
  const double expected = 0.2 * (a * (1 - std::cos(u)) - a * a * a / 6 * cube) / k;
  EXPECT_NEAR(PathHeight(curve, 2.0), expected, 1e-18);
}

}  // namespace
}  // namespace wip
