// Work over all cores: a parallel loop whose results do not depend on the thread count (each
// index writes its own slot), with progress reported from the calling thread.
#pragma once

#include <cstddef>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace wip {

// Called from the calling thread, about ten times a second and once at the end.
using ProgressCallback = std::function<void(size_t done, size_t total)>;

// Cooperative cancellation of the long computations (everything on ParallelFor: Basin, Sweep,
// StabilityMap, AnalyseCycle's noise runs; and Tune). A progress callback, which runs on the
// calling thread, calls RequestCancel(); the computation polls the request where it reports progress
// (and its workers before each item), stops handing out work, joins its threads and throws
// wip::cancelled, clearing the request. The request belongs to the calling thread: a computation on
// another thread is not affected.
class cancelled : public std::runtime_error {
 public:
  cancelled() : std::runtime_error("cancelled") {}
};
void RequestCancel();
bool CancelRequested();
void ClearCancel();
// Throws wip::cancelled, clearing the request, when one is pending on the calling thread.
void ThrowIfCancelled();

// Number of hardware threads (at least 1).
int HardwareThreads();

// The most threads a computation may ask for: a small multiple of the cores.
int MaxThreads();  // 4 x HardwareThreads()
// Refuses (wip::invalid_argument "threads") a count outside 0 (all cores) .. MaxThreads().
void ValidateThreads(int threads);

// Runs body(i) for i in [0, n) on `threads` threads (0 = all cores). Exceptions thrown by body
// are rethrown on the calling thread after all threads have stopped; a cancellation requested on
// the calling thread (by `progress`) stops the loop and throws wip::cancelled.
void ParallelFor(size_t n, int threads, const std::function<void(size_t)>& body,
                 const ProgressCallback& progress = {});

// Work over several processes (issue 14 item 4). The library knows no MPI: a program that runs
// as several ranks (the CLI under mpirun) installs a Distribution on the thread that calls the
// long computations, and DistributedFor gives each rank a share of the indices and hands every
// rank all the results, so what follows the loop runs alike on all ranks.
class Distribution {
 public:
  virtual ~Distribution() = default;
  virtual int rank() const = 0;  // 0 .. size() - 1
  virtual int size() const = 0;
  // A collective: every rank passes its bytes, in the same order of calls, and receives every
  // rank's, in rank order.
  virtual std::vector<std::string> AllGather(const std::string& mine) = 0;
};
// The calling thread's distribution (nullptr, the default: this process does all the work). The
// pointer is not owned and must outlive its use.
void SetDistribution(Distribution* distribution);
Distribution* CurrentDistribution();

// The bytes of one index's results, written on the rank that computed them and read on the
// others by the same calls (a transfer function does both: loading() says which). Values are
// copied bit for bit, so a gathered result is the computed one exactly.
class Archive {
 public:
  Archive() = default;  // writing
  explicit Archive(std::string bytes) : bytes_(std::move(bytes)), loading_(true) {}
  bool loading() const { return loading_; }
  const std::string& bytes() const { return bytes_; }
  bool exhausted() const { return at_ == bytes_.size(); }

  // `count` values of a trivially copyable type at `p`.
  template <class T>
  void Array(T* p, size_t count) {
    static_assert(std::is_trivially_copyable_v<T>, "Archive copies bytes: use Each for others");
    const size_t bytes = count * sizeof(T);
    if (!loading_) {
      bytes_.append(reinterpret_cast<const char*>(p), bytes);
      return;
    }
    if (bytes_.size() - at_ < bytes) throw std::runtime_error("a distributed result is truncated");
    if (bytes > 0) std::memcpy(static_cast<void*>(p), bytes_.data() + at_, bytes);
    at_ += bytes;
  }
  template <class T>
  void operator()(T& x) {
    Array(&x, 1);
  }
  // A vector's (a string's) length, then its elements as bytes; Each(v, each) calls each(element)
  // for elements that are not trivially copyable.
  template <class T>
  void operator()(std::vector<T>& v) {
    size_t n = v.size();
    (*this)(n);
    if (loading_) v.resize(n);
    Array(v.data(), n);
  }
  void operator()(std::string& text) {
    size_t n = text.size();
    (*this)(n);
    if (loading_) text.resize(n);
    Array(text.data(), n);
  }
  template <class T, class F>
  void Each(std::vector<T>& v, F each) {
    size_t n = v.size();
    (*this)(n);
    if (loading_) v.resize(n);
    for (T& x : v) each(x);
  }

 private:
  std::string bytes_;
  size_t at_ = 0;
  bool loading_ = false;
};

// ParallelFor over the ranks of the calling thread's distribution: this rank runs body(i) for
// i = rank, rank + size, ... on `threads` threads, then transfer(i, archive) saves its indices'
// results and loads every other rank's, so each rank ends holding all n results, as a single
// process would (body writes index i's slot alone, transfer moves that slot). Without a
// distribution (or with one rank) it is ParallelFor. An exception on any rank is thrown on every
// rank (the lowest failing rank's: wip::invalid_argument, wip::cancelled or std::runtime_error
// with its message), after the gather, so no rank waits for another that stopped. Nested calls
// (a basin inside a map point) run on their rank alone. `progress` sees this rank's share, scaled
// to n.
void DistributedFor(size_t n, int threads, const std::function<void(size_t)>& body,
                    const std::function<void(size_t, Archive&)>& transfer,
                    const ProgressCallback& progress = {});

}  // namespace wip
