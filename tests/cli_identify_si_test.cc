// The command line's contract for wip identify with a robot file and SI logs, and the library's messages spelled as the command line's options.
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
