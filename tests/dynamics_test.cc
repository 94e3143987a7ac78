#include "wip/dynamics.h"

#include <cmath>
#include <random>

#include <ceres/jet.h>

#include "test_utilities/controllers.h"
#include "test_utilities/matchers.h"
#include "test_utilities/reference.h"

namespace wip {
namespace {

using testing::Pd;

const Params kParams(reference::kZeta, reference::kRho);
constexpr double kZ = reference::kZeta, kR = reference::kRho;


struct RandomStates {
  std::mt19937_64 rng{20261213};
  std::uniform_real_distribution<double> angle{-1.4, 1.4}, rate{-2.0, 2.0};
  std::array<double, kFullDim> Next() {
    return {angle(rng), rate(rng), 10 * angle(rng), rate(rng), angle(rng)};
  }
};

// The paper's EqPendulumOnWheel0WithStab, as printed.
double PaperFlatAlphaDdot(double a, double ad, double h) {
  return ((kZ + 2) * std::sin(a) - 0.5 * ad * ad * kZ * std::sin(2 * a) -
          2 * (std::cos(a) / kR + (1 + 2 / kZ) * kR) * h) /
         (std::sin(a) * std::sin(a) * kZ + 2);
}

// The paper's EqPendulumOnWheel1WithStab, as printed (ERRATA row 30: consistent with model P).
double PaperInclineAlphaDdot(double a, double ad, double e, double h) {
  return ((2 + kZ) * std::sin(a) + std::sin(e) * std::cos(e - a) +
          0.5 * kZ * ad * ad * std::sin(2 * (e - a)) -
          2 * (std::cos(e - a) / kR + (1 + 2 / kZ) * kR) * h) /
         (2 + kZ * std::sin(e - a) * std::sin(e - a));
}

// ERRATA.md 2.3, model A on the incline (S-convention, theta = alpha + eps).
double PhysicalInclineAlphaDdot(double a, double ad, double e, double h) {
  const double th = a + e;
  return ((kZ + 2) * std::sin(a) + (1 + kZ) * std::sin(e) * std::cos(th) -
          0.5 * kZ * ad * ad * std::sin(2 * th) - 2 * (std::cos(th) + kR * (1 + 2 / kZ)) * h) /
         (2 + kZ * std::sin(th) * std::sin(th));
}

TEST(ReducedEquation, PaperPresetReproducesEqPendulumOnWheel0WithStab) {
  const Model m(kParams, Preset::kPaper);
  const Controller c = Pd(1.5, 0.05);
  RandomStates states;
  for (int i = 0; i < 200; ++i) {
    const auto y = states.Next();
    const double h = 1.5 * y[0] + 0.05 * y[1];
    EXPECT_NEAR(ReducedAlphaDdot(m, c, y[0], y[1], 0.0), PaperFlatAlphaDdot(y[0], y[1], h),
                testing::kRoundOff);
  }
}

TEST(ReducedEquation, PaperPresetReproducesEqPendulumOnWheel1WithStab) {
  const Model m(kParams, Preset::kPaper, Incline{0.2});
  const Controller c = Pd(2.0, 0.3, 0.1);
  RandomStates states;
  for (int i = 0; i < 200; ++i) {
    const auto y = states.Next();
    const double h = 0.1 + 2.0 * y[0] + 0.3 * y[1];
    EXPECT_NEAR(ReducedAlphaDdot(m, c, y[0], y[1], 0.0),
                PaperInclineAlphaDdot(y[0], y[1], 0.2, h), testing::kRoundOff);
  }
}

TEST(ReducedEquation, PhysicalPresetIsErrataModelA) {
  const Model m(kParams, Preset::kPhysical, Incline{0.2});
  const Controller c = Pd(5.0, 0.3);
  RandomStates states;
  for (int i = 0; i < 200; ++i) {
    const auto y = states.Next();
    const double h = 5.0 * y[0] + 0.3 * y[1];
    EXPECT_NEAR(ReducedAlphaDdot(m, c, y[0], y[1], 0.0),
                PhysicalInclineAlphaDdot(y[0], y[1], 0.2, h), testing::kRoundOff);
  }
}

TEST(ReducedEquation, PhysicalLWithGainsKEqualsPhysicalWithGainsKOverRho) {
  // ERRATA.md table of models: "B with gains k equals A with gains k/rho".
  const Model a(kParams, Preset::kPhysical, Incline{0.1});
  const Model b(kParams, Preset::kPhysicalL, Incline{0.1});
  RandomStates states;
  for (int i = 0; i < 100; ++i) {
    const auto y = states.Next();
    EXPECT_NEAR(ReducedAlphaDdot(b, Pd(1.5, 0.2), y[0], y[1], 0.0),
                ReducedAlphaDdot(a, Pd(1.5 / kR, 0.2 / kR), y[0], y[1], 0.0), 1e-12);
  }
}

TEST(FullModel, OnAStraightPathAgreesWithTheReducedEquation) {
  for (Preset p : {Preset::kPaper, Preset::kPhysical, Preset::kPhysicalL}) {
    for (double eps : {0.0, 0.2, -0.3}) {
      const Model m(kParams, p, Incline{eps});
      Controller c = Pd(1.5, 0.05, 0.02);
      c.gains.k3 = 0.05;
      RandomStates states;
      for (int i = 0; i < 100; ++i) {
        const auto y = states.Next();
        std::array<double, kFullDim> f{};
        FullRhs(m, c, y.data(), f.data());
        EXPECT_NEAR(f[kAlphaDot], ReducedAlphaDdot(m, c, y[0], y[1], y[4]), 1e-12);
        EXPECT_NEAR(f[kBetaDot], ReducedWheelAcceleration(m, c, y[0], y[1], y[4]), 1e-12);
        EXPECT_EQ(f[kIntegral], y[kAlpha]);
      }
    }
  }
}

TEST(FullModel, PaperPresetSatisfiesThePapersTwoDofSystemOnACurve) {
  // ERRATA.md 2.3, last paragraph: the paper's system with the z' beta'^2 sign fixed (row 20).
  const Model m(kParams, Preset::kPaper, BumpsCurve(0.15, 0.3));
  const Controller c = Pd(1.5, 0.05);
  RandomStates states;
  for (int i = 0; i < 100; ++i) {
    const auto y = states.Next();
    std::array<double, kFullDim> f{};
    FullRhs(m, c, y.data(), f.data());
    const double z = m.curve()->z(y[2]), zp = m.curve()->z_prime(y[2]);
    const double h = 1.5 * y[0] + 0.05 * y[1];
    const double add = f[1], bdd = f[3], a = y[0], ad = y[1], bd = y[3];
    EXPECT_NEAR(add + kR * std::cos(a - z) * bdd,
                std::sin(a) - kR * zp * std::sin(a - z) * bd * bd - 2 * kR / kZ * h, 1e-12);
    EXPECT_NEAR(kZ * std::cos(a - z) * add + (kZ + 2) * kR * bdd,
                -std::sin(z) + kZ * ad * ad * std::sin(a - z) + 2 / kR * h, 1e-12);
  }
}

TEST(FullModel, PhysicalPresetSatisfiesErrataSection22OnACurve) {
  const Model m(kParams, Preset::kPhysical, BumpsCurve(0.15, 0.3));
  const Controller c = Pd(6.0, 0.5);
  RandomStates states;
  for (int i = 0; i < 100; ++i) {
    const auto y = states.Next();
    std::array<double, kFullDim> f{};
    FullRhs(m, c, y.data(), f.data());
    const double z = m.curve()->z(y[2]), zp = m.curve()->z_prime(y[2]);
    const double h = 6.0 * y[0] + 0.5 * y[1];
    const double add = f[1], bdd = f[3], a = y[0], ad = y[1], bd = y[3];
    const double r1 = std::sin(a) + kR * zp * std::sin(a + z) * bd * bd - 2 * kR / kZ * h;
    const double r2 = -(1 + kZ) * std::sin(z) + kZ * std::sin(a + z) * ad * ad + 2 * h;
    EXPECT_NEAR(add + kR * std::cos(a + z) * bdd, r1, 1e-12);
    EXPECT_NEAR(kZ * std::cos(a + z) * add + (kZ + 2) * kR * bdd, r2, 1e-12);
  }
}

TEST(Symmetry, FlatGroundFlowIsOddUnderAlphaToMinusAlpha) {
  for (Preset p : {Preset::kPaper, Preset::kPhysical, Preset::kPhysicalL}) {
    const Model m(kParams, p);
    Controller c = Pd(1.5, 0.05);
    c.gains.k3 = 0.05;
    RandomStates states;
    for (int i = 0; i < 100; ++i) {
      auto y = states.Next();
      std::array<double, kFullDim> f{}, g{}, minus{};
      for (int j = 0; j < kFullDim; ++j) minus[j] = -y[j];
      FullRhs(m, c, y.data(), f.data());
      FullRhs(m, c, minus.data(), g.data());
      for (int j = 0; j < kFullDim; ++j) EXPECT_NEAR(g[j], -f[j], 1e-14) << j;
    }
  }
}

TEST(Jacobian, JetDerivativesEqualCentralFiniteDifferences) {
  using Jet = ceres::Jet<double, kFullDim>;
  const Model m(kParams, Preset::kPhysical, BumpsCurve(0.2, 0.7));
  Controller c = Pd(6.0, 0.5);
  c.gains.k3 = 0.1;
  RandomStates states;
  for (int i = 0; i < 50; ++i) {
    const auto y = states.Next();
    std::array<Jet, kFullDim> yj, fj;
    for (int j = 0; j < kFullDim; ++j) yj[j] = Jet(y[j], j);
    FullRhs<Jet>(m, c, yj.data(), fj.data());
    const double h = 1e-6;  // central differences: error ~ h^2 f''' + eps/h
    for (int col = 0; col < kFullDim; ++col) {
      auto yp = y, ym = y;
      yp[col] += h;
      ym[col] -= h;
      std::array<double, kFullDim> fp{}, fm{};
      FullRhs(m, c, yp.data(), fp.data());
      FullRhs(m, c, ym.data(), fm.data());
      for (int row = 0; row < kFullDim; ++row) {
        const double fd = (fp[row] - fm[row]) / (2 * h);
        EXPECT_NEAR(fj[row].v[col], fd, 1e-7 * (1 + std::fabs(fd))) << row << "," << col;
      }
    }
  }
}

TEST(StationaryFunction, ZerosAreEquilibriaOfTheReducedFlow) {
  const Model m(kParams, Preset::kPaper, Incline{0.2});
  const Gains g{1.5, 0.05, 0.0, 0.0};
  Controller c;
  c.gains = g;
  // golden_smooth.json inclined_PD.P.cases[1].equilibria: center 0.055084273729660946
  const double center = 0.055084273729660946;
  EXPECT_NEAR(StationaryFunction(m, g, center), 0.0, 1e-13);
  EXPECT_NEAR(ReducedAlphaDdot(m, c, center, 0.0, 0.0), 0.0, 1e-13);
}

}  // namespace
}  // namespace wip
