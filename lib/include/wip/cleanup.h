// Temporaries that no run leaves behind. Each temporary file or directory of an output is guarded
// while it exists: on an exception its guard removes it, and on SIGINT, SIGTERM or SIGHUP the
// handler (installed once by the program) removes every guarded path with async-signal-safe calls,
// then lets the signal end the process as it would have.
#pragma once

#include <string>

namespace wip {

// Installs the SIGINT/SIGTERM/SIGHUP handler (a signal the process inherited as ignored stays
// ignored). Idempotent.
void InstallInterruptCleanup();

// Guards `path` (a file or a directory tree) until Release(); removes it on destruction otherwise.
class TemporaryGuard {
 public:
  explicit TemporaryGuard(std::string path);
  ~TemporaryGuard();
  TemporaryGuard(const TemporaryGuard&) = delete;
  TemporaryGuard& operator=(const TemporaryGuard&) = delete;
  // The temporary became the output (it was renamed): stop guarding it.
  void Release();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int slot_ = -1;
};

// A directory moved aside (`moved`, once at `original`) while its replacement is put in place: on
// destruction or a signal it is renamed back, until Release() says the replacement is in.
class RestoreGuard {
 public:
  RestoreGuard(std::string moved, std::string original);
  ~RestoreGuard();
  RestoreGuard(const RestoreGuard&) = delete;
  RestoreGuard& operator=(const RestoreGuard&) = delete;
  void Release();

 private:
  std::string moved_, original_;
  int slot_ = -1;
};

// A child process that leads its own process group (pdflatex and whatever it starts): on
// destruction, or on SIGINT, SIGTERM or SIGHUP before the temporaries are removed, the group is
// killed (SIGKILL) and the child reaped, so no child outlives the run. Release() once it is reaped.
class ChildGuard {
 public:
  explicit ChildGuard(int pid);
  ~ChildGuard();
  ChildGuard(const ChildGuard&) = delete;
  ChildGuard& operator=(const ChildGuard&) = delete;
  void Release();

 private:
  int pid_ = -1;
  int slot_ = -1;
};

}  // namespace wip
