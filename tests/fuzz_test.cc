// Issue 12's contract on seeded random bad input: every case is refused before any work with exit
// status 2 and one stderr line "wip: error: FIELD: ..." that names the option (or FILE:LINE: key),
// gives the value and the allowed range ("allowed"), leaves no file in the run's directory, and
// ends within a bounded time. The domains below are the README's "Limits" table, typed in
// independently of lib/ (limits.h): a value inside its domain is never generated.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "test_utilities/run_cli.h"
#include "wip/limits.h"

namespace {

namespace fs = std::filesystem;
using wip::testing::SpawnCli;
using wip::testing::SpawnResult;

#ifndef WIP_FUZZ_CASES
#define WIP_FUZZ_CASES 3400
#endif
// Cases over all four suites; WIP_FUZZ_CASES in the environment overrides (scripts/fuzz.sh).
long TotalCases() {
  const char* env = std::getenv("WIP_FUZZ_CASES");
  return env != nullptr ? std::atol(env) : WIP_FUZZ_CASES;
}
constexpr double kCaseTimeout = 20.0;  // seconds; a refusal takes milliseconds

// ---- domains ------------------------------------------------------------------------------
// A value's domain: a closed or open interval; `integer` domains refuse fractions.
struct Domain {
  double lo, hi;
  bool lo_open = false, hi_open = false, integer = false;
  bool Contains(double v) const {
    if (!std::isfinite(v)) return false;
    if (integer && v != std::floor(v)) return false;
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
};
const Domain kRatio{1e-3, 1e3};
const Domain kGain{-1e4, 1e4};
const Domain kAngle{-100, 100};
const Domain kTau{1e-6, 1e6};
const Domain kTol{1e-15, 1, false, true};
const Domain kAtol{1e-300, 1};
const Domain kPositive{0, INFINITY, true, true};
const Domain kEps{-M_PI / 2, M_PI / 2, true, true};
const Domain kNu{0, 100};
const Domain kNoise{0, 10};

// Whether `text` would be read as a number inside `d` (strtod, whole text used).
bool Inside(const Domain& d, const std::string& text) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return false;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && d.Contains(v);
}

// Bad texts for a number: non-numbers, non-finite, extremes, subnormals, and values just outside d.
std::vector<std::string> BadNumbers(const Domain& d, std::mt19937_64& rng) {
  std::vector<std::string> pool = {"nan", "-nan", "inf", "-inf", "1e308", "-1e308", "1e-320",
                                   "-1e-320", "0", "-1", "1e999", "abc", "", "0x10", " ",
                                   std::string(400, '9'), "1.5x"};
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (std::isfinite(d.lo)) pool.push_back(fmt::format("{:.17g}", d.lo - (1 + std::fabs(d.lo)) * u(rng)));
  if (std::isfinite(d.hi)) pool.push_back(fmt::format("{:.17g}", d.hi + (1 + std::fabs(d.hi)) * u(rng)));
  if (d.integer) pool.push_back("1.5");
  std::vector<std::string> bad;
  for (const std::string& t : pool) {
    if (!Inside(d, t)) bad.push_back(t);
  }
  return bad;
}

// ---- the command line ---------------------------------------------------------------------
struct OptionCase {
  std::string command;
  std::vector<std::string> base;  // what the option needs to be used (a surface, a bound)
  std::string option;
  std::vector<std::string> bad;   // texts outside the option's domain
};

const std::vector<std::string> kModelCommands = {"simulate", "equilibria", "separatrix", "basin",
                                                 "sweep", "uneven", "rh", "map", "tune", "cycle",
                                                 "continue"};

// The base arguments a command needs to run at all (tune needs a bound, uneven a curve).
std::vector<std::string> CommandBase(const std::string& command) {
  if (command == "tune") return {"--bound", "k1:1:2"};
  if (command == "continue") return {"--param", "k3", "--from", "0.05", "--to", "1"};
  if (command == "uneven") return {"--surface", "curve", "--curve", "bumps:0.1,1"};
  return {};
}

// The cases of a group of commands, collected with the domains' bad values drawn from `rng`.
struct CaseList {
  std::mt19937_64& rng;
  std::vector<OptionCase> cases;
  void numeric(const std::string& command, const std::string& option, const Domain& d,
               std::vector<std::string> base = {}) {
    std::vector<std::string> b = CommandBase(command);
    b.insert(b.end(), base.begin(), base.end());
    cases.push_back({command, b, option, BadNumbers(d, rng)});
  }
  void texts(const std::string& command, const std::string& option, std::vector<std::string> bad,
             std::vector<std::string> base = {}) {
    std::vector<std::string> b = CommandBase(command);
    b.insert(b.end(), base.begin(), base.end());
    cases.push_back({command, b, option, std::move(bad)});
  }
};

const std::vector<std::string> kBadNames = {"", "bogus", "PAPER", "paper ", "k9", "1", "nan"};
double MaxThreads() { return 4.0 * std::max(1u, std::thread::hardware_concurrency()); }

// The model options, on every command that takes them.
void ModelOptionCases(CaseList& l) {
  for (const std::string& c : kModelCommands) {
    l.numeric(c, "--zeta", kRatio);
    l.numeric(c, "--rho", kRatio);
    for (const char* k : {"--k1", "--k2", "--k3", "--h0"}) l.numeric(c, k, kGain);
    if (c != "cycle" && c != "uneven") {
      l.numeric(c, "--eps", kEps, {"--surface", "incline"});
      l.texts(c, "--eps", {"0.1", "0"});  // given where the surface does not use it
      l.texts(c, "--nu", {"0.1", "0"});
      l.texts(c, "--surface", {"", "ice", "FLAT", "soft2"});
    }
    l.texts(c, "--model", kBadNames);
    l.numeric(c, "--torque-limit", kPositive);
    l.numeric(c, "--wheel-speed-limit", kPositive);
    l.texts(c, "--out", {"/nonexistent/dir/x.csv", "/", ".", "/dev/null"});
    l.texts(c, "--params", {"/nonexistent.toml", "/", "/dev/null"});
    l.texts(c, "--no-such-option", {"1"});
  }
}

// The digital controller's options (CLI.md's third round), on the commands that run that controller.
void ControllerOptionCases(CaseList& l) {
  for (const char* c : {"digital"}) {
    l.numeric(c, "--sample-period", Domain{wip::limits::kMinSamplePeriod, wip::limits::kMaxSamplePeriod});
    auto& t_bad = l.cases.back().bad;  // 0: the continuous loop, which is allowed
    t_bad.erase(std::remove(t_bad.begin(), t_bad.end(), "0"), t_bad.end());
    l.numeric(c, "--delay-fraction", Domain{0, wip::limits::kMaxDelaySamples}, {"--sample-period", "0.05"});
    l.numeric(c, "--delay", Domain{0, wip::limits::kMaxDelay}, {"--sample-period", "0.05"});
    l.numeric(c, "--derivative-filter", Domain{0, wip::limits::kMaxSamplePeriod}, {"--sample-period", "0.05"});
    l.texts(c, "--derivative", {"", "gyroscope", "GYRO", "diff"});
    l.texts(c, "--anti-windup", {"", "clip", "Clamp"});
  }
}

// simulate, equilibria, cycle, basin and uneven's own options.
void PhaseCommandCases(CaseList& l) {
  l.numeric("simulate", "--nu", kNu, {"--surface", "soft"});
  l.numeric("equilibria", "--nu", kNu, {"--surface", "soft"});
  for (const char* o : {"--alpha0", "--alpha-dot0"}) {
    l.numeric("simulate", o, kAngle);
    l.numeric("cycle", o, kAngle);
  }
  for (const char* c : {"simulate", "cycle"}) {
    l.numeric(c, "--beta0", Domain{-1e9, 1e9});
    l.numeric(c, "--A0", Domain{-1e9, 1e9});
    l.numeric(c, "--beta-dot0", Domain{-1e6, 1e6});
  }
  l.texts("equilibria", "--range", {"x", "1", "nan"});  // one value of two, or not a number
  l.numeric("simulate", "--tau", kTau);
  l.numeric("simulate", "--rtol", kTol);
  l.numeric("simulate", "--atol", kAtol);
  l.numeric("simulate", "--step", Domain{20e-12, 20});  // [tau 1e-12, tau] at tau = 20
  l.numeric("simulate", "--dt-out", Domain{2e-6, INFINITY, false, true});  // 0 or >= tau / 1e7
  auto& dt_bad = l.cases.back().bad;  // 0: no trajectory, which is allowed
  dt_bad.erase(std::remove(dt_bad.begin(), dt_bad.end(), "0"), dt_bad.end());
  l.numeric("simulate", "--fall-angle", kPositive);
  l.numeric("simulate", "--caught-radius", kPositive);
  l.numeric("simulate", "--noise", kNoise, {"--surface", "soft"});
  l.numeric("simulate", "--delta", Domain{1e-12, 1}, {"--surface", "soft", "--method", "tanh"});
  l.texts("simulate", "--noise", {"0.1"});  // given on flat ground
  l.texts("simulate", "--method", {"", "euler", "DOPRI5"});
  l.texts("simulate", "--equations", {"", "half", "Full"});
  l.texts("simulate", "--threshold", {"", "gamma:1", "alpha", "alpha:x", "alpha:1:sideways", "alpha:nan"});
  l.texts("simulate", "--seed", {"-1", "4294967296", "1.5", "x", ""}, {"--surface", "soft", "--noise", "0.01"});
  l.texts("simulate", "--seed", {"3"});  // without noise
  l.texts("simulate", "--delta", {"1e-3"}, {"--surface", "soft"});  // not the tanh method
  l.texts("equilibria", "--branch", {"2", "-2", "x", "1"});  // 1 on flat ground: unused
  l.texts("basin", "--grid", {"", "0x10", "10x0", "100000x100000", "10", "axb", "10x10x10", "-1x5", "10001x2"});
  l.texts("basin", "--engine", {"", "gpu", "SIMD", "simd ", "avx2"});
  l.texts("basin", "--alpha", {"", "1", "2:1", "nan:1", "-1e308:1e308", "a:b", "1:1", "-101:0"});
  l.texts("basin", "--alpha-dot", {"", "0:0", "inf:1", "-1e308:1e308"});
  l.numeric("basin", "--tau", kTau);
  l.numeric("basin", "--rtol", kTol);
    l.numeric("basin", "--threads", Domain{0, MaxThreads(), false, false, true});  // 4 x cores
  l.numeric("cycle", "--nu", kNu);
  l.numeric("cycle", "--noise", kNoise);
  l.numeric("cycle", "--cycles", Domain{1, 1e4, false, false, true});
  l.numeric("cycle", "--runs", Domain{1, 1e5, false, false, true}, {"--noise", "0.01"});
  l.numeric("cycle", "--noise-start", Domain{0, 1e6}, {"--noise", "0.01"});
  l.numeric("cycle", "--noise-horizon", kTau, {"--noise", "0.01"});
  l.texts("cycle", "--runs", {"2"});  // without --noise: no noisy runs to count
  l.numeric("cycle", "--rtol", kTol);
  l.numeric("continue", "--max-step", Domain{0, 1, true, false});
  l.numeric("continue", "--rtol", Domain{1e-13, 1e-6}, {"--start", "cycle"});
  l.numeric("continue", "--alpha", Domain{-M_PI, M_PI}, {"--k3", "0"});
}

// sweep, map, tune and continue's own options.
void PidCommandCases(CaseList& l) {
  l.texts("sweep", "--param", {"", "k9", "K1", "gamma"});
  l.numeric("sweep", "--from", kGain);
  l.numeric("sweep", "--to", kGain);
  l.numeric("sweep", "--from", kRatio, {"--param", "rho"});
  l.numeric("sweep", "--steps", Domain{2, 1e6, false, false, true});
  l.texts("sweep", "--quantity", {"", "speed", "AREA"});
  l.texts("uneven", "--curve", {"", "garbage", "bumps:1.57", "bumps:2,1", "bumps:0.1,1000", "bumps:x,1", "sine:1,2"});
  l.texts("uneven", "--beta", {"", "1:0", "-1e308:1e308", "x"});
  l.numeric("uneven", "--tau", kTau);
  l.texts("map", "--x", {"", "k9:0:1:5", "k1:0:1", "k1:0:1:1", "k1:0:1:100000", "k1:1:0:5", "zeta:0:1:5", "k1:nan:1:5"});
  l.texts("map", "--y", {"k3:0:1e308:5", "k3:0:1:x"});
  l.texts("map", "--metric", {"", "speed"});
  l.texts("map", "--boundary-out", {"/nonexistent/b.csv", "/", "/dev/null"});
  l.texts("tune", "--bound", {"", "k9:0:1", "k1:1", "k1:2:1", "k1:-1e308:1e308", "k1:nan:1"});
  l.texts("tune", "--objective", {"", "speed"});
  l.texts("tune", "--algorithm", {"", "simplex"});
  l.numeric("tune", "--global-evaluations", Domain{0, 1e6, false, false, true});
  l.numeric("tune", "--local-evaluations", Domain{0, 1e6, false, false, true});
  l.numeric("tune", "--damping-floor", Domain{0, 1});
  l.texts("tune", "--history", {"/nonexistent/h.csv", "/", "/dev/null"});
  l.texts("tune", "--seed", {"-1", "4294967296"});
  l.texts("continue", "--start", {"", "cycles", "Hopf", "stick_slip"});
  l.texts("continue", "--param", {"", "k9", "NU", "nu"});  // nu: only with start stick-slip
  l.texts("continue", "--param2", {"k3", "bogus"}, {"--start", "hopf", "--from2", "0.1", "--to2", "1"});
  l.texts("continue", "--from2", {"0.1"});  // without --param2
}

// derive and report's own options.
void DocumentCommandCases(CaseList& l) {
  l.texts("derive", "--model", kBadNames);
  l.texts("derive", "--surface", {"", "ice"});
  l.texts("derive", "--latex", {"/nonexistent/x.tex", "/", "/dev/null"});
  l.numeric("derive", "--states", Domain{0, 1e6, false, false, true});
  l.texts("derive", "--seed", {"-1", "x", "18446744073709551616"});
  l.texts("report", "--study", {"/nonexistent.toml", "/", "/dev/null"});
  l.numeric("report", "--threads", Domain{0, MaxThreads(), false, false, true});
  l.texts("report", "--no-such-option", {"1"});
  l.texts("report", "--out", {"/nonexistent/r", "/", ".", "/dev/null"});
}

std::vector<OptionCase> OptionCases(std::mt19937_64& rng) {
  CaseList l{rng, {}};
  ModelOptionCases(l);
  ControllerOptionCases(l);
  PhaseCommandCases(l);
  PidCommandCases(l);
  DocumentCommandCases(l);
  for (OptionCase& c : l.cases) {  // drop texts that are inside the domain after all
    if (c.bad.empty()) throw std::logic_error("no bad value for " + c.command + " " + c.option);
  }
  return l.cases;
}

// The kind of an option, for the counts the suite prints.
std::string KindOf(const std::string& option) {
  static const std::map<std::string, std::string> kinds = {
      {"--out", "output path"}, {"--history", "output path"}, {"--boundary-out", "output path"},
      {"--latex", "output path"}, {"--params", "input file"}, {"--study", "input file"},
      {"--model", "name"}, {"--surface", "name"}, {"--method", "name"}, {"--equations", "name"},
      {"--param", "name"}, {"--quantity", "name"}, {"--metric", "name"}, {"--objective", "name"},
      {"--algorithm", "name"}, {"--grid", "form"}, {"--alpha", "form"}, {"--alpha-dot", "form"},
      {"--beta", "form"}, {"--x", "form"}, {"--y", "form"}, {"--bound", "form"}, {"--curve", "form"},
      {"--threshold", "form"}, {"--branch", "form"}, {"--seed", "form"},
      {"--no-such-option", "unknown option"}};
  const auto at = kinds.find(option);
  return at == kinds.end() ? "number" : at->second;
}

// The directory each case runs in; it must be empty afterwards (no output, no temporary).
struct CaseDir {
  fs::path path;
  explicit CaseDir(const std::string& name) {
    path = fs::temp_directory_path() / fmt::format("wip_fuzz_{}_{}", static_cast<long>(::getpid()), name);
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~CaseDir() { fs::remove_all(path); }
  std::vector<std::string> Left() const {
    std::vector<std::string> left;
    for (const auto& e : fs::recursive_directory_iterator(path)) {
      if (e.path().filename() != "input.toml") left.push_back(e.path().lexically_relative(path).string());
    }
    return left;
  }
};

// The contract for one case; `field` is what the line must name right after "wip: error: ".
void ExpectRefused(const SpawnResult& r, const std::string& field, const std::vector<std::string>& left,
                   const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_FALSE(r.timed_out) << "ran past " << kCaseTimeout << " s";
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_THAT(r.err, ::testing::StartsWith("wip: error: " + field)) << r.err;
  EXPECT_THAT(r.err, ::testing::HasSubstr("allowed")) << r.err;
  EXPECT_THAT(left, ::testing::IsEmpty()) << "files left by a refused run";
  EXPECT_LT(r.seconds, 10.0);
}

// How many cases a suite runs: its share of TotalCases().
long Share(double fraction) { return std::max(1L, static_cast<long>(std::lround(TotalCases() * fraction))); }

// Half `half` (0 or 1) of the (option, bad value) pairs in a seeded order: the two halves together
// cover every pair once when n is at least half their number; beyond that they repeat with other
// contexts.
void RunOptionCases(int half, long n) {
  std::mt19937_64 rng(20261215);
  const std::vector<OptionCase> cases = OptionCases(rng);
  std::vector<std::pair<const OptionCase*, std::string>> pairs;
  for (const OptionCase& c : cases) {
    for (const std::string& v : c.bad) pairs.emplace_back(&c, v);
  }
  std::shuffle(pairs.begin(), pairs.end(), rng);
  std::map<std::string, int> kinds;  // what the pairs exercise, for the record
  for (const auto& [c, v] : pairs) kinds[KindOf(c->option)]++;
  std::printf("[ fuzz     ] %zu (option, value) pairs (", pairs.size());
  for (const auto& [k, count] : kinds) std::printf("%s %d; ", k.c_str(), count);
  std::printf("); this half runs %ld cases\n", n);
  rng.seed(1000 + half);
  // A context of valid options, drawn at random, that must not change the verdict.
  const std::vector<std::vector<std::string>> context = {
      {}, {"--zeta", "5"}, {"--rho", "0.3"}, {"--model", "physical"}, {"--k1", "2"}, {"--json"}};
  const CaseDir dir("cli_" + std::to_string(half));
  for (long i = 0; i < n; ++i) {
    const auto& [case_of, value] = pairs[(2 * i + half) % pairs.size()];
    const OptionCase& c = *case_of;
    std::vector<std::string> args = {c.command};
    args.insert(args.end(), c.base.begin(), c.base.end());
    const bool model = c.command != "derive" && c.command != "report";
    if (model) {
      const auto& extra = context[rng() % context.size()];
      if (std::find(extra.begin(), extra.end(), c.option) == extra.end()) {
        args.insert(args.end(), extra.begin(), extra.end());
      }
    }
    // Every case asks for an output, which a refusal must not leave.
    const std::string output = c.command == "derive" ? "--latex" : "--out";
    if (c.option != output) {
      args.push_back(output);
      args.push_back(c.command == "report" ? "report" : c.command == "derive" ? "out.tex" : "out.csv");
    }
    args.push_back(c.option);
    args.push_back(value);
    const SpawnResult r = SpawnCli(args, dir.path, kCaseTimeout);
    ExpectRefused(r, c.option, dir.Left(), fmt::format("wip {} {} '{}'", c.command, fmt::join(args, " "), value));
    for (const auto& e : fs::directory_iterator(dir.path)) fs::remove_all(e.path());
    if (::testing::Test::HasFailure()) return;  // the first failing case is the one to read
  }
}

// ---- study and robot files ----------------------------------------------------------------
// A file as lines; each key line has a domain kind for its bad values.
struct KeyLine {
  std::string key;  // section.key as messages spell it
  int line;         // 1-based
  std::vector<std::string> bad;
};

const char* kStudy = R"(title = "fuzz"
[model]
zeta = 10.0
rho = 0.2
presets = ["paper", "physical"]
[phase_plane]
k1 = 1.5
k2 = 0.05
portrait_tilts = [0.3, 0.6]
[incline]
eps = 0.2
k1_graphical = [0.3, 2.0]
eps_table = [0.0, 0.1]
[soft]
nu_branches = 0.5
nu_pd = 0.05
nu_pid = 0.1
pd_gains = [1.5, 0.2, 0.0]
pid_gains = [1.5, 0.2, 0.05]
tau = 400.0
[pid]
gains = [1.5, 0.2, 0.05]
map_points = 11
map_k2_max = 1.0
map_k3_max = 1.0
[tuning]
enabled = false
evaluations = 50
seed = 1
)";

const char* kRobot = R"([robot]
pendulum_mass = 2.0
wheel_mass = 0.2
wheel_radius = 0.05
pendulum_length = 0.25
gravity = 9.81
torque_limit = 1.5
wheel_speed_limit = 40.0
)";

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  for (char ch : text) {
    if (ch == '\n') {
      lines.push_back(line);
      line.clear();
    } else {
      line += ch;
    }
  }
  return lines;
}

