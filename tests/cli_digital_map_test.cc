// `wip map`, `wip sweep` and `wip continue` over the digital loop's parameters as a user runs
// them (issue 27 item 6): the traced boundary at T_max, the CSV's columns and bytes for one and two
// threads, and every refusal with its field and range, exit status 2 and nothing written.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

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

// tests/data/reference/digital_reference.py: T_max of the paper's PD gains with R = 0 and R = 1.
constexpr double kTmaxR0 = 0.06681541024398907508964575;
constexpr double kTmaxR1 = 0.02221404327303447439217427;
const std::string kPd = " --k1 1.5 --k2 0.05 --k3 0";

fs::path TempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("wip_cli_digital_map_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

// The smallest boundary point (x) on the row y = yv of a map's JSON.
double FirstOnRow(const nlohmann::json& j, double yv) {
  double best = HUGE_VAL;
  for (const auto& p : j.at("boundary")) {
    if (p[1].get<double>() == yv) best = std::min(best, p[0].get<double>());
  }
  return best;
}

TEST(CliDigitalMap, PeriodFractionMapTracesTheLongestSamplePeriodsAndWritesItsColumns) {
  const fs::path csv = TempPath("tr.csv"), boundary = TempPath("tr_boundary.csv");
  const auto r = RunCli("map --x sample_period:0:0.1:41 --y delay_fraction:0:1:3 --threads 1" + kPd +
                        " --json --out " + csv.string() + " --boundary-out " + boundary.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.at("digital").get<bool>());
  EXPECT_EQ(j.at("metric"), "spectral_radius");
  EXPECT_EQ(j.at("points"), 123);
  EXPECT_LT(std::fabs(FirstOnRow(j, 0.0) / kTmaxR0 - 1), 1e-9);
  EXPECT_LT(std::fabs(FirstOnRow(j, 1.0) / kTmaxR1 - 1), 1e-9);
  const std::string text = ReadFile(csv);
  EXPECT_THAT(text, HasSubstr("sample_period,delay_fraction,spectral_radius,radius_excess,"
                              "growth_rate,stable\n"));
  EXPECT_THAT(ReadFile(boundary), HasSubstr("spectral radius is 1"));
}

TEST(CliDigitalMap, TheMapCsvIsTheSameBytesForOneAndTwoThreads) {
  const fs::path one = TempPath("one.csv"), two = TempPath("two.csv");
  const std::string map = "map --x k2:0:1:15 --y sample_period:0:0.2:15 --delay-fraction 1" + kPd;
  ASSERT_EQ(RunCli(map + " --threads 1 --out " + one.string()).status, 0);
  ASSERT_EQ(RunCli(map + " --threads 2 --out " + two.string()).status, 0);
  EXPECT_EQ(ReadFile(one), ReadFile(two));
  EXPECT_THAT(ReadFile(one), HasSubstr("T 0, D 0, derivative gyro"));  // the fixed settings
}

TEST(CliDigitalMap, BadRangesAreRefusedWithFieldAndRangeAndNothingWritten) {
  struct Bad {
    std::string args, field, range;
  };
  const Bad cases[] = {
      {"--x sample_period:-0.1:0.2:10 --y k2:0:1:5", "x", "[1e-06, 100]"},
      {"--x sample_period:0:101:10 --y k2:0:1:5", "x", "[1e-06, 100]"},
      {"--x k2:0:1:5 --y delay:0:101:5 --sample-period 0.01", "y", "[0, 100]"},
      {"--x k2:0:1:5 --y delay_fraction:0:300:5 --sample-period 0.01", "y", "[0, 256]"},
      {"--x sample_period:0:0.1:5 --y delay:0:0.1:5 --delay 0.01", "delay", "an axis varies it"},
      {"--x sample_period:0:0.1:5 --y k2:0:1:5 --sample-period 0.01", "sample_period",
       "an axis varies it"},
      {"--x sample_period:0:0.1:5 --y k2:0:1:5 --metric hurwitz", "metric", "spectral_radius"},
      {"--x k2:0:1:5 --y k3:0:1:5 --metric spectral_radius", "metric", "sample_period"},
      {"--x delay:0:1:5 --y delay_fraction:0:1:5 --sample-period 0.01", "y", "one of delay"},
  };
  for (const Bad& b : cases) {
    const fs::path out = TempPath("bad.csv");
    fs::remove(out);
    const auto r = RunCli("map " + b.args + kPd + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << b.args << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr("wip: error:")) << b.args;
    EXPECT_THAT(r.err, HasSubstr(b.field)) << b.args << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(b.range)) << b.args << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << b.args;
  }
}

TEST(CliDigitalMap, SweepInThePeriodGivesTheSpectralRadiusAndRefusesTheContinuousQuantities) {
  const fs::path csv = TempPath("sweep.csv");
  const auto r = RunCli("sweep --param sample_period --from 0 --to 0.1 --steps 11 --quantity "
                        "spectral_radius --json --threads 1" + kPd + " --out " + csv.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& rows = j.at("rows");
  ASSERT_EQ(rows.size(), 11u);
  for (const auto& row : rows) {
    const double T = row.at("value").get<double>();
    EXPECT_EQ(row.at("stable").get<bool>(), T < kTmaxR0) << T;
  }
  EXPECT_THAT(ReadFile(csv), HasSubstr("sample_period,spectral_radius,radius_excess,stable\n"));
  const auto bad = RunCli("sweep --param delay --from 0 --to 0.1 --sample-period 0.02" + kPd);
  EXPECT_EQ(bad.status, 2);
  EXPECT_THAT(bad.err, HasSubstr("allowed quantity = spectral_radius"));
  const auto unsampled = RunCli("sweep --param k1 --from 1 --to 2 --quantity spectral_radius" + kPd);
  EXPECT_EQ(unsampled.status, 2);
  EXPECT_THAT(unsampled.err, HasSubstr("sample period"));
}

TEST(CliDigitalMap, ContinuationRefusesTheDigitalParametersNamingWhatItVaries) {
  for (const char* p : {"sample_period", "delay", "delay_fraction"}) {
    const auto r = RunCli(std::string("continue --param ") + p + " --from 0 --to 0.1");
    EXPECT_EQ(r.status, 2) << p;
    EXPECT_THAT(r.err, HasSubstr("setting of the digital loop")) << r.err;
    EXPECT_THAT(r.err, HasSubstr("allowed k1, k2, k3, h0, eps, zeta, rho, nu")) << r.err;
  }
}

}  // namespace
}  // namespace wip
