// The paper's claims, each a computation: a predicate over the study's computed results
// (study_results.h) that returns its verdict and the numbers it was decided from, or "does not
// apply" where the claim's premise fails at the study's parameters. No verdict is typed in; no
// claim is evidenced by the code that defines it.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "wip/enum_names.h"

namespace wip {

enum class ClaimVerdict { kCorrect, kWrong, kDoesNotApply };
inline constexpr EnumName<ClaimVerdict> kClaimVerdictNames[] = {
    {ClaimVerdict::kCorrect, "correct"},
    {ClaimVerdict::kWrong, "wrong"},
    {ClaimVerdict::kDoesNotApply, "does not apply"},
};
std::string_view ToString(ClaimVerdict verdict);  // correct, wrong, does not apply

// One number behind a verdict: its name in CSV and in LaTeX mathematics, and its value.
struct ClaimNumber {
  std::string name;      // e.g. k1_threshold
  std::string name_tex;  // e.g. k_1^*
  double value = 0.0;
};

struct Claim {
  std::string id;            // stable key of claims.csv
  std::string statement;     // the paper's claim, LaTeX text
  ClaimVerdict verdict = ClaimVerdict::kDoesNotApply;
  std::string qualifier;     // a computed refinement: "sign", "factor 2", "for the physics", ...
  std::string reason;        // the comparison that decided it, LaTeX text
  std::vector<ClaimNumber> evidence;  // only numbers computed for this study, never a default
};

struct StudyResults;  // study_results.h

// The claims of the paper, each from the study's parameters (results.study) and what the report's
// sections computed: the model's thresholds, the paper's incline loop, the soft-ground runs (a
// soft claim does not apply without results.soft; a run that falls gives the verdict the fall
// calls for, or none, and only its fall time as evidence), and the flat equilibria and PID conditions
// where a section has them at the claim's preset and gains (else the claim computes them). A
// renamed result is a compile error here, never a silent NaN.
std::vector<Claim> EvaluateClaims(const StudyResults& results);

}  // namespace wip
