// Work over all cores: a parallel loop whose results do not depend on the thread count (each
// index writes its own slot), with progress reported from the calling thread.
#pragma once

#include <cstddef>
#include <functional>

namespace wip {

// Called from the calling thread, about ten times a second and once at the end.
using ProgressCallback = std::function<void(size_t done, size_t total)>;

// Number of hardware threads (at least 1).
int HardwareThreads();

// The most threads a computation may ask for: a small multiple of the cores.
int MaxThreads();  // 4 x HardwareThreads()
// Refuses (wip::invalid_argument "threads") a count outside 0 (all cores) .. MaxThreads().
void ValidateThreads(int threads);

// Runs body(i) for i in [0, n) on `threads` threads (0 = all cores). Exceptions thrown by body
// are rethrown on the calling thread after all threads have stopped.
void ParallelFor(size_t n, int threads, const std::function<void(size_t)>& body,
                 const ProgressCallback& progress = {});

}  // namespace wip
