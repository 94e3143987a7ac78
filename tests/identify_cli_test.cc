// `wip identify` as a user runs it, on issue 30's inputs (the second fuzz campaign): every fit
// whose work or memory is beyond README's limits is refused before any work with the estimate,
// every refusal of a log or an option says what is allowed, a fit that did not converge says so
// in its status and exit status, and an output that is an input is refused.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_utilities/run_cli.h"

namespace wip {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::ReadFile;
using testing::RunCli;

const std::string kExamples = std::string(WIP_SOURCE_DIR) + "/examples/";
const std::string kRobot = " --params " + kExamples + "robot.toml";

fs::path TempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("wip_identify_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

int Lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

fs::path Write(const std::string& name, const std::string& text) {
  const fs::path p = TempPath(name);
  std::ofstream(p) << text;
  return p;
}

// The example robot's log with every time multiplied by `scale` (1000: a log in milliseconds).
fs::path ScaledExampleLog(const std::string& name, double scale) {
  std::ifstream in(kExamples + "robot_log.csv");
  std::string line, text;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 't') {
      text += line + "\n";
      continue;
    }
    const size_t comma = line.find(',');
    text += fmt::format("{:.10g}", std::stod(line.substr(0, comma)) * scale) + line.substr(comma) + "\n";
  }
  return Write(name, text);
}

struct Timed {
  testing::CliResult r;
  double seconds;
};
Timed TimedCli(const std::string& args) {
  const auto start = std::chrono::steady_clock::now();
  testing::CliResult r = RunCli(args);
  return {r, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()};
}

// A refusal of bad input: status 2, one line, within `seconds` (a guard against the 60-240 s hangs,
// not a timing: refusals take 0.1-0.2 s), no output written.
void ExpectRefused(const std::string& args, const std::string& message, double seconds = 30.0) {
  const fs::path out = TempPath("refused_residuals.csv");
  fs::remove(out);
  const Timed t = TimedCli(args + " --out " + out.string());
  EXPECT_EQ(t.r.status, 2) << args << "\n" << t.r.err;
  EXPECT_THAT(t.r.err, HasSubstr(message)) << args;
  EXPECT_EQ(Lines(t.r.err), 1) << t.r.err;
  EXPECT_LT(t.seconds, seconds) << args;
  EXPECT_FALSE(fs::exists(out)) << args;
}

// Issue 30.1: the 8000 s run of a log in milliseconds hung (killed after 60-240 s).
TEST(CliIdentifyWork, ALogInMillisecondsIsRefusedWithTheEstimateBeforeAnyWork) {
  const fs::path log = ScaledExampleLog("milliseconds.csv", 1000.0);
  ExpectRefused("identify" + kRobot + " --fit zeta,motor_gain --data " + log.string(),
                "--step: the fit's work is estimated at 2.04e+10 units (600 Ceres iterations allowed x "
                "(2e+06 RK4 steps at step = 0.02");
}

TEST(CliIdentifyWork, SamplesFarApartInTimeAreRefusedWithTheEstimate) {
  std::string text = "tau,alpha,beta\n";
  for (int i = 0; i < 20; ++i) text += fmt::format("{},{},{}\n", i * 5e5, 0.1 * std::cos(i), 0.01 * i);
  const fs::path log = Write("far_apart.csv", text);
  ExpectRefused("identify --model physical --k1 8 --k2 2 --fit zeta --data " + log.string(),
                "allowed at most 1e+08 units");
}

// Issue 30.1 and 30.3: --step 1e-7 hung; --step 1e-300 overflowed a cast to int (UB) and returned
// a coarse fit.
TEST(CliIdentifyWork, ATinyStepIsRefusedWithTheEstimateNotCast) {
  const std::string base = "identify" + kRobot + " --fit zeta,motor_gain --data " + kExamples + "robot_log.csv";
  ExpectRefused(base + " --step 1e-7", "(4e+08 RK4 steps at step = 1e-07");
  ExpectRefused(base + " --step 1e-300", "(4e+301 RK4 steps at step = 1e-300");
}

// Issue 30.1: a 46 502-row log under the 1 MiB file limit hung in the dense solves.
TEST(CliIdentifyWork, ALongLogIsRefusedForItsLinearAlgebraWithTheEstimate) {
  std::string text = "tau,alpha,beta\n";
  for (int i = 0; i < 46502; ++i) text += fmt::format("{:g},{:.4f},{:g}\n", i * 0.05, 0.1 * std::cos(i * 0.05), 0.01 * i);
  ASSERT_LT(text.size(), 1u << 20);
  const fs::path log = Write("long.csv", text);
  ExpectRefused("identify --model physical --k1 8 --k2 2 --fit zeta --data " + log.string(),
                "9.316e+04 residual rows x 129 unknowns): allowed at most 1e+08 units");
}

