// pdflatex (report.h): run from an argument vector (no shell), its log read, and the report's PDF
// built in a private directory and moved in whole.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "report_internal.h"
#include "wip/cleanup.h"

namespace wip {

namespace fs = std::filesystem;

std::string_view ToString(PdfStatus status) { return NameIn(kPdfStatusNames, status); }

namespace {

// The file execvp would run for `program`: the first executable regular file of that name in a
// PATH directory ("" when there is none).
std::string FindOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/bin:/usr/bin");  // glibc's default
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string file = (dir.empty() ? std::string(".") : dir) + "/" + program;
    struct stat st {};
    if (::stat(file.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
        ::access(file.c_str(), X_OK) == 0) {
      return fs::absolute(file).string();  // the child runs it after changing directory
    }
  }
  return "";
}

using Clock = std::chrono::steady_clock;
constexpr int kTimedOut = -2;  // Spawn's status for a child killed at its deadline

// The environment of pdflatex (report.h, RunPdflatex): the caller's, less what it must not
// choose, plus paranoid file access, FORCE_SOURCE_DATE=1 and a SOURCE_DATE_EPOCH.
std::vector<std::string> TexEnvironment() {
  std::vector<std::string> env;
  bool epoch = false;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string_view v(*e);
    const auto is = [&](std::string_view name) { return v.rfind(name, 0) == 0; };
    if (is("FORCE_SOURCE_DATE=") || is("openin_any=") || is("openout_any=")) continue;
    if (is("SOURCE_DATE_EPOCH=")) {
      if (v.size() == 18) continue;  // set but empty: the default
      epoch = true;
    }
    env.emplace_back(v);
  }
  env.emplace_back("openin_any=p");
  env.emplace_back("openout_any=p");
  env.emplace_back("FORCE_SOURCE_DATE=1");  // the PDF's dates are SOURCE_DATE_EPOCH's
  if (!epoch) env.emplace_back(std::string("SOURCE_DATE_EPOCH=") + kTexSourceDateEpoch);
  return env;
}

// Waits for `pid` until `deadline`, then kills its process group. Its exit status, -1 when it was
// killed by a signal, kTimedOut past the deadline.
int WaitUntil(pid_t pid, Clock::time_point deadline) {
  int raw = 0;
  for (;;) {
    const pid_t done = ::waitpid(pid, &raw, WNOHANG);
    if (done == pid) return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    if (done < 0 && errno != EINTR) return -1;
    if (Clock::now() >= deadline) {
      ::kill(-pid, SIGKILL);
      while (::waitpid(pid, &raw, 0) < 0 && errno == EINTR) {
      }
      return kTimedOut;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

// Runs `program` with `args` in `dir` in a process group of its own, the environment `env`, stdin
// from /dev/null, stdout and stderr appended to `log`, killed (with its group) at `deadline` or
// when a signal ends this process (ChildGuard). Returns its exit status; -1 when it could not be
// started or was killed, kTimedOut at the deadline. Not std::system: that ignores SIGINT in the
// caller, so Ctrl-C would not reach the cleanup.
int Spawn(const std::string& program, const std::vector<std::string>& args,
          const std::vector<std::string>& env, const fs::path& dir, const fs::path& log,
          Clock::time_point deadline) {
  std::vector<char*> argv, envp;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (const std::string& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  ::posix_spawn_file_actions_init(&actions);
  ::posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  ::posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  ::posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  ::posix_spawn_file_actions_adddup2(&actions, 1, 2);
  // The child leads a group of its own (so the group can be killed whole) with no signal
  // blocked; ours are blocked until its guard is registered, so no signal falls in between.
  posix_spawnattr_t attributes;
  ::posix_spawnattr_init(&attributes);
  sigset_t none, interrupts, old;
  sigemptyset(&none);
  sigemptyset(&interrupts);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&interrupts, sig);
  ::posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK);
  ::posix_spawnattr_setpgroup(&attributes, 0);
  ::posix_spawnattr_setsigmask(&attributes, &none);
  ::pthread_sigmask(SIG_BLOCK, &interrupts, &old);
  // The mask comes back however this block ends (a guard that cannot register throws).
  struct Unblock {
    const sigset_t* old;
    ~Unblock() { ::pthread_sigmask(SIG_SETMASK, old, nullptr); }
  };
  pid_t pid = -1;
  std::optional<ChildGuard> guard;
  int started = -1;
  {
    const Unblock unblock{&old};
    started = ::posix_spawn(&pid, program.c_str(), &actions, &attributes, argv.data(), envp.data());
    ::posix_spawn_file_actions_destroy(&actions);
    ::posix_spawnattr_destroy(&attributes);
    if (started == 0) {
      try {
        guard.emplace(pid);
      } catch (...) {
        ::kill(-pid, SIGKILL);  // unguarded, the child would outlive us
        ::waitpid(pid, nullptr, 0);
        throw;
      }
    }
  }
  if (started != 0) return -1;
  const int status = WaitUntil(pid, deadline);
  guard->Release();  // reaped
  return status;
}

// The pass's log asks for another (references, longtable widths).
bool AsksForRerun(const fs::path& log) {
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("Rerun to get") != std::string::npos ||
        line.find("Rerun LaTeX") != std::string::npos) {
      return true;
    }
  }
  return false;
}

