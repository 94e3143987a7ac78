#include "wip/continuation.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <type_traits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <ceres/jet.h>

#include "wip/dynamics.h"
#include "wip/equilibria.h"
#include "wip/error.h"
#include "wip/folds.h"
#include "wip/second_order.h"
#include "wip/simulate.h"

namespace wip {
namespace {

// golden_smooth.json meta: zeta = 10, rho = 0.2.
const Params kParams(10.0, 0.2);

Model Flat(Preset preset) { return Model(kParams, preset, wip::Flat{}); }
Model Incline(Preset preset, double eps) { return Model(kParams, preset, wip::Incline{eps}); }

ContinuationOptions Branch1(Parameter p, double from, double to, double alpha = 0.0) {
  ContinuationOptions o;
  o.parameter = p;
  o.from = from;
  o.to = to;
  o.alpha = alpha;
  return o;
}

ContinuationOptions Curve(ContinuationStart start, Parameter p, double from, double to,
                          Parameter p2, double from2, double to2) {
  ContinuationOptions o = Branch1(p, from, to);
  o.start = start;
  o.parameter2 = p2;
  o.from2 = from2;
  o.to2 = to2;
  return o;
}

std::vector<SpecialPoint> OfKind(const Branch& b, SpecialKind kind) {
  std::vector<SpecialPoint> out;
  for (const SpecialPoint& p : b.special_points) {
    if (p.kind == kind) out.push_back(p);
  }
  return out;
}

TEST(ContinuationTaylor, DerivativesOfAQuotientOfSinesAreExact) {
  // f(x) = sin x / (2 + cos x) at x = 0.3: f' = (1 + 2 cos x) / (2 + cos x)^2 and higher from
  // the same formula differentiated by hand: checked against the second-order type and a series.
  const double x = 0.3;
  const ThirdOrder t = sin(ThirdOrder(x, 1, 0, 0)) / (2.0 + cos(ThirdOrder(x, 1, 0, 0)));
  const SecondOrder<double> s =
      sin(SecondOrder<double>::Variable(x)) / (2.0 + cos(SecondOrder<double>::Variable(x)));
  EXPECT_NEAR(t.value, std::sin(x) / (2 + std::cos(x)), 1e-15);
  EXPECT_NEAR(t.first, (1 + 2 * std::cos(x)) / std::pow(2 + std::cos(x), 2), 1e-15);
  EXPECT_NEAR(t.second, s.second, 1e-14);
  // f''' from f'' = d/dx of s.second: its own Taylor numbers at x +- h (h = 1e-4) agree to 1e-7.
  const auto second_at = [](double y) {
    return (sin(SecondOrder<double>::Variable(y)) / (2.0 + cos(SecondOrder<double>::Variable(y))))
        .second;
  };
  EXPECT_NEAR(t.third, (second_at(x + 1e-4) - second_at(x - 1e-4)) / 2e-4, 1e-7);
}

TEST(ContinuationOptions, RefusesBadInputNamingTheField) {
  const auto field_of = [](ContinuationOptions o) {
    try {
      o.Validate();
    } catch (const invalid_argument& e) {
      return e.field();
    }
    return std::string("none");
  };
  ContinuationOptions o = Branch1(Parameter::kK1, 1.0, 2.0);
  EXPECT_EQ(field_of(o), "none");
  o.start = ContinuationStart::kCycle;
  EXPECT_EQ(field_of(o), "none");
  o.parameter = Parameter::kNu;  // nu only on the stick-slip branch
  EXPECT_EQ(field_of(o), "param");
  o.start = ContinuationStart::kStickSlip;
  o.from = 0.1;
  o.to = 0.2;
  EXPECT_EQ(field_of(o), "none");
  o.parameter = Parameter::kEps;  // soft ground is flat
  EXPECT_EQ(field_of(o), "param");
  o = Branch1(Parameter::kK1, 1.0, 2.0);
  o.rtol = 1e-3;
  EXPECT_EQ(field_of(o), "rtol");
  o = Curve(ContinuationStart::kHopf, Parameter::kK3, 0.1, 1, Parameter::kNu, 0.1, 0.2);
  EXPECT_EQ(field_of(o), "param2");  // nu enters no smooth curve
  o = Branch1(Parameter::kNu, 0.1, 0.0);
  o.start = ContinuationStart::kStickSlip;
  EXPECT_EQ(field_of(o), "to");  // the friction margins divide by nu
  EXPECT_THROW(Continue(Model(kParams, Preset::kPaper, Soft{0.1}), Gains{1.5, 0.2, 0.0, 0.0},
                        [] {
                          ContinuationOptions s = Branch1(Parameter::kNu, 0.1, 0.2);
                          s.start = ContinuationStart::kStickSlip;
                          return s;
                        }()),
               invalid_argument);  // k3 = 0: A enters nothing, the map's fixed points not isolated
  o = Branch1(Parameter::kK1, 1.0, 1.0);
  EXPECT_EQ(field_of(o), "to");
  o = Branch1(Parameter::kK3, -0.1, 0.5);
  EXPECT_EQ(field_of(o), "from");
  o = Branch1(Parameter::kEps, 0.0, 2.0);
  EXPECT_EQ(field_of(o), "to");
  o = Branch1(Parameter::kK1, 1.0, 2.0);
  o.max_step = 0.0;
  EXPECT_EQ(field_of(o), "max_step");
  o = Branch1(Parameter::kK1, 1.0, 2.0, 4.0);
  EXPECT_EQ(field_of(o), "alpha");
  o = Curve(ContinuationStart::kHopf, Parameter::kK3, 0.1, 1, Parameter::kK3, 0.2, 1);
  EXPECT_EQ(field_of(o), "param2");
  o = Branch1(Parameter::kK1, 1.0, 2.0);
  o.start = ContinuationStart::kFold;
  EXPECT_EQ(field_of(o), "param2");
  EXPECT_THROW(Continue(Model(kParams, Preset::kPaper, Soft{0.1}), kPaperPidGains,
                        Branch1(Parameter::kK3, 0.1, 1.0)),
               invalid_argument);
}

TEST(ContinuationTaylor, AJetAlongEpsKeepsItsDerivativeOnFlatGround) {
  // dynamics.h takes theta = alpha on flat ground; a Jet carrying d/deps at eps = 0 must not.
  using Jet = ceres::Jet<double, 1>;
  const auto alpha_ddot = [](const auto& eps) {
    using T = std::decay_t<decltype(eps)>;
    const BasicFlow<T> f = FlowOf<T>(Preset::kPhysicalL, T(10.0), T(0.2), eps, T(0.0), T(1.5),
                                     T(0.2), T(0.0));
    return ReducedAlphaDdot(f, T(0.3), T(0.1), T(0.0));
  };
  const Jet d = alpha_ddot(Jet(0.0, 0));
  // Checked against a central difference of the double form (h = 1e-6).
  EXPECT_NEAR(d.v[0], (alpha_ddot(1e-6) - alpha_ddot(-1e-6)) / 2e-6, 1e-7);
  EXPECT_GT(std::fabs(d.v[0]), 0.1);
}

// ---- item 1: equilibria, folds, branch points, Hopf points ---------------------------------

TEST(ContinuationEquilibria, InclineFoldEqualsTheSweepsAndTheBranchComesBackOnTheSaddle) {
  const Model m = Flat(Preset::kPhysicalL);
  const Gains pd{1.5, 0.05, 0.0, 0.0};
  const Branch b = Continue(m, pd, Branch1(Parameter::kEps, 0.0, 0.4, 0.0));
  const auto folds = OfKind(b, SpecialKind::kFold);
  ASSERT_EQ(folds.size(), 1u) << b.message;
  // golden_smooth.json eps_table_k1_1p5 (model B = physical-l): eps_max = 0.2121835154.
  EXPECT_NEAR(folds[0].point.parameter, 0.2121835154, 1e-10);
  const ThresholdFolds sweep = FindThresholdFolds(m, pd);
  ASSERT_FALSE(sweep.eps.empty());
  EXPECT_NEAR(folds[0].point.parameter, sweep.eps[0].parameter, 1e-10);
  EXPECT_NEAR(folds[0].point.alpha, sweep.eps[0].alpha, 1e-7);
  // Past the fold the branch comes back to eps = 0 on the other equilibrium, a saddle.
  ASSERT_FALSE(b.points.empty());
  const ContinuationPoint& last = b.points.back();
  EXPECT_EQ(last.special, SpecialKind::kEnd);
  EXPECT_NEAR(last.parameter, 0.0, 1e-12);
  EXPECT_GT(std::fabs(last.alpha), 0.1);
  EXPECT_EQ(last.type, EquilibriumType::kSaddle);
  EXPECT_NEAR(StationaryFunction(m, pd, last.alpha), 0.0, 1e-11);
  EXPECT_EQ(b.points.front().type, EquilibriumType::kStableFocus);
}

TEST(ContinuationEquilibria, FlatPitchforkIsABranchPointAtTheThreshold) {
  const Branch b = Continue(Flat(Preset::kPaper), Gains{1.0, 0.0, 0.0, 0.0},
                            Branch1(Parameter::kK1, 0.5, 2.0, 0.0));
  const auto bp = OfKind(b, SpecialKind::kBranchPoint);
  ASSERT_EQ(bp.size(), 1u) << b.message;
  // golden_smooth.json PID_linearised.P.k1_min = (zeta + 2) / (2 s) = 1.1450381679389312.
  EXPECT_NEAR(bp[0].point.parameter, 1.1450381679389312, 1e-10);
  EXPECT_NEAR(bp[0].point.alpha, 0.0, 1e-14);
  EXPECT_TRUE(OfKind(b, SpecialKind::kHopf).empty()) << "k2 = 0: a center, no Hopf point";
  EXPECT_TRUE(OfKind(b, SpecialKind::kFold).empty());
}

TEST(ContinuationEquilibria, NoHopfPointAlongK2ZeroBranches) {
  const Gains k2_zero{1.5, 0.0, 0.05, 0.0};
  for (const Preset preset : {Preset::kPaper, Preset::kPhysicalL}) {
    const Branch in_k3 = Continue(Flat(preset), k2_zero, Branch1(Parameter::kK3, 0.01, 2.0));
    EXPECT_TRUE(OfKind(in_k3, SpecialKind::kHopf).empty());
    const Branch in_k1 = Continue(Flat(preset), k2_zero, Branch1(Parameter::kK1, 0.1, 6.0));
    EXPECT_TRUE(OfKind(in_k1, SpecialKind::kHopf).empty());
  }
  // physical at k1 = 1.5 < k1* = 4.8387: the Hurwitz determinant vanishes at k3 = k2 (k1 s -
  // zeta/2 - 1) = -0.828 with a real pair +-lambda, a neutral saddle: refused, and counted.
  const Branch saddle = Continue(Flat(Preset::kPhysical), Gains{1.5, 0.2, -1.0, 0.0},
                                 Branch1(Parameter::kK3, -1.5, -0.1));
  EXPECT_TRUE(OfKind(saddle, SpecialKind::kHopf).empty());
  EXPECT_EQ(saddle.rejected_neutral_saddles, 1);
}

struct HopfCase {
  Preset preset;
  double eps, k1, k2;
  double s;  // golden_smooth.json PID_linearised.<P|A|B>.s
  // omega and l1 at the Hopf point (MATCONT's normalisation, <q, q> = <p, q> = 1), from an
  // independent derivation: `python3 tests/data/reference/scripts/hopf_l1.py` (sympy's exact
  // derivatives of the flow of ERRATA.md 2.3, mpmath at 50 digits, Kuznetsov's eq. 3.20).
  double omega, l1;
};

TEST(ContinuationEquilibria, HopfPointsOfThePidLoopWithTheirLyapunovCoefficients) {
  const HopfCase cases[] = {
      {Preset::kPaper, 0.0, 1.5, 0.2, 5.24, 1.3638181696985856, 1.0263598579414915},
      {Preset::kPhysicalL, 0.0, 1.5, 0.2, 6.2, 1.816590212458495, 0.63224424207578829},
      {Preset::kPhysical, 0.0, 6.0, 0.2, 1.24, 1.2, 0.44790255139345118}};
  for (const HopfCase& c : cases) {
    const Branch b = Continue(Flat(c.preset), Gains{c.k1, c.k2, 0.05, 0.0},
                              Branch1(Parameter::kK3, 0.01, 2.0));
    const auto hopf = OfKind(b, SpecialKind::kHopf);
    ASSERT_EQ(hopf.size(), 1u) << ToString(c.preset) << ": " << b.message;
    // ERRATA.md 2.5: k3 = k2 (k1 s - zeta/2 - 1).
    EXPECT_NEAR(hopf[0].point.parameter, c.k2 * (c.k1 * c.s - 6.0), 1e-10) << ToString(c.preset);
    ASSERT_TRUE(hopf[0].lyapunov_coefficient.has_value());
    ASSERT_TRUE(hopf[0].frequency.has_value());
    EXPECT_NEAR(*hopf[0].frequency, c.omega, 1e-9 * c.omega) << ToString(c.preset);
    EXPECT_NEAR(*hopf[0].lyapunov_coefficient, c.l1, 1e-8 * c.l1) << ToString(c.preset);
    std::printf("%s: k3_H = %.12f  l1 = %.10f  omega = %.10f\n",
                std::string(ToString(c.preset)).c_str(), hopf[0].point.parameter,
                *hopf[0].lyapunov_coefficient, *hopf[0].frequency);
  }
}

// ---- item 2: the first Lyapunov coefficient against simulation ------------------------------

struct HopfHere {
  double k3 = 0.0, l1 = 0.0, A = 0.0;
  HopfNormalForm nf;
};
HopfHere HopfOnK3Branch(const Model& m, const Gains& g) {
  const Branch b = Continue(m, g, Branch1(Parameter::kK3, 0.01, 2.0));
  const auto hopf = OfKind(b, SpecialKind::kHopf);
  EXPECT_EQ(hopf.size(), 1u);
  HopfHere h;
  if (hopf.empty()) return h;
  h.k3 = hopf[0].point.parameter;
  h.l1 = *hopf[0].lyapunov_coefficient;
  h.A = hopf[0].point.A;
  Gains at = g;
  at.k3 = h.k3;
  h.nf = HopfCoefficients(m, at, 0.0, h.A);
  EXPECT_NEAR(h.nf.lyapunov_coefficient, h.l1, 1e-12);
  return h;
}

// The real part of the complex pair and the equilibrium's A at gains g (PID).
std::pair<double, double> PairRealPartAndA(const Model& m, const Gains& g) {
  const Equilibrium e = FindEquilibria(m, ControllerWith(g)).equilibria.at(0);
  double mu = -INFINITY;
  for (const auto& l : e.eigenvalues) {
    if (l.imag() != 0.0) mu = std::max(mu, l.real());
  }
  return {mu, e.A};
}

// A run of the reduced PID flow from the equilibrium plus 2 Re(z0 q).
SimulateSummary RunFrom(const Model& m, const Gains& g, double A_star, const HopfNormalForm& nf,
                        double z0, double tau_end) {
  State s;
  s.alpha = 2.0 * z0 * nf.q[0].real();
  s.alpha_dot = 2.0 * z0 * nf.q[1].real();
  s.A = A_star + 2.0 * z0 * nf.q[2].real();
  SimulateOptions o;
  o.equations = Equations::kReduced;
  o.tau_end = tau_end;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.dt_out = 0.05;
  o.fall_angle = 1.0;
  return Simulate(m, ControllerWith(g), s, o);
}

// Half the peak-to-peak swing of alpha over the last `window` of the run: the second-order
// terms of the centre manifold (a constant and a second harmonic) cancel from it.
double LateAmplitude(const SimulateSummary& s, double window) {
  double lo = INFINITY, hi = -INFINITY;
  for (const Sample& p : s.trajectory) {
    if (p.tau < s.tau_final - window) continue;
    lo = std::min(lo, p.state.alpha);
    hi = std::max(hi, p.state.alpha);
  }
  return 0.5 * (hi - lo);
}

TEST(ContinuationLyapunov, SubcriticalOnFlatGroundAsSimulationShows) {
  const HopfCase cases[] = {
      {Preset::kPaper, 0.0, 1.5, 0.2, 5.24, 1.3638181696985856, 1.0263598579414915},
      {Preset::kPhysicalL, 0.0, 1.5, 0.2, 6.2, 1.816590212458495, 0.63224424207578829},
      {Preset::kPhysical, 0.0, 6.0, 0.2, 1.24, 1.2, 0.44790255139345118}};
  for (const HopfCase& c : cases) {
    SCOPED_TRACE(std::string(ToString(c.preset)));
    const Model m = Flat(c.preset);
    const Gains g{c.k1, c.k2, 0.05, 0.0};
    const HopfHere h = HopfOnK3Branch(m, g);
    ASSERT_GT(h.l1, 0.0);
    const double d = 0.004;
    // Just past the Hopf point the upright is unstable and no small cycle catches it: it falls.
    Gains past = g;
    past.k3 = h.k3 + d;
    EXPECT_EQ(RunFrom(m, past, 0.0, h.nf, 1e-3, 5000).termination, Termination::kFell);
    // Just before it the upright is stable inside an unstable cycle of radius sqrt(-mu/(omega
    // l1)) (in the normal form's z): from half of it the wobble dies out, from twice it the robot
    // falls.
    Gains before = g;
    before.k3 = h.k3 - d;
    const auto [mu, A] = PairRealPartAndA(m, before);
    ASSERT_LT(mu, 0.0);
    const double radius = std::sqrt(-mu / (h.nf.omega * h.l1));
    const SimulateSummary inside = RunFrom(m, before, A, h.nf, 0.5 * radius, 3000);
    EXPECT_EQ(inside.termination, Termination::kReachedEnd);
    EXPECT_LT(LateAmplitude(inside, 100), 0.1 * radius);
    EXPECT_EQ(RunFrom(m, before, A, h.nf, 2.0 * radius, 5000).termination, Termination::kFell);
    // The radius is l1's: 5% inside the wobble survives, 5% outside the robot falls (a 10%
    // error in l1 would move the radius by 5%; for paper the threshold lies between 1.00 and
    // 1.02 of it).
    EXPECT_EQ(RunFrom(m, before, A, h.nf, 0.95 * radius, 5000).termination,
              Termination::kReachedEnd);
    EXPECT_EQ(RunFrom(m, before, A, h.nf, 1.05 * radius, 5000).termination, Termination::kFell);
  }
}

TEST(ContinuationLyapunov, SupercriticalOnTheInclineAsSimulationShows) {
  const Model m = Incline(Preset::kPaper, 0.4);
  const Gains g{1.5, 0.2, 0.05, 0.0};
  const HopfHere h = HopfOnK3Branch(m, g);
  ASSERT_LT(h.l1, 0.0);
  // Before the Hopf point a small wobble dies out.
  Gains before = g;
  before.k3 = h.k3 - 0.004;
  const auto [mu_b, A_b] = PairRealPartAndA(m, before);
  const SimulateSummary decays = RunFrom(m, before, A_b, h.nf, 0.02, 3000);
  EXPECT_EQ(decays.termination, Termination::kReachedEnd);
  EXPECT_LT(LateAmplitude(decays, 100), 1e-3);
  // Past it a small stable cycle, of alpha amplitude 2 |q_alpha| sqrt(-mu / (omega l1)): it grows
  // like the square root of the distance to the Hopf point.
  double amplitude[3];
  const double ds[3] = {0.0005, 0.002, 0.008};
  for (int i = 0; i < 3; ++i) {
    Gains past = g;
    past.k3 = h.k3 + ds[i];
    const auto [mu, A] = PairRealPartAndA(m, past);
    ASSERT_GT(mu, 0.0);
    const double predicted = 2.0 * std::abs(h.nf.q[0]) * std::sqrt(-mu / (h.nf.omega * h.l1));
    const SimulateSummary s = RunFrom(m, past, A, h.nf, 1e-3, 20000);
    ASSERT_EQ(s.termination, Termination::kReachedEnd);
    amplitude[i] = LateAmplitude(s, 100);
    std::printf("incline: k3_H = %.10f l1 = %.6f d = %g amplitude %.6g predicted %.6g ratio %.4f\n",
                h.k3, h.l1, ds[i], amplitude[i], predicted, amplitude[i] / predicted);
    // The normal form's error is of relative order d: 0.2% at the smallest distance.
    EXPECT_NEAR(amplitude[i] / predicted, 1.0, 0.01 + 5.0 * ds[i]) << "k3 = " << past.k3;
  }
  EXPECT_NEAR(amplitude[1] / amplitude[0], 2.0, 0.03);
  EXPECT_NEAR(amplitude[2] / amplitude[1], 2.0, 0.08);
}

// ---- item 4a: the cycles born at a Hopf point, continued by shooting -------------------------

ContinuationOptions CycleOptions(double from, double to) {
  ContinuationOptions o = Branch1(Parameter::kK3, from, to);
  o.start = ContinuationStart::kCycle;
  return o;
}

// The trivial Floquet multiplier (+1, the flow's direction) of every cycle of the branch. Near
// a fold of cycles a second multiplier nears +1 and the two split by the square root of the
// monodromy matrix's error (a Jordan block): there 1e-5.
void ExpectTrivialMultiplier(const Branch& b) {
  for (const ContinuationPoint& p : b.points) {
    ASSERT_FALSE(p.multipliers.empty());
    std::vector<double> d;
    for (const auto& mu : p.multipliers) d.push_back(std::abs(mu - 1.0));
    std::sort(d.begin(), d.end());
    EXPECT_LT(d[0], d[1] < 1e-3 ? 1e-5 : 1e-7) << "k3 = " << p.parameter;
  }
}

// The normal form's small cycle: alpha amplitude 2 |q_alpha| sqrt(-mu / (omega l1)), mu the
// pair's real part at the cycle's k3. Shooting knows nothing of l1, so a branch that follows this
// law near the Hopf point checks the coefficient independently of its formula.
double PredictedAmplitude(const Model& m, const Gains& g, const HopfHere& h, double k3) {
  Gains at = g;
  at.k3 = k3;
  const double mu = PairRealPartAndA(m, at).first;
  return 2.0 * std::abs(h.nf.q[0]) * std::sqrt(-mu / (h.nf.omega * h.l1));
}

TEST(ContinuationCycles, SubcriticalCyclesAreUnstableBeforeTheHopfPointWithTheNormalFormsAmplitude) {
  const Model m = Flat(Preset::kPaper);
  const Gains g{1.5, 0.2, 0.05, 0.0};
  const HopfHere h = HopfOnK3Branch(m, g);
  const Branch b = Continue(m, g, CycleOptions(0.05, 1.0));
  ASSERT_GT(b.points.size(), 10u) << b.message;
  EXPECT_EQ(b.curve, CurveKind::kCycles);
  // Born at the Hopf point of the equilibrium branch, with its period 2 pi / omega.
  ASSERT_EQ(b.special_points.front().kind, SpecialKind::kHopf);
  EXPECT_NEAR(b.points.front().parameter, h.k3, 1e-12);
  EXPECT_NEAR(*b.points.front().period, 2.0 * M_PI / h.nf.omega, 1e-12);
  // l1 > 0: the cycles exist where the upright is still stable (k3 < k3_H) and are unstable.
  for (std::size_t i = 1; i < b.points.size(); ++i) {
    EXPECT_LT(b.points[i].parameter, h.k3);
    EXPECT_FALSE(b.points[i].stable);
  }
  ExpectTrivialMultiplier(b);
  // The smallest cycles follow the normal form: relative error of order the amplitude squared.
  for (std::size_t i = 1; i <= 3; ++i) {
    const ContinuationPoint& p = b.points[i];
    const double predicted = PredictedAmplitude(m, g, h, p.parameter);
    std::printf("flat: k3 = %.10f amplitude %.6g predicted %.6g ratio %.6f\n", p.parameter,
                p.amplitude->alpha, predicted, p.amplitude->alpha / predicted);
    EXPECT_NEAR(p.amplitude->alpha / predicted, 1.0, 0.01) << "k3 = " << p.parameter;
  }
  // It grows until the range ends (k3 = 0.05) without reaching the fall angle.
  EXPECT_EQ(b.special_points.back().kind, SpecialKind::kEnd);
  EXPECT_NEAR(b.points.back().parameter, 0.05, 1e-12);
  EXPECT_GT(b.points.back().amplitude->alpha, 0.5);
}

TEST(ContinuationCycles, SupercriticalCyclesAreStableAndMatchSimulation) {
  const Model m = Incline(Preset::kPaper, 0.4);
  const Gains g{1.5, 0.2, 0.05, 0.0};
  const HopfHere h = HopfOnK3Branch(m, g);
  const Branch b = Continue(m, g, CycleOptions(0.05, 0.2));
  ASSERT_GT(b.points.size(), 5u) << b.message;
  // The stable cycle grows past the Hopf point until it meets an unstable one in a fold of
  // cycles; the branch turns back on the unstable cycle.
  const auto folds = OfKind(b, SpecialKind::kFoldOfCycles);
  ASSERT_EQ(folds.size(), 1u);
  const double k3_fold = folds[0].point.parameter;
  std::printf("incline: fold of cycles at k3 = %.12f, period %.10f, alpha amplitude %.6f\n",
              k3_fold, *folds[0].point.period, folds[0].point.amplitude->alpha);
  bool past_fold = false;
  for (std::size_t i = 1; i < b.points.size(); ++i) {
    const ContinuationPoint& p = b.points[i];
    if (p.special == SpecialKind::kFoldOfCycles) {
      past_fold = true;
      continue;
    }
    EXPECT_LE(p.parameter, k3_fold + 1e-12);
    if (!past_fold) {
      EXPECT_GT(p.parameter, h.k3);
    }
    EXPECT_EQ(p.stable, !past_fold) << "k3 = " << p.parameter;
  }
  ExpectTrivialMultiplier(b);
  // Simulation on both sides of the fold, from near the (unstable) upright: the robot wobbles on
  // the stable cycle before it and falls past it.
  for (const double dk3 : {-0.002, 0.002}) {
    Gains at = g;
    at.k3 = k3_fold + dk3;
    const auto [mu, A] = PairRealPartAndA(m, at);
    ASSERT_GT(mu, 0.0);
    const SimulateSummary s = RunFrom(m, at, A, h.nf, 1e-3, 3000);
    EXPECT_EQ(s.termination, dk3 < 0.0 ? Termination::kReachedEnd : Termination::kFell)
        << "k3 = " << at.k3;
  }
  for (std::size_t i = 1; i <= 3; ++i) {
    const ContinuationPoint& p = b.points[i];
    EXPECT_NEAR(p.amplitude->alpha / PredictedAmplitude(m, g, h, p.parameter), 1.0, 0.01);
    // The wheel's swing is of the body's order, the steady drift of beta' on the incline removed
    // (the drift over a period is of order 1 whatever the amplitude).
    EXPECT_LT(p.amplitude->beta_dot, 20.0 * p.amplitude->alpha) << "k3 = " << p.parameter;
  }
  EXPECT_TRUE(b.points.front().stable);  // the Hopf point itself: supercritical
  // A point well past the Hopf point: the library's simulation from the cycle's section point
  // returns to it after one period, and from a point off the cycle it is attracted to it.
  const auto it = std::find_if(b.points.begin(), b.points.end(),
                               [&](const ContinuationPoint& p) { return p.parameter > h.k3 + 0.01; });
  ASSERT_NE(it, b.points.end());
  Gains at = g;
  at.k3 = it->parameter;
  SimulateOptions o;
  o.equations = Equations::kReduced;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  o.tau_end = *it->period;
  State x0;
  x0.alpha = it->alpha;
  x0.A = it->A;
  const SimulateSummary one = Simulate(m, ControllerWith(at), x0, o);
  EXPECT_NEAR(one.final.alpha, x0.alpha, 1e-8);
  EXPECT_NEAR(one.final.alpha_dot, 0.0, 1e-8);
  EXPECT_NEAR(one.final.A, x0.A, 1e-8);
  State off = x0;
  off.alpha += 0.2 * it->amplitude->alpha;
  o.tau_end = 400.0 * *it->period;
  o.rtol = 1e-10;
  o.atol = 1e-12;
  o.dt_out = 0.01;
  const SimulateSummary attracted = Simulate(m, ControllerWith(at), off, o);
  ASSERT_EQ(attracted.termination, Termination::kReachedEnd);
  EXPECT_NEAR(LateAmplitude(attracted, *it->period), it->amplitude->alpha,
              1e-4 * it->amplitude->alpha);
}

TEST(ContinuationCycles, ThePdFlowHasNoCycleToContinueWithoutAHopfPoint) {
  // k2 = 0.2 > 0, k3 = 0: the planar flow's trace is -c k2 < 0 along the k1 branch: no Hopf point.
  EXPECT_THROW(Continue(Flat(Preset::kPaper), Gains{1.5, 0.2, 0.0, 0.0},
                        [] {
                          ContinuationOptions o = Branch1(Parameter::kK1, 1.2, 3.0);
                          o.start = ContinuationStart::kCycle;
                          return o;
                        }()),
               invalid_argument);
}

// ---- item 3: two-parameter curves -----------------------------------------------------------

TEST(ContinuationCurves, HopfCurveInK2K3IsTheLinearBoundary) {
  const HopfCase cases[] = {
      {Preset::kPaper, 0.0, 1.5, 0.2, 5.24, 1.3638181696985856, 1.0263598579414915},
      {Preset::kPhysicalL, 0.0, 1.5, 0.2, 6.2, 1.816590212458495, 0.63224424207578829},
      {Preset::kPhysical, 0.0, 6.0, 0.2, 1.24, 1.2, 0.44790255139345118}};
  for (const HopfCase& c : cases) {
    const Branch b = Continue(Flat(c.preset), Gains{c.k1, c.k2, 0.05, 0.0},
                              Curve(ContinuationStart::kHopf, Parameter::kK3, 0.01, 5.0,
                                    Parameter::kK2, 0.2, 1.0));
    ASSERT_GT(b.points.size(), 10u) << b.message;
    double k2_max = 0.0;
    for (const ContinuationPoint& p : b.points) {
      // ERRATA.md 2.5.
      EXPECT_NEAR(p.parameter, *p.parameter2 * (c.k1 * c.s - 6.0), 1e-10) << ToString(c.preset);
      k2_max = std::max(k2_max, *p.parameter2);
    }
    EXPECT_NEAR(k2_max, 1.0, 1e-12) << "the curve runs to the range's end";
    EXPECT_TRUE(OfKind(b, SpecialKind::kBogdanovTakens).empty());
  }
}

TEST(ContinuationCurves, HopfCurveInEpsHasAGeneralisedHopfPoint) {
  const Branch b = Continue(Flat(Preset::kPaper), Gains{1.5, 0.2, 0.05, 0.0},
                            Curve(ContinuationStart::kHopf, Parameter::kK3, 0.01, 2.0,
                                  Parameter::kEps, 0.4, 0.0));
  const auto gh = OfKind(b, SpecialKind::kGeneralisedHopf);
  ASSERT_EQ(gh.size(), 1u) << b.message;
  std::printf("GH: eps = %.10f  k3 = %.10f\n", *gh[0].point.parameter2, gh[0].point.parameter);
  // The independent estimate: eps ~ 0.2355, k3 ~ 0.2597.
  EXPECT_NEAR(*gh[0].point.parameter2, 0.2355, 2e-3);
  EXPECT_NEAR(gh[0].point.parameter, 0.2597, 2e-3);
  // l1 vanishes there.
  Gains at{1.5, 0.2, gh[0].point.parameter, 0.0};
  EXPECT_NEAR(HopfCoefficients(Incline(Preset::kPaper, *gh[0].point.parameter2), at, 0.0,
                               gh[0].point.A).lyapunov_coefficient, 0.0, 1e-9);
}

TEST(ContinuationCurves, FoldCurveInEpsK1MeetsTheSweepAndEndsInTheCusp) {
  const Model m = Flat(Preset::kPhysicalL);
  const Branch b = Continue(m, Gains{1.5, 0.05, 0.0, 0.0},
                            Curve(ContinuationStart::kFold, Parameter::kEps, -0.1, 0.5,
                                  Parameter::kK1, 1.5, 0.5));
  ASSERT_GT(b.points.size(), 10u) << b.message;
  // Its point at k1 = 1.5 is the sweep's eps_max (golden_smooth.json eps_table_k1_1p5, model B).
  bool at_start = false;
  for (const ContinuationPoint& p : b.points) {
    if (std::fabs(*p.parameter2 - 1.5) < 1e-14) {
      EXPECT_NEAR(p.parameter, 0.2121835154, 1e-10);
      at_start = true;
    }
    EXPECT_NEAR(StationaryTaylor(Flow::Of(Incline(Preset::kPhysicalL, p.parameter),
                                          ControllerWith(Gains{*p.parameter2, 0.05, 0, 0})),
                                 p.alpha).first, 0.0, 1e-10);
  }
  EXPECT_TRUE(at_start);
  const auto cusp = OfKind(b, SpecialKind::kCusp);
  ASSERT_EQ(cusp.size(), 1u) << b.message;
  // The cusp is the flat pitchfork: eps = 0, alpha = 0, k1 = k1* (golden_smooth.json
  // PID_linearised.B.k1_min = 0.967741935483871).
  EXPECT_NEAR(cusp[0].point.parameter, 0.0, 1e-10);
  EXPECT_NEAR(cusp[0].point.alpha, 0.0, 1e-8);
  EXPECT_NEAR(*cusp[0].point.parameter2, 0.967741935483871, 1e-10);
  EXPECT_TRUE(OfKind(b, SpecialKind::kBogdanovTakens).empty());
}

}  // namespace
}  // namespace wip
