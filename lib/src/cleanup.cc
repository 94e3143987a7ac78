#include "wip/cleanup.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <mutex>

namespace wip {
namespace {

constexpr int kSlots = 64;
constexpr int kPathMax = 4096;

struct Slot {
  std::atomic<bool> used{false};
  char path[kPathMax];
};
Slot g_slots[kSlots];
std::mutex g_register;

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
  for (Slot& s : g_slots) {
    if (s.used.load(std::memory_order_acquire)) RemovePathFromHandler(s.path);
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

}  // namespace

void InstallInterruptCleanup() {
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &action, nullptr);
}

TemporaryGuard::TemporaryGuard(std::string path) : path_(std::move(path)) {
  if (path_.size() >= static_cast<size_t>(kPathMax)) return;  // unguarded against signals only
  std::lock_guard<std::mutex> lock(g_register);
  for (int i = 0; i < kSlots; ++i) {
    if (!g_slots[i].used.load(std::memory_order_relaxed)) {
      std::memcpy(g_slots[i].path, path_.c_str(), path_.size() + 1);
      g_slots[i].used.store(true, std::memory_order_release);
      slot_ = i;
      return;
    }
  }
}

void TemporaryGuard::Release() {
  if (slot_ >= 0) {
    std::lock_guard<std::mutex> lock(g_register);
    g_slots[slot_].used.store(false, std::memory_order_release);
  }
  slot_ = -1;
  path_.clear();
}

TemporaryGuard::~TemporaryGuard() {
  if (path_.empty()) return;
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
  Release();
}

}  // namespace wip
