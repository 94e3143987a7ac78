// `wip margins` as a user runs it (CLI.md's third round): the JSON fields, the reference margins
// through the command line, the frequency response CSV, the text table, and the refusals.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_utilities/run_cli.h"

namespace wip {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::ReadFile;
using testing::RunCli;

fs::path TempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("wip_margins_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

nlohmann::json Json(const std::string& args) {
  const testing::CliResult r = RunCli("margins " + args + " --json");
  EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
  return nlohmann::json::parse(r.out);
}

const char* kRobot = "--model physical --zeta 8 --rho 0.2 --k1 8.21 --k2 3 --k3 0";
const char* kOnePeriodLate = " --sample-period 0.02 --delay-fraction 1";

TEST(CliMargins, JsonHasTheContractsFieldsWithTheirTypes) {
  for (const std::string extra : {"", kOnePeriodLate}) {
    const nlohmann::json j = Json(std::string(kRobot) + extra);
    EXPECT_EQ(j["loop"], extra.empty() ? "continuous" : "digital");
    EXPECT_EQ(j["open_loop_unstable_poles"], 1);
    ASSERT_FALSE(j["gain_margins"].empty());
    for (const auto& g : j["gain_margins"]) {
      for (const char* key : {"factor", "db", "frequency"}) EXPECT_TRUE(g[key].is_number()) << key;
      EXPECT_TRUE(g["direction"] == "lower" || g["direction"] == "upper");
      EXPECT_EQ(g["direction"] == "lower", g["factor"].get<double>() < 1.0);
      EXPECT_NEAR(g["db"].get<double>(), 20.0 * std::log10(g["factor"].get<double>()), 1e-12);
    }
    ASSERT_EQ(j["phase_margins"].size(), 1u);
    for (const char* key : {"degrees", "frequency", "delay_margin"}) {
      EXPECT_TRUE(j["phase_margins"][0][key].is_number()) << key;
    }
    EXPECT_EQ(j["delay_margin"], j["phase_margins"][0]["delay_margin"]);
    for (const char* peak : {"sensitivity_peak", "complementary_peak"}) {
      EXPECT_TRUE(j[peak]["value"].is_number() && j[peak]["frequency"].is_number()) << peak;
    }
    EXPECT_EQ(j["nyquist"]["encirclements"], -1);  // one counterclockwise: Z = -1 + 1 = 0
    EXPECT_EQ(j["nyquist"]["consistent"], true);
    EXPECT_EQ(j["model"]["gains"]["k1"], 8.21);
    EXPECT_EQ(j["model"]["controller"]["sample_period"], extra.empty() ? 0.0 : 0.02);
    EXPECT_EQ(j["exact_delay_margin"].is_null(), extra.empty());
  }
}

// margins_reference.py's values (see margins_test.cc) through the command line, to 1e-9.
TEST(CliMargins, ReadmeRobotsMarginsAreTheReferences) {
  const nlohmann::json c = Json(kRobot);
  EXPECT_NEAR(c["gain_margins"][0]["factor"].get<double>(), 0.48721071863580998782, 1e-9);
  EXPECT_EQ(c["gain_margins"].size(), 1u);  // no upper margin: the gains may grow
  EXPECT_NEAR(c["phase_margins"][0]["degrees"].get<double>(), 50.751756838731469493, 1e-9 * 51);
  EXPECT_NEAR(c["delay_margin"].get<double>(), 0.26443542801530652294, 1e-10);
  EXPECT_NEAR(c["sensitivity_peak"]["value"].get<double>(), 1.1937450444574695911, 1e-9);
  const nlohmann::json d = Json(std::string(kRobot) + kOnePeriodLate);
  ASSERT_EQ(d["gain_margins"].size(), 2u);
  EXPECT_NEAR(d["gain_margins"][1]["factor"].get<double>(), 12.960238833383010616, 1e-9 * 13);
  EXPECT_NEAR(d["gain_margins"][1]["frequency"].get<double>(), 50.719862903044411986, 1e-9 * 51);
  EXPECT_NEAR(d["phase_margins"][0]["degrees"].get<double>(), 45.01309972813784522, 1e-9 * 45);
  EXPECT_NEAR(d["complementary_peak"]["value"].get<double>(), 1.9658587575726129432, 1e-9);
  EXPECT_THAT(d["delay_margin_note"].get<std::string>(), HasSubstr("whole sample periods"));
}

// The paper's PD on flat ground: the lower margin is k1* / k1 = (a21 / -b) / k1 = (6 / 5.24) / 1.5.
TEST(CliMargins, PaperPdLowerMarginIsTheK1Threshold) {
  for (const std::string extra : {"", kOnePeriodLate}) {
    const nlohmann::json j = Json("--model paper --zeta 10 --rho 0.2 --k1 1.5 --k2 0.05 --k3 0" + extra);
    const double a21 = j["plant"]["a21"], b = j["plant"]["b"];
    EXPECT_EQ(j["gain_margins"][0]["direction"], "lower");
    EXPECT_NEAR(j["gain_margins"][0]["factor"].get<double>(), (-a21 / b) / 1.5, 1e-12);
  }
}

std::vector<std::vector<double>> CsvRows(const std::string& text, std::string* header,
                                         std::string* provenance) {
  std::istringstream in(text);
  std::string line;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    if (line.rfind("#", 0) == 0) {
      if (provenance->empty()) *provenance = line;
      continue;
    }
    if (header->empty()) {
      *header = line;
      continue;
    }
    std::vector<double> row;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

TEST(CliMargins, OutWritesTheFrequencyResponseWithItsPhaseUnwrapped) {
  for (const std::string extra : {"", kOnePeriodLate}) {
    const fs::path out = TempPath("response.csv");
    fs::remove(out);
    const testing::CliResult r = RunCli(std::string("margins ") + kRobot + extra + " --out " +
                                        out.string());
    ASSERT_EQ(r.status, 0) << r.err;
    std::string header, provenance;
    const auto rows = CsvRows(ReadFile(out), &header, &provenance);
    EXPECT_EQ(header, "omega,magnitude,magnitude_db,phase_deg,re,im");
    EXPECT_THAT(provenance, HasSubstr("margins"));
    ASSERT_GT(rows.size(), 100u);
    for (size_t i = 0; i < rows.size(); ++i) {
      const auto& q = rows[i];
      ASSERT_EQ(q.size(), 6u);
      EXPECT_NEAR(q[1], std::hypot(q[4], q[5]), 1e-12 * q[1]);
      EXPECT_NEAR(q[2], 20.0 * std::log10(q[1]), 1e-9);
      if (i > 0) {
        EXPECT_GT(q[0], rows[i - 1][0]);
        EXPECT_LT(std::fabs(q[3] - rows[i - 1][3]), 90.0) << "omega " << q[0];
      }
    }
    if (!extra.empty()) {
      EXPECT_LT(rows.back()[0], M_PI / 0.02);
    }
  }
}

TEST(CliMargins, TextOutputIsATableOfEveryMargin) {
  const testing::CliResult r = RunCli(std::string("margins ") + kRobot);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("gain margins"));
  EXPECT_THAT(r.out, HasSubstr("lower"));
  EXPECT_THAT(r.out, HasSubstr("upper: none"));
  EXPECT_THAT(r.out, HasSubstr("phase margins"));
  EXPECT_THAT(r.out, HasSubstr("Nyquist"));
  EXPECT_THAT(r.out, HasSubstr("consistent"));
}

// A bad value: status 2, one line naming the field and what is allowed, no file written.
TEST(CliMargins, RefusesSoftGroundCurvesAndBadControllersWritingNothing) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--surface soft --nu 0.1", "allowed --surface flat or incline"},
      {"--surface curve --curve bumps:0.1,2", "allowed --surface flat or incline"},
      {"--sample-period -0.1", "allowed 0 (continuous) or [1e-06, 100]"},
      {"--sample-period 0.1 --delay 0.1 --delay-fraction 1", "delay"},
      {"--k2 0 --sample-period 0.1 --derivative-filter 0.1", "derivative"},
      {"--delay 0.1", "allowed only with --sample-period > 0"},  // the continuous L has no delay
  };
  for (const auto& [args, message] : cases) {
    const fs::path out = TempPath("refused.csv");
    fs::remove(out);
    const testing::CliResult r = RunCli("margins " + args + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr(message)) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

}  // namespace
}  // namespace wip