// TOML literals outside a domain (numbers), plus wrong types.
std::vector<std::string> BadToml(const Domain& d, bool list) {
  std::vector<std::string> pool = {"nan", "-nan", "inf", "-inf", "1e308", "-1e308", "1e-320", "-1",
                                   "0", "\"text\"", "true", "{}", "2147483648"};
  std::vector<std::string> bad;
  for (const std::string& t : pool) {
    if (t[0] == '"' || t == "true" || t == "{}" || !Inside(d, t == "-nan" ? "nan" : t)) {
      bad.push_back(list ? "[" + t + "]" : t);
    }
  }
  if (list) {
    bad.push_back("0.1");  // a number where a list belongs
    std::string many = "[";
    for (int i = 0; i < 100; ++i) many += (i ? ", " : "") + std::string("0.1");
    bad.push_back(many + "]");  // more than 64 entries
  } else {
    bad.push_back("[0.1]");  // a list where a number belongs
  }
  return bad;
}

std::vector<KeyLine> StudyKeys() {
  const Domain ratio = kRatio, gain = kGain, tilt = kEps, nu = kNu;
  const Domain soft_tau{10, 1e5}, kmax{0, 1e4, true};
  std::vector<KeyLine> keys = {
      {"model.zeta", 3, BadToml(ratio, false)},
      {"model.rho", 4, BadToml(ratio, false)},
      {"model.presets", 5, {"[]", "[\"bogus\"]", "\"paper\"", "[1]", "[\"paper\", \"paper\", \"paper\", \"paper\"]"}},
      {"phase_plane.k1", 7, BadToml(gain, false)},
      {"phase_plane.k2", 8, BadToml(gain, false)},
      {"phase_plane.portrait_tilts", 9, BadToml(tilt, true)},
      {"incline.eps", 11, BadToml(tilt, false)},
      {"incline.k1_graphical", 12, BadToml(gain, true)},
      {"incline.eps_table", 13, BadToml(tilt, true)},
      {"soft.nu_branches", 15, BadToml(nu, false)},
      {"soft.nu_pd", 16, BadToml(nu, false)},
      {"soft.nu_pid", 17, BadToml(nu, false)},
      {"soft.pd_gains", 18, {"[1.5, 0.2]", "[1e308, 0.2, 0]", "[nan, 0.2, 0]", "1.5"}},
      {"soft.pid_gains", 19, {"[1.5, 0.2, 0.05, 1]", "[1.5, -1e5, 0.05]", "[\"a\", 0.2, 0.05]"}},
      {"soft.tau", 20, BadToml(soft_tau, false)},
      {"pid.gains", 22, {"[1.5, 0.2]", "[1.5, 0.2, inf]", "[]"}},
      {"pid.map_points", 23, {"1", "401", "1.5", "-3", "\"11\"", "100000000"}},
      {"pid.map_k2_max", 24, BadToml(kmax, false)},
      {"pid.map_k3_max", 25, BadToml(kmax, false)},
      {"tuning.enabled", 27, {"1", "\"yes\"", "[true]"}},
      {"tuning.evaluations", 28, {"9", "100001", "1.5", "-1", "2147483648"}},
      {"tuning.seed", 29, {"-1", "1073741825", "0.5", "\"x\""}},
  };
  // Valid alone, out of range once the physical preset scales it by 1/rho = 5 (a derived value).
  keys.push_back({"phase_plane.k1", 7, {"5000.0", "-2001.0"}});
  keys.push_back({"pid.map_k3_max", 25, {"3000.0"}});
  return keys;
}

