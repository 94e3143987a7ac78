// Runs under an MPI launcher (issue 14 item 4; README "Running on a cluster"): `mpirun -n N wip
// basin|map|sweep|cycle ...` splits the work over the ranks (wip::DistributedFor) and rank 0
// alone writes. Built with WIP_MPI; the rest of the CLI sees only IsOutputRank() (common.h).
#pragma once

#include <memory>

#include "wip/parallel.h"

namespace wip::cli {

// Whether the process was started by an MPI launcher (OMPI_COMM_WORLD_SIZE, PMI_SIZE or
// PMIX_RANK in the environment): only then is MPI initialised, since a singleton MPI_Init costs
// about 0.4 s that every plain run would pay.
bool LaunchedByMpi();

// Whether the launcher's stderr is a terminal: the parent's (mpirun starts the ranks of its own
// node, rank 0 among them), read through /proc; false where that cannot be read (srun's step
// daemon, another user's process).
bool LauncherStderrIsTerminal();

// MPI from construction to destruction (MPI_Init_thread, funneled: only the thread that calls the
// computations talks to MPI; MPI_Finalize), and the Distribution over MPI_COMM_WORLD. With
// WIP_MPI_VERBOSE=1 every rank prints, on its stderr, the bytes of its share at each gather.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const;
  int size() const;
  Distribution* distribution();

 private:
  std::unique_ptr<Distribution> distribution_;
};

}  // namespace wip::cli
