// Issue 12's listed failures, each a regression case: the exact command that hung, ran unbounded,
// accepted a bad value, printed NaN or named the wrong field now exits 2 within seconds with one
// line naming the option (or FILE:LINE: key) and the allowed range, and leaves no file; reports
// interrupted by a signal leave neither a partial report nor a temporary.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>

#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "test_utilities/reliability_files.h"
#include "test_utilities/run_cli.h"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using wip::testing::Entries;
using wip::testing::FreshDir;
using wip::testing::kNoHang;
using wip::testing::ScopedPath;
using wip::testing::Snapshot;
using wip::testing::SpawnCli;
using wip::testing::StandInTex;
using wip::testing::TinyStudy;

struct Refusal {
  std::string name;
  std::vector<std::string> args;   // with --out out.csv appended unless `output` is false
  std::string field;               // the line must start "wip: error: FIELD"
  std::vector<std::string> says;   // and contain these
  bool output = true;
};

class ListedFailure : public ::testing::TestWithParam<Refusal> {};

TEST_P(ListedFailure, ExitsTwoAtOnceNamingTheFieldAndRangeAndLeavesNoFile) {
  const Refusal& c = GetParam();
  const fs::path dir = FreshDir(c.name);
  std::vector<std::string> args = c.args;
  if (c.output) {
    args.push_back("--out");
    args.push_back("out.csv");
  }
  const auto r = SpawnCli(args, dir, 30.0);
  EXPECT_FALSE(r.timed_out);
  EXPECT_LT(r.seconds, 5.0) << "judged before any work";
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_THAT(r.err, StartsWith("wip: error: " + c.field)) << r.err;
  EXPECT_THAT(r.err, HasSubstr("allowed")) << r.err;
  for (const std::string& s : c.says) EXPECT_THAT(r.err, HasSubstr(s)) << r.err;
  EXPECT_THAT(Entries(dir), ::testing::IsEmpty());
  fs::remove_all(dir);
}

std::string Name(const ::testing::TestParamInfo<Refusal>& info) { return info.param.name; }

using V = std::vector<std::string>;
const char* kCurve[] = {"--surface", "curve", "--curve", "bumps:0.1,1"};

INSTANTIATE_TEST_SUITE_P(
    Hangs, ListedFailure,
    ::testing::Values(
        Refusal{"equilibria_k1_1e308", V{"equilibria", "--k1", "1e308"}, "--k1", {"[-10000, 10000]"}},
        Refusal{"equilibria_h0_1e308", V{"equilibria", "--h0", "1e308"}, "--h0", {"[-10000, 10000]"}},
        Refusal{"equilibria_rho_1e_320", V{"equilibria", "--rho", "1e-320"}, "--rho", {"[0.001, 1000]"}},
        Refusal{"separatrix_rho_1e_320", V{"separatrix", "--rho", "1e-320"}, "--rho", {}},
        Refusal{"basin_rho_1e_320", V{"basin", "--rho", "1e-320"}, "--rho", {}},
        Refusal{"sweep_rho_1e_320", V{"sweep", "--rho", "1e-320"}, "--rho", {}},
        Refusal{"map_rho_1e_320", V{"map", "--rho", "1e-320"}, "--rho", {}},
        Refusal{"equilibria_range_1e308", V{"equilibria", "--range", "-1e308", "1e308"}, "--range", {}},
        Refusal{"uneven_tau_1e_320", V{"uneven", kCurve[0], kCurve[1], kCurve[2], kCurve[3], "--tau", "1e-320"}, "--tau", {"[1e-06, 1e+06]"}},
        Refusal{"uneven_curve_bumps_1000", V{"uneven", "--surface", "curve", "--curve", "bumps:1.57,1000"}, "--curve", {"wavenumber", "[-10, 10]"}},
        Refusal{"sweep_from_1e_320", V{"sweep", "--param", "rho", "--from", "1e-320", "--to", "1", "--steps", "3"}, "--from", {"[0.001, 1000]"}},
        Refusal{"simulate_dt_out_1e_320", V{"simulate", "--dt-out", "1e-320"}, "--dt-out", {"10000000 samples"}}),
    Name);