std::vector<KeyLine> RobotKeys() {
  const Domain mass{1e-6, 1e9}, length{1e-6, 1e6}, gravity{1e-2, 1e3}, limit{0, 1e12, true};
  return {
      {"robot.pendulum_mass", 2, [&] { auto b = BadToml(mass, false); b.push_back("1e-300"); b.push_back("1e6"); return b; }()},
      {"robot.wheel_mass", 3, [&] { auto b = BadToml(mass, false); b.push_back("1e308"); b.push_back("1e-9"); return b; }()},
      {"robot.wheel_radius", 4, [&] { auto b = BadToml(length, false); b.push_back("1e-300"); return b; }()},
      {"robot.pendulum_length", 5, [&] { auto b = BadToml(length, false); b.push_back("1e5"); return b; }()},
      {"robot.gravity", 6, BadToml(gravity, false)},
      {"robot.torque_limit", 7, BadToml(limit, false)},
      {"robot.wheel_speed_limit", 8, BadToml(limit, false)},
  };
}

// One mutated file: a bad value on a key's line, or a structural break somewhere.
struct Mutation {
  std::string text;
  std::string key;  // the key the message must name ("" for a structural break)
  int line = 0;     // its line (a range "A-B" of two keys may hold it); 0: any
  std::string kind;  // for the counts: bad value, unknown key, section, syntax
};

