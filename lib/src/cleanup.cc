#include "wip/cleanup.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <stdexcept>

namespace wip {
namespace {

constexpr int kSlots = 256;
constexpr int kPathMax = 4096;

// A guarded path: removed on a signal, or (restore_to set) renamed back to where it came from.
struct Slot {
  std::atomic<bool> used{false};
  char path[kPathMax];
  char restore_to[kPathMax];
};
Slot g_slots[kSlots];
std::mutex g_register;
// The process groups of the children that die with the run (ChildGuard): a leader's pid, or 0.
constexpr int kChildSlots = 16;
std::atomic<int> g_children[kChildSlots];

struct LinuxDirent64 {
  ino64_t d_ino;
  off64_t d_off;
  unsigned short d_reclen;
  unsigned char d_type;
  char d_name[];
};

// Removes the entries of the directory open as `dir` and below (depth-limited), with system calls
// only: this runs inside a signal handler.
void RemoveEntries(int dir, int depth) {
  alignas(8) char buffer[4096];
  for (;;) {
    const long n = ::syscall(SYS_getdents64, dir, buffer, sizeof buffer);
    if (n <= 0) return;
    bool removed_any = false;
    for (long at = 0; at < n;) {
      const auto* e = reinterpret_cast<const LinuxDirent64*>(buffer + at);
      at += e->d_reclen;
      if (std::strcmp(e->d_name, ".") == 0 || std::strcmp(e->d_name, "..") == 0) continue;
      if (::unlinkat(dir, e->d_name, 0) == 0) {
        removed_any = true;
        continue;
      }
      if (depth > 0) {
        const int sub = ::openat(dir, e->d_name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (sub >= 0) {
          RemoveEntries(sub, depth - 1);
          ::close(sub);
        }
        if (::unlinkat(dir, e->d_name, AT_REMOVEDIR) == 0) removed_any = true;
      }
    }
    if (removed_any) ::lseek(dir, 0, SEEK_SET);  // entries moved: read the directory again
  }
}

void RemovePathFromHandler(const char* path) {
  if (::unlink(path) == 0) return;
  const int dir = ::open(path, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (dir < 0) return;
  RemoveEntries(dir, 4);
  ::close(dir);
  ::rmdir(path);
}

void OnInterrupt(int sig) {
  for (std::atomic<int>& child : g_children) {  // first: a child may still write a temporary
    const int pid = child.load(std::memory_order_acquire);
    if (pid <= 0) continue;
    ::kill(-pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
  }
  for (Slot& s : g_slots) {
    if (!s.used.load(std::memory_order_acquire)) continue;
    if (s.restore_to[0] != '\0') {
      ::rename(s.path, s.restore_to);
    } else {
      RemovePathFromHandler(s.path);
    }
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

int Register(const std::string& path, const std::string& restore_to) {
  if (path.size() >= static_cast<size_t>(kPathMax) || restore_to.size() >= static_cast<size_t>(kPathMax)) {
    throw std::runtime_error("a temporary path is too long to guard: " + path);
  }
  std::lock_guard<std::mutex> lock(g_register);
  for (int i = 0; i < kSlots; ++i) {
    if (!g_slots[i].used.load(std::memory_order_relaxed)) {
      std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
      std::memcpy(g_slots[i].restore_to, restore_to.c_str(), restore_to.size() + 1);
      g_slots[i].used.store(true, std::memory_order_release);
      return i;
    }
  }
  throw std::runtime_error("more than 256 temporaries at once: " + path);
}

void Unregister(int slot) {
  if (slot < 0) return;
  std::lock_guard<std::mutex> lock(g_register);
  g_slots[slot].used.store(false, std::memory_order_release);
}

}  // namespace

void InstallInterruptCleanup() {
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&action.sa_mask, sig);  // one handler at a time
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    ::sigaction(sig, nullptr, &old);
    if (old.sa_handler == SIG_IGN) continue;  // nohup, a background job: the signal stays ignored
    ::sigaction(sig, &action, nullptr);
  }
}

TemporaryGuard::TemporaryGuard(std::string path) : path_(std::move(path)), slot_(Register(path_, "")) {}

void TemporaryGuard::Release() {
  Unregister(slot_);
  slot_ = -1;
  path_.clear();
}

RestoreGuard::RestoreGuard(std::string moved, std::string original)
    : moved_(std::move(moved)), original_(std::move(original)), slot_(Register(moved_, original_)) {}

RestoreGuard::~RestoreGuard() {
  if (slot_ < 0) return;
  std::error_code ec;
  std::filesystem::rename(moved_, original_, ec);
  Unregister(slot_);
}

void RestoreGuard::Release() {
  Unregister(slot_);
  slot_ = -1;
}

ChildGuard::ChildGuard(int pid) : pid_(pid) {
  for (int i = 0; i < kChildSlots; ++i) {
    int empty = 0;
    if (g_children[i].compare_exchange_strong(empty, pid, std::memory_order_acq_rel)) {
      slot_ = i;
      return;
    }
  }
  ::kill(-pid, SIGKILL);  // no slot: a child no signal could stop is not run
  ::waitpid(pid, nullptr, 0);
  throw std::runtime_error("more than 16 child processes at once");
}

ChildGuard::~ChildGuard() {
  if (slot_ < 0) return;
  ::kill(-pid_, SIGKILL);
  int raw = 0;
  while (::waitpid(pid_, &raw, 0) < 0 && errno == EINTR) {
  }
  Release();
}

void ChildGuard::Release() {
  if (slot_ >= 0) g_children[slot_].store(0, std::memory_order_release);
  slot_ = -1;
}

TemporaryGuard::~TemporaryGuard() {
  if (path_.empty()) return;
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
  Release();
}

}  // namespace wip
