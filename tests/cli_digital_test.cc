// The command line's contract for wip digital (CLI.md's third round) and a robot file's digital keys.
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

// wip basin under the digital controller (issue 27 item 6): the lanes and the scalar engine write
// the same fates, the echo names the controller, a robot file's keys reach the grid, and a bad
// period is refused before any file.
TEST(CliDigitalBasin, TheEnginesWriteTheSameFatesUnderAPeriodAndTheEchoNamesIt) {
  const std::string args = "basin --k1 2.5 --k2 0.3 --grid 12x12 --tau 60 --sample-period 0.05 "
                           "--delay-fraction 1 --threads 1 --json --out ";
  const fs::path lanes = TempPath("sampled_lanes.csv"), scalar = TempPath("sampled_scalar.csv");
  const auto a = RunCli(args + lanes.string() + " --engine ensemble");
  const auto b = RunCli(args + scalar.string() + " --engine scalar");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const auto body = [](const fs::path& p) {  // the rows, without the provenance line
    const std::string t = testing::ReadFile(p);
    return t.substr(t.find('\n') + 1);
  };
  EXPECT_EQ(body(lanes), body(scalar));
  EXPECT_THAT(testing::ReadFile(lanes), HasSubstr("sample period 0.05, delay 0.05"));
  const auto j = nlohmann::json::parse(a.out);
  EXPECT_EQ(j["model"]["controller"]["sample_period"], 0.05);
  EXPECT_EQ(j["exact"], false);
  EXPECT_THAT(j["exact_message"].get<std::string>(), HasSubstr("sample period"));
  EXPECT_GT(j["caught"].get<int>(), 0);
  EXPECT_GT(j["fell"].get<int>(), 0);
  fs::remove(lanes);
  fs::remove(scalar);
}

TEST(CliDigitalBasin, ARobotFilesPeriodReachesTheGridAndABadOneIsRefusedWritingNothing) {
  const fs::path robot = HandRobotFile("digital_basin.toml", std::string(kDigitalGains) + kDigitalKeys);
  const auto j = DigitalJson("--params " + robot.string());  // wip digital: the file's T in tau
  const auto r = RunCli("basin --params " + robot.string() + " --grid 4x4 --tau 5 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["model"]["controller"], j["model"]["controller"]);
  const fs::path out = TempPath("sampled_refused.csv");
  const auto bad = RunCli("basin --grid 4x4 --sample-period -0.1 --out " + out.string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(Lines(bad.err), 1) << bad.err;
  EXPECT_THAT(bad.err, HasSubstr("--sample-period"));
  EXPECT_FALSE(fs::exists(out));
  fs::remove(robot);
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