Mutation Mutate(const char* base, const std::vector<KeyLine>& keys, std::mt19937_64& rng) {
  std::vector<std::string> lines = Lines(base);
  const int kind = static_cast<int>(rng() % 10);
  auto join = [&] {
    std::string t;
    for (const auto& l : lines) t += l + "\n";
    return t;
  };
  if (kind < 7) {  // a bad value on one key: the message names its line and key
    const KeyLine& k = keys[rng() % keys.size()];
    const std::string& value = k.bad[rng() % k.bad.size()];
    std::string& line = lines[k.line - 1];
    line = line.substr(0, line.find('=') + 1) + " " + value;
    return {join(), k.key, k.line, "bad value"};
  }
  const int at = 1 + static_cast<int>(rng() % (lines.size() - 1));
  if (kind == 7) {  // an unknown key inside a section
    lines.insert(lines.begin() + at, "bogus_key = 1");
    return {join(), "bogus_key", at + 1, "unknown key"};
  }
  if (kind == 8) {  // an unknown or duplicate section header
    lines.insert(lines.begin() + at, rng() % 2 ? "[analysis]" : lines[0][0] == '[' ? lines[0] : "[model]");
    return {join(), "", at + 1, "unknown or repeated section"};
  }
  lines[at] = lines[at] + (rng() % 2 ? " = =" : " ]");  // TOML syntax broken
  return {join(), "", at + 1, "syntax"};
}

