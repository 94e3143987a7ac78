// Mentions in library messages (field_mention.h): a field alone, set to names or to a number, an
// analysis, and mentions given together, each in the library's own dialect (what()) and spelled by
// a face; the faces' own spellings are asserted in cli_test.cc (--surface soft) and
// python/tests/test_messages.py (surface='soft').
#include "wip/field_mention.h"

#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_utilities/matchers.h"
#include "wip/basin.h"
#include "wip/continuation.h"
#include "wip/equilibria.h"
#include "wip/model.h"
#include "wip/model_choice.h"

namespace wip {
namespace {

// A face that spells fields as flags and analyses as subcommands, as analysis/common.cc does.
std::string Flags(const Mention& m) {
  if (m.kind == Mention::Kind::kAnalysis) return "wip " + m.name;
  if (m.kind == Mention::Kind::kJoin) return " ";
  return AsFlagText("--" + m.name, m);
}
// A face that spells fields as keywords and analyses as calls, as python/src/module.cc does.
std::string Keywords(const Mention& m) {
  if (m.kind == Mention::Kind::kAnalysis) return "wip." + m.name + "()";
  if (m.kind == Mention::Kind::kJoin) return ", ";
  return AsKeywordText(m.name, m);
}

TEST(FieldMention, EachKindReadsInEachDialect) {
  const std::string marked = "allowed " + FieldMention("surface", {"flat", "incline", "soft"}) +
                             ", a larger " + FieldMention("step") + ", " +
                             Together({FieldMention("param2", {"NAME2"}), NumberMention("from2", "X2")}) +
                             " or " + AnalysisMention("cycle");
  EXPECT_EQ(PlainText(marked),
            "allowed surface = flat, incline or soft, a larger step, param2 = NAME2, from2 = X2 or cycle");
  EXPECT_EQ(SpelledText(marked, Flags),
            "allowed --surface flat, incline or soft, a larger --step, --param2 NAME2 --from2 X2 or "
            "wip cycle");
  EXPECT_EQ(SpelledText(marked, Keywords),
            "allowed surface='flat', 'incline' or 'soft', a larger step, param2='NAME2', from2=X2 or "
            "wip.cycle()");
  EXPECT_EQ(PlainText("no mention here"), "no mention here");
}

TEST(FieldMention, AChoiceKeepsItsMentionsAndEscapesTheRest) {
  const invalid_choice e("data", "a\nb: allowed " + FieldMention("params", {"robot.toml"}));
  EXPECT_EQ(std::string(e.what()), "a\\x0ab: allowed params = robot.toml");
  EXPECT_EQ(SpelledMessage(e, Flags), "a\\x0ab: allowed --params robot.toml");
  EXPECT_EQ(SpelledMessage(e, Keywords), "a\\x0ab: allowed params='robot.toml'");
  // Carried as marked text (an MPI rank's refusal) and thrown again: the same in each dialect.
  const invalid_choice again("data", MarkedMessage(e));
  EXPECT_EQ(SpelledMessage(again, Keywords), SpelledMessage(e, Keywords));
  EXPECT_EQ(std::string(again.what()), std::string(e.what()));
  // A plain invalid_argument is its what() in every dialect.
  const invalid_argument plain("zeta", "zeta = -1 is out of range: allowed (0, inf)");
  EXPECT_EQ(SpelledMessage(plain, Keywords), plain.what());
}

// The message of `statement`'s invalid_argument spelled by `spell` ("" where none is thrown).
template <typename F>
std::string Refusal(F&& statement, const Spelling& spell) {
  try {
    statement();
  } catch (const invalid_argument& e) {
    return SpelledMessage(e, spell);
  }
  return "";
}

// The library's messages that name fields, in both dialects: neither shows the other's spelling.
TEST(FieldMention, LibraryMessagesReadInBothDialects) {
  const Params p(10.0, 0.2);
  const Model curve(p, Preset::kPaper, ParseCurve("bumps:0.05,0.3"));
  const auto equilibria = [&] { FindEquilibria(curve, ControllerWith({1.5, 0.05, 0.0, 0.0}), {}); };
  EXPECT_EQ(Refusal(equilibria, Flags),
            "equilibria of the reduced flow need a straight path: allowed --surface flat, incline or "
            "soft (on a curve: wip uneven, the rest points of a bumpy path)");
  EXPECT_EQ(Refusal(equilibria, Keywords),
            "equilibria of the reduced flow need a straight path: allowed surface='flat', 'incline' "
            "or 'soft' (on a curve: wip.uneven(), the rest points of a bumpy path)");
  ModelChoice eps;
  eps.eps = 0.1;
  const auto resolve = [&] { Resolve(eps, GainCase::kPid); };
  EXPECT_EQ(Refusal(resolve, Flags),
            "eps is given but --surface flat does not use it: allowed only with --surface incline");
  EXPECT_EQ(Refusal(resolve, Keywords),
            "eps is given but surface='flat' does not use it: allowed only with surface='incline'");
  ContinuationOptions o;
  o.parameter = Parameter::kK3;
  o.from = 0.05;
  o.to = 1.0;
  o.start = ContinuationStart::kFold;
  const auto fold = [&] { o.Validate(); };
  EXPECT_EQ(Refusal(fold, Flags),
            "start = fold continues a curve in two parameters: allowed --param2 NAME2 --from2 X2 "
            "--to2 Y2");
  EXPECT_EQ(Refusal(fold, Keywords),
            "start = fold continues a curve in two parameters: allowed param2='NAME2', from2=X2, "
            "to2=Y2");
}

// A summary's explanation keeps its mentions for each face (basin.h exact_message).
TEST(FieldMention, TheExactBasinsReasonNamesTheSurfaceField) {
  const Model soft(Params(10.0, 0.2), Preset::kPaper, Soft{0.1});
  BasinOptions o;
  const ExactBasinSummary e = ExactBasin(soft, ControllerWith({1.5, 0.05, 0.0, 0.0}), o);
  ASSERT_FALSE(e.closed);
  EXPECT_EQ(PlainText(e.message),
            "the planar reduced flow needs a straight rigid path: allowed surface = flat or incline");
  EXPECT_EQ(SpelledText(e.message, Flags),
            "the planar reduced flow needs a straight rigid path: allowed --surface flat or incline");
  EXPECT_EQ(SpelledText(e.message, Keywords),
            "the planar reduced flow needs a straight rigid path: allowed surface='flat' or 'incline'");
}

}  // namespace
}  // namespace wip