INSTANTIATE_TEST_SUITE_P(
    UnboundedSizes, ListedFailure,
    ::testing::Values(
        Refusal{"basin_grid_100000", V{"basin", "--grid", "100000x100000"}, "--grid", {"10000"}},
        Refusal{"basin_grid_20000", V{"basin", "--grid", "20000x20000"}, "--grid", {"10000"}},
        Refusal{"basin_grid_cells", V{"basin", "--grid", "5000x5000"}, "--grid", {"[1, 10000000]"}},
        Refusal{"map_axis_100000", V{"map", "--x", "k2:0:1:100000"}, "--x", {"[2, 10000]"}},
        Refusal{"sweep_steps_int_max", V{"sweep", "--steps", "2147483647"}, "--steps", {"[2, 1000000]"}},
        Refusal{"sweep_steps_1e8", V{"sweep", "--steps", "100000000"}, "--steps", {"[2, 1000000]"}},
        Refusal{"cycle_runs_int_max", V{"cycle", "--noise", "0.01", "--runs", "2147483647"}, "--runs", {"[1, 100000]"}},
        Refusal{"tune_evaluations_int_max", V{"tune", "--bound", "k1:1:2", "--global-evaluations", "2147483647"}, "--global-evaluations", {"[0, 1000000]"}},
        Refusal{"basin_threads_10000", V{"basin", "--threads", "10000"}, "--threads", {}}),
    Name);

INSTANTIATE_TEST_SUITE_P(
    BadValuesAccepted, ListedFailure,
    ::testing::Values(
        Refusal{"eps_nan_on_flat_ground", V{"equilibria", "--eps", "nan"}, "--eps", {"allowed only with --surface incline"}},
        Refusal{"eps_on_flat_ground", V{"equilibria", "--eps", "0.1"}, "--eps", {"allowed only with --surface incline"}},
        Refusal{"nu_minus_one_on_flat_ground", V{"equilibria", "--nu", "-1"}, "--nu", {"allowed only with --surface soft"}},
        Refusal{"soft_noise_nan", V{"simulate", "--surface", "soft", "--noise", "nan"}, "--noise", {"[0, 10]"}},
        Refusal{"dt_out_nan", V{"simulate", "--dt-out", "nan"}, "--dt-out", {}},
        Refusal{"dt_out_minus_one", V{"simulate", "--dt-out", "-1"}, "--dt-out", {}},
        Refusal{"dt_out_minus_inf", V{"simulate", "--dt-out", "-inf"}, "--dt-out", {}},
        Refusal{"k1_empty", V{"equilibria", "--k1", ""}, "--k1", {"empty"}},
        Refusal{"curve_garbage", V{"uneven", "--surface", "curve", "--curve", "garbage"}, "--curve", {"bumps:AMP,WAVENUMBER"}},
        Refusal{"derive_seed_minus_one", V{"derive", "--seed", "-1"}, "--seed", {"[0, 18446744073709551615]"}, false},
        Refusal{"cycle_runs_without_noise", V{"cycle", "--runs", "3"}, "--runs", {"--noise > 0"}},
        Refusal{"simulate_seed_without_noise", V{"simulate", "--seed", "3"}, "--seed", {"--noise > 0"}},
        Refusal{"simulate_delta_without_tanh", V{"simulate", "--surface", "soft", "--delta", "1e-3"}, "--delta", {"--method tanh"}},
        Refusal{"range_second_value_empty", V{"equilibria", "--range", "1", ""}, "--range", {"empty"}},
        Refusal{"range_wider_than_the_domain", V{"equilibria", "--range", "0", "1e7"}, "--range", {"[-100, 100]"}},
        Refusal{"soft_fixed_step_too_small", V{"simulate", "--surface", "soft", "--method", "moreau-jean", "--step", "2e-11"}, "--step", {"fixed steps"}},
        Refusal{"uneven_window_too_many_periods", V{"uneven", "--surface", "curve", "--curve", "bumps:0.1,10", "--beta", "-100:100"}, "--beta", {"periods"}},
        Refusal{"same_file_twice", V{"map", "--x", "k2:0:1:5", "--y", "k3:0:1:5", "--boundary-out", "out.csv"}, "--boundary-out", {"--out writes too"}},
        Refusal{"value_echoed_as_given", V{"cycle", "--noise", "0x10"}, "--noise", {"given as '0x10'"}},
        Refusal{"report_without_out", V{"report"}, "--out", {"missing"}, false},
        Refusal{"study_is_a_directory", V{"report", "--study", "/", "--out", "r"}, "--study", {"is a directory"}, false}),
    Name);

