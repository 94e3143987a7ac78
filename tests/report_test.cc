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
#include "wip/io.h"
#include "wip/separatrix.h"
#include "wip/simulate.h"
#include "wip/study.h"

namespace wip {
namespace {

namespace fs = std::filesystem;
using testing::GoldenSmooth;
using testing::GoldenSoft;

fs::path Dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("wip_report_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());  // a report needs an existing parent, as on the CLI
  return d;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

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

std::map<std::string, double> KeyNumbers(const ReportSummary& s) {
  std::map<std::string, double> m;
  for (const auto& [k, v] : s.key_numbers) m[k] = v;
  return m;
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

// Issue 16 item 3: a robot study's report is about that robot. The robot, worked by hand (as in
// si_test.cc): m = 5 kg, M = 0.5 kg, r = 0.08 m, l = 0.4 m, g = 10 m/s^2, so zeta = 10, rho = 0.2,
// T = sqrt(l/g) = 0.2 s and, under the physical preset (the robot's default), U = 2 M r g = 0.8 N m
// and M g r = 0.4 N m. Its flat PD threshold is golden_smooth.json's physical k1* = 150/31, so
// Kp* = U k1* = 120/31 N m/rad; S = p + q = 1.24 (golden_smooth.json).
namespace wip {
namespace {

constexpr double kHandT = 0.2, kHandU = 0.8, kHandMgr = 0.4;

std::string HandRobotStudy(const std::string& more) {
  return "title = \"hand robot\"\n[robot]\npendulum_mass = 5\nwheel_mass = 0.5\nwheel_radius = 0.08\n"
         "pendulum_length = 0.4\ngravity = 10\n[pid]\nmap_points = 11\n[soft]\ntau = 400\n" + more;
}

// The rows of a quantity,value,unit table, by quantity.
std::map<std::string, double> Quantities(const fs::path& csv) {
  std::map<std::string, double> m;
  std::istringstream in(Read(csv));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("quantity,", 0) == 0) continue;
    const auto a = line.find(','), b = line.find(',', a + 1);
    m[line.substr(0, a)] = std::stod(line.substr(a + 1, b - a - 1));
  }
  return m;
}

// The SI cell of a robot-gains.csv row (gain,value,si_gain,si_value,si_unit,source).
std::vector<std::string> GainRow(const fs::path& csv, const std::string& gain) {
  std::istringstream in(Read(csv));
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(gain + ",", 0) != 0) continue;
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream row(line);
    while (std::getline(row, cell, ',')) cells.push_back(cell);
    return cells;
  }
  return {};
}

ReportSummary WriteRobotReport(const std::string& name, const std::string& toml, fs::path* dir) {
  *dir = Dir(name);
  ReportOptions o;
  o.out_dir = dir->string();
  o.pdf = false;
  return WriteReport(ParseStudy(toml, "robot.toml"), o);
}

bool Lists(const ReportSummary& s, const std::string& file) {
  return std::find(s.files.begin(), s.files.end(), file) != s.files.end();
}

TEST(RobotReport, IsAboutTheRobotItsSiThresholdsGainsBasinAndFloor) {
  // Kp = 6 N m/rad, Kd = 0.16 N m s/rad, Ki = 0.4 N m/(rad s): k1 = 6/0.8 = 7.5 > k1*,
  // k2 = 0.16/(0.8 * 0.2) = 1, k3 = 0.4 * 0.2/0.8 = 0.1 < k2 (k1 S - zeta/2 - 1) = 9.3 - 6 = 3.3,
  // so the PID loop is stable, and Ki may go up to U 3.3 / T = 13.2 N m/(rad s).
  // Floor: 0.04 N m = 0.1 M g r.
  fs::path dir;
  const ReportSummary s = WriteRobotReport(
      "robot_si", HandRobotStudy("nu_N_m = 0.04\n[controller]\nkp = 6\nkd = 0.16\nki = 0.4\n"), &dir);
  const auto robot = Quantities(dir / "robot.csv");
  EXPECT_NEAR(robot.at("zeta"), 10.0, 1e-12);
  EXPECT_NEAR(robot.at("rho"), 0.2, 1e-12);
  EXPECT_NEAR(robot.at("time_scale"), kHandT, 1e-12);
  EXPECT_NEAR(robot.at("torque_unit"), kHandU, 1e-12);
  EXPECT_NEAR(robot.at("k1_threshold"), reference::kPhysicalK1Threshold, 1e-9);
  EXPECT_NEAR(robot.at("kp_threshold"), 120.0 / 31.0, 1e-9);
  EXPECT_NEAR(robot.at("kp_threshold"), kHandU * reference::kPhysicalK1Threshold, 1e-9);
  // The gains it used, both forms, and where they came from.
  const auto k1 = GainRow(dir / "robot-gains.csv", "k1"), k2 = GainRow(dir / "robot-gains.csv", "k2"),
             k3 = GainRow(dir / "robot-gains.csv", "k3");
  ASSERT_EQ(k1.size(), 6u);
  EXPECT_NEAR(std::stod(k1[1]), 7.5, 1e-12);
  EXPECT_NEAR(std::stod(k1[3]), 6.0, 1e-12);
  EXPECT_NEAR(std::stod(k2[1]), 1.0, 1e-12);
  EXPECT_NEAR(std::stod(k2[3]), 0.16, 1e-12);
  EXPECT_NEAR(std::stod(k3[1]), 0.1, 1e-12);
  EXPECT_NEAR(std::stod(k3[3]), 0.4, 1e-12);
  EXPECT_THAT(k1[5], ::testing::HasSubstr("in SI"));
  const auto stability = Quantities(dir / "robot-stability.csv");
  EXPECT_EQ(stability.at("stable"), 1.0);
  EXPECT_EQ(stability.at("routh_hurwitz"), 1.0);
  EXPECT_NEAR(stability.at("k3_max"), 3.3, 1e-9);
  EXPECT_NEAR(stability.at("ki_max"), 13.2, 1e-8);
  EXPECT_LT(stability.at("spectral_abscissa_per_s"), 0.0);
  // A rate per second is a rate per tau over T = 0.2 s.
  EXPECT_NEAR(stability.at("spectral_abscissa_per_s"), stability.at("spectral_abscissa") / kHandT, 1e-9);
  // The basin at those gains: not empty, and the upright at rest (alpha = 0 rad, 0 rad/s, the
  // middle cell of the 61 x 61 grid) is caught; its rate axis is alpha' / T.
  EXPECT_GT(stability.at("basin_caught_cells"), 0.0);
  EXPECT_GT(stability.at("basin_caught_area"), 0.0);
  const std::string basin = Read(dir / "robot-basin.csv");
  EXPECT_NE(basin.find("alpha_rad,alpha_dot_rad_per_s,caught,fate\n"), std::string::npos);
  std::istringstream rows(basin);
  std::string line, nearest;
  double least = 1e300, rate_min = 1e300, rate_max = -1e300;
  long cells = 0;
  while (std::getline(rows, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'a') continue;
    ++cells;
    const auto a = line.find(','), b = line.find(',', a + 1);
    const double alpha = std::stod(line.substr(0, a)), rate = std::stod(line.substr(a + 1, b - a - 1));
    rate_min = std::min(rate_min, rate);
    rate_max = std::max(rate_max, rate);
    if (std::fabs(alpha) + std::fabs(rate) < least) {
      least = std::fabs(alpha) + std::fabs(rate);
      nearest = line;
    }
  }
  EXPECT_EQ(cells, 61 * 61);
  EXPECT_LT(least, 1e-12);
  EXPECT_THAT(nearest, ::testing::EndsWith(",1,caught"));
  // Cell centres of 61 cells across [-1.5, 1.5] (per unit tau): the outermost at +-(1.5 - 1.5/61).
  EXPECT_NEAR(rate_min, -(1.5 - 1.5 / 61) / kHandT, 1e-9);
  EXPECT_NEAR(rate_max, (1.5 - 1.5 / 61) / kHandT, 1e-9);
  // The map's axes in SI: Kd = U T k2 up to 0.16 * 2 (twice the robot's), Ki = U k3 / T.
  const std::string map = Read(dir / "robot-map.csv");
  EXPECT_NE(map.find("kd_N_m_s_per_rad,ki_N_m_per_rad_s,k2,k3,spectral_abscissa_per_s,hurwitz\n"),
            std::string::npos);
  // The floor: nu = 0.04 / 0.4.
  const auto soft = Quantities(dir / "robot-soft-summary.csv");
  EXPECT_NEAR(soft.at("nu_N_m"), 0.04, 1e-15);
  EXPECT_NEAR(soft.at("nu"), 0.04 / kHandMgr, 1e-12);
  EXPECT_NEAR(soft.at("t_end"), 400 * kHandT, 1e-9);  // soft.tau = 400 in units of T
  const std::string tex = Read(dir / "report.tex");
  EXPECT_NE(tex.find("\\section{The robot}"), std::string::npos);
  EXPECT_NE(tex.find("\\textbf{stable}"), std::string::npos);
  EXPECT_NE(tex.find("robot-basin.csv"), std::string::npos);
  // No paper claims: the study did not ask for them.
  for (const char* f : {"claims.csv", "errata.csv", "presets-compared.csv", "pid-map.csv"}) {
    EXPECT_FALSE(Lists(s, f)) << f;
    EXPECT_FALSE(fs::exists(dir / f)) << f;
  }
  EXPECT_EQ(tex.find("The paper's claims"), std::string::npos);
  EXPECT_EQ(tex.find("section{PID"), std::string::npos);
  const auto keys = KeyNumbers(s);
  EXPECT_NEAR(keys.at("robot_kp_threshold_N_m_per_rad"), 120.0 / 31.0, 1e-9);
  EXPECT_NEAR(keys.at("robot_ki_max_N_m_per_rad_s"), 13.2, 1e-8);
  EXPECT_EQ(keys.count("pid_k3_max"), 0u);
}

TEST(RobotReport, GainsBelowTheThresholdAreReportedUnstableWithNoBasin) {
  // k1 = 2 < k1* = 4.84: the upright is a saddle whatever k2; Kp = 0.8 * 2 = 1.6 N m/rad.
  fs::path dir;
  WriteRobotReport("robot_weak", HandRobotStudy("[controller]\nk1 = 2\nk2 = 0.5\n"), &dir);
  const auto k1 = GainRow(dir / "robot-gains.csv", "k1");
  ASSERT_EQ(k1.size(), 6u);
  EXPECT_NEAR(std::stod(k1[3]), 1.6, 1e-12);
  EXPECT_THAT(k1[5], ::testing::HasSubstr("dimensionless"));
  const auto stability = Quantities(dir / "robot-stability.csv");
  EXPECT_EQ(stability.at("stable"), 0.0);
  EXPECT_EQ(stability.at("basin_caught_cells"), 0.0);
  EXPECT_GT(stability.at("spectral_abscissa"), 0.0);
  const std::string tex = Read(dir / "report.tex");
  EXPECT_NE(tex.find("\\textbf{not stable}"), std::string::npos);
  EXPECT_NE(tex.find("no basin at them"), std::string::npos);
  EXPECT_NE(tex.find("no floor"), std::string::npos);  // no soft.nu_N_m
}

// Issue 30: the study's title went into \title{} as it was (\input{/etc/hostname} read that file
// into report.pdf, \loop\iftrue\repeat hung pdflatex, a special or an unbalanced brace made it
// fail), and the study file's name into a % comment (a newline in it ended the comment) and the
// manifest. Both are plain text now, escaped by TexText, the one escaping of the report.
TEST(RobotReport, TheTitleAndTheStudyFileNameReachLatexAsPlainText) {
  std::string toml = HandRobotStudy("[controller]\nk1 = 2\nk2 = 0.5\n");  // no basin: quick
  toml.replace(0, toml.find('\n'),
               R"(title = "\\input{/etc/hostname}\\loop\\iftrue\\repeat {open % & # $ _ ~ ^ \\\nM\u00fcller")");
  const Study study = ParseStudy(toml, "evil\n\\input{/etc/passwd}%.toml");
  ASSERT_EQ(study.title,
            "\\input{/etc/hostname}\\loop\\iftrue\\repeat {open % & # $ _ ~ ^ \\\nM\xC3\xBCller");
  const fs::path dir = Dir("hostile_title");
  ReportOptions o;
  o.out_dir = dir.string();
  o.pdf = false;
  WriteReport(study, o);
  const std::string tex = Read(dir / "report.tex");
  EXPECT_NE(tex.find("\\title{" + TexText(study.title) + "}\n"), std::string::npos);
  EXPECT_NE(tex.find("\\textbf{not stable}"), std::string::npos);  // the report is all there
  for (const char* command : {"\\input", "\\loop", "\\iftrue", "\\repeat"}) {
    EXPECT_EQ(tex.find(command), std::string::npos) << command << " reached report.tex";
  }
  EXPECT_EQ(tex.substr(tex.find('\n') + 1, 14), "\\documentclass") << "the provenance is one line";
  std::istringstream manifest(Read(dir / kReportManifest));
  std::string line;
  std::getline(manifest, line);  // its comment
  while (std::getline(manifest, line)) EXPECT_TRUE(fs::exists(dir / line)) << line;
  fs::remove_all(dir);
}

TEST(RobotReport, WithoutAControllerTheGainsAreTunedAndSaySo) {
  fs::path dir;
  const ReportSummary s =
      WriteRobotReport("robot_tuned", HandRobotStudy("[tuning]\nevaluations = 60\n"), &dir);
  const auto k1 = GainRow(dir / "robot-gains.csv", "k1"), k2 = GainRow(dir / "robot-gains.csv", "k2"),
             k3 = GainRow(dir / "robot-gains.csv", "k3");
  ASSERT_EQ(k1.size(), 6u);
  EXPECT_EQ(k1[5], "tuned");
  // Within the box [k1*, 4 k1*], and each SI gain the dimensionless one times U, U T, U / T.
  EXPECT_GE(std::stod(k1[1]), reference::kPhysicalK1Threshold);
  EXPECT_LE(std::stod(k1[1]), 4 * reference::kPhysicalK1Threshold);
  EXPECT_NEAR(std::stod(k1[3]), kHandU * std::stod(k1[1]), 1e-12);
  EXPECT_NEAR(std::stod(k2[3]), kHandU * kHandT * std::stod(k2[1]), 1e-12);
  EXPECT_NEAR(std::stod(k3[3]), kHandU / kHandT * std::stod(k3[1]), 1e-12);
  EXPECT_EQ(Quantities(dir / "robot-stability.csv").at("stable"), 1.0);
  EXPECT_GT(Quantities(dir / "robot-stability.csv").at("basin_caught_cells"), 0.0);
  EXPECT_NE(Read(dir / "report.tex").find("tuned for the fastest decay"), std::string::npos);
  EXPECT_FALSE(Lists(s, "claims.csv"));
}

TEST(RobotReport, PaperClaimsOnlyWhereTheStudyAsksAndTheSameBytesTwice) {
  const std::string toml = HandRobotStudy("[controller]\nkp = 6\nkd = 0.16\n[tuning]\nenabled = false\n"
                                          "[model]\npresets = [\"physical\"]\n") +
                           "";
  fs::path a, b;
  const ReportSummary sa = WriteRobotReport("robot_twice_a", toml, &a);
  const ReportSummary sb = WriteRobotReport("robot_twice_b", toml, &b);
  ASSERT_EQ(sa.files, sb.files);
  for (const std::string& f : sa.files) EXPECT_EQ(Read(a / f), Read(b / f)) << f;
  EXPECT_FALSE(Lists(sa, "claims.csv"));
  // paper_claims = true: the paper's sections and claims follow the robot's.
  fs::path c;
  const ReportSummary sc = WriteRobotReport("robot_claims", "paper_claims = true\n" + toml, &c);
  EXPECT_TRUE(Lists(sc, "robot.csv"));
  EXPECT_TRUE(Lists(sc, "claims.csv"));
  const std::string tex = Read(c / "report.tex");
  EXPECT_LT(tex.find("\\section{The robot}"), tex.find("The paper's claims"));
  EXPECT_NE(tex.find("The paper's claims"), std::string::npos);
}

// [identify]: a log of a heavier robot (m = 6 kg, so zeta = 12; the study says 5 kg, zeta = 10)
// under the study's PD (Kp = 6, Kd = 0.16: k1 = 7.5, k2 = 1 as U = 0.8 N m is the wheel's alone),
// tau 0..20 every 0.05 from alpha = 0.3, noise 1e-3 rad: the fit of zeta finds 12.
TEST(RobotReport, IdentifiesTheRobotFromItsLogs) {
  const fs::path logs = Dir("robot_logs");
  fs::create_directories(logs);
  SimulateOptions so;
  so.tau_end = 20.0;
  so.dt_out = 0.05;
  so.rtol = 1e-12;
  so.atol = 1e-14;
  Controller pd;
  pd.gains = {7.5, 1.0, 0.0, 0.0};
  const SimulateSummary run =
      Simulate(Model(Params(12.0, 0.2), Preset::kPhysical), pd, {0.3, 0.0, 0.0, 0.0, 0.0}, so);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1e-3);
  {
    std::ofstream f(logs / "run.csv");
    f << "tau,alpha,beta\n";
    for (const Sample& q : run.trajectory) {
      f << FormatNumber(q.tau) << "," << FormatNumber(q.state.alpha + noise(rng)) << ","
        << FormatNumber(q.state.beta + noise(rng)) << "\n";
    }
  }
  const fs::path dir = Dir("robot_identify");
  ReportOptions o;
  o.out_dir = dir.string();
  o.pdf = false;
  const std::string toml = HandRobotStudy("[controller]\nkp = 6\nkd = 0.16\n[identify]\n"
                                          "data = [\"run.csv\"]\nfit = \"zeta\"\n");
  const ReportSummary s = WriteReport(ParseStudy(toml, (logs / "robot.toml").string()), o);
  ASSERT_TRUE(Lists(s, "robot-identify.csv"));
  const auto cells = GainRow(dir / "robot-identify.csv", "zeta");  // estimate,value,std,...
  ASSERT_GE(cells.size(), 3u);
  const double zeta = std::stod(cells[1]), sd = std::stod(cells[2]);
  EXPECT_NEAR(zeta, 12.0, 4 * sd);
  EXPECT_LT(sd, 0.5);
  const auto fit = Quantities(dir / "robot-identify-fit.csv");
  EXPECT_LT(fit.at("rms_alpha"), 3e-3);  // the noise, 1e-3 rad
  EXPECT_EQ(fit.at("converged"), 1.0);
  const std::string tex = Read(dir / "report.tex");
  EXPECT_NE(tex.find("identified from its logs"), std::string::npos);
  EXPECT_NE(tex.find("\\texttt{run.csv}"), std::string::npos);
  EXPECT_EQ(KeyNumbers(s).at("robot_identified_zeta"), zeta);
  // A log that is not there is the study's error, naming the key.
  EXPECT_INVALID_ARGUMENT(
      WriteReport(ParseStudy(HandRobotStudy("[controller]\nkp = 6\nkd = 0.16\n[identify]\n"
                                            "data = [\"none.csv\"]\nfit = \"zeta\"\n"),
                             (logs / "robot.toml").string()),
                  o),
      "study", "identify.data = \"none.csv\"");
  EXPECT_INVALID_ARGUMENT(ParseStudy(HandRobotStudy("[controller]\nkp = 6\n[identify]\ndata = [\"a.csv\"]\n"
                                                    "fit = \"zeta,bogus\"\n"), "s.toml"),
                          "study", "identify.fit");
  EXPECT_INVALID_ARGUMENT(ParseStudy(HandRobotStudy("[identify]\ndata = [\"a.csv\"]\nfit = \"zeta\"\n"),
                                     "s.toml"), "study", "identify", "[controller]");
}

TEST(RobotReport, BadRobotKeysAreRefusedNamingTheFieldAndItsRange) {
  // nu_N_m in [0, 100 M g r] = [0, 40] N m.
  EXPECT_INVALID_ARGUMENT(ParseStudy(HandRobotStudy("nu_N_m = -0.01\n"), "s.toml"), "study",
                          "s.toml:12: soft.nu_N_m = -0.01", "[0, 40] N m");
  EXPECT_INVALID_ARGUMENT(ParseStudy(HandRobotStudy("nu_N_m = 41\n"), "s.toml"), "study",
                          "soft.nu_N_m = 41", "nu = 102.5", "[0, 40] N m");
  EXPECT_INVALID_ARGUMENT(ParseStudy(HandRobotStudy("nu_N_m = \"x\"\n"), "s.toml"), "study", "soft.nu_N_m");
  EXPECT_NO_THROW(ParseStudy(HandRobotStudy("nu_N_m = 40\n"), "s.toml"));
  EXPECT_INVALID_ARGUMENT(ParseStudy("[soft]\nnu_N_m = 0.1\n", "s.toml"), "study",
                          "s.toml:2: soft.nu_N_m", "[robot]");
  EXPECT_INVALID_ARGUMENT(ParseStudy("[controller]\nkp = 1\n", "s.toml"), "study", "controller", "[robot]");
  EXPECT_INVALID_ARGUMENT(ParseStudy("paper_claims = false\n", "s.toml"), "study", "paper_claims", "[robot]");
  EXPECT_INVALID_ARGUMENT(ParseStudy(HandRobotStudy("[controller]\nkp = 1\nk1 = 2\n"), "s.toml"), "study",
                          "controller.kp", "controller.k1", "one of them");
  // Kp = 1e4 N m/rad gives k1 = 1e4 / 0.8 = 12500 > 1e4.
  EXPECT_INVALID_ARGUMENT(ParseStudy(HandRobotStudy("[controller]\nkp = 1e4\n"), "s.toml"), "study",
                          "controller.kp = 10000", "k1 = 12500", "|kp| <= 8000");
  EXPECT_INVALID_ARGUMENT(ParseStudy(HandRobotStudy("[tuning]\nenabled = false\n"), "s.toml"), "study",
                          "tuning.enabled");
  EXPECT_INVALID_ARGUMENT(ParseStudy(HandRobotStudy("[controller]\nkq = 1\n"), "s.toml"), "study",
                          "controller.kq", "unknown key");
}

}  // namespace
}  // namespace wip
