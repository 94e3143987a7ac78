#include "wip/parallel.h"

#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "wip/error.h"
#include "wip/field_mention.h"

namespace wip {

namespace {
// The calling thread's cancellation request; ParallelFor's workers read the caller's through a
// pointer taken at the start.
std::atomic<bool>& CancelFlag() {
  thread_local std::atomic<bool> flag{false};
  return flag;
}
}  // namespace

void RequestCancel() { CancelFlag().store(true); }
bool CancelRequested() { return CancelFlag().load(); }
void ClearCancel() { CancelFlag().store(false); }
void ThrowIfCancelled() {
  if (CancelFlag().exchange(false)) throw cancelled();
}

int HardwareThreads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

int MaxThreads() { return 4 * HardwareThreads(); }

void ValidateThreads(int threads) {
  if (threads < 0 || threads > MaxThreads()) {
    throw invalid_argument("threads", fmt::format("threads = {} is out of range: allowed 0 (all "
                                                  "cores) to {} (4 x {} cores)",
                                                  threads, MaxThreads(), HardwareThreads()));
  }
}

void ParallelFor(size_t n, int threads, const std::function<void(size_t)>& body,
                 const ProgressCallback& progress) {
  ValidateThreads(threads);
  const int t = threads == 0 ? HardwareThreads() : threads;
  std::atomic<size_t> next{0}, done{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  const std::atomic<bool>& cancel = CancelFlag();
  auto worker = [&] {
    for (;;) {
      if (cancel.load(std::memory_order_relaxed)) return;
      const size_t i = next.fetch_add(1, std::memory_order_relaxed);
      if (i >= n) return;
      try {
        body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next.store(n);
      }
      done.fetch_add(1, std::memory_order_relaxed);
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < t && static_cast<size_t>(k) < n; ++k) pool.emplace_back(worker);
  if (progress) {
    // The calling thread reports progress; one more thread works in its place. A throwing
    // callback stops the work like a throwing body: rethrown once every thread has joined.
    std::thread self(worker);
    while (done.load() < n && !cancel.load()) {
      {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (error) break;
      }
      try {
        progress(done.load(), n);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next.store(n);
        break;
      }
      if (cancel.load()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    self.join();
  } else {
    worker();
  }
  for (auto& th : pool) th.join();
  if (error) {
    ClearCancel();
    std::rethrow_exception(error);
  }
  ThrowIfCancelled();
  if (progress) progress(n, n);
  ThrowIfCancelled();
}

namespace {
Distribution*& ThreadDistribution() {
  thread_local Distribution* distribution = nullptr;
  return distribution;
}

// Clears the calling thread's distribution for a scope: what runs inside runs on this rank alone.
class Undistributed {
 public:
  Undistributed() : saved_(ThreadDistribution()) { ThreadDistribution() = nullptr; }
  ~Undistributed() { ThreadDistribution() = saved_; }
  Undistributed(const Undistributed&) = delete;
  Undistributed& operator=(const Undistributed&) = delete;

 private:
  Distribution* saved_;
};

// A rank's outcome ahead of its results: 0 ok, 1 wip::invalid_argument, 2 wip::cancelled,
// 3 any other exception.
struct Outcome {
  unsigned char kind = 0;
  std::string field, message;
  void Transfer(Archive& ar) {
    ar(kind);
    ar(field);
    ar(message);
  }
  [[noreturn]] void Throw() const {
    if (kind == 1) throw invalid_choice(field, message);
    if (kind == 2) throw cancelled();
    throw std::runtime_error(message);
  }
};
}  // namespace

void SetDistribution(Distribution* distribution) { ThreadDistribution() = distribution; }
Distribution* CurrentDistribution() { return ThreadDistribution(); }

void DistributedFor(size_t n, int threads, const std::function<void(size_t)>& body,
                    const std::function<void(size_t, Archive&)>& transfer,
                    const ProgressCallback& progress) {
  Distribution* d = CurrentDistribution();
  if (d == nullptr || d->size() <= 1) {
    ParallelFor(n, threads, body, progress);
    return;
  }
  const size_t rank = static_cast<size_t>(d->rank()), size = static_cast<size_t>(d->size());
  // An interleaved share: neighbouring indices (rows of similar cost) go to different ranks.
  const size_t mine = n > rank ? (n - rank + size - 1) / size : 0;
  Outcome outcome;
  Archive results;
  try {
    Undistributed alone;
    ParallelFor(
        mine, threads, [&](size_t k) { body(rank + k * size); },
        progress ? ProgressCallback([&](size_t done, size_t total) {
          progress(total == 0 ? n : done * n / total, n);
        })
                 : ProgressCallback());
    for (size_t k = 0; k < mine; ++k) transfer(rank + k * size, results);
  } catch (const invalid_argument& e) {
    outcome = {1, e.field(), MarkedMessage(e)};  // the fields it names, for each face to spell
  } catch (const cancelled&) {
    outcome = {2, "", "cancelled"};
  } catch (const std::exception& e) {
    outcome = {3, "", e.what()};
  } catch (...) {
    outcome = {3, "", "unknown exception"};
  }
  Archive head;
  outcome.Transfer(head);
  const std::vector<std::string> all = d->AllGather(head.bytes() + results.bytes());
  if (all.size() != size) throw std::runtime_error("the distribution gathered a wrong rank count");
  std::vector<Archive> ranks;
  for (const std::string& bytes : all) {
    ranks.emplace_back(bytes);
    Outcome o;
    o.Transfer(ranks.back());
    if (o.kind != 0) o.Throw();  // the lowest failing rank's, alike on every rank
  }
  for (size_t r = 0; r < size; ++r) {
    if (r == rank) continue;
    for (size_t i = r; i < n; i += size) transfer(i, ranks[r]);
    if (!ranks[r].exhausted()) throw std::runtime_error("a distributed result has extra bytes");
  }
}

}  // namespace wip
