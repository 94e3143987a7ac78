// Issue 12's listed failures of the reports and outputs, each a regression case: reports interrupted
// by a signal leave neither a partial report nor a temporary; an output that cannot be written is
// an error in one line, never a silent zero; an infeasible tuning is a status, not NaN.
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

// move) the whole report; never a temporary or a part.
TEST(Interrupt, ASignalDuringAReportLeavesNoTemporaryAndNoPartialReport) {
  for (int sig : {SIGINT, SIGTERM}) {
    for (double at : {0.05, 0.4, 1.0, 2.0}) {
      const fs::path dir = FreshDir(fmt::format("signal_{}_{}", sig, static_cast<int>(at * 100)));
      const pid_t pid = ::fork();
      if (pid == 0) {
        ::chdir(dir.c_str());
        ::freopen("/dev/null", "w", stdout);
        ::freopen("/dev/null", "w", stderr);
        ::execl(WIP_CLI_PATH, WIP_CLI_PATH, "report", "--out", "r", static_cast<char*>(nullptr));
        ::_exit(127);
      }
      ASSERT_GT(pid, 0) << "fork failed";  // never kill(-1, ...): that signals every process
      std::this_thread::sleep_for(std::chrono::duration<double>(at));
      ::kill(pid, sig);
      int raw = 0;
      ::waitpid(pid, &raw, 0);
      const std::vector<std::string> left = Entries(dir);
      SCOPED_TRACE(fmt::format("signal {} at {} s", sig, at));
      if (WIFSIGNALED(raw)) {
        EXPECT_EQ(WTERMSIG(raw), sig);
        EXPECT_THAT(left, ::testing::IsEmpty()) << "a report interrupted leaves nothing";
      } else {  // it had finished: the whole report, with its manifest
        EXPECT_EQ(WEXITSTATUS(raw), 0);
        ASSERT_THAT(left, ::testing::ElementsAre("r"));
        EXPECT_TRUE(fs::exists(dir / "r" / "wip-manifest.txt"));
      }
      fs::remove_all(dir);
    }
  }
}

// A directory of the user's is never replaced; a previous report is, whole.
TEST(ReportOut, AUsersDirectoryIsRefusedAndAPreviousReportIsReplaced) {
  const fs::path dir = FreshDir("replace");
  fs::create_directories(dir / "mine");
  std::ofstream(dir / "mine" / "notes.txt") << "my notes";
  const std::string study = TinyStudy(dir);  // issue 26: the output's handling, not a computation
  auto r = SpawnCli({"report", "--study", study, "--out", "mine"}, dir, kNoHang);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, StartsWith("wip: error: --out: "));
  EXPECT_THAT(r.err, HasSubstr("notes.txt"));
  EXPECT_THAT(Entries(dir / "mine"), ::testing::ElementsAre("notes.txt"));
  r = SpawnCli({"report", "--study", study, "--out", "r"}, dir, kNoHang);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ofstream(dir / "r" / "report.tex", std::ios::app) << "% edited\n";  // a file the manifest lists
  r = SpawnCli({"report", "--study", study, "--out", "r"}, dir, kNoHang);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(wip::testing::ReadFile(dir / "r" / "report.tex"), ::testing::Not(HasSubstr("% edited")));
  EXPECT_THAT(Entries(dir), ::testing::ElementsAre("mine", "r"));  // nothing beside it
  std::ofstream(dir / "r" / "extra.txt") << "x";
  r = SpawnCli({"report", "--study", study, "--out", "r"}, dir, kNoHang);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("extra.txt"));
  fs::remove_all(dir);
  fs::remove(study);
}

// --out: a directory named like the manifest is the user's; a trailing slash, a dangling symlink
// (followed, kept) and a nested new directory behave as a user expects; the current directory is
// refused.
TEST(ReportOut, EdgesOfTheOutputDirectory) {
  const fs::path dir = FreshDir("edges");
  const std::string study = TinyStudy(dir);  // issue 26: the output's handling, not a computation
  const auto report = [&](const std::string& out) {
    return SpawnCli({"report", "--study", study, "--out", out}, dir, kNoHang);
  };
  fs::create_directories(dir / "m" / "wip-manifest.txt");
  std::ofstream(dir / "m" / "wip-manifest.txt" / "thesis.tex") << "mine";
  auto r = report("m");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(fs::exists(dir / "m" / "wip-manifest.txt" / "thesis.tex"));
  r = report(".");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("current directory"));
  r = report("new/");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "new" / "wip-manifest.txt"));
  fs::create_symlink("target", dir / "link");  // dangling
  r = report("link");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "link")));
  EXPECT_TRUE(fs::exists(dir / "target" / "wip-manifest.txt"));
  r = report("a/b/c");  // the parent must exist, as for files
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("does not exist"));
  std::ofstream(dir / "file") << "x";
  r = report("file/x");  // an ancestor that is a file
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, StartsWith("wip: error: --out:"));
  fs::remove_all(dir);
  fs::remove(study);
}

