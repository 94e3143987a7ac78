// `wip simulate` with the digital controller's options (issue 27): the hybrid loop's --out column
// and JSON echo, and its bad values refused with the field and range, exit 2, nothing written.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_utilities/run_cli.h"

namespace wip {
namespace {

namespace fs = std::filesystem;
using testing::RunCli;

fs::path Scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("wip_cli_hybrid_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

TEST(CliHybrid, OutGainsTheHeldCommandColumnAndTheJsonEchoesTheController) {
  const fs::path out = Scratch("sampled.csv");
  const auto r = RunCli("simulate --tau 2 --alpha0 0.2 --sample-period 0.02 --delay-fraction 0.5 "
                        "--dt-out 0.005 --json --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["model"]["controller"]["sample_period"], 0.02);
  EXPECT_EQ(j["model"]["controller"]["effective_delay"], 0.01);
  std::ifstream in(out);
  std::string line, header;
  while (std::getline(in, line) && line.rfind("#", 0) == 0) {}
  header = line;
  EXPECT_EQ(header, "tau,alpha,alpha_dot,beta,beta_dot,A,mode,command");
  // The command is constant between landings (t_k + 0.01): rows 0.0125 and 0.0175 share one.
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<double> row;
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  ASSERT_GT(rows.size(), 6u);
  EXPECT_EQ(rows[3][7], rows[5][7]);   // tau 0.015, 0.025: u_0 held (lands 0.01, next 0.03)
  EXPECT_NE(rows[5][7], rows[7][7]);   // tau 0.035: u_1 landed at 0.03
  fs::remove(out);
  // T = 0: the continuous run's columns.
  const auto c = RunCli("simulate --tau 1 --out " + out.string());
  ASSERT_EQ(c.status, 0) << c.err;
  std::ifstream in2(out);
  while (std::getline(in2, line) && line.rfind("#", 0) == 0) {}
  EXPECT_EQ(line, "tau,alpha,alpha_dot,beta,beta_dot,A,mode");
  fs::remove(out);
}

// A robot file's [controller] sample_period_s and delay_s (in s; its time unit sqrt(l/g) = 0.2 s)
// now apply to simulate as to wip digital, an option beside the file winning.
TEST(CliHybrid, ARobotFilesSamplePeriodAppliesToSimulate) {
  const fs::path toml = Scratch("sampled_robot.toml");
  std::ofstream(toml) << "[robot]\npendulum_mass = 5\nwheel_mass = 0.5\nwheel_radius = 0.08\n"
                         "pendulum_length = 0.4\ngravity = 10\n[controller]\nkp = 6.4\nkd = 0.32\n"
                         "sample_period_s = 0.01\ndelay_s = 0.005\n";
  const auto r = RunCli("simulate --params " + toml.string() + " --alpha0 0.1 --tau 3 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["model"]["controller"]["sample_period"].get<double>(), 0.05, 1e-12);
  EXPECT_NEAR(j["model"]["controller"]["effective_delay"].get<double>(), 0.025, 1e-12);
  const auto given = RunCli("simulate --params " + toml.string() +
                            " --alpha0 0.1 --tau 3 --json --sample-period 0");
  ASSERT_EQ(given.status, 2) << given.err;  // the file's delay without a sample period
  const auto faster = RunCli("simulate --params " + toml.string() +
                             " --alpha0 0.1 --tau 3 --json --sample-period 0.01 --delay 0");
  ASSERT_EQ(faster.status, 0) << faster.err;
  const nlohmann::json f = nlohmann::json::parse(faster.out);
  EXPECT_EQ(f["model"]["controller"]["sample_period"], 0.01);
  EXPECT_NE(f["final"]["alpha"], j["final"]["alpha"]);
  fs::remove(toml);
}

TEST(CliHybrid, RefusesBadDigitalValuesWithTheFieldAndRangeAndWritesNothing) {
  const fs::path out = Scratch("refused.csv");
  struct Bad {
    const char* args;
    const char* field;
    const char* range;
  };
  const Bad cases[] = {
      {"--sample-period -0.01", "sample_period", "allowed 0 (continuous) or [1e-06, 100]"},
      {"--sample-period nan", "sample-period", "is not a finite number"},
      {"--sample-period 0.1 --delay 30", "delay", "[0, 25.6]"},
      {"--k2 0 --sample-period 0.01 --derivative-filter 0.05", "derivative-filter", "k2 = 0"},
      {"--delay 0.1", "delay", "sample-period > 0"},
      {"--delay-fraction 0.5", "delay-fraction", "sample-period > 0"},
      {"--derivative difference", "derivative", "sample-period > 0"},
      {"--anti-windup clamp --k3 0.05", "anti-windup", "sample-period > 0"},
      {"--surface soft --method moreau-jean --sample-period 0.05 --delay 20", "delay", "[0, 12.8]"},
  };
  for (const Bad& b : cases) {
    const auto r = RunCli(std::string("simulate --tau 1 ") + b.args + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << b.args << ": " << r.err;
    EXPECT_NE(r.err.find("wip: error:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(b.field), std::string::npos) << b.args << ": " << r.err;
    EXPECT_NE(r.err.find(b.range), std::string::npos) << b.args << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << b.args;
  }
}

}  // namespace
}  // namespace wip