// Issue 30, the second fuzz campaign: windows whose cells would coincide were accepted (exit 0).
INSTANTIATE_TEST_SUITE_P(
    SecondCampaign, ListedFailure,
    ::testing::Values(
        Refusal{"basin_subnormal_window", V{"basin", "--alpha-dot", "1e-320:2e-320"}, "--alpha-dot", {"too narrow", "HI - LO >="}},
        Refusal{"basin_ulp_wide_window", V{"basin", "--alpha", "1:1.0000000000000002"}, "--alpha", {"too narrow"}},
        Refusal{"map_subnormal_axis", V{"map", "--x", "k2:1e-320:2e-320:5"}, "--x", {"too narrow"}}),
    Name);

// CLI.md's engine name `ensemble` was refused (allowed simd, scalar): it is the lanes, as simd.
TEST(ContractNames, BasinTakesTheContractsEngineNameForTheLanes) {
  const auto named = wip::testing::RunCli("basin --grid 8x8 --tau 20 --engine ensemble --json");
  const auto simd = wip::testing::RunCli("basin --grid 8x8 --tau 20 --engine simd --json");
  ASSERT_EQ(named.status, 0) << named.err;
  ASSERT_EQ(simd.status, 0) << simd.err;
  const auto a = nlohmann::json::parse(named.out), b = nlohmann::json::parse(simd.out);
  EXPECT_EQ(a["engine"], "ensemble");
  EXPECT_EQ(a["caught_area"], b["caught_area"]);
}

INSTANTIATE_TEST_SUITE_P(
    NanPrinted, ListedFailure,
    ::testing::Values(
        Refusal{"cycle_noise_hex", V{"cycle", "--noise", "0x10"}, "--noise", {"noise = 16", "[0, 10]"}},
        Refusal{"equilibria_k2_1e308", V{"equilibria", "--k2", "1e308"}, "--k2", {}},
        Refusal{"basin_alpha_1e308", V{"basin", "--alpha", "-1e308:1e308"}, "--alpha", {"[-100, 100]"}},
        Refusal{"rh_rho_1e_300", V{"rh", "--rho", "1e-300"}, "--rho", {}}),
    Name);

INSTANTIATE_TEST_SUITE_P(
    WrongField, ListedFailure,
    ::testing::Values(
        Refusal{"rh_k1_names_k1", V{"rh", "--k1", "1e308"}, "--k1", {}},
        Refusal{"sweep_from_names_from", V{"sweep", "--from", "-1e308", "--to", "1e308"}, "--from", {}},
        Refusal{"map_axis_names_x", V{"map", "--x", "k9:0:1:5"}, "--x", {"k9"}},
        Refusal{"unknown_subcommand", V{"foo"}, "unknown subcommand 'foo'", {"simulate"}, false},
        Refusal{"cli11_conversion", V{"basin", "--threads", "two"}, "--threads", {"'two'"}}),
    Name);

// Issue 30: a 5000-byte name, or a /proc path (which passes the access checks as root), exited 1
// when it was written; a bad output path is bad input: status 2, one line naming the option.
const std::string kLongName(5000, 'a');

INSTANTIATE_TEST_SUITE_P(
    BadOutputPaths, ListedFailure,
    ::testing::Values(
        Refusal{"equilibria_out_5000_bytes", V{"equilibria", "--out", kLongName + ".csv"}, "--out", {"too long", "5004 bytes"}, false},
        Refusal{"simulate_out_name_300_bytes", V{"simulate", "--out", "d/" + std::string(300, 'b') + ".csv"}, "--out", {"too long"}, false},
        Refusal{"derive_latex_5000_bytes", V{"derive", "--latex", kLongName}, "--latex", {"too long"}, false},
        Refusal{"tune_history_5000_bytes", V{"tune", "--bound", "k1:1:2", "--history", kLongName}, "--history", {"too long"}, false},
        Refusal{"report_out_5000_bytes", V{"report", "--out", kLongName}, "--out", {"too long"}, false},
        Refusal{"equilibria_out_proc_file", V{"equilibria", "--out", "/proc/version"}, "--out", {}, false},
        Refusal{"derive_latex_in_proc", V{"derive", "--latex", "/proc/wip-derive.tex"}, "--latex", {}, false},
        Refusal{"report_out_in_proc", V{"report", "--out", "/proc/wip-report"}, "--out", {}, false}),
    Name);

// A file-borne failure: the study or robot text, the option, and what the line must say.
struct FileRefusal {
  std::string name;
  std::string text;
  bool study;
  std::vector<std::string> says;
};

class ListedFileFailure : public ::testing::TestWithParam<FileRefusal> {};