// Issue 30: a failed PDF moved the new report in without its PDF (and with its log), replacing the
// previous one. All or nothing, as every output: one line with pdflatex's last word, status 1,
// and the previous report exactly as it was, with nothing beside it.
TEST(PdfFailure, LeavesThePreviousReportAsItWasAndSaysWhyInOneLine) {
  const fs::path dir = FreshDir("pdf_failure");
  const std::string study = TinyStudy(dir);
  auto r = SpawnCli({"report", "--study", study, "--out", "r"}, dir, kNoHang);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto before = Snapshot(dir);
  const fs::path bin = dir.string() + ".bin";
  StandInTex(bin, "echo 'stand-in pdflatex fails'\nexit 1\n");
  {
    const ScopedPath path(bin.string());
    r = SpawnCli({"report", "--pdf", "--study", study, "--out", "r"}, dir, kNoHang);
  }
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_THAT(r.err, StartsWith("wip: error: pdflatex failed on report.tex: stand-in pdflatex fails"));
  EXPECT_THAT(r.err, HasSubstr("nothing written"));
  EXPECT_TRUE(Snapshot(dir) == before) << "the previous report changed";
  fs::remove_all(dir);
  fs::remove_all(bin);
  fs::remove(study);
}

// Whether process `pid` still runs (a zombie, dead but not yet reaped by its new parent, does not).
bool Running(pid_t pid) {
  const std::string stat = wip::testing::ReadFile(fmt::format("/proc/{}/stat", static_cast<long>(pid)));
  return !stat.empty() && stat.find(") Z") == std::string::npos;
}