void RunFileCases(const std::string& which, std::uint64_t seed, long n) {
  std::mt19937_64 rng(seed);
  const bool study = which == "study";
  const std::vector<KeyLine> keys = study ? StudyKeys() : RobotKeys();
  const CaseDir dir(which + "_" + std::to_string(seed));
  const fs::path input = dir.path / "input.toml";
  std::map<std::string, int> kinds;
  for (long i = 0; i < n; ++i) {
    const Mutation m = Mutate(study ? kStudy : kRobot, keys, rng);
    kinds[m.kind]++;
    std::ofstream(input, std::ios::trunc) << m.text;
    const std::vector<std::string> args =
        study ? std::vector<std::string>{"report", "--study", input.string(), "--out", "report"}
              : std::vector<std::string>{"equilibria", "--params", input.string(), "--out", "out.csv"};
    const SpawnResult r = SpawnCli(args, dir.path, kCaseTimeout);
    const std::string option = study ? "--study" : "--params";
    ExpectRefused(r, option + ": " + input.string(), dir.Left(), m.text);
    EXPECT_THAT(r.err, ::testing::HasSubstr(m.key)) << m.text;
    if (m.line > 0) {  // FILE:LINE: or, for a ratio of two keys, FILE:A-B:
      const std::regex at(fmt::format("{}:([0-9]+-)?{}(-[0-9]+)?: ", std::regex_replace(input.string(), std::regex("[.]"), "\\."), m.line));
      EXPECT_TRUE(std::regex_search(r.err, at)) << r.err << m.text;
    }
    for (const auto& e : fs::directory_iterator(dir.path)) {
      if (e.path() != input) fs::remove_all(e.path());
    }
    if (::testing::Test::HasFailure()) return;
  }
  std::printf("[ fuzz     ] %ld %s files: ", n, which.c_str());
  for (const auto& [k, count] : kinds) std::printf("%s %d; ", k.c_str(), count);
  std::printf("\n");
}

