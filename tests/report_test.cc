#include "wip/report.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include "test_utilities/golden.h"
#include "test_utilities/matchers.h"
#include "test_utilities/reference.h"
#include "test_utilities/report_files.h"
#include "wip/io.h"
#include "wip/separatrix.h"
#include "wip/simulate.h"
#include "wip/study.h"

namespace wip {
namespace {

namespace fs = std::filesystem;
using testing::GoldenSmooth;
using testing::GoldenSoft;

// The report tests' names for the shared helpers.
fs::path Dir(const std::string& name) { return testing::ReportDir(name); }
std::string Read(const fs::path& p) { return testing::ReadText(p); }
using testing::KeyNumbers;

// A small study: one preset, few points, no tuning.
Study SmallStudy() {
  Study s = PaperStudy();
  s.presets = {Preset::kPaper};
  s.portrait_tilts = {0.5};
  s.eps_table = {0.0, 0.2};
  s.map_points = 11;
  s.soft_tau = 2000.0;
  s.tuning = false;
  s.source = "small.toml";
  return s;
}

TEST(Report, SmallStudyWritesTexAndCsvsWithTheLibrarysNumbers) {
  const fs::path dir = Dir("small");
  ReportOptions o;
  o.out_dir = dir.string();
  o.pdf = false;
  const ReportSummary s = WriteReport(SmallStudy(), o);
  ASSERT_TRUE(fs::exists(dir / "report.tex"));
  for (const std::string& f : s.files) {
    ASSERT_TRUE(fs::exists(dir / f)) << f;
    const std::string text = Read(dir / f);
    // Provenance first: the version and the study.
    EXPECT_EQ(text.rfind(f == "report.tex" ? "% wip " : "# wip ", 0), 0u) << f;
    EXPECT_NE(text.find("small.toml"), std::string::npos) << f;
  }
  // Every number of a table equals the library's result for the same inputs.
  const auto keys = KeyNumbers(s);
  const SeparatrixSummary flat = TraceSeparatrix(Model(Params(10, 0.2), Preset::kPaper), {1.5, 0, 0, 0});
  EXPECT_EQ(keys.at("flat_separatrix_area"), flat.area);
  const std::string area_csv = Read(dir / "incline-area.csv");
  EXPECT_NE(area_csv.find("preset,eps,kind,area,level,alpha_dot_max\n"), std::string::npos);
  EXPECT_NE(area_csv.find(FormatNumber(flat.area)), std::string::npos);
  EXPECT_NE(Read(dir / "report.tex").find("\\begin{document}"), std::string::npos);
  // The documented columns of the figure tables.
  EXPECT_NE(Read(dir / "soft-pid.csv").find("tau,alpha,alpha_dot,A,beta,beta_dot,mode\n"), std::string::npos);
  EXPECT_NE(Read(dir / "pid-map.csv").find("k2,k3,spectral_abscissa,hurwitz\n"), std::string::npos);
  EXPECT_NE(Read(dir / "flat-separatrix.csv").find("alpha,alpha_dot\n"), std::string::npos);
}

TEST(Report, PaperStudyKeyNumbersMatchTheReference) {
  const fs::path dir = Dir("paper");
  ReportOptions o;
  o.out_dir = dir.string();
  o.pdf = false;
  const Study study = LoadStudy(std::string(WIP_SOURCE_DIR) + "/reports/paper.toml");
  const auto keys = KeyNumbers(WriteReport(study, o));
  const auto& smooth = GoldenSmooth();
  EXPECT_NEAR(keys.at("k1_threshold_paper"), smooth["horizontal_PD"]["P"]["k1_threshold"].get<double>(), 1e-12);
  EXPECT_NEAR(keys.at("k1_threshold_physical"), smooth["horizontal_PD"]["A"]["k1_threshold"].get<double>(), 1e-12);
  EXPECT_NEAR(keys.at("flat_saddle_alpha"), smooth["horizontal_PD"]["P"]["cases"][1]["equilibria"][2]["alpha"].get<double>(), 1e-10);
  EXPECT_NEAR(keys.at("flat_separatrix_area"), smooth["horizontal_PD"]["P"]["cases"][1]["separatrix"]["area_quadrature"].get<double>(), 1e-8);
  EXPECT_NEAR(keys.at("incline_loop_area"), smooth["inclined_PD"]["P"]["cases"][1]["separatrix"]["area_quadrature"].get<double>(), 1e-8);
  EXPECT_NEAR(keys.at("incline_k1_fold"), smooth["inclined_PD"]["P"]["k1_saddle_node"]["k1"].get<double>(), 1e-10);
  EXPECT_NEAR(keys.at("eps_max_physical_l"), smooth["eps_table_k1_1p5"]["B"]["eps_max"].get<double>(), 1e-10);
  EXPECT_NEAR(keys.at("pid_k3_max"), 0.372, 1e-12);  // PID_linearised.P.k3_max_table[2]
  const auto& soft = GoldenSoft()["pid"];
  EXPECT_NEAR(keys.at("soft_A_plus"), soft["analytic"]["A_plus"].get<double>(), 1e-14);
  EXPECT_NEAR(keys.at("soft_first_stick_entry"), soft["exact"]["IC1_bd0"]["first_stick_entry"].get<double>(), 1e-5);
  EXPECT_NEAR(keys.at("soft_first_switch"), soft["exact"]["IC1_bd0"]["first_sign_change_of_betadot"].get<double>(), 1e-5);
  EXPECT_NEAR(keys.at("soft_stick_dwell"), soft["exact"]["IC1_bd0"]["stick_dwell"][0].get<double>(), 1e-5);
  EXPECT_NEAR(keys.at("soft_cycle_period"), soft["exact"]["IC1_bd0"]["period"].get<double>(), 1e-4);
  EXPECT_NEAR(keys.at("soft_pd_beta_ddot"), GoldenSoft()["pd"]["betaddot_fit_late"].get<double>(), 1e-9);
  // The continuation section: the Hopf point in k3 on the exact bound (PID_linearised.P.k3_max_table),
  // the cusp of the fold curve at the flat pitchfork k1* (horizontal_PD.P.k1_threshold), and the
  // stick-slip branch through the cycle that `wip cycle` finds (golden_soft.json IC1_bd0 period).
  EXPECT_NEAR(keys.at("continuation_hopf_k3"), 0.372, 1e-10);
  EXPECT_GT(keys.at("continuation_hopf_l1"), 0.0);
  EXPECT_LT(keys.at("continuation_incline_hopf_l1"), 0.0);
  EXPECT_GT(keys.at("continuation_incline_fold_of_cycles_k3"), keys.at("continuation_incline_hopf_k3"));
  EXPECT_NEAR(keys.at("continuation_cusp_k1"), smooth["horizontal_PD"]["P"]["k1_threshold"].get<double>(), 1e-10);
  EXPECT_NEAR(keys.at("continuation_stick_slip_period"), soft["exact"]["IC1_bd0"]["period"].get<double>(), 1e-4);
  // The numbers appear in the report itself.
  const std::string tex = Read(dir / "report.tex");
  EXPECT_NE(tex.find("1.145038168"), std::string::npos);
  EXPECT_NE(tex.find("1925.18686"), std::string::npos);
}

// The study's run lengths, rows and noise runs reach the computation and the provenance.
TEST(Report, TheStudysRunSettingsReachTheReport) {
  const fs::path dir = Dir("settings");
  Study study = SmallStudy();
  study.portrait_tau = 10.0;
  study.pid_k3_rows = {0.45};
  study.pid_run_tau = 100.0;
  study.noise_runs = 2;
  ReportOptions o;
  o.out_dir = dir.string();
  o.pdf = false;
  WriteReport(study, o);
  const std::string rh = Read(dir / "pid-routh-hurwitz.csv");
  EXPECT_NE(rh.find("tau 100\n"), std::string::npos) << rh;
  EXPECT_EQ(std::count(rh.begin(), rh.end(), '\n'), 4) << rh;  // provenance, header, k3 0.05 and 0.45
  EXPECT_NE(rh.find("\n1.5,0.2,0.45,"), std::string::npos) << rh;
  EXPECT_NE(Read(dir / "soft-cycle-summary.csv").find("noise 2 runs of 1e-5 kicks"), std::string::npos);
  EXPECT_EQ(Read(dir / "flat-trajectories.csv").find("\n10.0"), std::string::npos);  // no tau past 10
  EXPECT_NE(Read(dir / "flat-trajectories.csv").find("\n10,"), std::string::npos);
}

TEST(Report, CsvsAreByteIdenticalForOneAndTwoThreads) {
#if defined(__SANITIZE_ADDRESS__)
  // The same report twice, its bytes compared: a rerun of a path the other tests run once under
  // the sanitizers (119 s there); the Release pass checks the bytes.
  GTEST_SKIP() << "a rerun, checked in the Release pass";
#endif
  const fs::path a = Dir("threads1"), b = Dir("threads2");
  ReportOptions o;
  o.pdf = false;
  o.out_dir = a.string();
  o.threads = 1;
  const ReportSummary sa = WriteReport(SmallStudy(), o);
  o.out_dir = b.string();
  o.threads = 2;
  const ReportSummary sb = WriteReport(SmallStudy(), o);
  ASSERT_EQ(sa.files, sb.files);
  for (const std::string& f : sa.files) EXPECT_EQ(Read(a / f), Read(b / f)) << f;
}

// pdflatex runs from an argument vector in the job's directory, twice (no rerun asked), without
// shell escape, with paranoid file access (issue 30: a title could \input any file), and with
// FORCE_SOURCE_DATE=1 and a fixed SOURCE_DATE_EPOCH unless the user set one (issue 30: two runs
// gave two PDFs): a stand-in on PATH records each call. Its status is an enum, not a string.
TEST(RunPdflatex, RunsTheArgumentVectorInTheDirectoryAndReturnsItsStatus) {
  const fs::path bin = Dir("fake-bin"), job = Dir("job");
  fs::create_directories(bin);
  fs::create_directories(job);
  const std::string old_path = std::getenv("PATH") ? std::getenv("PATH") : "";
  const char* old_epoch = std::getenv("SOURCE_DATE_EPOCH");
  const std::string kept_epoch = old_epoch ? old_epoch : "";
  ::unsetenv("SOURCE_DATE_EPOCH");
  ::setenv("openin_any", "a", 1);  // the user's own setting does not open the files up
  ::setenv("PATH", bin.c_str(), 1);
  EXPECT_FALSE(TexAvailable());
  EXPECT_EQ(RunPdflatex(job, "doc"), PdfStatus::kNoTex);
  const fs::path tex = bin / "pdflatex";
  std::ofstream(tex) << "#!/bin/sh\necho \"$(pwd)|$*|$FORCE_SOURCE_DATE|$openin_any|$openout_any|"
                        "$SOURCE_DATE_EPOCH\" >>calls.txt\necho run\n";
  fs::permissions(tex, fs::perms::owner_all);
  EXPECT_TRUE(TexAvailable());
  const PdfStatus built = RunPdflatex(job, "doc");
  ::setenv("SOURCE_DATE_EPOCH", "1234", 1);
  const PdfStatus with_epoch = RunPdflatex(job, "doc");
  std::ofstream(tex) << "#!/bin/sh\nexit 3\n";
  const PdfStatus failed = RunPdflatex(job, "doc");
  ::setenv("PATH", old_path.c_str(), 1);
  ::unsetenv("openin_any");
  if (old_epoch) {
    ::setenv("SOURCE_DATE_EPOCH", kept_epoch.c_str(), 1);
  } else {
    ::unsetenv("SOURCE_DATE_EPOCH");
  }
  EXPECT_EQ(built, PdfStatus::kBuilt);
  EXPECT_EQ(with_epoch, PdfStatus::kBuilt);
  EXPECT_EQ(failed, PdfStatus::kFailed);
  const std::string call = fs::canonical(job).string() +
                           "|-no-shell-escape -interaction=nonstopmode -halt-on-error doc.tex|1|p|p|";
  EXPECT_EQ(Read(job / "calls.txt"),
            call + kTexSourceDateEpoch + "\n" + call + kTexSourceDateEpoch + "\n" + call + "1234\n" +
                call + "1234\n");
  EXPECT_EQ(ToString(PdfStatus::kNoTex), "no TeX");
  fs::remove_all(bin);
  fs::remove_all(job);
}

// Issue 30: \loop\iftrue\repeat hung pdflatex for ever. A run past its limit is killed with every
// process it started (its process group), and says so: a stand-in that starts a child and waits.
TEST(RunPdflatex, ARunPastItsLimitIsKilledWithTheProcessesItStarted) {
  const fs::path bin = Dir("hang-bin"), job = Dir("hang-job");
  fs::create_directories(bin);
  fs::create_directories(job);
  std::ofstream(bin / "pdflatex") << "#!/bin/sh\n/bin/sleep 300 &\necho $! >child.pid\nwait\n";
  fs::permissions(bin / "pdflatex", fs::perms::owner_all);
  const std::string old_path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", bin.c_str(), 1);
  const auto start = std::chrono::steady_clock::now();
  const PdfStatus status = RunPdflatex(job, "doc", 1.0);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ::setenv("PATH", old_path.c_str(), 1);
  EXPECT_EQ(status, PdfStatus::kTimedOut);
  EXPECT_LT(seconds, 100.0) << "killed at its 1 s limit, not after the 300 s sleep";
  const std::string child = Read(job / "child.pid");
  ASSERT_FALSE(child.empty());
  // Gone, or a zombie that its new parent has not reaped yet: no longer running (SIGKILL is
  // delivered a moment after kill() returns; 10 s is a guard, not a timing).
  const fs::path stat = "/proc/" + child.substr(0, child.find('\n')) + "/stat";
  const auto running = [&] {
    const std::string s = Read(stat);
    return !s.empty() && s.find(") Z") == std::string::npos;
  };
  for (int i = 0; i < 1000 && running(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_FALSE(running()) << Read(stat);
  EXPECT_EQ(ToString(PdfStatus::kTimedOut), "timed out");
  fs::remove_all(bin);
  fs::remove_all(job);
}

// Issue 30: pdflatex read any file a document named (openin_any=a): \input{/etc/hostname} put the
// machine's name into the PDF. With paranoid access an absolute path or ".." is refused.
TEST(RunPdflatex, ADocumentCannotReadAFileByAnAbsolutePathOrFromAbove) {
  if (!TexAvailable()) GTEST_SKIP() << "pdflatex is not installed";
  const fs::path job = Dir("paranoid");
  fs::create_directories(job);
  std::ofstream(job.parent_path() / "secret.tex") << "secret\n";
  for (const std::string& name : {std::string("/etc/hostname"), std::string("../secret.tex")}) {
    std::ofstream(job / "doc.tex") << "\\documentclass{article}\\begin{document}\\input{" << name
                                   << "}\\end{document}\n";
    EXPECT_EQ(RunPdflatex(job, "doc", 120.0), PdfStatus::kFailed) << name;
    EXPECT_FALSE(fs::exists(job / "doc.pdf")) << name;
  }
  std::ofstream(job / "doc.tex") << "\\documentclass{article}\\begin{document}x\\end{document}\n";
  EXPECT_EQ(RunPdflatex(job, "doc", 120.0), PdfStatus::kBuilt) << "see " << job / "latex.log";
  fs::remove_all(job);
  fs::remove(job.parent_path() / "secret.tex");
}

TEST(Study, MalformedStudyNamesTheKeyAndLine) {
  // Issue 12: every study error is the --study option's, naming FILE:LINE: key inside.
  EXPECT_INVALID_ARGUMENT(ParseStudy("[model]\nzeta = 10\nrhoo = 0.2\n", "s.toml"), "study", "s.toml:3: model.rhoo",
                          "unknown key", "rho");
  EXPECT_INVALID_ARGUMENT(ParseStudy("[model]\nzeta = -1\n", "s.toml"), "study", "s.toml:2: model.zeta", "[0.001, 1000]");
  EXPECT_INVALID_ARGUMENT(ParseStudy("[soft]\npid_gains = [1.5, 0.2]\n", "s.toml"), "study", "s.toml:2: soft.pid_gains");
  EXPECT_INVALID_ARGUMENT(ParseStudy("[analysis]\nx = 1\n", "s.toml"), "study", "s.toml:1: analysis", "unknown key");
  EXPECT_INVALID_ARGUMENT(ParseStudy("[model]\npresets = [\"paper\", \"bogus\"]\n", "s.toml"), "study", "s.toml:2: model.presets",
                          "bogus");
  EXPECT_INVALID_ARGUMENT(ParseStudy("[model\n", "s.toml"), "study", "s.toml:1:");
  const Study s = ParseStudy("title = \"x\"\n[incline]\neps = 0.1\n", "s.toml");
  EXPECT_EQ(s.eps, 0.1);
  EXPECT_EQ(s.title, "x");
}

TEST(Study, TheReportsRunLengthsRowsAndTuningBoundsAreKeysWithDomains) {
  const Study s = ParseStudy("[phase_plane]\ntau = 30\n[incline]\ncaught_tau = 100\n[soft]\nnoise_runs = 4\n"
                             "[pid]\nk3_rows = [0.4]\nrun_tau = 200\n[tuning]\nk1_range = [1, 2]\n"
                             "k2_range = [0.1, 0.1]\nk3_range = [0, 0.5]\ntorque_limit = 1.5\n"
                             "wheel_speed_limit = 20\n", "s.toml");
  EXPECT_EQ(s.portrait_tau, 30.0);
  EXPECT_EQ(s.caught_tau, 100.0);
  EXPECT_EQ(s.noise_runs, 4);
  EXPECT_EQ(s.pid_k3_rows, std::vector<double>{0.4});
  EXPECT_EQ(s.pid_run_tau, 200.0);
  EXPECT_EQ(s.tuning_k1, (std::array<double, 2>{1.0, 2.0}));
  EXPECT_EQ(s.tuning_k2, (std::array<double, 2>{0.1, 0.1}));
  EXPECT_EQ(s.tuning_k3, (std::array<double, 2>{0.0, 0.5}));
  EXPECT_EQ(s.tuning_torque_limit, 1.5);
  EXPECT_EQ(s.tuning_wheel_speed_limit, 20.0);
  EXPECT_TRUE(ParseStudy("[pid]\nk3_rows = []\n", "s.toml").pid_k3_rows.empty());  // the study's k3 alone
  EXPECT_INVALID_ARGUMENT(ParseStudy("[tuning]\nk1_range = [2, 1]\n", "s.toml"), "study", "s.toml:2: tuning.k1_range",
                          "lower first");
  EXPECT_INVALID_ARGUMENT(ParseStudy("[tuning]\nk2_range = [1]\n", "s.toml"), "study", "s.toml:2: tuning.k2_range");
  EXPECT_INVALID_ARGUMENT(ParseStudy("[phase_plane]\ntau = 0\n", "s.toml"), "study", "s.toml:2: phase_plane.tau");
  EXPECT_INVALID_ARGUMENT(ParseStudy("[soft]\nnoise_runs = 0\n", "s.toml"), "study", "s.toml:2: soft.noise_runs");
  EXPECT_INVALID_ARGUMENT(ParseStudy("[tuning]\ntorque_limit = 0\n", "s.toml"), "study", "s.toml:2: tuning.torque_limit");
  EXPECT_INVALID_ARGUMENT(ParseStudy("[pid]\nrun_tau = 1e9\n", "s.toml"), "study", "s.toml:2: pid.run_tau");
}

TEST(Study, AStudyBuiltInCodeIsHeldToTheTuningBoxTheFileReaderDemands) {
  Study s;
  s.tuning_k2 = {2.0, 0.5};
  EXPECT_INVALID_ARGUMENT(ValidateStudy(s), "study", "tuning.k2_range = [2, 0.5] is not [lo, hi]",
                          "the lower first");
  s.tuning_k2 = {0.5, 0.5};  // a degenerate box fixes the gain
  EXPECT_NO_THROW(ValidateStudy(s));
  s.tuning_k3 = {0.0, 1e5};
  EXPECT_INVALID_ARGUMENT(ValidateStudy(s), "study", "tuning.k3_range", "[-10000, 10000]");
}

TEST(Study, TheDefaultStudyFileIsThePapersStudy) {
  const Study file = LoadStudy(std::string(WIP_SOURCE_DIR) + "/reports/paper.toml");
  const Study builtin = PaperStudy();
  EXPECT_EQ(file.zeta, builtin.zeta);
  EXPECT_EQ(file.presets, builtin.presets);
  EXPECT_EQ(file.k1, builtin.k1);
  EXPECT_EQ(file.eps, builtin.eps);
  EXPECT_EQ(file.soft_pid_gains, builtin.soft_pid_gains);
  EXPECT_EQ(file.portrait_tau, builtin.portrait_tau);
  EXPECT_EQ(file.caught_tau, builtin.caught_tau);
  EXPECT_EQ(file.noise_runs, builtin.noise_runs);
  EXPECT_EQ(file.pid_k3_rows, builtin.pid_k3_rows);
  EXPECT_EQ(file.pid_run_tau, builtin.pid_run_tau);
  EXPECT_EQ(file.tuning_k1, builtin.tuning_k1);
  EXPECT_EQ(file.tuning_k2, builtin.tuning_k2);
  EXPECT_EQ(file.tuning_k3, builtin.tuning_k3);
  EXPECT_EQ(file.tuning_torque_limit, builtin.tuning_torque_limit);
  EXPECT_EQ(file.tuning_wheel_speed_limit, builtin.tuning_wheel_speed_limit);
}

}  // namespace
}  // namespace wip

namespace wip {
namespace {
// Found by fuzz/study_parser_fuzzer: toml++ quotes the text it stopped at, newline included.
TEST(Study, AParseErrorQuotingANewlineStaysOneLine) {
  try {
    ParseStudy("[tuning]\nenabled = t\nseed = 1\n", "s.toml");
    ADD_FAILURE() << "a broken boolean was accepted";
  } catch (const invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_THAT(what, ::testing::StartsWith("s.toml:2:"));
    EXPECT_THAT(what, ::testing::HasSubstr("allowed"));
  }
}
}  // namespace
}  // namespace wip