TEST_P(ListedFileFailure, IsRefusedNamingFileLineAndKeyBeforeAnyFile) {
  const FileRefusal& c = GetParam();
  const fs::path dir = FreshDir(c.name);
  const fs::path input = dir / "input.toml";
  std::ofstream(input) << c.text;
  const auto r = SpawnCli(c.study ? std::vector<std::string>{"report", "--study", "input.toml", "--out", "r"}
                                  : std::vector<std::string>{"equilibria", "--params", "input.toml", "--out", "o.csv"},
                          dir, 30.0);
  EXPECT_LT(r.seconds, 5.0);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_THAT(r.err, StartsWith(std::string("wip: error: ") + (c.study ? "--study" : "--params") + ": input.toml:"));
  EXPECT_THAT(r.err, HasSubstr("allowed"));
  for (const std::string& s : c.says) EXPECT_THAT(r.err, HasSubstr(s)) << r.err;
  EXPECT_THAT(Entries(dir), ::testing::ElementsAre("input.toml"));
  fs::remove_all(dir);
}

std::string FileName(const ::testing::TestParamInfo<FileRefusal>& info) { return info.param.name; }

const char* kRobot = "[robot]\npendulum_mass = 2.0\nwheel_mass = 0.2\nwheel_radius = 0.05\npendulum_length = 0.25\n";

std::string Robot(const std::string& key, const std::string& value) {
  std::string text = kRobot;
  const auto at = text.find(key + " = ");
  const auto end = text.find('\n', at);
  return text.substr(0, at) + key + " = " + value + text.substr(end);
}

std::string ManyEntries(int n) {
  std::string s = "[incline]\neps_table = [";
  for (int i = 0; i < n; ++i) s += i ? ", 0.1" : "0.1";
  return s + "]\n";
}

INSTANTIATE_TEST_SUITE_P(
    StudiesAndRobots, ListedFileFailure,
    ::testing::Values(
        FileRefusal{"eps_table_two", "[incline]\neps_table = [0.0, 2.0]\n", true, {"input.toml:2: incline.eps_table", "(-1.5708, 1.5708)"}},
        FileRefusal{"zeta_1e308", "[model]\nzeta = 1e308\n", true, {"input.toml:2: model.zeta"}},
        FileRefusal{"pid_gains_k2_1e308", "[pid]\ngains = [1.5, 1e308, 0.05]\n", true, {":2: pid.gains"}},
        FileRefusal{"phase_plane_k1_1e308", "[phase_plane]\nk1 = 1e308\n", true, {":2: phase_plane.k1"}},
        FileRefusal{"rho_1e_320", "[model]\nrho = 1e-320\n", true, {":2: model.rho"}},
        FileRefusal{"eps_table_1e5_entries", ManyEntries(100000), true, {":2: incline.eps_table", "64"}},
        FileRefusal{"soft_tau_1e308", "[soft]\ntau = 1e308\n", true, {":2: soft.tau", "[10, 100000]"}},
        FileRefusal{"scaled_gain", "[phase_plane]\nk1 = 5000.0\n", true, {":2: phase_plane.k1", "preset physical"}},
        FileRefusal{"study_robot_without_pendulum_mass", "[robot]\nwheel_mass = 0.2\nwheel_radius = 0.05\npendulum_length = 0.25\n", true, {"robot.pendulum_mass is missing"}},
        FileRefusal{"robot_pendulum_mass_1e_300", Robot("pendulum_mass", "1e-300"), false, {":2: robot.pendulum_mass", "[1e-06, 1e+09]"}},
        FileRefusal{"robot_mass_ratio", Robot("pendulum_mass", "1e-5"), false, {":2-3: robot.pendulum_mass", "robot.wheel_mass", "zeta", "[0.001, 1000]"}},
        FileRefusal{"robot_wheel_mass_1e308", Robot("wheel_mass", "1e308"), false, {":3: robot.wheel_mass", "[1e-06, 1e+09]"}},
        FileRefusal{"robot_gravity_tiny", Robot("pendulum_length", "0.25\ngravity = 1e-300\ntorque_limit = 1e12"), false, {":6: robot.gravity", "[0.01, 1000]"}},
        FileRefusal{"study_rho_scales_a_default_gain", "[model]\nrho = 1e-3\n[pid]\nmap_k2_max = 20.0\n", true, {":4: pid.map_k2_max", "preset physical"}},
        FileRefusal{"robot_unknown_key", std::string(kRobot) + "wheel_colour = 3\n", false, {":6: robot.wheel_colour"}}),
    FileName);

// Interrupted reports: SIGINT or SIGTERM at several moments leaves either nothing or (after the
}  // namespace