// The bound refuses what would take hours, not an ordinary log: 40 tau at 40 samples per tau with
// both rates (1601 samples, 32 segments) fits with the defaults.
TEST(CliIdentifyWork, AnOrdinaryLogIsNotRefused) {
  const fs::path log = TempPath("ordinary.csv");
  const auto sim = RunCli("simulate --model physical --k1 8 --k2 2 --alpha0 0.3 --tau 40 --dt-out 0.025 --out " +
                          log.string());
  ASSERT_EQ(sim.status, 0) << sim.err;
  const auto r = RunCli("identify --model physical --k1 8 --k2 2 --zeta 9 --fit zeta --json --data " + log.string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(nlohmann::json::parse(r.out).at("segments"), 32);
}

// Issue 30.2: 64 logs took 9 min and 4.2 GB; 300 ended in std::bad_alloc (exit 1). The linear
// algebra after the solve is sparse now (memory with the Jacobian's non-zeros and the q x q
// covariance, q: theta and each log's initial state): 64 and 300 logs of the example are refused
// for the work of the iterations allowed (identify_test refuses 5000 short logs for memory).
TEST(CliIdentifyWork, ManyLogsAreRefusedWithTheEstimate) {
  for (int logs : {64, 300}) {
    std::string args = "identify" + kRobot + " --fit zeta,motor_gain";
    for (int i = 0; i < logs; ++i) args += " --data " + kExamples + "robot_log.csv";
    ExpectRefused(args, "--step: the fit's work is estimated at");
    ExpectRefused(args, "allowed at most 1e+08 units");
  }
}

// Issue 30.4: beta = 1e300 ended in Boost's "Chi Square parameter was -nan" (exit 1) after
// Ceres's glog lines; every log refusal says what is allowed.
TEST(CliIdentifyLog, EveryBadValueIsRefusedSayingWhatIsAllowed) {
  struct Case {
    std::string name, text, message;
  };
  const std::string ok = "0.1,0.1,0\n0.2,0.1,0\n0.3,0.1,0\n";
  for (const Case& c : {
           Case{"beta", "tau,alpha,beta\n0,0.1,1e300\n" + ok, "2: beta = 1e300 is out of range: allowed a finite number with |beta| <= 1e9 rad"},
           Case{"nan", "tau,alpha,beta\n0,nan,0\n" + ok, "2: alpha = nan is not finite: allowed a finite number with |alpha| <= pi rad"},
           Case{"huge", "tau,alpha,beta\n0,0.1,1e400\n" + ok, "2: beta = 1e400 is not finite: allowed a finite number"},
           Case{"text", "tau,alpha,beta\n0,0.1,x\n" + ok, "2: beta = 'x' is not a number: allowed a finite number"},
           Case{"rate", "tau,alpha,beta,alpha_dot\n0,0.1,0,1e300\n0.1,0.1,0,0\n0.2,0.1,0,0\n",
                "2: alpha_dot = 1e300 is out of range: allowed a finite number with |alpha_dot| <= 1e6"},
           Case{"torque", "tau,alpha,beta,torque\n0,0.1,0,inf\n0.1,0.1,0,0\n0.2,0.1,0,0\n",
                "2: torque = inf is not finite: allowed"},
           Case{"time", "tau,alpha,beta\n1e10,0.1,0\n2e10,0.1,0\n", "2: tau = 1e10 is out of range: allowed a finite number with |tau| <= 1e9"},
           Case{"twice", "tau,alpha,beta,beta\n", "1: column 'beta' appears twice: allowed each column once"},
           Case{"both", "t,tau,alpha,beta\n", "1: columns 't' and 'tau' both given: allowed one time column"},
           Case{"no_time", "alpha,beta\n", "1: the header has no time column: allowed"},
           Case{"no_alpha", "tau,beta\n", "1: the header has no column 'alpha' (rad): allowed"},
           Case{"fields", "tau,alpha,beta\n0,0.1\n", "2: 2 fields where the header has 3: allowed 3 fields a row"},
           Case{"empty", "# nothing\n", "1: the log is empty: allowed a header and at least two samples"},
           Case{"one", "tau,alpha,beta\n0,0.1,0\n", "2: 1 sample(s): allowed at least two samples"},
       }) {
    const fs::path log = Write("bad_" + c.name + ".csv", c.text);
    ExpectRefused("identify --model physical --k1 8 --k2 2 --fit zeta --data " + log.string(),
                  log.string() + ":" + c.message);
  }
  const fs::path seconds = ScaledExampleLog("seconds.csv", 1.0);
  ExpectRefused("identify --model physical --k1 8 --k2 2 --fit zeta --data " + seconds.string(),
                "allowed with --params robot.toml, or a log in tau");
}

// Issue 30.4: the options' refusals state their ranges, whatever the form of the bad value.
TEST(CliIdentifyOptions, EveryRefusalStatesTheAllowedRange) {
  const std::string base = "identify --model physical --k1 8 --k2 2 --fit zeta --data " + kExamples + "robot_log.csv";
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"--segments -1", "--segments: segments = '-1' is out of range: allowed 0 (one per 50 samples, at most 32) or an integer in [1, 100000]"},
           {"--segments 2.5", "segments = '2.5' is not an integer: allowed 0 (one per 50 samples"},
           {"--segments 1e12", "segments = '1e12' is not an integer: allowed 0"},
           {"--lags 0", "--lags: lags = '0' is out of range: allowed an integer in [1, 200]"},
           {"--lags x", "lags = 'x' is not an integer: allowed an integer in [1, 200]"},
           {"--max-iterations 0", "--max-iterations: max_iterations = '0' is out of range: allowed an integer in [1, 10000]"},
           {"--max-iterations 99999999999999999999", "is not an integer: allowed an integer in [1, 10000]"},
           {"--step x", "--step: step = 'x' is not a finite number: allowed (0, 1]"},
           {"--step 0", "--step: step = 0 is out of range: allowed (0, 1]"},
           {"--step 2", "allowed (0, 1]"},
           {"--segments +0.5", "segments = '+0.5' is not an integer: allowed 0"},
           {"--lags ' 5'", "lags = ' 5' is not an integer: allowed an integer in [1, 200]"},
           {"--step ' 0.01'", "step = ' 0.01' is not a finite number: allowed (0, 1]"},
           {"--significance x", "--significance: significance = 'x' is not a finite number: allowed (0, 0.5)"},
           {"--significance 0.7", "--significance: significance = 0.7 is out of range: allowed (0, 0.5)"},
       }) {
    ExpectRefused(base + " " + args, message);
  }
}