// Issue 30: SIGINT or SIGTERM during the TeX phase ended wip, and pdflatex ran on. The signal ends
// pdflatex too (its whole process group), and the interrupted report leaves nothing.
TEST(Interrupt, ASignalDuringTheTexPhaseEndsPdflatexTooAndLeavesNothing) {
  for (int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(fmt::format("signal {}", sig));
    const fs::path dir = FreshDir(fmt::format("tex_signal_{}", sig));
    const std::string study = TinyStudy(dir);
    const fs::path bin = dir.string() + ".bin", tex_pid = dir.string() + ".tex.pid";
    StandInTex(bin, fmt::format("echo $$ >{0}.part && /bin/mv {0}.part {0}\nexec /bin/sleep 300\n",
                                tex_pid.string()));
    const ScopedPath path(bin.string());
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::chdir(dir.c_str());
      ::freopen("/dev/null", "w", stdout);
      ::freopen("/dev/null", "w", stderr);
      ::execl(WIP_CLI_PATH, WIP_CLI_PATH, "report", "--pdf", "--study", study.c_str(), "--out", "r",
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ASSERT_GT(pid, 0) << "fork failed";  // never kill(-1, ...): that signals every process
    const auto start = std::chrono::steady_clock::now();
    const auto waited = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    int raw = 0;
    bool exited = false;
    while (!fs::exists(tex_pid) && waited() < kNoHang && !exited) {
      exited = ::waitpid(pid, &raw, WNOHANG) == pid;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!exited) {
      ::kill(pid, sig);
      ::waitpid(pid, &raw, 0);
    }
    ASSERT_TRUE(fs::exists(tex_pid)) << "the stand-in pdflatex never ran";
    const pid_t tex = std::stoi(wip::testing::ReadFile(tex_pid));
    ASSERT_GT(tex, 1);
    EXPECT_TRUE(WIFSIGNALED(raw) && WTERMSIG(raw) == sig);
    const auto signalled = std::chrono::steady_clock::now();
    while (Running(tex) && std::chrono::steady_clock::now() - signalled < std::chrono::seconds(30)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_FALSE(Running(tex)) << "pdflatex outlived wip report";
    if (Running(tex)) ::kill(tex, SIGKILL);  // the stand-in's own pid, read from its file
    EXPECT_THAT(Entries(dir), ::testing::IsEmpty()) << "an interrupted report leaves nothing";
    fs::remove_all(dir);
    fs::remove_all(bin);
    fs::remove(tex_pid);
    fs::remove(study);
  }
}

// Runs wip with `args` in `dir`, its stdout to `out`, every file it writes limited to
// `max_file_bytes` (RLIMIT_FSIZE with SIGXFSZ ignored: a write past it fails, as on a full disk).
wip::testing::SpawnResult RunLimited(const std::vector<std::string>& args, const fs::path& dir,
                                     const char* out, rlim_t max_file_bytes) {
  const fs::path err = dir.string() + ".stderr";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::chdir(dir.c_str());
    ::freopen(out, "w", stdout);
    ::freopen(err.c_str(), "w", stderr);
    const struct rlimit limit = {max_file_bytes, max_file_bytes};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    ::signal(SIGXFSZ, SIG_IGN);
    std::vector<std::string> text = {WIP_CLI_PATH};
    text.insert(text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : text) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(WIP_CLI_PATH, argv.data());
    ::_exit(127);
  }
  wip::testing::SpawnResult r;
  if (pid < 0) return r;
  const auto start = std::chrono::steady_clock::now();
  int raw = 0;
  while (::waitpid(pid, &raw, WNOHANG) != pid) {
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (r.seconds > kNoHang) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &raw, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!r.timed_out && WIFEXITED(raw)) r.status = WEXITSTATUS(raw);
  r.err = wip::testing::ReadFile(err);
  fs::remove(err);
  return r;
}

// Issue 30: `wip derive --latex FILE` with its standard output on a full disk exited 0. Every
// output's write is checked: the standard output too (one line, status 1).
TEST(Outputs, AStandardOutputThatCannotBeWrittenIsAnErrorNotASilentZero) {
  const fs::path dir = FreshDir("stdout_full");
  const auto r = RunLimited({"derive", "--latex", "d.tex"}, dir, "/dev/full", RLIM_INFINITY);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_THAT(r.err, StartsWith("wip: error: cannot write the standard output"));
  // The help and the version, which exit before any subcommand runs, are checked alike.
  for (const std::vector<std::string>& early : {std::vector<std::string>{"--help"},
                                                std::vector<std::string>{"--version"},
                                                std::vector<std::string>{"simulate", "--help"}}) {
    const auto h = RunLimited(early, dir, "/dev/full", RLIM_INFINITY);
    EXPECT_EQ(h.status, 1) << early.back() << h.err;
    EXPECT_THAT(h.err, StartsWith("wip: error: cannot write the standard output")) << early.back();
  }
  fs::remove_all(dir);
}

// A file that cannot be written whole (a full disk, a quota: here a file-size limit) fails with
// one line naming it and the reason, status 1, and leaves neither the file nor a temporary: the
// atomic writer (derive --latex), the streamed table (simulate --out) and the report.
TEST(Outputs, AFileThatCannotBeWrittenWholeFailsInOneLineAndLeavesNoFile) {
  const fs::path dir = FreshDir("file_full");
  const std::string study = TinyStudy(dir);
  const std::vector<std::vector<std::string>> commands = {
      {"derive", "--latex", "d.tex"},
      {"simulate", "--tau", "200", "--out", "t.csv"},
      {"report", "--study", study, "--out", "r"}};
  for (const auto& command : commands) {
    SCOPED_TRACE(command.front());
    const auto r = RunLimited(command, dir, "/dev/null", 1000);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_THAT(r.err, StartsWith("wip: error: cannot write ")) << r.err;
    EXPECT_THAT(r.err, HasSubstr("File too large")) << r.err;
    EXPECT_THAT(Entries(dir), ::testing::IsEmpty());
  }
  fs::remove_all(dir);
  fs::remove(study);
}

// A signal the caller ignores (nohup, a background job) stays ignored.
TEST(Interrupt, AnIgnoredSignalStaysIgnored) {
  const fs::path dir = FreshDir("ignored");
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::chdir(dir.c_str());
    ::freopen("/dev/null", "w", stdout);
    ::freopen("/dev/null", "w", stderr);
    ::signal(SIGINT, SIG_IGN);
    ::execl(WIP_CLI_PATH, WIP_CLI_PATH, "report", "--out", "r", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ASSERT_GT(pid, 0) << "fork failed";
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ::kill(pid, SIGINT);
  int raw = 0;
  ::waitpid(pid, &raw, 0);
  ASSERT_TRUE(WIFEXITED(raw)) << "killed by signal " << WTERMSIG(raw);
  EXPECT_EQ(WEXITSTATUS(raw), 0);
  EXPECT_TRUE(fs::exists(dir / "r" / "wip-manifest.txt"));
  fs::remove_all(dir);
}

// No silent NaN: a tuning with no feasible point says so and gives no number for the optimum.
TEST(NoSilentNan, InfeasibleTuningIsAStatusNotNan) {
  const fs::path dir = FreshDir("tune");
  const auto r = SpawnCli({"tune", "--bound", "k1:0:0.1", "--global-evaluations", "20",
                           "--local-evaluations", "10", "--history", "h.csv", "--out", "t.csv"},
                          dir, 120);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string t = wip::testing::ReadFile(dir / "t.csv");
  EXPECT_THAT(t, HasSubstr(",none,0,"));
  EXPECT_THAT(t, HasSubstr(",infeasible"));
  EXPECT_THAT(t, ::testing::Not(HasSubstr("nan")));
  fs::remove_all(dir);
}

}  // namespace
