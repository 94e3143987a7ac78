// The command line's contract (CLI.md): JSON fields, CSV output, and the error channel.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdlib>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "test_utilities/golden.h"
#include "test_utilities/matchers.h"
#include "test_utilities/reference.h"
#include "test_utilities/run_cli.h"

namespace wip {
namespace {

using ::testing::HasSubstr;
using testing::RunCli;
namespace fs = std::filesystem;

fs::path TempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("wip_cli_files_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

int Lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

TEST(CliSimulate, AcceptanceRunMatchesTheReferenceTrajectory) {
  const auto r = RunCli("simulate --k1 1.5 --k2 0.05 --alpha0 0.5 --tau 20 --rtol 1e-12 "
                        "--atol 1e-14 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& f = j.at("final");
  const auto& ref = reference::kSimPaperFlat;
  EXPECT_NEAR(f.at("alpha").get<double>(), ref.alpha, 1e-7);
  EXPECT_NEAR(f.at("alpha_dot").get<double>(), ref.alpha_dot, 1e-7);
  EXPECT_NEAR(f.at("beta").get<double>(), ref.beta, 1e-7);
  EXPECT_NEAR(f.at("beta_dot").get<double>(), ref.beta_dot, 1e-7);
  EXPECT_EQ(f.at("mode").get<int>(), 1);
  EXPECT_GT(j.at("rhs_evaluations").get<long>(), 0);
  EXPECT_EQ(j.at("termination"), "reached_end");
  EXPECT_EQ(j.at("model").at("preset"), "paper");
  EXPECT_TRUE(j.contains("wip_version"));
  for (const char* key : {"events", "steps", "rejected"}) EXPECT_TRUE(j.contains(key)) << key;
}

TEST(CliSimulate, OutWritesTheTrajectoryCsv) {
  const fs::path csv = TempPath("traj.csv");
  const auto r = RunCli("simulate --tau 1 --dt-out 0.25 --out " + csv.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string text = testing::ReadFile(csv);
  EXPECT_THAT(text, HasSubstr("tau,alpha,alpha_dot,beta,beta_dot,A,mode\n"));
  EXPECT_EQ(Lines(text), 1 + 1 + 5);  // provenance, header, tau = 0, 0.25, ..., 1
  fs::remove(csv);
}

struct BadInput {
  std::string args;
  std::vector<std::string> message_parts;
};
std::string CaseName(const ::testing::TestParamInfo<BadInput>& info) {
  std::string name;
  for (char c : info.param.args) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return name + "_" + std::to_string(info.index);
}

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, ExitsWithStatus2AndOneLineNamingTheOptionAndLeavesNoFile) {
  const fs::path csv = TempPath("never.csv");
  fs::remove(csv);
  const auto r = RunCli("simulate " + GetParam().args + " --out " + csv.string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("wip: error: "));
  for (const auto& part : GetParam().message_parts) EXPECT_THAT(r.err, HasSubstr(part));
  EXPECT_FALSE(fs::exists(csv));
  EXPECT_TRUE(r.out.empty()) << r.out;
}

INSTANTIATE_TEST_SUITE_P(
    ErrorPaths, CliBadInput,
    ::testing::Values(
        BadInput{"--zeta -1", {"--zeta", "-1", "[0.001, 1000]"}},
        BadInput{"--rho 0", {"--rho", "[0.001, 1000]"}},
        BadInput{"--zeta nan", {"--zeta", "not a finite number"}},
        BadInput{"--k1 ''", {"--k1", "k1 = '' is empty", "allowed"}},     // issue 12: not the default
        BadInput{"--k1 abc", {"--k1", "'abc'", "allowed a finite number"}},  // CLI11's conversion error
        BadInput{"--model paperr", {"--model", "paperr", "paper, physical, physical-l"}},
        BadInput{"--surface ice", {"--surface", "ice", "flat, incline, soft, curve"}},
        BadInput{"--surface incline --eps 1.6", {"--eps", "1.6", "(-1.5708, 1.5708)"}},
        BadInput{"--surface curve --curve bumps:1", {"--curve", "bumps:AMP,WAVENUMBER"}},
        BadInput{"--surface curve", {"--curve"}},
        BadInput{"--tau 0", {"--tau", "[1e-06, 1e+06]"}},
        BadInput{"--rtol 5", {"--rtol", "[1e-15, 1)"}},
        BadInput{"--k1 inf", {"--k1", "not a finite number"}},
        BadInput{"--method euler", {"--method", "euler", "dopri5, rk4, rk78"}},
        BadInput{"--alpha0 abc", {"--alpha0"}},
        BadInput{"--no-such-option 1", {"no-such-option"}},
        BadInput{"--threshold gamma:1", {"--threshold", "gamma"}},
        BadInput{"--params /nonexistent.toml", {"--params", "/nonexistent.toml"}}),
    CaseName);

TEST(CliDerive, CheckPaperJsonListsEquationsProofsAndVerdicts) {
  const fs::path tex = TempPath("derive.tex");
  fs::remove(tex);
  const auto r = RunCli("derive --check-paper --states 20 --json --latex " + tex.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.at("all_passed").get<bool>());
  EXPECT_EQ(j.at("model"), "paper");
  bool has_alpha_ddot = false;
  for (const auto& e : j.at("equations")) {
    has_alpha_ddot = has_alpha_ddot || e.at("name") == "alpha_ddot";
    EXPECT_FALSE(e.at("latex").get<std::string>().empty());
  }
  EXPECT_TRUE(has_alpha_ddot);
  for (const auto& c : j.at("checks")) EXPECT_TRUE(c.at("passed").get<bool>()) << c.at("name");
  std::map<std::string, std::string> verdict;
  for (const auto& v : j.at("paper")) verdict[v.at("label")] = v.at("verdict");
  EXPECT_EQ(verdict.at("PID characteristic equation"), "wrong");
  EXPECT_EQ(verdict.at("calE_nu"), "not_conserved");
  EXPECT_EQ(verdict.at("EqPendulumOnWheel1WithStab1"), "inconsistent");
  EXPECT_THAT(testing::ReadFile(tex), HasSubstr("Stab1 (ERRATA row 31) & \\texttt{inconsistent}"));
}

TEST(CliDerive, UnknownModelOrSurfaceExitsWith2AndWritesNoLatex) {
  const fs::path tex = TempPath("never.tex");
  fs::remove(tex);
  for (const std::string args : {"--model paperr", "--surface ice", "--states -5"}) {
    const auto r = RunCli("derive " + args + " --latex " + tex.string());
    EXPECT_EQ(r.status, 2) << args << r.err;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_FALSE(fs::exists(tex));
  }
}

TEST(CliParams, MalformedRobotFileNamesTheKeyAndLine) {
  const fs::path toml = TempPath("robot.toml");
  {
    std::ofstream f(toml);
    f << "[robot]\npendulum_mass = 2.0\nwheel_mass = 0.2\nwheel_radius = -0.05\n"
         "pendulum_length = 0.25\n";
  }
  auto r = RunCli("simulate --params " + toml.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("--params"));  // issue 12: the option; the key is in the file
  EXPECT_THAT(r.err, HasSubstr("robot.wheel_radius = -0.05"));
  EXPECT_THAT(r.err, HasSubstr(":4:"));
  {
    std::ofstream f(toml);
    f << "[robot]\npendulum_mass = 2.0\nwheel_mass = 0.2\nwheel_radius = 0.05\n"
         "pendulum_length = 0.25\nwheel_colour = 3\n";
  }
  r = RunCli("simulate --params " + toml.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("wheel_colour"));
  EXPECT_THAT(r.err, HasSubstr(":6:"));
  {
    std::ofstream f(toml);
    f << "[robot]\npendulum_mass = 2.0\nwheel_mass = 0.2\nwheel_radius = 0.05\n"
         "pendulum_length = 0.25\n";
  }
  r = RunCli("simulate --params " + toml.string() + " --json --tau 1");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_DOUBLE_EQ(j["model"]["zeta"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(j["model"]["rho"].get<double>(), 0.2);
  fs::remove(toml);
}

// Issue 16 item 1: SI out wherever SI came in. The robot of si_test.cc, worked by hand:
// m = 5 kg, M = 0.5 kg, r = 0.08 m, l = 0.4 m, g = 10 m/s^2 (zeta = 10, rho = 0.2), so
// T = sqrt(l/g) = 0.2 s, U = 2 M r g = 0.8 N m (paper, physical) or 2 M l g = 4 N m (physical-l).
fs::path HandRobotFile(const std::string& name, const std::string& controller) {
  const fs::path toml = TempPath(name);
  std::ofstream f(toml);
  f << "[robot]\npendulum_mass = 5\nwheel_mass = 0.5\nwheel_radius = 0.08\npendulum_length = 0.4\n"
       "gravity = 10\ntorque_limit = 100\nwheel_speed_limit = 400\n" << controller;
  return toml;
}
constexpr double kSiTol = 1e-9;

TEST(CliSi, ControllerSectionInSiSetsTheGainsOfEachPreset) {
  // Kp = 1.2 N m/rad, Kd = 0.008 N m s/rad, Ki = 0.8 N m/(rad s):
  // physical: k1 = 1.2/0.8 = 1.5, k2 = 0.008/(0.8 * 0.2) = 0.05, k3 = 0.8 * 0.2/0.8 = 0.2;
  // physical-l (U = 4): k1 = 0.3, k2 = 0.01, k3 = 0.04, the same SI gains.
  const fs::path toml = HandRobotFile("si_pid.toml", "[controller]\nkp = 1.2\nkd = 0.008\nki = 0.8\n");
  struct Case { const char* model; double u, k1, k2, k3; bool physical; };
  for (const Case& c : {Case{"", 0.8, 1.5, 0.05, 0.2, true}, Case{"physical-l", 4.0, 0.3, 0.01, 0.04, true},
                        Case{"paper", 0.8, 1.5, 0.05, 0.2, false}}) {
    const std::string model = *c.model ? std::string(" --model ") + c.model : "";
    const auto r = RunCli("rh --params " + toml.string() + model + " --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["model"]["preset"], *c.model ? c.model : "physical");  // the default with --params
    const auto& g = j["model"]["gains"];
    EXPECT_NEAR(g["k1"].get<double>(), c.k1, kSiTol) << c.model;  // k1 = Kp / U
    EXPECT_NEAR(g["k2"].get<double>(), c.k2, kSiTol) << c.model;
    EXPECT_NEAR(g["k3"].get<double>(), c.k3, kSiTol) << c.model;
    const auto& si = j.at("si");
    EXPECT_EQ(si["physical"].get<bool>(), c.physical) << c.model;
    EXPECT_NEAR(si["time_scale_s"].get<double>(), 0.2, kSiTol);
    EXPECT_NEAR(si["torque_unit_N_m"].get<double>(), c.u, kSiTol);
    EXPECT_NEAR(si["kp_N_m_per_rad"].get<double>(), 1.2, kSiTol);
    EXPECT_NEAR(si["kd_N_m_s_per_rad"].get<double>(), 0.008, kSiTol);
    EXPECT_NEAR(si["ki_N_m_per_rad_s"].get<double>(), 0.8, kSiTol);
    EXPECT_NEAR(si["torque_limit_N_m"].get<double>(), 100.0, 1e-9);
    EXPECT_NEAR(si["wheel_speed_limit_rad_per_s"].get<double>(), 400.0, 1e-9);
    EXPECT_NEAR(si["wheel_speed_limit_m_per_s"].get<double>(), 32.0, 1e-9);  // r * 400
    // The threshold as Kp: U k1_min (a property of the robot, not of the gains' units).
    EXPECT_NEAR(si["kp_threshold_N_m_per_rad"].get<double>(),
                c.u * j["k1_min"].get<double>(), 1e-9);
  }
  // The physical threshold of model A, zeta (zeta + 2) / (2 (zeta + rho (zeta + 2))) = 4.8387...
  // (ERRATA.md row 25), times U = 0.8 N m.
  const auto e = RunCli("equilibria --params " + toml.string() + " --k3 0 --json");
  ASSERT_EQ(e.status, 0) << e.err;
  const auto je = nlohmann::json::parse(e.out);
  EXPECT_NEAR(je["si"]["kp_threshold_N_m_per_rad"].get<double>(), 0.8 * 4.8387096774, 1e-8);
  // A command-line gain wins over the file's.
  const auto k = RunCli("rh --params " + toml.string() + " --k1 2 --json");
  ASSERT_EQ(k.status, 0) << k.err;
  EXPECT_NEAR(nlohmann::json::parse(k.out)["si"]["kp_N_m_per_rad"].get<double>(), 1.6, kSiTol);
  fs::remove(toml);
}

TEST(CliSi, AnSiGainOutOfRangeIsRefusedNamingItsKeyLineAndSiRange) {
  const fs::path toml = HandRobotFile("si_bad.toml", "[controller]\nkp = 1e9\n");
  const auto r = RunCli("rh --params " + toml.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(Lines(r.err), 1);
  EXPECT_THAT(r.err, HasSubstr(":10: controller.kp = 1e+09 gives k1 = 1.25e+09"));
  EXPECT_THAT(r.err, HasSubstr("allowed controller.kp in [-8000, 8000] N m/rad"));  // U kMaxGain
  fs::remove(toml);
}

TEST(CliSi, WithoutParamsThereIsNoSiBlockAndThePresetStaysPaper) {
  const auto r = RunCli("rh --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j.contains("si"));
  EXPECT_EQ(j["model"]["preset"], "paper");
}

TEST(CliSi, SimulateGivesTimesAndWheelSpeedsInSeconds) {
  const fs::path toml = HandRobotFile("si_sim.toml", "");
  const auto r = RunCli("simulate --params " + toml.string() + " --k1 6 --alpha0 0.1 --tau 5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& f = j["final"];
  const auto& sf = j.at("si").at("final");
  EXPECT_NEAR(sf["t_s"].get<double>(), 0.2 * f["tau"].get<double>(), kSiTol);  // t = T tau = 1 s
  EXPECT_NEAR(sf["t_s"].get<double>(), 1.0, kSiTol);
  EXPECT_NEAR(sf["beta_dot_rad_per_s"].get<double>(), f["beta_dot"].get<double>() / 0.2, kSiTol);
  EXPECT_NEAR(sf["ground_speed_m_per_s"].get<double>(), 0.08 * f["beta_dot"].get<double>() / 0.2,
              kSiTol);
  EXPECT_NEAR(sf["alpha_dot_rad_per_s"].get<double>(), f["alpha_dot"].get<double>() / 0.2, kSiTol);
  EXPECT_TRUE(j["si"]["physical"].get<bool>());
  // The text summary gives the same in SI.
  const auto t = RunCli("simulate --params " + toml.string() + " --k1 6 --alpha0 0.1 --tau 5");
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_THAT(t.out, HasSubstr("T = sqrt(l/g) = 0.2 s, U = 2 M r g = 0.8 N·m"));
  EXPECT_THAT(t.out, HasSubstr("Kp = 4.8 N·m/rad"));  // U k1 = 0.8 * 6
  EXPECT_THAT(t.out, HasSubstr("SI final: t = 1 s"));
  fs::remove(toml);
}

TEST(CliSi, PaperCycleGivesPeriodAndDwellInSecondsAndIsMarkedNotPhysical) {
  const fs::path toml = HandRobotFile("si_cycle.toml", "");
  const auto r = RunCli("cycle --params " + toml.string() + " --model paper --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // golden_soft.json pid.exact.IC1_bd0.period and stick_dwell, times T = 0.2 s
  EXPECT_NEAR(j["period"].get<double>(), 1925.1868606790729, 1e-4);
  const auto& si = j.at("si");
  EXPECT_FALSE(si["physical"].get<bool>());
  EXPECT_NEAR(si["period_s"].get<double>(), 0.2 * 1925.1868606790729, 2e-5);
  EXPECT_NEAR(si["dwell_s"].get<double>(), 0.2 * 4.976413443030651, 2e-6);
  EXPECT_NEAR(si["nu_N_m"].get<double>(), 0.1 * 0.4, kSiTol);  // nu M g r
  ASSERT_EQ(si["switch_times_s"].size(), j["switch_times"].size());
  EXPECT_NEAR(si["switch_times_s"][0].get<double>(), 0.2 * j["switch_times"][0].get<double>(), kSiTol);
  fs::remove(toml);
}

TEST(CliSi, BasinGivesItsWindowsInRadAndRadPerSecond) {
  const fs::path toml = HandRobotFile("si_basin.toml", "");
  const auto r = RunCli("basin --params " + toml.string() + " --k1 6 --grid 4x4 --tau 5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto si = nlohmann::json::parse(r.out).at("si");
  EXPECT_NEAR(si["alpha_window_rad"][0].get<double>(), -1.5, kSiTol);
  EXPECT_NEAR(si["alpha_dot_window_rad_per_s"][1].get<double>(), 1.5 / 0.2, kSiTol);
  EXPECT_NEAR(si["horizon_s"].get<double>(), 1.0, kSiTol);
  EXPECT_NEAR(si["kp_N_m_per_rad"].get<double>(), 4.8, kSiTol);
  fs::remove(toml);
}

TEST(CliSi, SweepGivesTheSweptGainAndTheThresholdsInSi) {
  const fs::path toml = HandRobotFile("si_sweep.toml", "");
  const auto r = RunCli("sweep --params " + toml.string() + " --param k1 --from 1 --to 2 --steps 3 "
                        "--quantity threshold --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& sweep = j.at("si").at("sweep");
  EXPECT_EQ(sweep["param"], "kp_N_m_per_rad");
  ASSERT_EQ(sweep["values"].size(), 3u);
  EXPECT_NEAR(sweep["values"][2].get<double>(), 0.8 * 2.0, kSiTol);  // Kp = U k1
  EXPECT_NEAR(sweep["kp_threshold_N_m_per_rad"][0].get<double>(),
              0.8 * j["rows"][0]["k1_threshold"].get<double>(), kSiTol);
  fs::remove(toml);
}

TEST(CliSi, TunePrintsFirmwareReadyTunedGains) {
  const fs::path toml = HandRobotFile("si_tune.toml", "");
  const auto r = RunCli("tune --params " + toml.string() + " --objective decay --bound k1:5:20 "
                        "--bound k2:0.01:2 --bound k3:0:1 --global-evaluations 40 "
                        "--local-evaluations 20 --history '' --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& g = j["gains"];  // the tuned ones
  const auto& si = j.at("si");
  EXPECT_NEAR(si["kp_N_m_per_rad"].get<double>(), 0.8 * g["k1"].get<double>(), kSiTol);
  EXPECT_NEAR(si["kd_N_m_s_per_rad"].get<double>(), 0.8 * 0.2 * g["k2"].get<double>(), kSiTol);
  EXPECT_NEAR(si["ki_N_m_per_rad_s"].get<double>(), 0.8 * g["k3"].get<double>() / 0.2, kSiTol);
  EXPECT_TRUE(si.contains("start"));
  const auto t = RunCli("tune --params " + toml.string() + " --objective decay --bound k1:5:20 "
                        "--bound k2:0.01:2 --bound k3:0:1 --global-evaluations 40 "
                        "--local-evaluations 20 --history ''");
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_THAT(t.out, HasSubstr("firmware gains (tuned, SI): Kp = "));
  fs::remove(toml);
}

TEST(CliEquilibria, JsonListsEquilibriaThresholdAndFolds) {
  const auto r = RunCli("equilibria --surface incline --eps 0.2 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["equilibria"].size(), 3u);
  // golden_smooth.json inclined_PD.P.cases[1]: center 0.055084273729660946 (stable focus, k2 > 0)
  EXPECT_NEAR(j["equilibria"][1]["alpha"].get<double>(), 0.055084273729660946, 1e-10);
  EXPECT_EQ(j["equilibria"][1]["type"], "stable_focus");
  for (const char* key : {"alpha", "type", "eigenvalues", "energy", "beta_ddot", "tangent", "enclosure", "certified"}) {
    EXPECT_TRUE(j["equilibria"][0].contains(key)) << key;
  }
  // Each certified enclosure holds the reference root, not only the toolkit's own alpha, and is
  // tight: golden_smooth.json inclined_PD.P.cases[1].equilibria[*].alpha (k1 = 1.5, eps = 0.2).
  const auto& golden = testing::GoldenSmooth()["inclined_PD"]["P"]["cases"][1];
  ASSERT_EQ(golden["k1"].get<double>(), 1.5);
  ASSERT_EQ(golden["equilibria"].size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const double root = golden["equilibria"][i]["alpha"].get<double>();
    const auto& e = j["equilibria"][i];
    ASSERT_EQ(e["enclosure"].size(), 2u);
    EXPECT_TRUE(e["certified"].get<bool>()) << i;
    EXPECT_LE(e["enclosure"][0].get<double>(), root) << i;
    EXPECT_GE(e["enclosure"][1].get<double>(), root) << i;
    EXPECT_LT(e["enclosure"][1].get<double>() - e["enclosure"][0].get<double>(), 1e-8) << i;
  }
  EXPECT_NEAR(j["k1_threshold"].get<double>(), reference::kPaperK1Threshold, 1e-12);
  ASSERT_GE(j["folds"].size(), 1u);
  EXPECT_NEAR(j["folds"][0]["value"].get<double>(), 1.1826397142731022, 1e-9);
}

TEST(CliEquilibria, JsonListsEachEnclosureAndTheCertificate) {
  // Issue 11 (a): 2.7e-11 above the incline fold (golden_smooth.json inclined_PD.P.k1_saddle_node)
  const auto r = RunCli("equilibria --surface incline --eps 0.2 --k1 1.1826397143 --k2 0 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["certified"].get<bool>());
  EXPECT_TRUE(j["undecided"].empty());
  ASSERT_EQ(j["equilibria"].size(), 3u);
  // The roots of G at this k1 from an independent computation (mpmath at 40 digits on ERRATA.md
  // 2.3-2.4's G; `python3 tests/data/reference/scripts/incline_roots_near_fold.py`): the pair
  // 1.3e-5 apart straddles golden_smooth.json inclined_PD.P.k1_saddle_node.alpha, and each
  // enclosure holds its reference root and no other.
  const double roots[] = {-0.25780340111274581902, 0.44154935892914274384, 0.44156273970723252015};
  const double fold_alpha = testing::GoldenSmooth()["inclined_PD"]["P"]["k1_saddle_node"]["alpha"].get<double>();
  for (size_t i = 0; i < 3; ++i) {
    const auto& e = j["equilibria"][i];
    ASSERT_EQ(e["enclosure"].size(), 2u);
    EXPECT_LE(e["enclosure"][0].get<double>(), roots[i]) << i;
    EXPECT_GE(e["enclosure"][1].get<double>(), roots[i]) << i;
    EXPECT_NEAR(e["alpha"].get<double>(), roots[i], 1e-9) << i;
    EXPECT_TRUE(e["certified"].get<bool>());
  }
  EXPECT_LT(j["equilibria"][1]["enclosure"][1].get<double>(), fold_alpha);
  EXPECT_GT(j["equilibria"][2]["enclosure"][0].get<double>(), fold_alpha);
  // At the fold itself the double root is an undecided cell, and the search is not certified.
  const auto f = RunCli("equilibria --surface incline --eps 0.2 --k1 1.1826397142731022 --k2 0 --json");
  ASSERT_EQ(f.status, 0) << f.err;
  const auto k = nlohmann::json::parse(f.out);
  EXPECT_FALSE(k["certified"].get<bool>());
  ASSERT_EQ(k["undecided"].size(), 1u);
  EXPECT_LE(k["undecided"][0][0].get<double>(), 0.4415560493);
  EXPECT_GE(k["undecided"][0][1].get<double>(), 0.4415560493);
}

// Issue 30 item 3: the text prints alpha only to the decimals its enclosure proves. Beside the
// fold the enclosures are 6e-10 wide: the reference roots above, 0.441549358929 and 0.441562739707,
// read 0.441549359 and 0.441562740; at the fold the undecided cell is 2e-7 wide; elsewhere 12.
TEST(CliEquilibria, TextPrintsAlphaToTheDecimalsItsEnclosureProves) {
  const auto r = RunCli("equilibria --surface incline --eps 0.2 --k1 1.1826397143 --k2 0");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("alpha = -0.257803401113 "));
  EXPECT_THAT(r.out, HasSubstr("alpha = +0.441549359 "));
  EXPECT_THAT(r.out, HasSubstr("alpha = +0.441562740 "));
  const auto f = RunCli("equilibria --surface incline --eps 0.2 --k1 1.1826397142731022 --k2 0");
  ASSERT_EQ(f.status, 0) << f.err;
  EXPECT_THAT(f.out, HasSubstr("alpha = +0.441556 "));
}

TEST(CliSeparatrix, JsonDescribesTheBoundingCurveAndWritesIt) {
  const fs::path csv = TempPath("curve.csv");
  const auto r = RunCli("separatrix --json --out " + csv.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["kind"], "heteroclinic");
  // golden_smooth.json horizontal_PD.P.cases[1].separatrix.area_quadrature
  EXPECT_NEAR(j["area"].get<double>(), 1.5021671215357557, 1e-8);
  for (const char* key : {"saddles", "level", "alpha_dot_max", "alpha_range", "agreement", "loops"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_THAT(testing::ReadFile(csv), HasSubstr("alpha,alpha_dot\n"));
  fs::remove(csv);
}

TEST(CliBasin, JsonReportsTheCaughtFraction) {
  const auto r = RunCli("basin --grid 12x10 --tau 100 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["trajectories"].get<int>(), 120);
  for (const char* key : {"caught_fraction", "caught_area", "separatrix_area", "rhs_evaluations",
                          "exact", "exact_area", "exact_area_error", "boundary_length",
                          "grid_error_bound"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_GT(j["caught_fraction"].get<double>(), 0.0);
  ASSERT_TRUE(j["exact"].get<bool>()) << j["exact_message"];
  EXPECT_GT(j["exact_area"].get<double>(), j["separatrix_area"].get<double>());
  EXPECT_GT(j["exact_area_error"].get<double>(), 0.0);
  EXPECT_LT(j["exact_area_error"].get<double>(), 1e-8);
}

TEST(CliBasin, TextPrintsTheExactAreaToTheDigitsItsErrorEstimateLeavesCorrect) {
  // Issue 30: W1's area 2.1056710773 (tests/data/reference/exact_basin_area.py) with an estimate
  // of about 1e-10 is printed to 9 decimals, not to a fixed 6 or the 9 digits that were wrong.
  const auto r = RunCli("basin --grid 2x2 --k1 1.5 --k2 0.05");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("exact basin area 2.105671077 +- "));
}

TEST(CliBasin, TheEnginesAreNamedInJsonAndWriteTheSameCsvOnW1Cells) {
  // --engine ensemble (the default; simd is its old name) and scalar: JSON says which ran where; a 40 x 40 W1 grid is the
  // same bytes from both (no cell of it ends within the tolerance of the boundary).
  const fs::path a = TempPath("basin_simd.csv"), b = TempPath("basin_scalar.csv");
  const auto simd = RunCli("basin --grid 40x40 --tau 200 --rtol 1e-8 --json --out " + a.string());
  const auto scalar = RunCli("basin --grid 40x40 --tau 200 --rtol 1e-8 --engine scalar --json --out " + b.string());
  ASSERT_EQ(simd.status, 0) << simd.err;
  ASSERT_EQ(scalar.status, 0) << scalar.err;
  const auto js = nlohmann::json::parse(simd.out), jc = nlohmann::json::parse(scalar.out);
  EXPECT_EQ(js["engine"], "ensemble");
  EXPECT_FALSE(js["simd_target"].get<std::string>().empty());
  EXPECT_GE(js["lanes"].get<int>(), 2);
  EXPECT_EQ(jc["engine"], "scalar");
  EXPECT_TRUE(jc["simd_target"].is_null());
  EXPECT_EQ(jc["lanes"].get<int>(), 1);
  EXPECT_EQ(js["caught"], jc["caught"]);
  std::ifstream fa(a), fb(b);
  const std::string sa((std::istreambuf_iterator<char>(fa)), {}), sb((std::istreambuf_iterator<char>(fb)), {});
  EXPECT_EQ(sa, sb);
  EXPECT_GT(sa.size(), 1600u * 10);
  const auto bad = RunCli("basin --grid 4x4 --engine gpu");
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.err, HasSubstr("--engine"));
  EXPECT_THAT(bad.err, HasSubstr("ensemble, scalar, simd"));
}

TEST(CliSimulate, SoftGroundStreamsTheTrajectoryWithItsModes) {
  // Soft ground streams its samples to --out (SoftOptions::on_sample): one row per dt_out to the
  // JSON's final tau, each with its mode.
  const fs::path csv = TempPath("soft_stream.csv");
  const auto r = RunCli("simulate --surface soft --alpha0 -0.1 --alpha-dot0 -0.1 --tau 50 --dt-out 0.5 "
                        "--json --out " + csv.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::ifstream in(csv);
  std::string line, header;
  int rows = 0;
  std::string last;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header.empty()) {
      header = line;
      continue;
    }
    ++rows;
    last = line;
    EXPECT_EQ(line.substr(line.rfind(',') + 1), "-1") << line;  // slipping backwards until tau ~ 1000
  }
  EXPECT_EQ(header, "tau,alpha,alpha_dot,beta,beta_dot,A,mode");
  EXPECT_EQ(rows, 101);  // tau = 0, 0.5, ..., 50
  EXPECT_EQ(last.substr(0, last.find(',')), "50");
  EXPECT_NEAR(j["final"]["tau"].get<double>(), 50.0, 1e-12);
}

TEST(CliBasin, JsonSaysWhyThereIsNoExactAreaForPid) {
  const auto r = RunCli("basin --k3 0.05 --grid 4x4 --tau 5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["exact"].get<bool>());
  EXPECT_TRUE(j["exact_area"].is_null());
  EXPECT_TRUE(j["grid_error_bound"].is_null());
  EXPECT_THAT(j["exact_message"].get<std::string>(), HasSubstr("3-D"));
}

TEST(CliSweep, JsonRowsAndExactFold) {
  const auto r = RunCli("sweep --param eps --from 0 --to 0.3 --steps 7 --model physical-l "
                        "--quantity area --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["rows"].size(), 7u);
  ASSERT_EQ(j["folds"].size(), 1u);
  // golden_smooth.json eps_table_k1_1p5.B.eps_max
  EXPECT_NEAR(j["folds"][0]["value"].get<double>(), 0.2121835154410232, 1e-9);
}

TEST(CliPhaseCommands, BadInputExitsWithStatus2) {
  for (const std::string args : {"basin --grid 0x5", "basin --alpha 1:0", "basin --grid 5", 
                                 "sweep --param k9", "sweep --steps 1", "sweep --quantity size",
                                 "equilibria --range 1 -1", "basin --threads -1"}) {
    const auto r = RunCli(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_EQ(Lines(r.err), 1) << args << ": " << r.err;
  }
}

TEST(CliRh, JsonHasTheCubicRouthArrayAndBothConditions) {
  const auto r = RunCli("rh --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // golden_smooth.json PID_linearised.P: coefficients 1, 1.048, 1.86, 0.262, k3_max = 1.86 k2
  EXPECT_NEAR(j["coefficients"][1].get<double>(), 1.048, 1e-12);
  EXPECT_NEAR(j["coefficients"][3].get<double>(), 0.262, 1e-12);
  EXPECT_TRUE(j["hurwitz"].get<bool>());
  EXPECT_NEAR(j["k3_max"].get<double>(), 0.372, 1e-12);
  EXPECT_NEAR(j["s"].get<double>(), 5.24, 1e-12);
  for (const char* key : {"roots", "routh_array", "conditions", "k1_min", "paper_condition"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  const auto bad = nlohmann::json::parse(RunCli("rh --k3 0.45 --json").out);
  EXPECT_FALSE(bad["hurwitz"].get<bool>());
  EXPECT_TRUE(bad["paper_condition"]["holds"].get<bool>());
  EXPECT_FALSE(bad["paper_condition"]["agrees_with_exact"].get<bool>());
}

TEST(CliMap, JsonAndCsvOfTheK2K3Plane) {
  const fs::path csv = TempPath("map.csv");
  const auto r = RunCli("map --x k2:0:1:21 --y k3:0:1:21 --json --out " + csv.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["points"].get<int>(), 441);
  EXPECT_GT(j["stable_fraction"].get<double>(), 0.5);
  EXPECT_TRUE(j.contains("rhs_evaluations"));
  EXPECT_EQ(Lines(testing::ReadFile(csv)), 2 + 441);
  fs::remove(csv);
}

TEST(CliTune, ReportsGainsObjectiveAndThePapersValue) {
  const fs::path hist = TempPath("hist.csv");
  const auto r = RunCli("tune --objective decay --bound k1:0.5:5 --bound k2:0.01:2 --bound k3:0:1 "
                        "--seed 3 --json --history " + hist.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["objective"].get<double>(), j["paper_objective"].get<double>());
  for (const char* key : {"gains", "evaluations", "termination", "history_csv"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(Lines(testing::ReadFile(hist)), 1 + j["evaluations"].get<int>());
  fs::remove(hist);
  EXPECT_EQ(RunCli("tune --objective decay").status, 2);  // no bound
  EXPECT_EQ(RunCli("tune --bound k9:0:1").status, 2);
}

TEST(CliSoft, FilippovSimulationListsModeEvents) {
  const auto r = RunCli("simulate --surface soft --method filippov --alpha0 -0.1 --alpha-dot0 -0.1 "
                        "--tau 1000 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_GE(j["events"].size(), 2u);
  // golden_soft.json pid.exact.IC1_bd0.events[0..1]
  EXPECT_EQ(j["events"][0]["kind"], "stick");
  EXPECT_NEAR(j["events"][0]["tau"].get<double>(), 741.5648179065994, 1e-5);
  EXPECT_EQ(j["events"][1]["kind"], "slip");
  EXPECT_EQ(j["events"][1]["mode_after"].get<int>(), 1);
  EXPECT_EQ(j["final"]["mode"].get<int>(), 1);
  for (const char* m : {"naive-sign", "tanh", "moreau-jean"}) {
    EXPECT_EQ(RunCli(std::string("simulate --surface soft --tau 10 --method ") + m).status, 0) << m;
  }
  EXPECT_EQ(RunCli("simulate --surface soft --method dopri5").status, 2);
}

TEST(CliCycle, JsonReportsPeriodDwellAndNoise) {
  const auto r = RunCli("cycle --noise 1e-6 --runs 2 --noise-horizon 900 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // golden_soft.json pid.exact.IC1_bd0.period and stick_dwell
  EXPECT_NEAR(j["period"].get<double>(), 1925.1868606790729, 1e-4);
  EXPECT_NEAR(j["stick_dwell"].get<double>(), 4.976413443030651, 1e-5);
  for (const char* key : {"switch_times", "amplitude", "contraction", "noise"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  for (const char* key : {"switch_time_mean", "switch_time_std", "period_mean", "period_std",
                          "wrong_way_fraction"}) {
    EXPECT_TRUE(j["noise"].contains(key)) << key;
  }
}

TEST(CliEquilibria, SoftBranchesMarkVirtualRoots) {
  const auto r = RunCli("equilibria --surface soft --nu 0.5 --k3 0 --branch 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["equilibria"].size(), 3u);
  EXPECT_TRUE(j["equilibria"][0]["virtual"].get<bool>());
  EXPECT_FALSE(j["equilibria"][1]["virtual"].get<bool>());
  // golden_soft.json pd_stationary_points.branches["s=+1"].roots[1]
  EXPECT_NEAR(j["equilibria"][1]["alpha"].get<double>(), 0.13694028270838146, 1e-10);
  EXPECT_EQ(RunCli("equilibria --surface soft --branch 2").status, 2);
}

TEST(CliReport, MalformedStudyExitsWith2AndLeavesNothingInDir) {
  const fs::path study = TempPath("bad-study.toml");
  {
    std::ofstream f(study);
    f << "[model]\nzeta = 10\n[soft]\nnu_pid = -0.1\n";
  }
  const fs::path dir = TempPath("report-never");
  fs::remove_all(dir);
  const auto r = RunCli("report --out " + dir.string() + " --study " + study.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("soft.nu_pid"));
  EXPECT_THAT(r.err, HasSubstr(":4:"));
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir));
}

// Issue 16 item 3: a robot study's floor in N m is judged with the robot, before any work. The
// robot: M g r = 0.5 kg * 10 m/s^2 * 0.08 m = 0.4 N m, so nu_N_m in [0, 100 * 0.4] = [0, 40].
TEST(CliReport, ARobotStudysBadFloorExitsWith2NamingTheFieldAndItsRange) {
  const fs::path study = TempPath("bad-floor.toml");
  const fs::path dir = TempPath("report-floor-never");
  for (const char* nu : {"-0.5", "40.5", "nan"}) {
    {
      std::ofstream f(study);
      f << "[robot]\npendulum_mass = 5\nwheel_mass = 0.5\nwheel_radius = 0.08\npendulum_length = 0.4\n"
           "gravity = 10\n[controller]\nkp = 6\nkd = 0.16\n[soft]\nnu_N_m = " << nu << "\n";
    }
    fs::remove_all(dir);
    const auto r = RunCli("report --out " + dir.string() + " --study " + study.string());
    EXPECT_EQ(r.status, 2) << nu;
    EXPECT_THAT(r.err, HasSubstr("--study")) << nu;
    EXPECT_THAT(r.err, HasSubstr(":11: soft.nu_N_m")) << nu;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir)) << nu;
    if (std::string(nu) != "nan") {
      EXPECT_THAT(r.err, HasSubstr("[0, 40] N m")) << nu;
    }
  }
}

TEST(CliReport, SmallStudyListsItsFiles) {
  const fs::path study = TempPath("small-study.toml");
  {
    std::ofstream f(study);
    f << "title = \"small\"\n[model]\npresets = [\"paper\"]\n[pid]\nmap_points = 5\n"
         "[tuning]\nenabled = false\n[soft]\ntau = 1000.0\n";
  }
  const fs::path dir = TempPath("report-small");
  fs::remove_all(dir);
  const auto r = RunCli("report --out " + dir.string() + " --study " + study.string() + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["files"].size(), 15u);
  for (const auto& f : j["files"]) EXPECT_TRUE(fs::exists(dir / f.get<std::string>())) << f;
  EXPECT_TRUE(j["key_numbers"].contains("soft_cycle_period"));
  fs::remove_all(dir);
}

// The exit status of `report --pdf` follows the PDF's status: a missing TeX is no error (the .tex
// and CSVs are the report), a failed typesetting is. A stand-in pdflatex on PATH decides which.
TEST(CliReport, PdfExitStatusFollowsThePdfStatus) {
  const fs::path bin = TempPath("fake-tex-bin");
  fs::create_directories(bin);
  const fs::path study = TempPath("pdf-study.toml");
  std::ofstream(study) << "[model]\npresets = [\"paper\"]\n[phase_plane]\nportrait_tilts = [0.5]\n"
                          "[pid]\nmap_points = 5\n[tuning]\nenabled = false\n[soft]\ntau = 1000.0\n";
  const std::string old_path = std::getenv("PATH") ? std::getenv("PATH") : "";
  const fs::path dir = TempPath("report-pdf-status");
  const std::string args = "report --pdf --out " + dir.string() + " --study " + study.string();
  // No pdflatex on PATH: exit 0, the reason on stderr, no PDF.
  ::setenv("PATH", bin.c_str(), 1);
  const auto none = RunCli(args);
  EXPECT_EQ(none.status, 0) << none.err;
  EXPECT_THAT(none.err, HasSubstr("pdflatex not found"));
  EXPECT_FALSE(fs::exists(dir / "report.pdf"));
  // A pdflatex that fails: exit 1, its last word in the one line, nothing written (issue 30).
  const fs::path tex = bin / "pdflatex";
  std::ofstream(tex) << "#!/bin/sh\necho 'stand-in pdflatex fails'\nexit 1\n";
  fs::permissions(tex, fs::perms::owner_all);
  const auto failed = RunCli(args);
  ::setenv("PATH", old_path.c_str(), 1);
  EXPECT_EQ(failed.status, 1) << failed.err;
  EXPECT_THAT(failed.err, HasSubstr("pdflatex failed"));
  EXPECT_THAT(failed.err, HasSubstr("stand-in pdflatex fails"));
  EXPECT_FALSE(fs::exists(dir / "report.latex.log"));
  fs::remove_all(dir);
  fs::remove_all(bin);
}

TEST(CliHelp, HelpAndVersionExitZero) {
  EXPECT_EQ(RunCli("--help").status, 0);
  const auto v = RunCli("--version");
  EXPECT_EQ(v.status, 0);
  EXPECT_THAT(v.out, HasSubstr("0."));
}

// Issue 12: an output that cannot be written is refused before any work, naming the option.
struct BadOutput {
  std::string command;  // with PATH for the output
  std::string option;   // the option the message names
};

class CliBadOutput : public ::testing::TestWithParam<BadOutput> {};

TEST_P(CliBadOutput, IsRefusedUpFrontWithStatus2NamingTheOption) {
  for (const std::string& path : std::vector<std::string>{"/nonexistent/dir/x.csv", fs::temp_directory_path().string(), "/dev/full"}) {
    std::string command = GetParam().command;
    command.replace(command.find("PATH"), 4, path);
    const auto start = std::chrono::steady_clock::now();
    const auto r = RunCli(command);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(r.status, 2) << command << ": " << r.err;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr(GetParam().option + ": ")) << command;
    EXPECT_THAT(r.err, HasSubstr(path)) << command;
    EXPECT_THAT(r.err, HasSubstr("allowed")) << command;
    EXPECT_LT(seconds, 5.0) << command << ": refused after the work, not before";
  }
  EXPECT_FALSE(fs::exists("/dev/full") && !fs::is_character_file("/dev/full"));  // never replaced
}

TEST(CliOutput, AFifoIsRefusedAndKept) {
  const fs::path fifo = TempPath("fifo.csv");
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto r = RunCli("simulate --tau 1 --out " + fifo.string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--out: "));
  EXPECT_THAT(r.err, HasSubstr("special file"));
  EXPECT_TRUE(fs::is_fifo(fifo));
  fs::remove(fifo);
}

TEST(CliOutput, AReportOutThatIsAFileOrInAMissingDirectoryIsRefusedBeforeAnyWork) {
  const fs::path file = TempPath("not-a-dir");
  { std::ofstream(file) << "x\n"; }
  for (const std::string& out : {file.string(), std::string("/nonexistent/dir/report")}) {
    const auto r = RunCli("report --out " + out);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(Lines(r.err), 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr("--out: "));
    EXPECT_THAT(r.err, HasSubstr(out));
  }
  EXPECT_EQ(testing::ReadFile(file), "x\n");
  fs::remove(file);
}

INSTANTIATE_TEST_SUITE_P(
    Outputs, CliBadOutput,
    ::testing::Values(BadOutput{"simulate --tau 5 --out PATH", "--out"},
                      BadOutput{"basin --grid 40x40 --out PATH", "--out"},
                      BadOutput{"map --x k2:0:1:41 --y k3:0:1:41 --boundary-out PATH", "--boundary-out"},
                      BadOutput{"tune --objective decay --bound k1:0.5:5 --global-evaluations 50 --local-evaluations 20 --history PATH", "--history"},
                      BadOutput{"derive --latex PATH", "--latex"}),
    [](const ::testing::TestParamInfo<BadOutput>& info) {
      return info.param.command.substr(0, info.param.command.find(' '));
    });

// --out through a symlink: the link is kept and its target written (created if the link dangles).
void ExpectWrittenThroughLink(bool target_exists) {
  const fs::path target = TempPath("link-target.csv"), link = TempPath("link.csv");
  fs::remove(link);
  fs::remove(target);
  if (target_exists) std::ofstream(target) << "old\n";
  fs::create_symlink(target, link);
  const auto r = RunCli("simulate --tau 1 --out " + link.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_THAT(testing::ReadFile(target), HasSubstr("tau,alpha"));
  fs::remove(link);
  fs::remove(target);
}

TEST(CliOutput, ADanglingSymlinkIsKeptAndItsTargetCreated) { ExpectWrittenThroughLink(false); }

TEST(CliOutput, ASymlinkIsFollowedAndKept) { ExpectWrittenThroughLink(true); }

TEST(CliOutput, TuneWritesItsGainsToOut) {
  const fs::path csv = TempPath("tuned.csv");
  fs::remove(csv);
  const auto r = RunCli("tune --objective decay --bound k1:0.5:5 --bound k2:0.01:2 --bound k3:0:1 --global-evaluations 40 --local-evaluations 20 --history '' --out " + csv.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(testing::ReadFile(csv), HasSubstr("k1,k2,k3,h0,objective,feasible"));
  fs::remove(csv);
}

TEST(CliErrors, AnUnknownSubcommandIsNamedWithTheOnesThereAre) {
  const auto r = RunCli("foo");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("unknown subcommand 'foo': allowed simulate"));
  EXPECT_THAT(r.err, HasSubstr("derive"));
}

TEST(CliErrors, ThreadsBeyondASmallMultipleOfTheCoresAreRefused) {
  const auto r = RunCli("basin --grid 10x10 --threads 10000");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--threads: threads = 10000 is out of range: allowed 0"));
}

TEST(CliContinuation, HopfPointWithItsLyapunovCoefficientInJsonAndCsv) {
  const fs::path csv = TempPath("continue_branch.csv");
  fs::remove(csv);
  const auto r = RunCli("continue --param k3 --from 0.05 --to 1 --json --out " + csv.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_GT(j["branch"].size(), 10u);
  for (const char* key : {"k3", "alpha", "type", "eigenvalues"}) {
    EXPECT_TRUE(j["branch"][0].contains(key)) << key;
  }
  bool hopf = false;
  for (const auto& s : j["special_points"]) {
    if (s["kind"] != "hopf") continue;
    hopf = true;
    // ERRATA.md 2.5 (golden_smooth.json PID_linearised.P.k3_max_table: k2 = 0.2 -> 0.372).
    EXPECT_NEAR(s["k3"].get<double>(), 0.372, 1e-10);
    EXPECT_GT(s["lyapunov_coefficient"].get<double>(), 0.0);  // subcritical
    EXPECT_THAT(s["note"].get<std::string>(), HasSubstr("subcritical"));
  }
  EXPECT_TRUE(hopf);
  EXPECT_EQ(j["special_points"].back()["kind"], "end");
  EXPECT_NEAR(j["special_points"].back()["k3"].get<double>(), 1.0, 1e-12);
  EXPECT_THAT(j["lyapunov_normalisation"].get<std::string>(), HasSubstr("<q,q> = <p,q> = 1"));
  std::ifstream in(csv);
  std::string line, all;
  int rows = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    ++rows;
    all += line + "\n";
  }
  EXPECT_EQ(rows, static_cast<int>(j["branch"].size()) + 1);  // the header and one row per point
  EXPECT_THAT(all, HasSubstr(",hopf,"));
}

TEST(CliContinuation, CyclesFromTheHopfPointWithPeriodsAmplitudesAndMultipliersInJsonAndCsv) {
  const fs::path csv = TempPath("continue_cycles.csv");
  fs::remove(csv);
  const auto r = RunCli("continue --surface incline --eps 0.4 --param k3 --from 0.05 --to 0.2 "
                        "--start cycle --json --out " + csv.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["curve"], "cycle");
  ASSERT_GT(j["branch"].size(), 10u);
  const auto& p = j["branch"][5];
  for (const char* key : {"k3", "alpha", "A", "type", "period", "amplitude", "multipliers", "stable"}) {
    EXPECT_TRUE(p.contains(key)) << key;
  }
  EXPECT_TRUE(p["amplitude"].contains("beta_dot"));
  EXPECT_EQ(p["multipliers"].size(), 3u);
  EXPECT_EQ(p["type"], "stable_cycle");  // supercritical: the cycle born is stable
  std::vector<std::string> kinds;
  for (const auto& s : j["special_points"]) kinds.push_back(s["kind"]);
  EXPECT_THAT(kinds, ::testing::ElementsAre("hopf", "fold_of_cycles", "end"));
  const std::string text = testing::ReadFile(csv);
  EXPECT_THAT(text, HasSubstr("period,dwell,amplitude_alpha,amplitude_beta_dot,stable"));
  EXPECT_THAT(text, HasSubstr("fold_of_cycles"));
}

TEST(CliContinuation, FoldCurveInTwoParametersEndsInTheCusp) {
  const auto r = RunCli("continue --model physical-l --k3 0 --k2 0.05 --param eps --from -0.1 "
                        "--to 0.5 --start fold --param2 k1 --from2 1.5 --to2 0.5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["curve"], "fold");
  ASSERT_GT(j["branch"].size(), 10u);
  EXPECT_TRUE(j["branch"][0].contains("eps"));
  EXPECT_TRUE(j["branch"][0].contains("k1"));
  int cusps = 0;
  for (const auto& s : j["special_points"]) {
    if (s["kind"] != "cusp") continue;
    ++cusps;
    // golden_smooth.json PID_linearised.B.k1_min: the flat pitchfork k1* = 0.967741935483871.
    EXPECT_NEAR(s["k1"].get<double>(), 0.967741935483871, 1e-10);
    EXPECT_NEAR(s["eps"].get<double>(), 0.0, 1e-10);
  }
  EXPECT_EQ(cusps, 1);
}

TEST(CliContinuation, StickSlipBranchInNuStartsOnThePaperCycleInJsonAndCsv) {
  const fs::path csv = TempPath("continue_stick_slip.csv");
  fs::remove(csv);
  const auto r = RunCli("continue --surface soft --nu 0.1 --param nu --from 0.1 --to 0.15 --start "
                        "stick-slip --json --out " + csv.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["curve"], "stick-slip");
  ASSERT_GE(j["branch"].size(), 2u);
  const auto& first = j["branch"][0];
  EXPECT_EQ(first["nu"].get<double>(), 0.1);
  // SOFT.md 3b: the exact event-driven cycle's period and stick dwell.
  EXPECT_NEAR(first["period"].get<double>(), 1925.186861, 1e-6 * 1925.186861);
  EXPECT_NEAR(first["dwell"].get<double>(), 4.976413443, 1e-7);
  EXPECT_TRUE(first["stable"].get<bool>());
  EXPECT_EQ(first["multipliers"].size(), 3u);
  EXPECT_EQ(j["special_points"].back()["kind"], "end");
  EXPECT_NEAR(j["special_points"].back()["nu"].get<double>(), 0.15, 1e-12);
  std::ifstream in(csv);
  std::string line, header;
  int rows = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header.empty()) header = line;
    ++rows;
  }
  EXPECT_EQ(rows, static_cast<int>(j["branch"].size()) + 1);  // the header and one row per point
  EXPECT_THAT(header, HasSubstr("nu,alpha,A,"));
  EXPECT_THAT(header, HasSubstr("period,dwell,amplitude_alpha,amplitude_beta_dot,stable,mult1_re"));
}

TEST(CliContinuation, BadInputExitsWith2NamingTheOptionAndWritesNothing) {
  const fs::path csv = TempPath("continue_refused.csv");
  for (const std::string args :
       {"--param k3 --from 0.5 --to 1 --start cycle", "--param k3 --from 0.05 --to 1 --start "
        "stick-slip", "--param k3 --from 0.05 --to 1 --start cycle --rtol 1e-3",
        "--param k3 --from 0.05 --to 1 --start cycle --param2 k2 --from2 0.1 --to2 0.3", "--param k9 --from 0 --to 1", "--param k1 --from 1 --to 1",
        "--param k3 --from 0.1", "--param k1 --from 1 --to 2 --max-step 0",
        "--param k1 --from 1 --to 2 --surface soft", "--param k3 --from -0.1 --to 1",
        "--param k3 --from 0.1 --to 1 --start hopf", "--param k1 --from 1 --to 2 --alpha 9",
        "--param k3 --from 0.01 --to 0.1 --start hopf --param2 k2 --from2 0.2 --to2 1"}) {
    fs::remove(csv);
    const auto r = RunCli("continue " + args + " --out " + csv.string());
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_EQ(Lines(r.err), 1) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(csv)) << args;
  }
  const auto nu = RunCli("continue --param nu --from 0.1 --to 0.2");
  EXPECT_EQ(nu.status, 2);
  EXPECT_THAT(nu.err, HasSubstr("param = nu with start = equilibrium"));
  const auto sweep_nu = RunCli("sweep --param nu --from 0.1 --to 0.2 --steps 3");
  EXPECT_EQ(sweep_nu.status, 2);
  EXPECT_THAT(sweep_nu.err, HasSubstr("param = nu enters only the soft ground"));
}

TEST(CliSi, MapAxesAndBoundaryComeOutInSi) {
  // The hand robot (U = 0.8 N m, T = 0.2 s): k2 in [0.5, 2] is Kd = U T k2 in [0.08, 0.32]
  // N m s/rad, k3 in [0, 1] is Ki = U k3 / T in [0, 4] N m/(rad s).
  const fs::path toml = HandRobotFile("map_si.toml", "[controller]\nkp = 6.4\n");
  const auto r = RunCli("map --params " + toml.string() + " --x k2:0.5:2:6 --y k3:0:1:5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& m = j.at("si").at("map");
  EXPECT_EQ(m["x"]["param"], "kd_N_m_s_per_rad");
  EXPECT_NEAR(m["x"]["lo"].get<double>(), 0.08, kSiTol);
  EXPECT_NEAR(m["x"]["hi"].get<double>(), 0.32, kSiTol);
  EXPECT_EQ(m["y"]["param"], "ki_N_m_per_rad_s");
  EXPECT_NEAR(m["y"]["hi"].get<double>(), 4.0, kSiTol);
  ASSERT_EQ(m["boundary"].size(), j["boundary"].size());
  for (size_t i = 0; i < m["boundary"].size(); ++i) {
    EXPECT_NEAR(m["boundary"][i][0].get<double>(), 0.16 * j["boundary"][i][0].get<double>(), kSiTol);
    EXPECT_NEAR(m["boundary"][i][1].get<double>(), 4.0 * j["boundary"][i][1].get<double>(), kSiTol);
  }
}

TEST(CliSi, ZetaOrRhoBesideARobotFileIsRefusedNotIgnored) {
  const fs::path toml = HandRobotFile("zeta_beside.toml", "");
  for (const char* option : {"--zeta 8", "--rho 0.3"}) {
    const auto r = RunCli(std::string("rh --params ") + toml.string() + " " + option);
    EXPECT_EQ(r.status, 2) << option;
    EXPECT_THAT(r.err, HasSubstr("is given but --params sets")) << option;
  }
}

// wip identify. The robot of CliSi (T = 0.2 s, U = 0.8 N m, zeta = 10, rho = 0.2) under PD firmware
// gains Kp = 6.4 N m/rad and Kd = 0.32 N m s/rad (k1 = 6.4/0.8 = 8, k2 = 0.32/(0.8 * 0.2) = 2); its
// log is the simulator's tau 0..20 every 0.05 (401 samples) written in seconds (t = 0.2 tau) with
// Gaussian noise of sigma 1e-3 rad on alpha and beta.
fs::path RobotLog(const fs::path& robot, const std::string& name, double sigma, bool seconds = true,
                  const std::string& run = "--alpha0 0.3 --tau 20 --dt-out 0.05 --rtol 1e-12 --atol 1e-14") {
  const fs::path sim = TempPath(name + ".sim.csv");
  const auto r = RunCli("simulate --params " + robot.string() + " " + run + " --out " + sim.string());
  EXPECT_EQ(r.status, 0) << r.err;
  std::istringstream in(testing::ReadFile(sim));
  const fs::path log = TempPath(name);
  std::ofstream out(log);
  out << "# a robot log\n" << (seconds ? "t" : "tau") << ",alpha,beta\n";
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, sigma);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 't') continue;
    double v[7];
    char comma;
    std::istringstream row(line);
    row >> v[0] >> comma >> v[1] >> comma >> v[2] >> comma >> v[3];
    out << fmt::format("{:.17g},{:.17g},{:.17g}\n", seconds ? 0.2 * v[0] : v[0], v[1] + noise(rng),
                       v[3] + noise(rng));
  }
  fs::remove(sim);
  return log;
}

TEST(CliIdentify, AnSiLogAndARobotFileGiveTheRobotsParametersWithTheirStandardDeviations) {
  const fs::path robot = HandRobotFile("identify_robot.toml", "[controller]\nkp = 6.4\nkd = 0.32\n");
  const fs::path log = RobotLog(robot, "identify_si.csv", 1e-3);
  const fs::path residuals = TempPath("identify_residuals.csv");
  fs::remove(residuals);
  // rho would also move the torque unit U = 2 M r g the file's gains were converted with: refused.
  const auto rho = RunCli("identify --params " + robot.string() + " --data " + log.string() +
                          " --fit zeta,rho --out " + residuals.string());
  EXPECT_EQ(rho.status, 2);
  EXPECT_THAT(rho.err, HasSubstr("fit names rho, but the robot file's r and l also set the torque unit"));
  EXPECT_FALSE(fs::exists(residuals));
  const auto r = RunCli("identify --params " + robot.string() + " --data " + log.string() +
                        " --fit zeta,motor_gain --json --out " + residuals.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& e = j.at("estimates");
  const double truth[] = {10.0, 1.0};
  int k = 0;
  for (const char* name : {"zeta", "motor_gain"}) {
    const double value = e.at(name).at("value").get<double>(), std = e.at(name).at("std").get<double>();
    EXPECT_GT(std, 0.0) << name;
    EXPECT_LT(std, 0.02 * truth[k]) << name;
    EXPECT_NEAR(value, truth[k], 4 * std) << name;
    ++k;
  }
  EXPECT_EQ(j.at("correlation").size(), 2u);
  EXPECT_NEAR(j.at("correlation")[0][0].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(j.at("correlation_names"), nlohmann::json({"zeta", "motor_gain"}));  // the fit's order
  // The residuals are the noise: rms near sigma = 1e-3 rad.
  EXPECT_NEAR(j.at("residual_rms").at("alpha").get<double>(), 1e-3, 2e-4);
  EXPECT_NEAR(j.at("residual_rms").at("beta").get<double>(), 1e-3, 2e-4);
  EXPECT_TRUE(j.at("whiteness").at("passed").get<bool>());
  for (const char* key : {"statistic", "p_value"}) EXPECT_TRUE(j.at("whiteness").contains(key)) << key;
  EXPECT_GT(j.at("iterations").get<int>(), 0);
  EXPECT_EQ(j.at("termination"), "CONVERGENCE");
  // The SI block: the firmware gains the robot file gave (Kp = 6.4, Kd = 0.32), T and U.
  const auto& si = j.at("si");
  EXPECT_NEAR(si.at("kp_N_m_per_rad").get<double>(), 6.4, 1e-9);
  EXPECT_NEAR(si.at("kd_N_m_s_per_rad").get<double>(), 0.32, 1e-9);
  EXPECT_NEAR(si.at("time_scale_s").get<double>(), 0.2, 1e-12);
  // The residual table: 401 samples, the log's own time in seconds (t = 0.2 tau, last 4 s).
  const std::string table = testing::ReadFile(residuals);
  EXPECT_THAT(table, HasSubstr("log,t,alpha_residual,beta_residual,weight\n"));
  EXPECT_EQ(Lines(table), 2 + 401);
  EXPECT_THAT(table, HasSubstr("\n1,4,"));
  fs::remove(residuals);
}

TEST(CliIdentify, FittedFirmwareGainsComeOutInSi) {
  // k1 and k2 fitted from the SI log: the si block gives them as Kp and Kd (6.4, 0.32).
  const fs::path robot = HandRobotFile("identify_gains.toml", "[controller]\nkp = 6.4\nkd = 0.32\n");
  const fs::path log = RobotLog(robot, "identify_gains.csv", 1e-3);
  const auto r = RunCli("identify --params " + robot.string() + " --data " + log.string() +
                        " --fit k1,k2 --k1 7 --k2 2.5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& kp = j.at("si").at("estimates").at("kp_N_m_per_rad");
  const auto& kd = j.at("si").at("estimates").at("kd_N_m_s_per_rad");
  EXPECT_NEAR(kp.at("value").get<double>(), 6.4, 4 * kp.at("std").get<double>());
  EXPECT_NEAR(kd.at("value").get<double>(), 0.32, 4 * kd.at("std").get<double>());
  // The model block holds the estimates: k1 = Kp / U.
  EXPECT_NEAR(j.at("model").at("gains").at("k1").get<double>(), kp.at("value").get<double>() / 0.8, 1e-9);
}

// nu from an SI log on soft ground: the sticking PD run of identify_test (nu = 0.3, alpha0 = -0.2,
// beta'0 = 1) of the hand robot, whose M g r = 0.5 * 10 * 0.08 = 0.4 N m: nu_N_m = 0.12 N m.
// Issue 26: the library's messages name the fields and analyses they point to, and the CLI spells
// each as its option and value (--surface soft) or its subcommand (wip uneven), never a Python
// keyword (surface='soft'); python/tests/test_messages.py asserts the same messages in Python's.
struct Spelled {
  std::string args;
  std::string line;  // stderr, exactly
};
class CliMessage : public ::testing::TestWithParam<Spelled> {};

TEST_P(CliMessage, NamesOptionsAsTheCommandLineSpellsThem) {
  const auto r = RunCli(GetParam().args);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "wip: error: " + GetParam().line + "\n");
  EXPECT_EQ(r.err.find("='"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("()"), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    LibraryMentions, CliMessage,
    ::testing::Values(
        Spelled{"simulate --eps 0.1",
                "--eps: eps is given but --surface flat does not use it: allowed only with "
                "--surface incline (given as '0.1')"},
        Spelled{"simulate --surface curve",
                "--curve: curve is missing: --surface curve needs --curve bumps:AMP,WAVENUMBER"},
        Spelled{"equilibria --surface curve --curve bumps:0.05,0.3",
                "--surface: equilibria of the reduced flow need a straight path: allowed --surface "
                "flat, incline or soft (on a curve: wip uneven, the rest points of a bumpy path)"},
        Spelled{"uneven",
                "--surface: uneven-ground analysis needs a curve: allowed --surface curve --curve "
                "bumps:AMP,WAVENUMBER"},
        Spelled{"simulate --surface soft --delta 1e-3",
                "--delta: delta is given but has no effect here: allowed only with --surface soft "
                "--method tanh (given as '1e-3')"},
        Spelled{"simulate --surface soft --seed 1",
                "--seed: seed is given but has no effect here: allowed only with --surface soft and "
                "--noise > 0 (given as '1')"},
        Spelled{"continue --param k3 --from 0.05 --to 1 --start fold",
                "--param2: start = fold continues a curve in two parameters: allowed --param2 NAME2 "
                "--from2 X2 --to2 Y2"},
        Spelled{"continue --param k3 --from 0.05 --to 1 --param2 eps --from2 0 --to2 0.1",
                "--param2: param2 is given with start = equilibrium: allowed only with --start fold "
                "or hopf (given as 'eps')"},
        Spelled{"map --x k2:0:1:5 --y k3:0:1:5 --out same.csv --boundary-out same.csv",
                "--boundary-out: boundary_out = 'same.csv' is the file --out writes too: allowed a "
                "path of its own"},
        Spelled{"basin --surface soft --k3 0 --grid 2x2 --tau 1",
                "--surface: the soft surface is a differential inclusion: allowed --surface flat, "
                "incline or curve here (soft ground: wip simulate with --surface soft, its "
                "stick-slip events located exactly, or wip cycle)"},
        Spelled{"tune", "--bound: bound is missing: allowed one or more --bound NAME:LO:HI, NAME in "
                        "k1, k2, k3, h0"},
        Spelled{"continue --param nu --from 0.1 --to 0.5",
                "--param: param = nu with start = equilibrium: nu enters only the soft ground's "
                "stick-slip: allowed --start stick-slip, or --param one of k1, k2, k3, h0, eps, "
                "zeta, rho"}),
    [](const ::testing::TestParamInfo<Spelled>& info) { return "Case" + std::to_string(info.index); });

TEST(CliIdentify, NuComesOutInNewtonMetres) {
  const fs::path robot = HandRobotFile("identify_nu.toml", "[controller]\nkp = 6.4\nkd = 0.32\n");
  const fs::path log = RobotLog(robot, "identify_nu.csv", 1e-3, true,
                                "--surface soft --nu 0.3 --alpha0 -0.2 --beta-dot0 1 --tau 20 --dt-out 0.05");
  const auto r = RunCli("identify --params " + robot.string() + " --surface soft --nu 0.2 --data " +
                        log.string() + " --fit nu --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double nu = j.at("estimates").at("nu").at("value").get<double>();
  const double std = j.at("estimates").at("nu").at("std").get<double>();
  EXPECT_NEAR(nu, 0.3, 4 * std);
  const auto& si = j.at("si").at("estimates").at("nu_N_m");
  EXPECT_NEAR(si.at("value").get<double>(), 0.4 * nu, 1e-12);
  EXPECT_NEAR(si.at("std").get<double>(), 0.4 * std, 1e-12);
}

TEST(CliIdentify, ALogInSecondsWithoutARobotFileIsRefused) {
  const fs::path robot = HandRobotFile("identify_nofile.toml", "[controller]\nkp = 6.4\nkd = 0.32\n");
  const fs::path log = RobotLog(robot, "identify_nofile.csv", 1e-3);
  const auto r = RunCli("identify --model physical --k1 8 --k2 2 --data " + log.string() + " --fit zeta");
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr(log.string() + ":3: a log in seconds"));
  EXPECT_THAT(r.err, HasSubstr("--params"));
  // The same log in tau is accepted without one.
  const fs::path tau_log = RobotLog(robot, "identify_tau.csv", 1e-3, false);
  const auto ok = RunCli("identify --model physical --k1 8 --k2 2 --data " + tau_log.string() +
                         " --fit zeta,rho --json");
  ASSERT_EQ(ok.status, 0) << ok.err;
  const auto j = nlohmann::json::parse(ok.out);
  EXPECT_NEAR(j.at("estimates").at("zeta").at("value").get<double>(), 10.0,
              4 * j.at("estimates").at("zeta").at("std").get<double>());
}

// The README's worked example: the log of a robot whose body is 4 kg, not the file's 5 (zeta 8, not
// 10), and whose motor gives 85% of its command (examples/make_robot_log.py), with 2 mrad of IMU
// noise and 1 mrad on the encoder. The README's command finds both, and white residuals.
TEST(CliIdentify, TheReadmesWorkedExampleFindsTheRobotAsItIs) {
  const std::string examples = std::string(WIP_TEST_DATA_DIR) + "/../../examples/";
  const auto r = RunCli("identify --params " + examples + "robot.toml --data " + examples +
                        "robot_log.csv --fit zeta,motor_gain --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& e = j.at("estimates");
  EXPECT_NEAR(e.at("zeta").at("value").get<double>(), 8.0, 4 * e.at("zeta").at("std").get<double>());
  EXPECT_NEAR(e.at("motor_gain").at("value").get<double>(), 0.85,
              4 * e.at("motor_gain").at("std").get<double>());
  const auto& m = j.at("si").at("estimates").at("pendulum_mass_kg");  // zeta M, M = 0.5 kg
  EXPECT_NEAR(m.at("value").get<double>(), 4.0, 4 * m.at("std").get<double>());
  EXPECT_NEAR(j.at("residual_rms").at("alpha").get<double>(), 2e-3, 2e-4);
  EXPECT_NEAR(j.at("residual_rms").at("beta").get<double>(), 1e-3, 1e-4);
  EXPECT_TRUE(j.at("whiteness").at("passed").get<bool>());
}

// Every bad log exits 2 with one line naming FILE:LINE, and writes no residual file.
struct BadLog {
  std::string name, text, message;
};
class CliIdentifyBadLog : public ::testing::TestWithParam<BadLog> {};

TEST_P(CliIdentifyBadLog, ExitsWithStatus2NamingFileAndLineAndLeavesNoFile) {
  const fs::path log = TempPath("bad_" + GetParam().name + ".csv");
  {
    std::ofstream f(log);
    f << GetParam().text;
  }
  const fs::path residuals = TempPath("bad_" + GetParam().name + "_res.csv");
  fs::remove(residuals);
  const auto r = RunCli("identify --model physical --k1 8 --k2 2 --fit zeta,rho --data " +
                        log.string() + " --out " + residuals.string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(log.string() + ":" + GetParam().message)) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(residuals));
}

std::string GoodRows(int n, double dt = 0.05) {
  std::string s;
  for (int i = 0; i < n; ++i) s += fmt::format("{},{},{}\n", i * dt, 0.1 * std::cos(i * dt), 0.01 * i);
  return s;
}

INSTANTIATE_TEST_SUITE_P(
    Logs, CliIdentifyBadLog,
    ::testing::Values(
        BadLog{"decreasing", "tau,alpha,beta\n0,0.1,0\n0.1,0.1,0\n0.05,0.1,0\n" + GoodRows(20, 0.0),
               "4: time 0.05 does not increase"},
        BadLog{"duplicate", "tau,alpha,beta\n0,0.1,0\n0.1,0.1,0\n0.1,0.1,0\n", "4: time 0.1 does not increase"},
        BadLog{"nan", "tau,alpha,beta\n0,0.1,0\n0.1,nan,0\n", "3: alpha = nan is not finite"},
        BadLog{"text", "tau,alpha,beta\n0,0.1,0\n0.1,0.1,x\n", "3: beta = 'x' is not a number"},
        BadLog{"missing", "tau,alpha,gamma\n0,0.1,0\n", "1: the header has no column 'beta'"},
        BadLog{"degrees", "tau,alpha,beta\n0,0.1,0\n0.1,12,0\n",
               "3: alpha = 12 rad is out of range: allowed [-pi, pi]"},
        BadLog{"short_row", "tau,alpha,beta\n0,0.1,0\n0.1,0.1\n", "3: 2 fields where the header has 3"},
        BadLog{"too_few", "# comment\ntau,alpha,beta\n0,0.1,0\n0.05,0.1,0.01\n0.1,0.1,0.02\n",
               "5: 3 samples give 6 residuals, too few for the 6 unknowns"},
        BadLog{"empty", "# nothing\n", "1: the log is empty"}),
    [](const ::testing::TestParamInfo<BadLog>& info) { return info.param.name; });

TEST(CliIdentify, AFitListThatCannotBeFittedIsRefusedBeforeAnyWork) {
  const fs::path log = TempPath("fit_list.csv");
  {
    std::ofstream f(log);
    f << "tau,alpha,beta\n" << GoodRows(40);
  }
  const fs::path seconds = TempPath("fit_list_seconds.csv");
  {
    std::ofstream f(seconds);
    f << "t,alpha,beta\n" << GoodRows(40);
  }
  struct Case { std::string args, message; };
  for (const Case& c : {Case{"--fit motor_gain,k1", "fit names motor_gain and k1, which enter only as their product"},
                        Case{"--fit nu", "fit names nu but surface is not 'soft'"},
                        Case{"--fit zeta,mass", "fit = 'mass' is unknown: allowed zeta, rho, nu"},
                        Case{"--fit zeta,zeta", "fit names 'zeta' twice"},
                        Case{"--fit zeta --loss l1", "loss = 'l1' is unknown: allowed squared, huber, cauchy"},
                        Case{"--fit zeta --step 2", "step"},
                        Case{"--fit zeta --segments 11", "segments = 11 is out of range for " +
                                                             log.string() + " (40 samples): allowed [1, 10]"},
                        Case{"--fit zeta --data " + seconds.string(), "this log's time is t in s and the first"}}) {
    const auto r = RunCli("identify --model physical --k1 8 --k2 2 --data " + log.string() + " " + c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_THAT(r.err, HasSubstr(c.message)) << c.args;
  }
}

}  // namespace
}  // namespace wip

namespace wip {
namespace {

// `wip digital` (CLI.md's third round): the fields of its JSON, the model echo's controller.
TEST(CliDigital, JsonHasTheContractsFieldsAndTheControllerEcho) {
  const auto r = RunCli("digital --model physical --zeta 8 --k1 8.21 --k2 3 --k3 0 "
                        "--sample-period 0.31 --delay-fraction 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"multipliers", "spectral_radius", "stable", "jury", "sample_period_max",
                          "delay_max", "continuous_delay_margin"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_FALSE(j["stable"]);  // one period of delay at T = 0.31 > T_max(R = 1) = 0.179
  EXPECT_GT(j["spectral_radius"].get<double>(), 1.0);
  EXPECT_GE(j["jury"]["outside_unit_circle"].get<int>(), 1);
  EXPECT_FALSE(j["jury"]["singular"]);
  // digital_reference.py: T_max(R = 1) = 0.1794345741527375332632737 (README robot)
  EXPECT_NEAR(j["sample_period_max"]["value"].get<double>(), 0.1794345741527375, 1e-10);
  EXPECT_TRUE(j["sample_period_max"]["crossing"].is_string());
  EXPECT_NEAR(j["continuous_delay_margin"]["value"].get<double>(), 0.2644354280153065, 1e-10);
  EXPECT_EQ(j["excluded_multipliers"][0]["state"], "A");
  const auto& c = j["model"]["controller"];
  EXPECT_EQ(c["sample_period"], 0.31);
  EXPECT_TRUE(c["delay"].is_null());
  EXPECT_EQ(c["delay_fraction"], 1.0);
  EXPECT_EQ(c["derivative"], "gyro");
  EXPECT_EQ(c["anti_windup"], "none");
}

TEST(CliDigital, TextSummaryNamesTheVerdictAndTheBounds) {
  const auto r = RunCli("digital --sample-period 0.1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("spectral radius"));
  EXPECT_THAT(r.out, HasSubstr("T_max = "));
  EXPECT_THAT(r.out, HasSubstr("continuous delay margin"));
}

TEST(CliDigital, OutWritesTheMultipliersTheExcludedOneLast) {
  const fs::path csv = TempPath("digital.csv");
  const auto r = RunCli("digital --k3 0 --sample-period 0.1 --out " + csv.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(csv);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_THAT(text.str(), HasSubstr("re,im,modulus,deciding\n"));
  EXPECT_THAT(text.str(), HasSubstr("\n1,0,1,0\n"));  // the integral's multiplier, not deciding
  fs::remove(csv);
}

TEST(CliDigital, OutOfAContinuousLoopIsRefusedAndWritesNothing) {
  const fs::path csv = TempPath("digital_continuous.csv");
  fs::remove(csv);
  const auto r = RunCli("digital --out " + csv.string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--sample-period"));
  EXPECT_FALSE(fs::exists(csv));
}

struct DigitalBadInput {
  std::string args;
  std::vector<std::string> message_parts;
};

class CliDigitalBadInput : public ::testing::TestWithParam<DigitalBadInput> {};

TEST_P(CliDigitalBadInput, ExitsWithStatus2AndOneLineNamingTheOptionAndItsRange) {
  const auto r = RunCli("digital " + GetParam().args);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("wip: error: "));
  for (const auto& part : GetParam().message_parts) EXPECT_THAT(r.err, HasSubstr(part));
  EXPECT_TRUE(r.out.empty()) << r.out;
}

INSTANTIATE_TEST_SUITE_P(
    ErrorPaths, CliDigitalBadInput,
    ::testing::Values(
        DigitalBadInput{"--sample-period -0.1",
                        {"--sample-period", "-0.1", "allowed 0 (continuous) or [1e-06, 100]"}},
        DigitalBadInput{"--sample-period 1000", {"--sample-period", "0 (continuous) or [1e-06, 100]"}},
        DigitalBadInput{"--sample-period nan", {"--sample-period", "not a finite number"}},
        DigitalBadInput{"--sample-period 1e-300", {"--sample-period", "0 (continuous) or [1e-06"}},
        DigitalBadInput{"--sample-period 0.1 --delay 30", {"--delay", "30", "[0, 25.6]"}},
        DigitalBadInput{"--delay 101", {"--delay", "[0, 100]"}},
        DigitalBadInput{"--sample-period 0.1 --delay 0.1 --delay-fraction 1",
                        {"--delay-fraction", "given with --delay 0.1:", "one of them"}},
        DigitalBadInput{"--sample-period 0.1 --k2 0 --derivative-filter 0.1",
                        {"--derivative-filter", "--k2", "allowed 0"}},
        DigitalBadInput{"--derivative imu", {"--derivative", "imu", "gyro, difference"}},
        DigitalBadInput{"--anti-windup soft", {"--anti-windup", "none, clamp"}},
        DigitalBadInput{"--derivative-filter -1", {"--derivative-filter", "[0, 100]"}},
        DigitalBadInput{"--surface soft --sample-period 0.1", {"--surface", "flat or incline"}},
        DigitalBadInput{"--out digital_continuous.csv", {"--out", "--sample-period", "> 0"}},
        DigitalBadInput{"--delay-fraction 300", {"--delay-fraction", "300", "[0, 256]"}}));

// A robot file's digital controller (robot_file.h): the hand robot's T = sqrt(l/g) = 0.2 s, so
// 10 ms = 0.05 tau, 5 ms = 0.025 tau and 4 ms = 0.02 tau; Kp = 6.4, Kd = 0.32 give k1 = 8, k2 = 2.
const char kDigitalGains[] = "[controller]\nkp = 6.4\nkd = 0.32\nki = 0\n";
const char kDigitalKeys[] = "sample_period_s = 0.01\ndelay_s = 0.005\nderivative = \"difference\"\n"
                            "derivative_filter_s = 0.004\nanti_windup = \"clamp\"\n";

nlohmann::json DigitalJson(const std::string& args) {
  const auto r = RunCli("digital " + args + " --json");
  EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
  return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

double RelativeTo(double a, double b) { return std::fabs(a - b) / std::max(std::fabs(b), 1e-300); }

TEST(CliDigitalRobotFile, TheFilesKeysGiveTheResultOfTheDimensionlessOptions) {
  const fs::path with = HandRobotFile("digital_keys.toml", std::string(kDigitalGains) + kDigitalKeys);
  const fs::path without = HandRobotFile("digital_gains.toml", kDigitalGains);
  const auto file = DigitalJson("--params " + with.string());
  const auto options = DigitalJson("--params " + without.string() + " --sample-period 0.05 "
                                   "--delay 0.025 --derivative difference --derivative-filter 0.02 "
                                   "--anti-windup clamp");
  ASSERT_FALSE(file.empty() || options.empty());
  const auto& c = file["model"]["controller"];
  EXPECT_LT(RelativeTo(c["sample_period"].get<double>(), 0.05), 1e-12);
  EXPECT_LT(RelativeTo(c["delay"].get<double>(), 0.025), 1e-12);
  EXPECT_LT(RelativeTo(c["derivative_filter"].get<double>(), 0.02), 1e-12);
  EXPECT_EQ(c["derivative"], "difference");
  EXPECT_EQ(c["anti_windup"], "clamp");
  EXPECT_EQ(file["stable"], options["stable"]);
  EXPECT_EQ(file["states"], options["states"]);
  EXPECT_LT(RelativeTo(file["spectral_radius"].get<double>(), options["spectral_radius"].get<double>()),
            1e-12);
  for (const char* bound : {"sample_period_max", "delay_max", "continuous_delay_margin"}) {
    ASSERT_TRUE(file[bound]["value"].is_number()) << bound;
    EXPECT_LT(RelativeTo(file[bound]["value"].get<double>(), options[bound]["value"].get<double>()),
              1e-12) << bound;
  }
  for (size_t i = 0; i < options["multipliers"].size(); ++i) {
    for (const char* part : {"re", "im"}) {
      EXPECT_NEAR(file["multipliers"][i][part].get<double>(), options["multipliers"][i][part].get<double>(),
                  1e-12 * (1.0 + std::fabs(options["multipliers"][i][part].get<double>())));
    }
  }
  fs::remove(with);
  fs::remove(without);
}

// The SI round trip: seconds in the file, tau in the analysis, milliseconds in the si block.
TEST(CliDigitalRobotFile, TheSiBlockGivesTheFilesTimesBackInMilliseconds) {
  const fs::path toml = HandRobotFile("digital_si.toml", std::string(kDigitalGains) + kDigitalKeys);
  const auto j = DigitalJson("--params " + toml.string());
  ASSERT_TRUE(j.contains("si"));
  const auto& si = j["si"];
  EXPECT_LT(RelativeTo(si["sample_period_ms"].get<double>(), 10.0), 1e-12);
  EXPECT_LT(RelativeTo(si["delay_ms"].get<double>(), 5.0), 1e-12);
  EXPECT_LT(RelativeTo(si["derivative_filter_ms"].get<double>(), 4.0), 1e-12);
  for (const auto& [ms, tau] : {std::pair{"sample_period_max_ms", "sample_period_max"},
                                std::pair{"delay_max_ms", "delay_max"}}) {
    ASSERT_TRUE(si[ms].is_number()) << ms;
    EXPECT_LT(RelativeTo(si[ms].get<double>(), 200.0 * j[tau]["value"].get<double>()), 1e-12) << ms;
  }
  fs::remove(toml);
}

// The gains' rule (model_choice.h): an option given wins over the file's key, the file fills the
// rest; a delay given (either form) replaces the file's delay.
TEST(CliDigitalRobotFile, OptionsGivenBesideTheFileWin) {
  const fs::path toml = HandRobotFile("digital_over.toml", std::string(kDigitalGains) + kDigitalKeys);
  auto c = DigitalJson("--params " + toml.string() + " --sample-period 0.1 --derivative gyro")
      ["model"]["controller"];
  EXPECT_EQ(c["sample_period"], 0.1);
  EXPECT_EQ(c["derivative"], "gyro");
  EXPECT_LT(RelativeTo(c["delay"].get<double>(), 0.025), 1e-12);  // the file's
  EXPECT_EQ(c["anti_windup"], "clamp");                            // the file's
  c = DigitalJson("--params " + toml.string() + " --delay-fraction 0.5")["model"]["controller"];
  EXPECT_TRUE(c["delay"].is_null());
  EXPECT_EQ(c["delay_fraction"], 0.5);
  EXPECT_LT(RelativeTo(c["effective_delay"].get<double>(), 0.025), 1e-12);  // 0.5 T, T the file's
  fs::remove(toml);
}

// The other subcommands run the continuous law: the keys change nothing of theirs.
TEST(CliDigitalRobotFile, OtherSubcommandsIgnoreTheDigitalKeys) {
  const std::string args = " --params " + TempPath("digital_rh.toml").string() + " --json";
  HandRobotFile("digital_rh.toml", std::string(kDigitalGains) + kDigitalKeys);
  const auto a = RunCli("rh" + args);
  HandRobotFile("digital_rh.toml", kDigitalGains);  // the same file without the keys
  const auto b = RunCli("rh" + args);
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  fs::remove(TempPath("digital_rh.toml"));
}

struct DigitalBadKey {
  std::string keys;  // after [controller], whose first key is line 10 of the file
  std::vector<std::string> message_parts;
};

class CliDigitalBadKey : public ::testing::TestWithParam<DigitalBadKey> {};

TEST_P(CliDigitalBadKey, IsRefusedWithStatus2NamingTheKeyAndItsLineAndWritesNothing) {
  const fs::path toml = HandRobotFile("digital_bad.toml", "[controller]\n" + GetParam().keys);
  const fs::path csv = TempPath("digital_bad.csv");
  fs::remove(csv);
  const auto r = RunCli("digital --params " + toml.string() + " --out " + csv.string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("wip: error: "));
  EXPECT_THAT(r.err, HasSubstr("--params"));
  for (const auto& part : GetParam().message_parts) EXPECT_THAT(r.err, HasSubstr(part));
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(fs::exists(csv));
  fs::remove(toml);
}

INSTANTIATE_TEST_SUITE_P(
    ErrorPaths, CliDigitalBadKey,
    ::testing::Values(
        DigitalBadKey{"sample_period_s = -0.01\n", {":10:", "controller.sample_period_s = -0.01", "[0, 20]"}},
        DigitalBadKey{"sample_period_s = nan\n", {":10:", "controller.sample_period_s", "not a finite number"}},
        DigitalBadKey{"sample_period_s = \"nan\"\n", {":10:", "controller.sample_period_s", "is not a number"}},
        DigitalBadKey{"sample_period_s = 1e-9\n", {":10:", "controller.sample_period_s", "0 (continuous) or [2e-07, 20] s"}},
        DigitalBadKey{"sample_period_s = 21\n", {":10:", "controller.sample_period_s = 21", "[0, 20]"}},
        DigitalBadKey{"delay_s = -1\n", {":10:", "controller.delay_s = -1", "[0, 20]"}},
        DigitalBadKey{"delay_s = inf\n", {":10:", "controller.delay_s", "not a finite number"}},
        DigitalBadKey{"delay_s = true\n", {":10:", "controller.delay_s", "is not a number"}},
        DigitalBadKey{"sample_period_s = 0.001\ndelay_s = 0.5\n", {":11:", "controller.delay_s = 0.5", "256 sample periods"}},
        DigitalBadKey{"delay_fraction = 300\n", {":10:", "controller.delay_fraction = 300", "[0, 256]"}},
        DigitalBadKey{"delay_s = 0.005\ndelay_fraction = 0.5\n", {":11:", "controller.delay_fraction", "controller.delay_s", "one of them"}},
        DigitalBadKey{"derivative_filter_s = -0.1\n", {":10:", "controller.derivative_filter_s = -0.1"}},
        DigitalBadKey{"derivative = \"imu\"\n", {":10:", "controller.derivative = 'imu'", "gyro, difference"}},
        DigitalBadKey{"derivative = 1\n", {":10:", "controller.derivative", "not a string"}},
        DigitalBadKey{"anti_windup = \"soft\"\n", {":10:", "controller.anti_windup = 'soft'", "none, clamp"}},
        DigitalBadKey{"sample_rate_hz = 100\n", {":10:", "controller.sample_rate_hz", "sample_period_s"}}));

}  // namespace
}  // namespace wip
