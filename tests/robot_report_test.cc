// A robot study's report (issue 16 item 3): about that robot, its SI thresholds, gains, basin, floor and identification.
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

// Issue 16 item 3: a robot study's report is about that robot. The robot, worked by hand (as in
// si_test.cc): m = 5 kg, M = 0.5 kg, r = 0.08 m, l = 0.4 m, g = 10 m/s^2, so zeta = 10, rho = 0.2,
// T = sqrt(l/g) = 0.2 s and, under the physical preset (the robot's default), U = 2 M r g = 0.8 N m
// and M g r = 0.4 N m. Its flat PD threshold is golden_smooth.json's physical k1* = 150/31, so
// Kp* = U k1* = 120/31 N m/rad; S = p + q = 1.24 (golden_smooth.json).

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