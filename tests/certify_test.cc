// Certified roots (certify.h) and the certified equilibria built on them (equilibria.h).
#include "wip/certify.h"

#include <cmath>
#include <tuple>
#include <vector>

#include "../lib/src/interval.h"
#include "test_utilities/controllers.h"
#include "test_utilities/golden.h"
#include "test_utilities/interval_trig_reference.h"
#include "test_utilities/matchers.h"
#include "test_utilities/reference.h"
#include "wip/equilibria.h"
#include "wip/soft_equilibria.h"

namespace wip {
namespace {

using testing::GoldenSmooth;
using testing::Pd;
using testing::PresetOfReference;

const Params kParams(reference::kZeta, reference::kRho);

bool Disjoint(const Enclosure& x, const Enclosure& y) { return x.hi < y.lo || y.hi < x.lo; }

// f(x) = (x - a)(x - b), written as the product so that its interval extension is sharp.
EnclosedFunction TwoRoots(double a, double b) {
  return [a, b](const Enclosure& e) {
    const Interval x = ToInterval(e);
    return TaylorEnclosure{ToEnclosure((x - a) * (x - b)), ToEnclosure((x - a) + (x - b)), {2.0, 2.0}};
  };
}

TEST(CertifyRoots, TwoRootsOneHundredMillionthApartGetDisjointEnclosures) {
  const double a = 0.3, b = 0.3 + 1e-8;
  const RootCertificate c = CertifyRoots(TwoRoots(a, b), -1.0, 1.0);
  EXPECT_TRUE(c.certified());
  ASSERT_EQ(c.roots.size(), 2u);
  EXPECT_TRUE(c.roots[0].enclosure.contains(a));
  EXPECT_TRUE(c.roots[1].enclosure.contains(b));
  EXPECT_TRUE(Disjoint(c.roots[0].enclosure, c.roots[1].enclosure));
  EXPECT_NEAR(c.roots[0].value, a, 1e-15);
  EXPECT_NEAR(c.roots[1].value, b, 1e-15);
}

TEST(CertifyRoots, ExactDoubleRootIsUndecidedAndTheSearchIsNotCertified) {
  const double a = 0.375;  // exact in binary: (x - a)^2 has an exact double root
  const RootCertificate c = CertifyRoots(TwoRoots(a, a), -1.0, 1.0);
  EXPECT_FALSE(c.certified());
  EXPECT_TRUE(c.roots.empty());
  ASSERT_EQ(c.undecided.size(), 1u);
  EXPECT_TRUE(c.undecided[0].contains(a));
  EXPECT_LT(c.undecided[0].width(), 1e-5);
  EXPECT_GT(c.root_free_cells, 0);
}

TEST(CertifyRoots, RootsOnCellBoundariesAndRangeEndsAreFoundOnce) {
  // 0 is a point of the first partition of [-1, 1]; -1 and 1 are the range's ends.
  const auto f = [](const Enclosure& e) {
    const Interval x = ToInterval(e);
    return TaylorEnclosure{ToEnclosure(x * (x - 1.0) * (x + 1.0)),
                           ToEnclosure(3.0 * x * x - 1.0), ToEnclosure(6.0 * x)};
  };
  const RootCertificate c = CertifyRoots(f, -1.0, 1.0);
  EXPECT_TRUE(c.certified());
  ASSERT_EQ(c.roots.size(), 3u);
  EXPECT_TRUE(c.roots[0].enclosure.contains(-1.0));
  EXPECT_TRUE(c.roots[1].enclosure.contains(0.0));
  EXPECT_TRUE(c.roots[2].enclosure.contains(1.0));
}

TEST(CertifyRoots, EnclosuresHoldTheRootsOfATranscendentalFunction) {
  // sin x = 0 on [-10, 10]: the roots k pi, k = -3..3.
  const auto f = [](const Enclosure& e) {
    const Interval x = ToInterval(e);
    return TaylorEnclosure{ToEnclosure(sin(x)), ToEnclosure(cos(x)), ToEnclosure(-sin(x))};
  };
  const RootCertificate c = CertifyRoots(f, -10.0, 10.0);
  EXPECT_TRUE(c.certified());
  ASSERT_EQ(c.roots.size(), 7u);
  for (int k = -3; k <= 3; ++k) {
    const Enclosure& e = c.roots[k + 3].enclosure;
    EXPECT_LE(e.lo, k * M_PI + 1e-15) << k;
    EXPECT_GE(e.hi, k * M_PI - 1e-15) << k;
    EXPECT_LT(e.width(), 1e-13) << k;
  }
}

TEST(CertifyRoots, ACellWhereTheFunctionCannotBeEvaluatedIsNeverProvedRootFree) {
  // f = x - 0.7, but NaN for x > 0.5 (an overflow): the root there must not be lost.
  const auto f = [](const Enclosure& e) {
    if (e.hi > 0.5) return TaylorEnclosure{{NAN, NAN}, {NAN, NAN}, {NAN, NAN}};
    const Interval x = ToInterval(e);
    return TaylorEnclosure{ToEnclosure(x - 0.7), {1.0, 1.0}, {0.0, 0.0}};
  };
  const RootCertificate c = CertifyRoots(f, 0.0, 1.0);
  EXPECT_FALSE(c.certified());
  EXPECT_TRUE(c.roots.empty());
  bool covered = false;
  for (const Enclosure& u : c.undecided) covered = covered || u.contains(0.7);
  EXPECT_TRUE(covered);
}

TEST(CertifyRoots, CellsThatRunOutAreUndecidedNotDropped) {
  const auto f = [](const Enclosure& e) {
    const Interval x = ToInterval(e);
    return TaylorEnclosure{ToEnclosure(sin(x)), ToEnclosure(cos(x)), ToEnclosure(-sin(x))};
  };
  CertifyOptions o;
  o.initial_grid = 4;
  o.max_cells = 3;
  const RootCertificate c = CertifyRoots(f, -10.0, 10.0, o);
  EXPECT_FALSE(c.certified());
  double width = 0.0;
  for (const Enclosure& u : c.undecided) width += u.width();
  EXPECT_GT(width, 0.0);
}

TEST(CertifyRoots, ADoubleRootWhereAnUlpExceedsTheFinestCellEndsUndecided) {
  // ulp(1e5) = 1.5e-11 > min_cell = 1e-12: cells stop at a few ulps instead of looping.
  const RootCertificate c = CertifyRoots(TwoRoots(1e5, 1e5), 1e5 - 1.0, 1e5 + 1.0);
  EXPECT_FALSE(c.certified());
  ASSERT_EQ(c.undecided.size(), 1u);
  EXPECT_TRUE(c.undecided[0].contains(1e5));
  EXPECT_LT(c.evaluations, 100000);
}

TEST(CertifyRoots, BadOptionsNameTheField) {
  CertifyOptions o;
  o.min_cell = 0.0;
  EXPECT_INVALID_ARGUMENT(CertifyRoots(TwoRoots(0, 1), -1, 1, o), "min_cell", "allowed");
  EXPECT_INVALID_ARGUMENT(CertifyRoots(TwoRoots(0, 1), 1, -1), "range", "LO < HI");
  EXPECT_INVALID_ARGUMENT(CertifyRoots(TwoRoots(0, 1), -1e308, 1e308), "range", "finite width");
}

// ---- pitchforks and thresholds (issue 30 item 1) ----------------------------------------------

// sin and cos of an interval are tight relative to the value: near 0, sin [x, x] is a few ulps of
// x wide (Boost's, as cos(x - pi/2), was 6.7e-15 wide for every x), and every enclosure holds the
// exact value (sin x = x - x^3/6 + ... to the precision that matters at these x).
TEST(IntervalTrigonometry, SinNearZeroIsTightRelativeToTheValueAndHoldsIt) {
  for (double x : {1e-300, 3e-12, 2.5e-5, 1e-3}) {
    const Interval s = sin(Interval(x));
    const double exact = x - x * x * x / 6.0 + x * x * x * x * x / 120.0;  // next term 2e-22 x
    EXPECT_LE(s.lower(), exact) << x;
    EXPECT_GE(s.upper(), exact) << x;
    EXPECT_LE(boost::numeric::width(s), 1e-15 * x) << x;
    const Interval minus = sin(Interval(-x));
    EXPECT_EQ(minus.lower(), -s.upper());
  }
  // An interval over an extremum reaches it; over a zero of cos the value changes sign.
  EXPECT_EQ(sin(Interval(1.5, 1.6)).upper(), 1.0);
  EXPECT_EQ(cos(Interval(3.0, 3.3)).lower(), -1.0);
  const Interval c = cos(Interval(M_PI / 2 - 1e-9, M_PI / 2 + 1e-9));
  EXPECT_LT(c.lower(), 0.0);
  EXPECT_GT(c.upper(), 0.0);
  EXPECT_LE(c.upper(), 1.1e-9);
  EXPECT_EQ(sin(Interval(-1.0, 10.0)).lower(), -1.0);
}

// At a large argument the extremum test's margin grows with the period count: the one-ulp
// interval [6283185307181.157, 6283185307181.158] holds the maximum pi/2 + 2 pi 10^12 (mpmath),
// which a fixed margin of 1e-9 periods missed (the period count's rounding is 5e-4 there).
TEST(IntervalTrigonometry, AnExtremumIsNotMissedAtALargeArgument) {
  const double lo = 6283185307181.157, hi = std::nextafter(lo, 1e13);
  ASSERT_EQ(hi, 6283185307181.158);
  EXPECT_EQ(sin(Interval(lo, hi)).upper(), 1.0);
  EXPECT_TRUE(std::isnan(sin(Interval::empty()).lower()));
}

// 400 seeded random intervals against mpmath's exact ranges at 700 digits (interval_trig_reference.h, made by
// tests/data/reference/scripts/certify/interval_trig.py): each enclosure holds the range (its
// lower end at most the largest double below the minimum, its upper end at least the smallest
// above the maximum: exact, not within a tolerance), and is tight: within 4 ulps of either end,
// but where the end is within the extremum test's margin of +-1 and the enclosure takes +-1.
double UlpsOutside(double enclosure_end, double range_end, double toward) {
  double d = range_end;
  for (int i = 0; i < 4; ++i) d = std::nextafter(d, toward);
  return (toward < 0 ? enclosure_end < d : enclosure_end > d) ? 1.0 : 0.0;
}
TEST(IntervalTrigonometry, RandomEnclosuresHoldMpmathsRangeAndAreTight) {
  int near_extremum = 0;
  for (const reference::TrigRange& r : reference::kIntervalTrig) {
    const Interval x(r.lo, r.hi);
    for (const auto& [e, lo, hi, name] :
         {std::tuple{sin(x), r.sin_min, r.sin_max, "sin"}, std::tuple{cos(x), r.cos_min, r.cos_max, "cos"}}) {
      SCOPED_TRACE(::testing::Message() << name << "[" << r.lo << ", " << r.hi << "]");
      EXPECT_LE(e.lower(), lo);
      EXPECT_GE(e.upper(), hi);
      const bool lower_at_minus_one = e.lower() == -1.0 && lo < -1.0 + 1e-12;
      const bool upper_at_one = e.upper() == 1.0 && hi > 1.0 - 1e-12;
      near_extremum += lower_at_minus_one || upper_at_one;
      if (!lower_at_minus_one) {
        EXPECT_EQ(UlpsOutside(e.lower(), lo, -2.0), 0.0) << e.lower() << " " << lo;
      }
      if (!upper_at_one) {
        EXPECT_EQ(UlpsOutside(e.upper(), hi, 2.0), 0.0) << e.upper() << " " << hi;
      }
    }
  }
  EXPECT_GT(near_extremum, 10);  // the cases beside multiples of pi/2 reach the extrema
}

// f(x) = x^3 - d x: odd, roots 0 and +-sqrt(d).
EnclosedFunction OddCubic(double d) {
  return [d](const Enclosure& e) {
    const Interval x = ToInterval(e);
    return TaylorEnclosure{ToEnclosure(x * x * x - d * x), ToEnclosure(3.0 * x * x - d),
                           ToEnclosure(6.0 * x)};
  };
}

TEST(CertifyRoots, AnOddFunctionKeepsItsExactRootZeroBesideTwoRootsAHundredThousandthAway) {
  CertifyOptions o;
  o.odd = true;
  const RootCertificate c = CertifyRoots(OddCubic(1e-10), -1.0, 1.0, o);
  EXPECT_TRUE(c.certified());
  ASSERT_EQ(c.roots.size(), 3u);
  EXPECT_TRUE(c.roots[0].enclosure.contains(-1e-5));
  EXPECT_EQ(c.roots[1].value, 0.0);
  EXPECT_TRUE(c.roots[1].isolated);
  EXPECT_TRUE(c.roots[2].enclosure.contains(1e-5));
  for (const CertifiedRoot& r : c.roots) EXPECT_LT(r.enclosure.width(), 1e-15);
}

// x^3 has a triple root at 0: no enclosure proves it isolated; it is listed, not lost, inside one
// small undecided cell, with nothing else listed.
TEST(CertifyRoots, ATripleRootOfAnOddFunctionIsListedAndNotIsolated) {
  CertifyOptions o;
  o.odd = true;
  const RootCertificate c = CertifyRoots(OddCubic(0.0), -3.0, 2.0, o);
  EXPECT_FALSE(c.certified());
  ASSERT_EQ(c.roots.size(), 1u);
  EXPECT_EQ(c.roots[0].value, 0.0);
  EXPECT_FALSE(c.roots[0].isolated);
  ASSERT_EQ(c.undecided.size(), 1u);
  EXPECT_TRUE(c.undecided[0].contains(0.0));
  EXPECT_LT(c.undecided[0].width(), 1e-4);
  EXPECT_LT(c.evaluations, 20000);
}

// The same triple root without the symmetry: bisection stops where f's enclosure hides f's change
// (not at min_cell, depth first, until max_cells runs out), and the rest of the range is decided.
TEST(CertifyRoots, BisectionStopsAtTheWidthWhereTheEnclosureHidesTheFunction) {
  const EnclosedFunction f = [](const Enclosure& e) {
    const Interval x = ToInterval(e) - 0.25;  // a triple root at 0.25, not at a cell boundary
    return TaylorEnclosure{ToEnclosure(x * x * x + 1e-18 * (x - x)), ToEnclosure(3.0 * x * x),
                           ToEnclosure(6.0 * x)};
  };
  const RootCertificate c = CertifyRoots(f, -1.0, 1.0);
  EXPECT_FALSE(c.certified());
  ASSERT_EQ(c.undecided.size(), 1u);
  EXPECT_TRUE(c.undecided[0].contains(0.25));
  EXPECT_LT(c.evaluations, 100000);
}

// A cell that could swallow the search gets only its share of max_cells: the other cells of the
// first partition are still decided.
TEST(CertifyRoots, OneCellCannotSwallowTheWholeBudget) {
  const EnclosedFunction f = [](const Enclosure& e) {  // one root, at 2
    const Interval x = ToInterval(e);
    return TaylorEnclosure{ToEnclosure(x - 2.0), ToEnclosure(Interval(1.0)), {0.0, 0.0}};
  };
  const EnclosedFunction dense = [&f](const Enclosure& e) {
    if (e.hi < 0.4 || e.lo > 0.6) return f(e);
    return TaylorEnclosure{{-1.0, 1.0}, {-1.0, 1.0}, {-1.0, 1.0}};  // open wherever it is asked
  };
  CertifyOptions o;
  o.initial_grid = 10;
  o.max_cells = 1000;
  const RootCertificate c = CertifyRoots(dense, 0.0, 3.0, o);
  ASSERT_EQ(c.roots.size(), 1u);
  EXPECT_TRUE(c.roots[0].enclosure.contains(2.0));
  ASSERT_FALSE(c.undecided.empty());
  for (const Enclosure& u : c.undecided) EXPECT_TRUE(u.lo >= 0.29 && u.hi <= 0.71) << u.lo;
}

// Paper preset, zeta 10, rho 0.2, PD with k2 = 0: the flat threshold k1* = 1.1450381679389312 is
// a pitchfork. Reference: tests/data/reference/scripts/certify/pitchfork_roots.py (mpmath at 50
// digits on G with the library's double coefficients): at k1* and k1*(1 - 3e-10) the only root
// near 0 is 0; at k1*(1 + 3e-10) the roots are 0 and +-3.1086864659621804007e-5.
// The work is bounded by evaluations, not timed (the old search took 25-115 s and millions of
// evaluations here; a bounded one takes a few thousand).
struct NearZero {
  std::vector<Equilibrium> roots;
  long evaluations;
};
NearZero EquilibriaNearZero(const Model& m, double k1) {
  const EquilibriaSummary s = FindEquilibria(m, Pd(k1, 0.0));
  NearZero out{{}, s.function_evaluations};
  for (const Equilibrium& e : s.equilibria) {
    if (std::fabs(e.alpha) < 0.1) out.roots.push_back(e);
  }
  return out;
}

TEST(CertifiedEquilibria, AtTheFlatPitchforkTheUprightIsListedAndNothingThatIsNotARoot) {
  const Model m(Params(10.0, 0.2), Preset::kPaper);
  ASSERT_EQ(K1Threshold(m), 1.1450381679389312);
  for (double k1 : {1.1450381679389312, 1.1450381675954198}) {
    SCOPED_TRACE(k1);
    const NearZero z = EquilibriaNearZero(m, k1);
    ASSERT_EQ(z.roots.size(), 1u);
    EXPECT_EQ(z.roots[0].alpha, 0.0);
    EXPECT_LT(z.evaluations, 100000);
  }
  // At k1* itself G'(0) = 9.8e-16 is below its enclosure's width: listed, marked undecided.
  const NearZero at = EquilibriaNearZero(m, 1.1450381679389312);
  EXPECT_FALSE(at.roots[0].certified);
  EXPECT_EQ(at.roots[0].type, EquilibriumType::kNonHyperbolic);
  EXPECT_TRUE(at.roots[0].enclosure.contains(0.0));
  EXPECT_LT(at.roots[0].enclosure.width(), 1e-4);
  // Below it 0 is a simple root, proved.
  EXPECT_TRUE(EquilibriaNearZero(m, 1.1450381675954198).roots[0].certified);
}

TEST(CertifiedEquilibria, JustPastTheFlatPitchforkItsThreeRootsAreCertifiedApart) {
  const Model m(Params(10.0, 0.2), Preset::kPaper);
  const NearZero z = EquilibriaNearZero(m, 1.1450381682824426);
  EXPECT_LT(z.evaluations, 100000);
  ASSERT_EQ(z.roots.size(), 3u);
  const double branch = 3.1086864659621804007e-5;
  EXPECT_TRUE(z.roots[0].enclosure.contains(-branch));
  EXPECT_EQ(z.roots[1].alpha, 0.0);
  EXPECT_TRUE(z.roots[2].enclosure.contains(branch));
  // |G'| = 7.2e-9 there and G's double rounding is about 1e-19, so no double-precision answer is
  // better than about 1.4e-11: the enclosures hold the reference, are 1e-9 wide at most (the three
  // roots 3.1e-5 apart), and the polished root is within that bound.
  for (const Equilibrium& e : z.roots) {
    EXPECT_TRUE(e.certified);
    EXPECT_LT(e.enclosure.width(), 1e-9);
    EXPECT_TRUE(e.enclosure.contains(e.alpha));
  }
  EXPECT_NEAR(z.roots[2].alpha, branch, 1.4e-11);
  EXPECT_NEAR(z.roots[0].alpha, -branch, 1.4e-11);
}

// Closer to k1* the side roots +-sqrt(-G'(0)/c) are narrower than G's enclosures can resolve: they
// lie in undecided cells and are listed there, uncertified, symmetric about 0 (pitchfork_roots.py's
// method at these k1: +-1.017668314358739e-7 and +-1.5723859304909465e-7).
TEST(CertifiedEquilibria, CloserToThePitchforkTheSideRootsAreListedSymmetricInTheirCells) {
  const Model m(Params(10.0, 0.2), Preset::kPaper);
  for (const auto& [k1, branch] : {std::pair{1.145038167938935, 1.017668314358739e-7},
                                   std::pair{1.14503816793894, 1.5723859304909465e-7}}) {
    SCOPED_TRACE(k1);
    const NearZero z = EquilibriaNearZero(m, k1);
    ASSERT_EQ(z.roots.size(), 3u);
    EXPECT_EQ(z.roots[1].alpha, 0.0);
    EXPECT_TRUE(z.roots[1].certified);
    EXPECT_EQ(z.roots[0].alpha, -z.roots[2].alpha);
    EXPECT_TRUE(z.roots[2].enclosure.contains(branch));
    EXPECT_TRUE(z.roots[0].enclosure.contains(-branch));
    EXPECT_FALSE(z.roots[2].certified);
  }
}

// A range with 0 at one end: the exact root 0 is listed, and nothing outside the range.
TEST(CertifiedEquilibria, AtThePitchforkARangeEndingAtZeroListsZeroAndNothingOutside) {
  const Model m(Params(10.0, 0.2), Preset::kPaper);
  EquilibriaOptions o;
  o.lo = 0.0;
  o.hi = 3.0;
  const EquilibriaSummary s = FindEquilibria(m, Pd(1.1450381679389312, 0.0), o);
  ASSERT_FALSE(s.equilibria.empty());
  EXPECT_EQ(s.equilibria[0].alpha, 0.0);
  for (const Equilibrium& e : s.equilibria) EXPECT_GE(e.alpha, 0.0);
  o.lo = -3.0;
  o.hi = 0.0;
  const EquilibriaSummary left = FindEquilibria(m, Pd(1.1450381679389312, 0.0), o);
  ASSERT_FALSE(left.equilibria.empty());
  EXPECT_EQ(left.equilibria.back().alpha, 0.0);
  for (const Equilibrium& e : left.equilibria) EXPECT_LE(e.alpha, 0.0);
}

// Soft ground, k1 = zeta / (2 rho) = 25: the blocked wheel's g = sin a - c_a k1 a with
// c_a k1 = 1 + 2.1e-17 (pitchfork_roots.py), whose only root is 0 (sin a < a for a > 0).
TEST(CertifiedEquilibria, AtTheBlockedWheelThresholdTheOnlyRootIsTheUpright) {
  const Model m(Params(10.0, 0.2), Preset::kPaper, Soft{0.1});
  const std::vector<BlockedEquilibrium> blocked = BlockedWheelEquilibria(m, Pd(25.0, 0.5));
  std::vector<double> near_zero;
  for (const BlockedEquilibrium& b : blocked) {
    if (std::fabs(b.alpha) < 0.1) near_zero.push_back(b.alpha);
  }
  ASSERT_EQ(near_zero.size(), 1u);
  EXPECT_EQ(near_zero[0], 0.0);
}

// Issue 11 (a): the incline fold (golden_smooth.json inclined_PD.P.k1_saddle_node.k1 =
// 1.1826397142731022) and k1 = 1.1826397143 just above it: the two roots born there are 1.34e-5
// apart with |G'| = 3.6e-5, which double precision can certify.
TEST(CertifiedEquilibria, TwoRootsJustAboveTheInclineFoldAreCertifiedApart) {
  const double fold = GoldenSmooth()["inclined_PD"]["P"]["k1_saddle_node"]["k1"];
  ASSERT_NEAR(fold, 1.1826397142731022, 1e-15);
  const Model m(kParams, Preset::kPaper, Incline{0.2});
  const EquilibriaSummary s = FindEquilibria(m, Pd(1.1826397143, 0.0));
  EXPECT_TRUE(s.certified);
  EXPECT_TRUE(s.undecided.empty());
  ASSERT_EQ(s.equilibria.size(), 3u);
  const Equilibrium &left = s.equilibria[1], &right = s.equilibria[2];
  EXPECT_NEAR(left.alpha, 0.441549, 1e-6);
  EXPECT_NEAR(right.alpha, 0.441563, 1e-6);
  EXPECT_TRUE(Disjoint(left.enclosure, right.enclosure));
  EXPECT_NEAR(std::fabs(left.stationary_slope), 3.6e-5, 0.1e-5);
  for (const Equilibrium& e : s.equilibria) {
    EXPECT_TRUE(e.certified);
    EXPECT_FALSE(e.tangent);
    EXPECT_TRUE(e.enclosure.contains(e.alpha));
  }
}

TEST(CertifiedEquilibria, AtTheFoldItselfTheDoubleRootIsUndecided) {
  const double fold = GoldenSmooth()["inclined_PD"]["P"]["k1_saddle_node"]["k1"];
  const double alpha_fold = GoldenSmooth()["inclined_PD"]["P"]["k1_saddle_node"]["alpha"];
  const Model m(kParams, Preset::kPaper, Incline{0.2});
  const EquilibriaSummary s = FindEquilibria(m, Pd(fold, 0.0));
  EXPECT_FALSE(s.certified);
  ASSERT_EQ(s.undecided.size(), 1u);
  EXPECT_TRUE(s.undecided[0].contains(alpha_fold));
  ASSERT_EQ(s.equilibria.size(), 2u);
  EXPECT_TRUE(s.equilibria[0].certified);
  EXPECT_TRUE(s.equilibria[1].tangent);
  EXPECT_FALSE(s.equilibria[1].certified);
}

// Issue 11 (d): every reference case certified, each enclosure holding the reference root.
void ExpectCertifiedAndEnclosing(const Model& m, double k1, const nlohmann::json& roots) {
  const EquilibriaSummary s = FindEquilibria(m, Pd(k1, 0.0));
  SCOPED_TRACE(::testing::Message() << ToString(m.preset()) << " k1 " << k1 << " eps " << m.eps());
  EXPECT_TRUE(s.certified);
  ASSERT_EQ(s.equilibria.size(), roots.size());
  for (size_t i = 0; i < roots.size(); ++i) {
    const double want = roots[i].is_object() ? roots[i]["alpha"].get<double>() : roots[i].get<double>();
    const Enclosure& e = s.equilibria[i].enclosure;
    EXPECT_TRUE(s.equilibria[i].certified);
    // The reference root is the exact one rounded: within an ulp of the enclosure.
    EXPECT_LE(e.lo, want + 1e-16 + 1e-16 * std::fabs(want)) << want;
    EXPECT_GE(e.hi, want - 1e-16 - 1e-16 * std::fabs(want)) << want;
    if (i > 0) {
      EXPECT_TRUE(Disjoint(s.equilibria[i - 1].enclosure, e));
    }
  }
}

TEST(CertifiedEquilibria, EveryReferenceCaseIsCertifiedWithEnclosuresHoldingTheRoots) {
  int cases = 0;
  for (const char* name : {"P", "A", "B"}) {
    for (const auto& c : GoldenSmooth()["horizontal_PD"][name]["cases"]) {
      ExpectCertifiedAndEnclosing(Model(kParams, PresetOfReference(name)), c["k1"], c["equilibria"]);
      ++cases;
    }
    const auto& inclined = GoldenSmooth()["inclined_PD"][name];
    for (const auto& c : inclined["cases"]) {
      ExpectCertifiedAndEnclosing(Model(kParams, PresetOfReference(name), Incline{inclined["eps"]}),
                                  c["k1"], c["equilibria"]);
      ++cases;
    }
  }
  for (const char* name : {"P", "B"}) {
    const auto& table = GoldenSmooth()["eps_table_k1_1p5"][name];
    for (const auto& row : table["rows"]) {
      ExpectCertifiedAndEnclosing(Model(kParams, PresetOfReference(name), Incline{row["eps"]}),
                                  table["k1"], row["equilibria"]);
      ++cases;
    }
  }
  EXPECT_GT(cases, 20);
}

}  // namespace
}  // namespace wip
