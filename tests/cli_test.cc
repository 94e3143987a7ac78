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

#include "test_utilities/cli_files.h"
#include "test_utilities/golden.h"
#include "test_utilities/matchers.h"
#include "test_utilities/reference.h"
#include "test_utilities/run_cli.h"

namespace wip {
namespace {

using ::testing::HasSubstr;
using testing::HandRobotFile;
using testing::kSiTol;
using testing::Lines;
using testing::RunCli;
using testing::TempPath;
namespace fs = std::filesystem;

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

}  // namespace
}  // namespace wip
