// The paper's claims as computations (claims.h): each claim's verdict at a study where its premise
// holds and at one where it fails, against verdicts this file derives by hand or copies from the
// reference files (tests/data/reference/, copied from the project's shared reference set; each
// value names its file and field). No expected verdict is read off the code under test.
#include "wip/claims.h"

#include <cmath>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "test_utilities/controllers.h"
#include "test_utilities/golden.h"
#include "test_utilities/reference.h"
#include "wip/report.h"
#include "wip/separatrix.h"
#include "wip/study.h"
#include "wip/study_results.h"

namespace wip {
namespace {

namespace fs = std::filesystem;
using testing::GoldenSmooth;
using testing::GoldenSoft;

struct Row {
  std::string verdict, qualifier;
  std::map<std::string, double> numbers;
};

// claims.csv: comment lines, a header "id,claim,verdict,qualifier,evidence", evidence "n=v n=v".
std::map<std::string, Row> ReadClaims(const fs::path& file) {
  std::ifstream in(file);
  std::map<std::string, Row> rows;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      EXPECT_EQ(line, "id,claim,verdict,qualifier,evidence");
      header = false;
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (cells.size() == 4) cells.push_back("");
    EXPECT_EQ(cells.size(), 5u) << line;
    if (cells.size() != 5) continue;
    Row r{cells[2], cells[3], {}};
    std::stringstream ev(cells[4]);
    std::string item;
    while (ev >> item) {
      const auto eq = item.find('=');
      const std::string value = item.substr(eq + 1);  // "none": not computed (io.h kNone)
      r.numbers[item.substr(0, eq)] = value == "none" ? std::nan("") : std::stod(value);
    }
    rows[cells[0]] = r;
  }
  return rows;
}

// The report of a study (no PDF, no tuning) with the given presets, the first the main one (the
// soft-ground runs' preset), and its claims.csv.
std::map<std::string, Row> ClaimsOf(Study study, const std::string& name,
                                    std::vector<Preset> presets = {Preset::kPaper}) {
  study.tuning = false;
  study.presets = std::move(presets);
  study.map_points = 11;
  study.eps_table = {0.2};
  study.source = name + ".toml";
  const fs::path dir = fs::temp_directory_path() / ("wip_claims_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  ReportOptions o;
  o.out_dir = dir.string();
  o.pdf = false;
  WriteReport(study, o);
  auto rows = ReadClaims(dir / "claims.csv");
  EXPECT_EQ(rows.size(), 14u);
  fs::remove_all(dir);
  return rows;
}

// The evidence names of a row, sorted.
std::vector<std::string> Names(const Row& r) {
  std::vector<std::string> v;
  for (const auto& [name, value] : r.numbers) v.push_back(name);
  return v;
}
using Names_ = std::vector<std::string>;

// The paper preset's S = p + q = 1/rho + (zeta + 2) rho / zeta (ERRATA.md, model P).
double PaperS(double zeta, double rho) { return 1.0 / rho + (zeta + 2.0) * rho / zeta; }

// The PID claim: wrong with a counterexample strictly between the two bounds, or "does not apply"
// where the bounds agree; the bounds derived here by hand (ERRATA.md row 51).
void ExpectPidVerdict(const Row& r, double zeta, double rho, double k1, double k2) {
  const double S = PaperS(zeta, rho), exact = k2 * (k1 * S - zeta / 2 - 1), paper = k2 * S;
  EXPECT_NEAR(r.numbers.at("k3_max_exact"), exact, 1e-12);
  EXPECT_NEAR(r.numbers.at("k3_max_paper"), paper, 1e-12);
  if (std::fabs(exact - paper) <= 1e-9 * std::max(1.0, std::fabs(paper))) {
    EXPECT_EQ(r.verdict, "does not apply");
    EXPECT_EQ(r.numbers.count("k3_counterexample"), 0u);
  } else {
    EXPECT_EQ(r.verdict, "wrong");
    const double k3 = r.numbers.at("k3_counterexample");
    EXPECT_GT(k3, std::min(exact, paper));
    EXPECT_LT(k3, std::max(exact, paper));
  }
}

// Every claim but the PID one at the paper's zeta, rho and gains, from the reference files.
void ExpectPaperVerdicts(const std::map<std::string, Row>& c) {
  // ERRATA row 25: the printed threshold is right (golden_smooth.json horizontal_PD.P.k1_threshold).
  EXPECT_EQ(c.at("flat_three_equilibria").verdict, "correct");
  EXPECT_NEAR(c.at("flat_three_equilibria").numbers.at("k1_threshold"), reference::kPaperK1Threshold, 1e-12);
  // k2 = 0.05 > 0 damps the upright: golden_smooth.json classifies it a stable focus, no centre.
  EXPECT_EQ(c.at("center_for_k2").verdict, "wrong");
  EXPECT_EQ(c.at("center_for_k2").qualifier, "stable focus");
  // ERRATA row 16: the printed alpha_s has the wrong sign (paper_printed_formula_alpha_s, P_alpha_s).
  EXPECT_EQ(c.at("alpha_s_sign").verdict, "wrong");
  EXPECT_EQ(c.at("alpha_s_sign").qualifier, "sign");
  EXPECT_NEAR(c.at("alpha_s_sign").numbers.at("root"), reference::kPaperAlphaS, 1e-12);
  // ERRATA row 41: beta'' = 0.2614978229791054 at (alpha_0, 0) (inclined_PD.P betaddot_at_center).
  EXPECT_EQ(c.at("theorem_3").verdict, "wrong");
  EXPECT_NEAR(c.at("theorem_3").numbers.at("beta_ddot"), 0.2614978229791054, 1e-9);
  // ERRATA row 38: eps = 0.2 > 0 has the homoclinic loop, area 0.7804679904; k2 = 0.05 > 0 catches.
  EXPECT_EQ(c.at("loop_bounds_caught").verdict, "correct");
  EXPECT_NEAR(c.at("loop_bounds_caught").numbers.at("area"), 0.7804679903829641, 1e-8);
  // ERRATA row 25: physical needs k1 > 4.8387 (horizontal_PD.A.k1_threshold): 1.5 does not do.
  EXPECT_EQ(c.at("k1_stabilises_physical").verdict, "wrong");
  EXPECT_EQ(c.at("k1_stabilises_physical").qualifier, "for the physics");
  EXPECT_NEAR(c.at("k1_stabilises_physical").numbers.at("k1_threshold_physical"),
              reference::kPhysicalK1Threshold, 1e-12);
  // SOFT.md 3(a): alpha settles at alpha_0^- while the wheel accelerates (golden_soft.json
  // pd.betaddot_branch_minus_formula).
  EXPECT_EQ(c.at("soft_pd").verdict, "correct");
  EXPECT_NEAR(c.at("soft_pd").numbers.at("beta_ddot"), GoldenSoft()["pd"]["betaddot_branch_minus_formula"].get<double>(), 1e-9);
  EXPECT_EQ(c.at("soft_pd").numbers.count("tau_fall"), 0u);
  // SOFT.md D9: beta is quadratic, no line fits it.
  EXPECT_EQ(c.at("beta_linear").verdict, "wrong");
  // golden_soft.json blocked_wheel "alpha=0 stable iff k1 >": correct 25, paper 50.
  const auto& blocked = GoldenSoft()["blocked_wheel"]["alpha=0 stable iff k1 >"];
  EXPECT_EQ(c.at("blocked_wheel_threshold").verdict, "wrong");
  EXPECT_EQ(c.at("blocked_wheel_threshold").qualifier, "factor 2");
  EXPECT_NEAR(c.at("blocked_wheel_threshold").numbers.at("threshold"), blocked["correct"].get<double>(), 1e-9);
  EXPECT_NEAR(c.at("blocked_wheel_threshold").numbers.at("printed"), blocked["paper"].get<double>(), 1e-12);
  // ERRATA row 45: the printed A^+ is right for the paper's model, +-0.1908396947 at nu = 0.1,
  // k3 = 0.05 (golden_soft.json pid.analytic.A_plus); the stick alpha'' there is -3.8e-4 != 0.
  const auto& pid = GoldenSoft()["pid"]["analytic"];
  EXPECT_EQ(c.at("a_plus").verdict, "correct");
  EXPECT_NEAR(c.at("a_plus").numbers.at("A_plus_printed"), 0.1908396947, 1e-10);
  EXPECT_NEAR(c.at("a_plus").numbers.at("A_plus_root"), pid["A_plus"].get<double>(), 1e-12);
  EXPECT_EQ(c.at("a_plus_stationary").verdict, "wrong");
  EXPECT_NEAR(c.at("a_plus_stationary").numbers.at("stick_alpha_ddot"), pid["stick_alphaddot_at_Aplus"].get<double>(), 1e-12);
  // golden_soft.json pid.exact.IC1_bd0: the exact (noise-free) solution switches, periodically,
  // period 1925.1868606790729, |alpha| <= 0.054958548851730335 (cycle_ranges.alpha).
  const auto& exact = GoldenSoft()["pid"]["exact"]["IC1_bd0"];
  EXPECT_EQ(c.at("switching_random").verdict, "wrong");
  EXPECT_NEAR(c.at("switching_random").numbers.at("period"), exact["period"].get<double>(), 1e-4);
  // SOFT.md section 5: right in substance, a cycle that never comes to rest.
  EXPECT_EQ(c.at("pid_soft").verdict, "correct");
  EXPECT_NEAR(c.at("pid_soft").numbers.at("alpha_max"), exact["cycle_ranges"]["alpha"][1].get<double>(), 1e-6);
  EXPECT_EQ(c.at("pid_soft").numbers.count("tau_fall"), 0u);
}

TEST(Claims, PaperStudyVerdictsFollowTheReferences) {
  const auto c = ClaimsOf(PaperStudy(), "paper");
  ExpectPaperVerdicts(c);
  ExpectPidVerdict(c.at("pid_condition"), reference::kZeta, reference::kRho, 1.5, 0.2);
}

TEST(Claims, AtZetaOneHalfThePhysicalPresetIsStabilisedByThePapersGain) {
  Study s = PaperStudy();
  s.zeta = 0.5;
  const auto c = ClaimsOf(s, "zeta-half");
  // Hand derivation: physical k1* = 2.5 / (2 (1 + 2.5 * 0.2 / 0.5)) = 0.625 < 1.5, and k2 > 0.
  EXPECT_EQ(c.at("k1_stabilises_physical").verdict, "correct");
  EXPECT_EQ(c.at("k1_stabilises_physical").qualifier, "");
  EXPECT_NEAR(c.at("k1_stabilises_physical").numbers.at("k1_threshold_physical"), 0.625, 1e-12);
  // S = 1/0.2 + 2.5 * 0.2 / 0.5 = 6: exact k3 < 0.2 (1.5 * 6 - 1.25) = 1.55, paper k3 < 1.2.
  ExpectPidVerdict(c.at("pid_condition"), 0.5, 0.2, 1.5, 0.2);
  EXPECT_NEAR(c.at("pid_condition").numbers.at("k3_max_exact"), 1.55, 1e-12);
  // The blocked upright: alpha'' = sin a - (2 rho / zeta) k1 a, stable iff k1 > zeta/(2 rho) = 1.25.
  EXPECT_EQ(c.at("blocked_wheel_threshold").verdict, "wrong");
  EXPECT_NEAR(c.at("blocked_wheel_threshold").numbers.at("threshold"), 1.25, 1e-9);
  EXPECT_EQ(c.at("center_for_k2").verdict, "wrong");
  EXPECT_EQ(c.at("alpha_s_sign").qualifier, "sign");
  EXPECT_EQ(c.at("flat_three_equilibria").verdict, "correct");
  EXPECT_NEAR(c.at("flat_three_equilibria").numbers.at("k1_threshold"), 2.5 / (2 * PaperS(0.5, 0.2)), 1e-12);
}

TEST(Claims, WhereThePapersPidBoundEqualsTheExactOneTheClaimDoesNotApply) {
  // k1 = 1 + (zeta/2 + 1)/S = 1 + 6/5.24 = 2.1450381679: k2 S = k2 (k1 S - zeta/2 - 1).
  Study s = PaperStudy();
  s.pid_gains = {2.1450381679, 0.2, 0.05};
  const auto c = ClaimsOf(s, "pid-bounds-agree");
  ExpectPidVerdict(c.at("pid_condition"), reference::kZeta, reference::kRho, 2.1450381679, 0.2);
  EXPECT_EQ(c.at("pid_condition").verdict, "does not apply");
  ExpectPaperVerdicts(c);  // the other claims do not read [pid]
}

// rho = 1.5: S = 1/1.5 + 12 * 1.5 / 10 = 37/15. The PD's k1 = 1.5 is below the flat threshold
// (zeta + 2)/(2 S) = 90/37 = 2.43, and k1 S - zeta/2 - 1 = 3.7 - 6 < 0 leaves no stable k3 > 0
// (ERRATA.md rows 25, 51: k3_max = 0.2 (3.7 - 6) = -0.46). The blocked wheel needs k1 > zeta/(2 rho)
// = 10/3 (SOFT.md D3), and on a slip branch the linearization is the flat one (SOFT.md: pid.analytic
// slip_char_roots are ERRATA row 50's roots): neither the PD nor the PID holds the robot up on
// soft ground, and both runs fall.
TEST(Claims, AtRhoOneAndAHalfTheSoftRunsFallAndTheClaimsOnThemSaySo) {
  Study s = PaperStudy();
  s.rho = 1.5;
  const auto c = ClaimsOf(s, "rho-1.5");
  // A fall supports "the PID cannot stabilise", and nothing of a cycle is evidence.
  EXPECT_EQ(c.at("pid_soft").verdict, "correct");
  EXPECT_EQ(c.at("pid_soft").qualifier, "falls");
  EXPECT_EQ(Names(c.at("pid_soft")), Names_{"tau_fall"});
  EXPECT_GT(c.at("pid_soft").numbers.at("tau_fall"), 0.0);
  EXPECT_LT(c.at("pid_soft").numbers.at("tau_fall"), s.soft_tau);
  // A fall refutes "alpha settles".
  EXPECT_EQ(c.at("soft_pd").verdict, "wrong");
  EXPECT_EQ(c.at("soft_pd").qualifier, "falls");
  EXPECT_EQ(Names(c.at("soft_pd")), Names_{"tau_fall"});
  // No large-tau beta to fit, no cycle whose switching to explain.
  EXPECT_EQ(c.at("beta_linear").verdict, "does not apply");
  EXPECT_EQ(Names(c.at("beta_linear")), Names_{"tau_fall"});
  EXPECT_EQ(c.at("switching_random").verdict, "does not apply");
  EXPECT_EQ(Names(c.at("switching_random")), Names_{"tau_fall"});
  // The printed A^+ is the paper model's at any rho: 10 * 0.1 * 1.5 / ((1 + 0.2) 2.25 + 1) = 15/37,
  // = nu / (2 S k3) (ERRATA row 45).
  EXPECT_EQ(c.at("a_plus").verdict, "correct");
  EXPECT_NEAR(c.at("a_plus").numbers.at("A_plus_printed"), 15.0 / 37.0, 1e-12);
  EXPECT_NEAR(c.at("a_plus").numbers.at("A_plus_root"), 15.0 / 37.0, 1e-12);
  // SOFT.md D13: the slip branch's beta'' there is -nu rho / (zeta + (zeta + 2) rho^2) = -0.15/37.
  EXPECT_EQ(c.at("a_plus_stationary").verdict, "wrong");
  EXPECT_NEAR(c.at("a_plus_stationary").numbers.at("slip_beta_ddot"), -0.15 / 37.0, 1e-12);
  // The PID bounds: exact -0.46, paper 0.2 * 37/15; a k3 between them is unstable.
  ExpectPidVerdict(c.at("pid_condition"), reference::kZeta, 1.5, 1.5, 0.2);
  EXPECT_NEAR(c.at("pid_condition").numbers.at("k3_max_exact"), -0.46, 1e-12);
  // The blocked upright: stable iff k1 > zeta/(2 rho) = 10/3, printed zeta/rho.
  EXPECT_EQ(c.at("blocked_wheel_threshold").verdict, "wrong");
  EXPECT_EQ(c.at("blocked_wheel_threshold").qualifier, "factor 2");
  EXPECT_NEAR(c.at("blocked_wheel_threshold").numbers.at("threshold"), 10.0 / 3.0, 1e-9);
  // The flat upright at k2 = 0: 2 alpha'' = ((zeta + 2) - 2 k1 S) alpha, 12 - 3 * 37/15 > 0 (ERRATA
  // row 24 linearized): a saddle, no centre for the claim to be about.
  EXPECT_EQ(c.at("center_for_k2").verdict, "does not apply");
  EXPECT_EQ(c.at("center_for_k2").qualifier, "");
  // Physical k1* = 12 / (2 (1 + 1.8)) = 15/7 > 1.5: the gain does not stabilise it.
  EXPECT_EQ(c.at("k1_stabilises_physical").verdict, "wrong");
  EXPECT_NEAR(c.at("k1_stabilises_physical").numbers.at("k1_threshold_physical"), 15.0 / 7.0, 1e-12);
}

// eps = 0, k2 = 0: the flat ground's loop is the heteroclinic pair (ERRATA row 27), and without
// damping nothing is caught: the loop claim does not apply, nor do the claims that need k2 > 0 or
// an incline.
TEST(Claims, OnFlatGroundWithoutDampingTheLoopClaimDoesNotApply) {
  Study s = PaperStudy();
  s.eps = 0.0;
  s.k2 = 0.0;
  const auto c = ClaimsOf(s, "flat-undamped");
  EXPECT_EQ(c.at("loop_bounds_caught").verdict, "does not apply");
  EXPECT_EQ(Names(c.at("loop_bounds_caught")), (Names_{"eps", "k2"}));
  EXPECT_EQ(c.at("loop_bounds_caught").numbers.at("eps"), 0.0);
  EXPECT_EQ(c.at("loop_bounds_caught").numbers.at("k2"), 0.0);
  EXPECT_EQ(c.at("center_for_k2").verdict, "does not apply");
  EXPECT_EQ(c.at("alpha_s_sign").verdict, "does not apply");
  EXPECT_EQ(c.at("theorem_3").verdict, "does not apply");
  EXPECT_EQ(c.at("k1_stabilises_physical").verdict, "does not apply");
}

// The loop claim's two premises one at a time, on results holding the paper preset's loop traced
// here: each failing premise is named in the reason; with both holding, the paper's verdict.
TEST(Claims, TheLoopClaimNeedsAHomoclinicLoopAndDamping) {
  auto judge = [](double eps, double k2) {
    StudyResults in;
    in.study.eps = eps;
    in.study.k2 = k2;
    in.model = ComputeModelSection(in.study);
    in.incline.paper_loop =
        TraceSeparatrix(Model(in.study.params(), Preset::kPaper, Incline{eps}), testing::Pd(1.5, 0.0).gains);
    for (const Claim& x : EvaluateClaims(in)) {
      if (x.id == "loop_bounds_caught") return x;
    }
    return Claim{};
  };
  const Claim flat = judge(0.0, 0.05);  // heteroclinic (ERRATA row 27), damped
  EXPECT_EQ(flat.verdict, ClaimVerdict::kDoesNotApply);
  EXPECT_NE(flat.reason.find("heteroclinic"), std::string::npos) << flat.reason;
  const Claim undamped = judge(0.2, 0.0);  // homoclinic (ERRATA row 38), k2 = 0
  EXPECT_EQ(undamped.verdict, ClaimVerdict::kDoesNotApply);
  EXPECT_NE(undamped.reason.find("k_2=0"), std::string::npos) << undamped.reason;
  const Claim both = judge(0.0, 0.0);
  EXPECT_EQ(both.verdict, ClaimVerdict::kDoesNotApply);
  EXPECT_NE(both.reason.find("heteroclinic"), std::string::npos) << both.reason;
  EXPECT_NE(both.reason.find("k_2=0"), std::string::npos) << both.reason;
  const Claim holds = judge(0.2, 0.05);
  EXPECT_EQ(holds.verdict, ClaimVerdict::kCorrect);
}

// The physical preset first: the soft-ground runs are physical's (gains / rho, k3 = 0.25), where
// the A^+ is nu / (k3 (c_a (zeta + 2) + c_b)) with c_a = 2 rho / zeta = 0.04, c_b = 2 (SOFT.md
// section 1, alpha = alpha' = 0 on slip branch +1): 0.1 / (0.25 * 2.48) = 0.16129; the paper's
// printed formula gives 10 * 0.1 * 0.2 / ((5 + 1) 0.04 + 5) = 0.2 / 5.24 = 0.03817.
TEST(Claims, ThePrintedAPlusIsWrongForThePhysicalPreset) {
  const auto c = ClaimsOf(PaperStudy(), "physical-first", {Preset::kPhysical});
  EXPECT_EQ(c.at("a_plus").verdict, "wrong");
  EXPECT_EQ(c.at("a_plus").qualifier, "for the physics");
  EXPECT_NEAR(c.at("a_plus").numbers.at("A_plus_printed"), 0.2 / 5.24, 1e-12);
  EXPECT_NEAR(c.at("a_plus").numbers.at("A_plus_root"), 0.1 / (0.25 * 2.48), 1e-12);
  // The claims that read the paper preset whatever comes first keep the paper study's verdicts.
  EXPECT_EQ(c.at("loop_bounds_caught").verdict, "correct");
  EXPECT_EQ(c.at("alpha_s_sign").qualifier, "sign");
  EXPECT_EQ(c.at("blocked_wheel_threshold").qualifier, "factor 2");
}

TEST(Claims, PremisesThatFailMakeTheClaimNotApply) {
  // Results of the model section alone: no loop, no PID or soft-ground runs.
  StudyResults in;
  in.study.k2 = 0.0;
  in.study.eps = 0.0;
  in.model = ComputeModelSection(in.study);
  std::map<std::string, Claim> c;
  for (const Claim& x : EvaluateClaims(in)) c[x.id] = x;
  EXPECT_EQ(c.at("center_for_k2").verdict, ClaimVerdict::kDoesNotApply);    // needs k2 > 0
  EXPECT_EQ(c.at("alpha_s_sign").verdict, ClaimVerdict::kDoesNotApply);     // needs eps != 0
  EXPECT_EQ(c.at("theorem_3").verdict, ClaimVerdict::kDoesNotApply);        // needs eps != 0
  EXPECT_EQ(c.at("loop_bounds_caught").verdict, ClaimVerdict::kDoesNotApply);  // no loop given
  // No soft-ground runs given: none of the soft claims is decided.
  for (const char* id : {"soft_pd", "beta_linear", "a_plus", "a_plus_stationary", "switching_random", "pid_soft"}) {
    EXPECT_EQ(c.at(id).verdict, ClaimVerdict::kDoesNotApply) << id;
    EXPECT_TRUE(c.at(id).evidence.empty()) << id;  // nothing computed, nothing shown
  }
  for (const auto& [id, claim] : c) EXPECT_FALSE(claim.reason.empty()) << id;
}

TEST(Claims, LargeValidPidGainsAreJudgedWithACounterexampleInTheGainsDomain) {
  // pid.gains = [2000, 2000, 2000] is a valid study (|gain| <= 1e4), but the midpoint of the
  // bounds, (k2 S + k2 (k1 S - 6)) / 2 = 1.04792e7, is not a gain: the report once refused the
  // study with "k3 = 1.04792e+07", a value the user never wrote.
  const auto claim_at = [](std::array<double, 3> gains) {
    StudyResults in;
    in.study.pid_gains = gains;
    in.model = ComputeModelSection(in.study);
    for (const Claim& x : EvaluateClaims(in)) {
      if (x.id == "pid_condition") return x;
    }
    ADD_FAILURE() << "no pid_condition claim";
    return Claim{};
  };
  const double S = PaperS(reference::kZeta, reference::kRho);
  // Both bounds above 1e4 (k2 S = 10480): no counterexample is a gain, the claim is not decided.
  const Claim big = claim_at({2000.0, 2000.0, 2000.0});
  EXPECT_EQ(big.verdict, ClaimVerdict::kDoesNotApply);
  EXPECT_NE(big.reason.find("domain"), std::string::npos) << big.reason;
  // k2 S = 524 < 1e4 < k2 (k1 S - 6) = 15120: the counterexample lies between 524 and 1e4.
  const Claim mid = claim_at({30.0, 100.0, 1.0});
  EXPECT_EQ(mid.verdict, ClaimVerdict::kWrong);
  double k3 = NAN;
  for (const auto& e : mid.evidence) {
    if (e.name == "k3_counterexample") k3 = e.value;
  }
  EXPECT_GT(k3, 100.0 * S);
  EXPECT_LE(k3, 1e4);
}

}  // namespace
}  // namespace wip
