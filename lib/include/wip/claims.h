// The paper's claims, each a computation: a predicate over the study's computed results that
// returns its verdict and the numbers it was decided from, or "does not apply" where the claim's
// premise fails at the study's parameters. No verdict is typed in; no claim is evidenced by the
// code that defines it.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wip/enum_names.h"
#include "wip/control.h"
#include "wip/params.h"
#include "wip/separatrix.h"
#include "wip/soft.h"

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
  std::vector<ClaimNumber> evidence;
};

// What the claims read: the study's parameters, and the results of the report's sections that
// are too costly to compute twice (the soft-ground runs). Everything else a claim needs is
// computed from these by the library.
struct ClaimInputs {
  Params params{10.0, 0.2};
  double k1 = kPaperPdGains.k1, k2 = kPaperPdGains.k2, eps = 0.2;  // [phase_plane], [incline]
  std::array<double, 3> pid_gains = PidTriple(kPaperPidGains);     // [pid]
  std::array<double, 3> soft_pid_gains = PidTriple(kPaperPidGains);
  double nu_pid = 0.1;
  bool soft_computed = false;              // the soft-ground results below were computed
  Preset soft_preset = Preset::kPaper;     // the preset the soft-ground results are for
  double soft_gain_scale = 1.0;            // its gains are the study's times this
  SeparatrixSummary incline_loop;          // paper, incline eps, k1, k2 = 0 flow
  // PD on soft ground: the end of the run and (tau, beta) on the window of the linear-fit claim.
  double soft_pd_alpha_dot_final = 0.0;
  int soft_pd_final_mode = 0;       // sgn beta' of the slip branch at the end, 0 in stick
  double soft_pd_beta_ddot = 0.0;   // on that slip branch (0 in stick: the wheel is held)
  std::vector<std::pair<double, double>> soft_pd_beta_window;
  // PID on soft ground.
  InclusionCheck inclusion;
  CycleSummary cycle;
};

std::vector<Claim> EvaluateClaims(const ClaimInputs& inputs);

}  // namespace wip