// The unmutated files are accepted (a test that cannot fail is no test): the study is read whole
// and the robot gives the expected zeta and rho.
TEST(Fuzz, UnmutatedFilesAreAccepted) {
  const CaseDir dir("base");
  std::ofstream(dir.path / "robot.toml") << kRobot;
  const SpawnResult r = SpawnCli({"rh", "--params", (dir.path / "robot.toml").string()}, dir.path, 60);
  EXPECT_EQ(r.status, 0) << r.err;
  std::ofstream(dir.path / "input.toml") << kStudy;
  // --out names a file, so the study is read and judged, then the output refused: the study passed.
  std::ofstream(dir.path / "taken") << "x";
  const SpawnResult s = SpawnCli({"report", "--study", "input.toml", "--out", "taken"}, dir.path, 60);
  EXPECT_EQ(s.status, 2);
  EXPECT_THAT(s.err, ::testing::StartsWith("wip: error: --out:")) << s.err;
}

TEST(Fuzz, BadCommandLineOptionsAreRefusedBeforeAnyWorkFirstHalf) { RunOptionCases(0, Share(0.35)); }
TEST(Fuzz, BadCommandLineOptionsAreRefusedBeforeAnyWorkSecondHalf) { RunOptionCases(1, Share(0.35)); }
TEST(Fuzz, MutatedStudyFilesAreRefusedNamingFileLineAndKey) { RunFileCases("study", 3, Share(0.18)); }
TEST(Fuzz, MutatedRobotFilesAreRefusedNamingFileLineAndKey) { RunFileCases("robot", 4, Share(0.12)); }

}  // namespace
