// Every enum's {value, name} table (enum_names.h): names unique, each parses back to its value,
// ToString never falls back to "?", and an unknown name is refused with the whole allowed list.
#include "wip/enum_names.h"

#include <set>
#include <string>

#include <gtest/gtest.h>

#include "test_utilities/matchers.h"
#include "wip/claims.h"
#include "wip/continuation.h"
#include "wip/digital_parameter.h"
#include "wip/ensemble.h"
#include "wip/classify.h"
#include "wip/model.h"
#include "wip/parameter.h"
#include "wip/report.h"
#include "wip/separatrix.h"
#include "wip/simulate.h"
#include "wip/soft_cycle.h"
#include "wip/soft_simulate.h"
#include "wip/stability_map.h"
#include "wip/sweep.h"
#include "wip/symbolic.h"
#include "wip/tuning.h"

namespace wip {
namespace {

template <typename E, std::size_t N>
void ExpectRoundTrip(const EnumName<E> (&table)[N]) {
  std::set<std::string_view> names;
  for (const EnumName<E>& e : table) {
    EXPECT_TRUE(names.insert(e.name).second) << "duplicate name " << e.name;
    EXPECT_EQ(ValueIn(table, "field", e.name), e.value) << e.name;
    EXPECT_EQ(ToString(e.value), NameIn(table, e.value));  // the first name; later ones alias it
    EXPECT_NE(NameIn(table, e.value), "?");
  }
  EXPECT_INVALID_ARGUMENT(ValueIn(table, "field", "no-such-name"), "field",
                          "'no-such-name' is unknown", AllowedNames(table));
}

TEST(EnumNames, EveryTableRoundTripsAndRefusesAnUnknownNameWithItsAllowedList) {
  ExpectRoundTrip(kPresetNames);
  ExpectRoundTrip(kMethodNames);
  ExpectRoundTrip(kEquationsNames);
  ExpectRoundTrip(kEventKindNames);
  ExpectRoundTrip(kTerminationNames);
  ExpectRoundTrip(kFateNames);
  ExpectRoundTrip(kSoftMethodNames);
  ExpectRoundTrip(kSweepQuantityNames);
  ExpectRoundTrip(kMapMetricNames);
  ExpectRoundTrip(kTuneObjectiveNames);
  ExpectRoundTrip(kEquilibriumTypeNames);
  ExpectRoundTrip(kSeparatrixKindNames);
  ExpectRoundTrip(kClaimVerdictNames);
  ExpectRoundTrip(kVerdictNames);
  ExpectRoundTrip(kParameterNames);
  ExpectRoundTrip(kSurfaceKindNames);
  ExpectRoundTrip(kNoiseStatusNames);
  ExpectRoundTrip(kTunePhaseNames);
  ExpectRoundTrip(kTuneTerminationNames);
  ExpectRoundTrip(kTuneStatusNames);
  ExpectRoundTrip(kPdfStatusNames);
  ExpectRoundTrip(kPaperReferenceNames);
  ExpectRoundTrip(kGainCaseNames);
  ExpectRoundTrip(kContinuationStartNames);
  ExpectRoundTrip(kSpecialKindNames);
  ExpectRoundTrip(kCurveKindNames);
}

// CLI.md names the lanes "ensemble" (issue 30, fuzz: basin refused it); "simd" is still accepted.
TEST(EnumNames, TheContractsEngineNameIsPrintedAndTheOldOneAccepted) {
  ExpectRoundTrip(kEngineNames);
  EXPECT_EQ(ValueIn(kEngineNames, "engine", "ensemble"), Engine::kSimd);
  EXPECT_EQ(ValueIn(kEngineNames, "engine", "simd"), Engine::kSimd);
  EXPECT_EQ(ToString(Engine::kSimd), "ensemble");
  EXPECT_INVALID_ARGUMENT(ValueIn(kEngineNames, "engine", "gpu"), "engine",
                          "allowed ensemble, scalar, simd");
}

TEST(EnumNames, ASurfaceIsNamedByTheKindOfItsVariantAlternative) {
  EXPECT_EQ(KindOf(Surface{Incline{0.1}}), SurfaceKind::kIncline);
  EXPECT_EQ(SurfaceName(Soft{0.1}), "soft");
  EXPECT_EQ(SurfaceName(BumpsCurve(0.1, 1.0)), "curve");
  EXPECT_EQ(AllowedNames(kSurfaceKindNames, " | "), "flat | incline | soft | curve");
}

TEST(EnumNames, TheGainAndFoldSubsetsNameTheirParametersAsTheWholeTableDoes) {
  for (const auto& e : kGainNames) EXPECT_EQ(ToString(e.value), e.name);
  for (const auto& e : kFoldParameterNames) EXPECT_EQ(ToString(e.value), e.name);
  EXPECT_TRUE(IsGain(Parameter::kH0));
  EXPECT_FALSE(IsGain(Parameter::kEps));
  EXPECT_TRUE(EntersStationaryFunction(Parameter::kRho));
  EXPECT_FALSE(EntersStationaryFunction(Parameter::kK2));
  EXPECT_FALSE(EntersStationaryFunction(Parameter::kK3));
}

TEST(EnumNames, EveryParameterReadsBackTheValueApplied) {
  for (const auto& e : kParameterNames) {
    Model m(Params(10.0, 0.2), Preset::kPaper);
    Controller c;
    DigitalController d;  // the digital loop's parameters live in it (digital_parameter.h)
    d.sample_period = 0.9;
    const double value = e.value == Parameter::kEps ? 0.3 : 0.7;
    Apply(e.value, value, &m, &c, &d);
    EXPECT_EQ(Get(e.value, m, c, d), value) << e.name;
    RequireParameterValue(e.value, std::string(e.name), value);  // inside every domain
  }
}

TEST(EnumNames, HelpListsUseTheGivenSeparator) {
  EXPECT_EQ(AllowedNames(kEquationsNames, " | "), "full | reduced");
  EXPECT_EQ(AllowedNames(kGainNames), "k1, k2, k3, h0");
}

}  // namespace
}  // namespace wip
