// The command line's contract (CLI.md) for the phase-plane, PID, soft-ground and report commands: JSON fields, CSV output, and the error channel.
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
}  // namespace
}  // namespace wip
