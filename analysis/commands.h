// One function per subcommand (one file each, under commands/) registers it with the application;
// the chosen one leaves its work in `runner`, which main() runs inside the error channel.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace wip::cli {

// The chosen subcommand's work, and whether it shares its loops over the ranks of an MPI launcher
// (mpi_session.h; wip::DistributedFor): where not, it runs on rank 0 alone and the others exit.
struct Runner {
  std::function<int()> run;
  bool distributed = false;
};

// A subcommand's registration: adds it to `app` with its options; when it is the one chosen, its
// work and its `distributed` flag are left in `runner`.
using Registration = void(CLI::App& app, Runner* runner);

// wip simulate, uneven, equilibria, separatrix, basin, sweep, rh, digital, map, tune, cycle, continue,
// identify, report and derive, in the order of the help text, then margins; each defined in
// commands/<name>.cc.
Registration RegisterSimulate, RegisterUneven, RegisterEquilibria, RegisterSeparatrix, RegisterBasin,
    RegisterSweep, RegisterRh, RegisterDigital, RegisterMap, RegisterTune, RegisterCycle, RegisterContinue, RegisterIdentify, RegisterReport,
    RegisterDerive, RegisterMargins;

}  // namespace wip::cli
