#include "mpi_session.h"

#include <fcntl.h>
#include <unistd.h>

// The C API alone: not Open MPI's (or MPICH's) deprecated C++ bindings, which need their library.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <climits>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace wip::cli {

bool LaunchedByMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

bool LauncherStderrIsTerminal() {
  const std::string path = "/proc/" + std::to_string(::getppid()) + "/fd/2";
  const int fd = ::open(path.c_str(), O_WRONLY | O_NOCTTY);
  if (fd < 0) return false;
  const bool terminal = ::isatty(fd) != 0;
  ::close(fd);
  return terminal;
}

namespace {

// All-gather of byte strings over MPI_COMM_WORLD: the lengths (MPI_Allgather), then the bytes
// (MPI_Allgatherv), each rank's at its offset.
class MpiDistribution : public Distribution {
 public:
  MpiDistribution() {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    const char* verbose = std::getenv("WIP_MPI_VERBOSE");
    verbose_ = verbose != nullptr && std::string(verbose) != "" && std::string(verbose) != "0";
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::vector<std::string> AllGather(const std::string& mine) override {
    // The lengths first, as 64-bit counts, so every rank judges the 2 GiB limit of MPI's int
    // counts alike and none is left waiting.
    const long long length = static_cast<long long>(mine.size());
    std::vector<long long> lengths64(size_);
    MPI_Allgather(&length, 1, MPI_LONG_LONG, lengths64.data(), 1, MPI_LONG_LONG, MPI_COMM_WORLD);
    std::vector<int> lengths(size_), offsets(size_);
    long long total = 0;
    for (int r = 0; r < size_; ++r) {
      total += lengths64[r];
      if (total > INT_MAX) throw std::runtime_error("the gathered results exceed 2 GiB");
      lengths[r] = static_cast<int>(lengths64[r]);
      offsets[r] = static_cast<int>(total - lengths64[r]);
    }
    if (verbose_) {  // every rank, on its stderr: what it computed against the whole
      std::fprintf(stderr, "wip: rank %d of %d: share of %lld bytes in %lld gathered\n", rank_,
                   size_, length, total);
    }
    std::string all(static_cast<size_t>(total), '\0');
    MPI_Allgatherv(mine.data(), lengths[rank_], MPI_BYTE, all.data(), lengths.data(),
                   offsets.data(), MPI_BYTE, MPI_COMM_WORLD);
    std::vector<std::string> out;
    for (int r = 0; r < size_; ++r) out.push_back(all.substr(offsets[r], lengths[r]));
    return out;
  }

 private:
  int rank_ = 0, size_ = 1;
  bool verbose_ = false;  // WIP_MPI_VERBOSE=1
};

}  // namespace

MpiSession::MpiSession() {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  distribution_ = std::make_unique<MpiDistribution>();
}

MpiSession::~MpiSession() {
  distribution_.reset();
  MPI_Finalize();
}

int MpiSession::rank() const { return distribution_->rank(); }
int MpiSession::size() const { return distribution_->size(); }
Distribution* MpiSession::distribution() { return distribution_.get(); }

}  // namespace wip::cli