// Issue 30.5: a fit that did not converge was reported as a fine one; it says so in its
// termination, prints its JSON and exits 3, with nothing of Ceres's on stderr.
TEST(CliIdentifyStatus, AFitThatDidNotConvergeSaysSoAndExits3WithItsJson) {
  const auto r = RunCli("identify" + kRobot + " --fit zeta,motor_gain --max-iterations 1 --json --data " +
                        kExamples + "robot_log.csv");
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_EQ(r.err, "");
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("termination"), "NO_CONVERGENCE");
  EXPECT_EQ(j.at("converged"), false);
  const auto text = RunCli("identify" + kRobot + " --fit zeta,motor_gain --max-iterations 1 --data " +
                           kExamples + "robot_log.csv");
  EXPECT_EQ(text.status, 3);
  EXPECT_THAT(text.out, HasSubstr("NO_CONVERGENCE after"));
  EXPECT_THAT(text.out, HasSubstr("warning: the fit did not converge (NO_CONVERGENCE)"));
  const auto fine = RunCli("identify" + kRobot + " --fit zeta,motor_gain --json --data " + kExamples + "robot_log.csv");
  EXPECT_EQ(fine.status, 0) << fine.err;
  EXPECT_EQ(nlohmann::json::parse(fine.out).at("termination"), "CONVERGENCE");
}

// Issue 30.6: --data out/log.csv --out out/log.csv overwrote the user's log with residuals.
TEST(CliIdentifyOutput, AnOutputThatIsAnInputIsRefusedByFileIdentity) {
  const fs::path log = TempPath("mine.csv");
  fs::copy_file(kExamples + "robot_log.csv", log, fs::copy_options::overwrite_existing);
  const std::string before = ReadFile(log);
  const fs::path link = TempPath("link_to_mine.csv");
  fs::remove(link);
  fs::create_symlink(log, link);
  const std::string other_spelling = (log.parent_path() / ".." / log.parent_path().filename() / "mine.csv").string();
  for (const std::string& out : {log.string(), other_spelling, link.string()}) {
    const Timed t = TimedCli("identify" + kRobot + " --fit zeta,motor_gain --data " + log.string() + " --out " + out);
    EXPECT_EQ(t.r.status, 2) << out << "\n" << t.r.err;
    EXPECT_THAT(t.r.err, HasSubstr("--out: out = " + out + " is the same file as --data " + log.string()));
    EXPECT_EQ(Lines(t.r.err), 1) << t.r.err;
    EXPECT_LT(t.seconds, 30.0);  // refused before any work (a guard, not a timing)
    EXPECT_EQ(ReadFile(log), before) << out;
  }
  const fs::path robot_file = TempPath("robot.toml");  // a copy: the old code overwrote it
  fs::copy_file(kExamples + "robot.toml", robot_file, fs::copy_options::overwrite_existing);
  const Timed robot = TimedCli("identify --params " + robot_file.string() + " --fit zeta --data " +
                               log.string() + " --out " + robot_file.string());
  EXPECT_EQ(robot.r.status, 2);
  EXPECT_THAT(robot.r.err, HasSubstr("is the same file as --params"));
}

}  // namespace
}  // namespace wip
