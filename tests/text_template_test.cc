// Named-placeholder templates (text_template.h): a placeholder without a value, or a value without
// a placeholder, is an error naming it, never an empty string; the report's compiled-in templates
// all parse.
#include "wip/text_template.h"

#include <stdexcept>
#include <algorithm>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace wip {
namespace {

using ::testing::HasSubstr;

// The message of the std::logic_error that `f` throws ("" when it throws none).
template <typename F>
std::string LogicError(F f) {
  try {
    f();
  } catch (const std::logic_error& e) {
    return e.what();
  }
  return "";
}

TEST(FillTemplate, ReplacesEachPlaceholderByItsValueOnce) {
  EXPECT_EQ(FillTemplate("$k_1=@{k1}$, again @{k1}; {\\#} stays", {{"k1", "1.5"}}, "t"),
            "$k_1=1.5$, again 1.5; {\\#} stays");
  // A value is not scanned again: a value holding "@{x}" is text.
  EXPECT_EQ(FillTemplate("@{a}", {{"a", "@{b}"}}, "t"), "@{b}");
  EXPECT_EQ(FillTemplate("no placeholder", {}, "t"), "no placeholder");
}

TEST(FillTemplate, APlaceholderWithoutAValueIsAnErrorNamingIt) {
  const std::string what = LogicError([] { FillTemplate("area @{area}, level @{level}", {{"area", "1"}}, "flat.tex"); });
  EXPECT_THAT(what, HasSubstr("flat.tex"));
  EXPECT_THAT(what, HasSubstr("@{level} has no value"));
}

TEST(FillTemplate, AValueThatFillsNoPlaceholderIsAnError) {
  // A renamed placeholder: the renderer's value no longer fills anything.
  const std::string what = LogicError([] { FillTemplate("area @{loop_area}", {{"loop_area", "1"}, {"area", "1"}}, "t"); });
  EXPECT_THAT(what, HasSubstr("value 'area' fills no placeholder"));
  EXPECT_THAT(LogicError([] { FillTemplate("@{a}", {{"a", "1"}, {"a", "2"}}, "t"); }), HasSubstr("given twice"));
  EXPECT_THAT(LogicError([] { FillTemplate("@{a", {{"a", "1"}}, "t"); }), HasSubstr("unclosed"));
}

TEST(ParseTemplateBlocks, SplitsNamedBlocksDropsCommentsAndJoinsLines) {
  const auto blocks = ParseTemplateBlocks("@# a comment\n@@ row\n@{a} & @{b}\\\\\n@# between\n@@ cell\n & @{x}@-\n@@ two\nx@-\ny\n", "t");
  ASSERT_EQ(blocks.size(), 3u);
  EXPECT_EQ(blocks.at("row"), "@{a} & @{b}\\\\\n");
  EXPECT_EQ(blocks.at("cell"), " & @{x}");
  EXPECT_EQ(blocks.at("two"), "xy\n");
}

TEST(ParseTemplateBlocks, MalformedTemplatesAreErrorsNamingTheLine) {
  EXPECT_THAT(LogicError([] { ParseTemplateBlocks("text\n@@ a\n", "t.tex"); }), HasSubstr("t.tex:1: text before"));
  EXPECT_THAT(LogicError([] { ParseTemplateBlocks("@@ a\nx\n@@ a\n", "t.tex"); }), HasSubstr("t.tex:3: block 'a' is defined twice"));
  EXPECT_THAT(LogicError([] { ParseTemplateBlocks("@@ a\nmail@host\n", "t.tex"); }), HasSubstr("t.tex:2: stray '@'"));
  EXPECT_THAT(LogicError([] { ParseTemplateBlocks("@@ a\n@{bad name}\n", "t.tex"); }), HasSubstr("bad placeholder"));
  EXPECT_THAT(LogicError([] { ParseTemplateBlocks("@@\n", "t.tex"); }), HasSubstr("bad block line"));
}

TEST(ReportTemplate, EveryCompiledInTemplateParsesAndUnknownNamesAreErrors) {
  const std::vector<std::string> files = ReportTemplateFiles();
  for (const char* name : {"document", "model", "flat", "incline", "pid", "soft", "physical", "tuning",
                           "errata", "claims", "derivation"}) {
    EXPECT_NE(std::find(files.begin(), files.end(), name), files.end()) << name;
  }
  EXPECT_EQ(ReportTemplate("document", "preset", {{"name", "paper"}}), "\\texttt{paper}");
  EXPECT_THAT(LogicError([] { ReportTemplate("flat", "no_such_block"); }), HasSubstr("flat.tex has no block 'no_such_block'"));
  EXPECT_THAT(LogicError([] { ReportTemplate("nofile", "section"); }), HasSubstr("no template file"));
  // The section's placeholders must all be given.
  EXPECT_THAT(LogicError([] { ReportTemplate("model", "section"); }), HasSubstr("@{rows} has no value"));
}

}  // namespace
}  // namespace wip
