// Certified roots (certify.h) and the certified equilibria built on them (equilibria.h).
#include "wip/certify.h"

#include <cmath>

#include "test_utilities/controllers.h"
#include "test_utilities/golden.h"
#include "test_utilities/matchers.h"
#include "test_utilities/reference.h"
#include "wip/equilibria.h"
#include "wip/interval.h"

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
