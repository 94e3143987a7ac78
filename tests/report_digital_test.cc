// The report's digital-loop section (issue 27 item 7): the paper's PD and PID gains' longest
// sample periods and delay margin against the mpmath reference, the (T, D) map's boundary against
// them, the study's [digital] key, a robot study's numbers in milliseconds, its caught area against
// T and its sampled run beside the continuous one, no claim of ours in the claims table, and the
// same bytes from two runs.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "wip/basin.h"
#include "wip/digital.h"
#include "wip/error.h"
#include "wip/io.h"
#include "wip/model.h"
#include "wip/si.h"
#include "wip/report.h"
#include "wip/study.h"
#include "wip/study_results.h"

namespace wip {
namespace {

namespace fs = std::filesystem;

// tests/data/reference/digital_reference.py (mpmath, 40 digits), as tests/digital_test.cc holds
// them: the paper's PD (1.5, 0.05) and PID (1.5, 0.2, 0.05) gains, model paper, zeta 10, rho 0.2.
constexpr double kPdTmax[2] = {0.06681541024398907508964575, 0.02221404327303447439217427};
constexpr double kPidTmax[2] = {0.2408706412747645366433386, 0.07727398969210194646784145};
constexpr double kPdMargin = 0.03331029839316508912316359;
constexpr double kPidMargin = 0.1153443709049851345249205;
constexpr double kTol = 1e-9;

double Relative(double got, double want) { return std::fabs(got - want) / std::fabs(want); }

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path Dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("wip_report_digital_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

// The paper's study, small: one preset, coarse maps, no tuning.
Study SmallStudy(const std::string& digital = "") {
  Study s = ParseStudy("[model]\npresets = [\"paper\"]\n[pid]\nmap_points = 11\n[tuning]\n"
                       "enabled = false\n[soft]\ntau = 2000.0\n" + digital, "small.toml");
  s.portrait_tilts = {0.5};
  s.eps_table = {0.0, 0.2};
  return s;
}

// The hand robot of report_test.cc (T = sqrt(l/g) = 0.2 s), with its gains given.
const char* kHandRobot =
    "title = \"hand robot\"\n[robot]\npendulum_mass = 5\nwheel_mass = 0.5\nwheel_radius = 0.08\n"
    "pendulum_length = 0.4\ngravity = 10\n[pid]\nmap_points = 11\n[soft]\ntau = 400\n"
    "[controller]\nkp = 6.4\nkd = 0.6\n[tuning]\nenabled = false\n";

const StudyResults& PaperResults() {
  static const StudyResults r = ComputeStudy(SmallStudy("[digital]\nsample_period = 0.03\n"), 2);
  return r;
}

TEST(ReportDigital, PaperGainsLongestSamplePeriodsAndMarginsAreTheReferences) {
  const StudyResults& r = PaperResults();
  ASSERT_TRUE(r.digital);
  const DigitalSection& s = *r.digital;
  ASSERT_EQ(s.cases.size(), 2u);
  const DigitalCase& pd = s.cases[0];
  const DigitalCase& pid = s.cases[1];
  EXPECT_EQ(pd.name, "PD");
  EXPECT_LT(Relative(*pd.t_max_r0.value, kPdTmax[0]), kTol);
  EXPECT_LT(Relative(*pd.t_max_r1.value, kPdTmax[1]), kTol);
  EXPECT_LT(Relative(*pid.t_max_r0.value, kPidTmax[0]), kTol);
  EXPECT_LT(Relative(*pid.t_max_r1.value, kPidTmax[1]), kTol);
  EXPECT_LT(Relative(*pd.margin.value, kPdMargin), kTol);
  EXPECT_LT(Relative(*pid.margin.value, kPidMargin), kTol);
  for (const DigitalCase& c : s.cases) {
    EXPECT_NE(c.t_max_r0.crossing, StabilityLoss::kNone) << c.name;
    EXPECT_NE(c.t_max_r1.crossing, StabilityLoss::kNone) << c.name;
  }
}

TEST(ReportDigital, TheMapsBoundaryMeetsTheAxesAtTmaxAndTheDelayMargin) {
  const DigitalSection& s = *PaperResults().digital;
  const MapSummary& m = s.map;
  EXPECT_EQ(m.xs.size(), 60u);
  EXPECT_EQ(m.ys.size(), 60u);
  // On the row D = 0: T_max(R = 0); on the column T = 0: the continuous delay margin.
  double on_row = std::numeric_limits<double>::infinity(), on_column = on_row;
  for (const auto& p : m.boundary) {
    if (p[1] == 0.0) on_row = std::min(on_row, p[0]);
    if (p[0] == 0.0) on_column = std::min(on_column, p[1]);
  }
  EXPECT_LT(Relative(on_row, kPdTmax[0]), kTol) << on_row;
  EXPECT_LT(Relative(on_column, kPdMargin), kTol) << on_column;
}

TEST(ReportDigital, TheStudysSamplePeriodGivesTheRadiusAndTheLargestDelay) {
  const DigitalSection& s = *PaperResults().digital;
  ASSERT_TRUE(s.sample_period);
  EXPECT_EQ(*s.sample_period, 0.03);
  const DigitalCase& pd = s.cases[0];
  ASSERT_TRUE(pd.loop && pd.d_max && pd.d_max->value);
  EXPECT_LT(pd.loop->spectral_radius, 1.0);  // 0.03 < T_max(R = 0)
  DigitalController d;
  d.sample_period = 0.03;
  const Model m(Params(10, 0.2), Preset::kPaper);
  const StabilityBound b = DelayMax(LinearisePlant(m, ControllerWith(kPaperPdGains)), kPaperPdGains, d);
  EXPECT_EQ(*pd.d_max->value, *b.value);
  // Without the key: no loop at a period, the bounds alone.
  const Study plain = SmallStudy();
  EXPECT_FALSE(plain.digital_sample_period);
}

TEST(ReportDigital, ClaimsTableHasNoneOfTheDigitalResults) {
  for (const Claim& c : PaperResults().claims) {
    EXPECT_EQ(c.id.find("digital"), std::string::npos) << c.id;
  }
}

TEST(ReportDigital, StudyKeysAreJudgedWithTheirLine) {
  const auto refused = [](const std::string& toml, const std::string& text) {
    try {
      ParseStudy(toml, "s.toml");
      ADD_FAILURE() << toml;
    } catch (const invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  refused("[digital]\nsample_period = -1\n", "s.toml:2");
  refused("[digital]\nsample_period = 200\n", "digital.sample_period");
  refused("[digital]\nsample_period_s = 0.01\n", "robot study's key");
  refused("[digital]\nperiod = 0.01\n", "sample_period");
  refused(std::string(kHandRobot) + "[digital]\nsample_period_s = 100\n", "allowed digital.sample_period_s in");
}

TEST(ReportDigital, RobotStudyGivesItsBoundsInMillisecondsAndTwoRunsWriteTheSameBytes) {
  const Study study = ParseStudy(kHandRobot, "robot.toml");
  const fs::path a = Dir("a"), b = Dir("b");
  ReportOptions o;
  o.pdf = false;
  o.out_dir = a.string();
  o.threads = 1;
  WriteReport(study, o);
  o.out_dir = b.string();
  o.threads = 2;
  WriteReport(study, o);
  for (const char* f : {"digital.csv", "digital-map.csv", "digital-map-boundary.csv",
                        "digital-caught.csv", "digital-trajectory.csv", "report.tex"}) {
    const std::string text = Read(a / f);
    EXPECT_FALSE(text.empty()) << f;
    EXPECT_TRUE(text == Read(b / f)) << f << " differs between two runs";
  }
  const StudyResults r = ComputeStudy(study, 2);
  ASSERT_TRUE(r.digital && r.robot);
  const DigitalSection& s = *r.digital;
  ASSERT_EQ(s.cases.size(), 1u);
  EXPECT_EQ(s.cases[0].name, "robot");
  EXPECT_EQ(s.time_scale, 0.2);
  EXPECT_NEAR(*s.sample_period, kDefaultRobotSamplePeriodS / 0.2, 1e-15);  // 10 ms
  // digital.csv's T_max in ms is 1000 T tau.
  const std::string csv = Read(a / "digital.csv");
  const double t_ms = 1e3 * 0.2 * *s.cases[0].t_max_r0.value;
  EXPECT_NE(csv.find("robot,t_max_r0," + FormatNumber(t_ms) + ",ms,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("robot,d_max,"), std::string::npos);
  EXPECT_NE(Read(a / "report.tex").find("milliseconds"), std::string::npos);
  // The manifest lists the two CSVs of the sampled figures, and the report reads them.
  const std::string manifest = Read(a / "wip-manifest.txt");
  const std::string tex = Read(a / "report.tex");
  for (const char* f : {"digital-caught.csv", "digital-trajectory.csv"}) {
    EXPECT_NE(manifest.find(std::string("\n") + f + "\n"), std::string::npos) << f;
    EXPECT_NE(tex.find(std::string("{") + f + "}"), std::string::npos) << f;
  }
  fs::remove_all(a.parent_path());
}

const StudyResults& RobotResults() {
  static const StudyResults r = ComputeStudy(ParseStudy(kHandRobot, "robot.toml"), 2);
  return r;
}

// The robot's controller as the section runs it: its gains and its limits.
Controller RobotLaw(const RobotSection& robot) {
  Controller c = ControllerWith(robot.gains);
  c.torque_limit = robot.robot.DimensionlessTorqueLimit(TorqueScaleOf(robot.preset));
  c.wheel_speed_limit = robot.robot.DimensionlessWheelSpeedLimit();
  return c;
}

TEST(ReportDigital, RobotCaughtAreaAtZeroPeriodIsTheContinuousBasinsAndShrinksPastTmax) {
  const StudyResults& r = RobotResults();
  const DigitalSection& s = *r.digital;
  ASSERT_EQ(s.caught_periods.size(), 9u);
  ASSERT_EQ(s.caught_areas.size(), 9u);
  EXPECT_EQ(s.caught_points, 40);
  EXPECT_EQ(s.caught_periods.front(), 0.0);
  EXPECT_TRUE(std::is_sorted(s.caught_periods.begin(), s.caught_periods.end()));
  // T = 0: the continuous basin on the same grid of the robot section's window.
  BasinOptions bo;
  bo.alpha_points = bo.alpha_dot_points = 40;
  bo.exact = false;
  const Model m(Params(r.robot->zeta, r.robot->rho), r.robot->preset);
  const BasinSummary continuous = Basin(m, RobotLaw(*r.robot), bo);
  EXPECT_EQ(s.caught_areas.front(), continuous.caught_area);
  EXPECT_GT(continuous.caught_area, 0.0);
  // The largest period lies past T_max (R = 0), where the upright is unstable: less is caught.
  const double t_max = *s.cases.front().t_max_r0.value;
  EXPECT_GT(s.caught_periods.back(), t_max);
  EXPECT_LT(s.caught_periods[1], 0.5 * t_max);
  EXPECT_LT(s.caught_areas.back(), s.caught_areas.front());
  // The CSV has them in ms and rad^2/s.
  const SiUnits si(r.robot->robot, r.robot->preset);
  const fs::path d = Dir("caught");
  ReportOptions o;
  o.pdf = false;
  o.out_dir = d.string();
  WriteReport(r.study, o);
  const std::string csv = Read(d / "digital-caught.csv");
  EXPECT_NE(csv.find("\n0," + FormatNumber(si.RatePerSecond(continuous.caught_area)) + "\n"),
            std::string::npos) << csv;
  fs::remove_all(d);
}

TEST(ReportDigital, RobotSampledRunHoldsItsCommandBetweenMultiplesOfThePeriod) {
  const DigitalSection& s = *RobotResults().digital;
  const double T = *s.sample_period;
  ASSERT_GT(s.run_tau.size(), 100u);
  ASSERT_EQ(s.run_command.size(), s.run_tau.size());
  ASSERT_EQ(s.run_alpha.size(), s.run_tau.size());
  EXPECT_EQ(s.run_alpha.front(), 0.1);
  EXPECT_EQ(s.run_alpha_sampled.front(), 0.1);
  // A jump of the held command between two samples has a sampling instant k T between them.
  int jumps = 0;
  for (size_t i = 0; i + 1 < s.run_tau.size(); ++i) {
    if (s.run_command[i + 1] == s.run_command[i]) continue;
    ++jumps;
    const double k = std::ceil(s.run_tau[i] / T - 1e-9);
    EXPECT_LE(k * T, s.run_tau[i + 1] * (1.0 + 1e-12)) << "a jump at tau " << s.run_tau[i];
  }
  // Five samples a period: a jump at most every fifth row, and one at nearly every period.
  const double periods = s.run_tau.back() / T;
  EXPECT_LE(jumps, periods + 1.0);
  EXPECT_GT(jumps, 0.9 * periods);
  // The sampled run lags the continuous one, a little at 10 ms (well inside T_max).
  double gap = 0.0;
  for (size_t i = 0; i < s.run_tau.size(); ++i) {
    gap = std::max(gap, std::fabs(s.run_alpha[i] - s.run_alpha_sampled[i]));
  }
  EXPECT_GT(gap, 0.0);
  EXPECT_LT(gap, 0.05);
}

}  // namespace
}  // namespace wip
