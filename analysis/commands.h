// One function per subcommand (one file each, under commands/) registers it with the application;
// the chosen one leaves its work in `runner`, which main() runs inside the error channel.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace wip::cli {

using Runner = std::function<int()>;

// A subcommand's registration: adds it to `app` with its options; when it is the one chosen, its
// work is left in `runner`.
using Registration = void(CLI::App& app, Runner* runner);

// wip simulate, uneven, equilibria, separatrix, basin, sweep, rh, map, tune, cycle, continue,
// identify, report and derive, in the order of the help text; each defined in commands/<name>.cc.
Registration RegisterSimulate, RegisterUneven, RegisterEquilibria, RegisterSeparatrix, RegisterBasin,
    RegisterSweep, RegisterRh, RegisterMap, RegisterTune, RegisterCycle, RegisterContinue, RegisterIdentify, RegisterReport,
    RegisterDerive;

}  // namespace wip::cli