// The last line of a file that is not blank ("" when none), at most 200 bytes of it.
std::string LastLine(const fs::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  }
  return last.substr(0, 200);
}

}  // namespace

bool TexAvailable() { return !FindOnPath("pdflatex").empty(); }

PdfStatus RunPdflatex(const fs::path& dir, const std::string& job, double seconds) {
  const std::string pdflatex = FindOnPath("pdflatex");
  if (pdflatex.empty()) return PdfStatus::kNoTex;
  const fs::path log = fs::absolute(dir / "latex.log");
  std::ofstream(log, std::ios::trunc).close();
  const std::vector<std::string> args = {"pdflatex", "-no-shell-escape", "-interaction=nonstopmode",
                                         "-halt-on-error", job + ".tex"};
  const std::vector<std::string> env = TexEnvironment();
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  // Two passes, then more while LaTeX asks for a rerun, four at most.
  for (int pass = 1; pass <= 4; ++pass) {
    if (pass > 2 && !AsksForRerun(dir / (job + ".log"))) break;
    const int status = Spawn(pdflatex, args, env, dir, log, deadline);
    if (status == kTimedOut) return PdfStatus::kTimedOut;
    if (status != 0) return PdfStatus::kFailed;
  }
  return PdfStatus::kBuilt;
}

std::string LatexError(const fs::path& log) {
  std::ifstream in(log);
  std::string line, error;
  while (std::getline(in, line)) {
    if (error.empty() && line.rfind("! ", 0) == 0) {
      error = line;
    } else if (!error.empty() && line.rfind("l.", 0) == 0) {
      return error + " (" + line.substr(0, line.find(' ')) + ")";  // the line's number only
    }
  }
  return error;
}

LatexLog ReadLatexLog(const fs::path& log) {
  LatexLog result;
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("Overfull \\hbox", 0) == 0) ++result.overfull_boxes;
    if (line.find("LaTeX Warning: Reference") != std::string::npos ||
        line.find("LaTeX Warning: Citation") != std::string::npos ||
        line.find("There were undefined references") != std::string::npos) {
      ++result.undefined_references;
    }
  }
  return result;
}

namespace report {

PdfBuild BuildReportPdf(const fs::path& dir, std::vector<std::string>* files, double seconds) {
  PdfBuild b;
  if (!TexAvailable()) {
    b.status = PdfStatus::kNoTex;
    b.message = "pdflatex not found: report.tex and the CSVs are written, no PDF";
    return b;
  }
  // Build in a private directory, then move the PDF in: an interrupted TeX run leaves no file.
  const fs::path build = dir / fmt::format(".latex.{}", static_cast<long>(::getpid()));
  fs::create_directories(build);
  for (const std::string& f : *files) {
    fs::copy_file(dir / f, build / f, fs::copy_options::overwrite_existing);
  }
  b.status = RunPdflatex(build, "report", seconds);
  if (b.status == PdfStatus::kBuilt && fs::exists(build / "report.pdf")) {
    b.log = ReadLatexLog(build / "report.log");
    fs::rename(build / "report.pdf", dir / "report.pdf");
    files->push_back("report.pdf");
  } else if (b.status == PdfStatus::kTimedOut) {
    b.message = fmt::format("pdflatex ran past its limit of {:g} s on report.tex and was stopped",
                            seconds);
  } else {
    b.status = PdfStatus::kFailed;
    std::string error = LatexError(build / "report.log");
    if (error.empty()) error = LastLine(build / "latex.log");  // no TeX error: what it said last
    b.message = "pdflatex failed on report.tex" + (error.empty() ? "" : ": " + error);
  }
  fs::remove_all(build);
  return b;
}

}  // namespace report
}  // namespace wip
