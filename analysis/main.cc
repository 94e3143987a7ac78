// The `wip` command line (CLI.md): wiring and output only; the numerics live in lib/.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "common.h"
#ifdef WIP_MPI
#include "mpi_session.h"
#endif
#include "wip/cleanup.h"
#include "wip/error.h"

namespace {
// The value of `option` as typed, where the message prints it otherwise (1e-320 as 9.99989e-321,
// 0x10 as 16): " (given as '0x10')", else "".
std::string GivenAs(int argc, char** argv, const std::string& option, const std::string& message) {
  for (int i = 2; i < argc; ++i) {
    std::string arg = argv[i], value;
    if (arg == option && i + 1 < argc) {
      value = argv[i + 1];
    } else if (arg.rfind(option + "=", 0) == 0) {
      value = arg.substr(option.size() + 1);
    } else {
      continue;
    }
    if (!value.empty() && message.find(value) == std::string::npos) return " (given as '" + value + "')";
    return "";
  }
  return "";
}

// An unknown or missing subcommand is named, with the ones there are; an empty value is refused (it
// would silently become the default), except where documented. The exit status 2 of a refusal, or
// none.
std::optional<int> RefusedArguments(CLI::App& app, int argc, char** argv) {
  using wip::cli::PrintError;
  std::string names;
  bool known = argc < 2 || argv[1][0] == '-';
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    names += (names.empty() ? "" : ", ") + sub->get_name();
    known = known || sub->get_name() == argv[1];
  }
  if (!known) {
    PrintError(std::string("unknown subcommand '") + argv[1] + "': allowed " + names);
    return 2;
  }
  if (argc < 2) {
    PrintError("a subcommand is required: allowed " + names);
    return 2;
  }
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    std::string owner;  // the option an empty value belongs to (also the second of two values)
    for (int j = i - 1; j >= 2 && owner.empty(); --j) {
      if (std::string(argv[j]).rfind("--", 0) == 0) owner = argv[j];
    }
    const bool empty_value = arg.empty() && !owner.empty() && owner != "--history";
    const bool empty_joined = arg.rfind("--", 0) == 0 && arg.back() == '=' && arg != "--history=";
    if (empty_value || empty_joined) {
      const std::string option = empty_value ? owner : arg.substr(0, arg.size() - 1);
      PrintError(option + ": " + option.substr(2) + " = '' is empty: allowed a value (see wip " +
                 argv[1] + " --help)");
      return 2;
    }
  }
  return std::nullopt;
}

// Parses the command line into the chosen subcommand; CLI11's refusals reworded as every other
// refusal is (the option first, then its value and what is allowed). The exit status of help,
// version or a refusal, or none where the subcommand is to run.
std::optional<int> Parse(CLI::App& app, int argc, char** argv) {
  using wip::cli::PrintError;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ConversionError& e) {
    // CLI11 says "Could not convert: --k1 = abc": name the option, the value and what is allowed.
    std::string what = e.what();
    const auto colon = what.find(": ");
    const std::string rest = colon == std::string::npos ? what : what.substr(colon + 2);
    const auto eq = rest.find(" = ");
    const std::string option = eq == std::string::npos ? rest : rest.substr(0, eq);
    const std::string value = eq == std::string::npos ? "" : rest.substr(eq + 3);
    PrintError(option + ": " + option.substr(option.find_first_not_of('-')) + " = '" + value +
               "' is not a number of the option's kind: allowed a finite number (an integer for "
               "counts)");
    return 2;
  } catch (const CLI::ExtrasError& e) {
    // "The following arguments were not expected: --foo 1": name the first, then the rest.
    std::string what = e.what();
    const auto colon = what.find(": ");
    const std::string rest = colon == std::string::npos ? what : what.substr(colon + 2);
    std::string first = rest.substr(0, rest.find(' '));
    for (size_t at = 0; at < rest.size();) {  // CLI11 lists them last first: name an option
      const size_t end = std::min(rest.find(' ', at), rest.size());
      if (rest.compare(at, 2, "--") == 0) first = rest.substr(at, end - at);
      at = end + 1;
    }
    PrintError(first + ": '" + rest + "' is not an option or value of wip " + argv[1] +
               ": allowed the options of wip " + argv[1] + " --help");
    return 2;
  } catch (const CLI::RequiredError& e) {
    // "--out is required": name the option first, as every other refusal does.
    const std::string what = e.what();
    const std::string option = what.substr(0, what.find(' '));
    PrintError(option + ": " + option.substr(option.find_first_not_of('-')) + " is missing: allowed " +
               option + " VALUE (see wip " + argv[1] + " --help)");
    return 2;
  } catch (const CLI::ParseError& e) {
    const std::string what = e.what();
    PrintError(what.find("allowed") == std::string::npos
                   ? what + ": allowed the forms of wip " + argv[1] + " --help"
                   : what);
    return 2;
  } catch (const wip::invalid_argument& e) {
    const std::string message = wip::cli::LibraryMessage(e);
    PrintError(wip::cli::OptionName(e.field()) + ": " + message +
               GivenAs(argc, argv, wip::cli::OptionName(e.field()), message));
    return 2;
  }
  return std::nullopt;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace wip::cli;
  wip::InstallInterruptCleanup();  // SIGINT/SIGTERM/SIGHUP remove every temporary output
#ifdef WIP_MPI
  // Under an MPI launcher only (mpi_session.h); finalised when main returns, whatever its status.
  // Every rank parses and validates alike, so bad input fails on all of them with the same status;
  // the ranks other than 0 print nothing.
  std::unique_ptr<MpiSession> mpi;
  if (LaunchedByMpi()) {
    mpi = std::make_unique<MpiSession>();
    if (mpi->rank() != 0) {
      SetOutputRank(false);
      if (std::freopen("/dev/null", "w", stdout) == nullptr) return 1;
    } else {
      SetLauncherTerminal(LauncherStderrIsTerminal());  // the progress bar, through the launcher
    }
  }
#endif
  CLI::App app{"wip: symbolic-numeric analysis of the wheeled inverted pendulum"};
  app.set_version_flag("--version", wip::LibraryVersion());
  app.require_subcommand(1);
  Runner runner;
  // The order of the help text and of "allowed ..." in the refusals.
  for (auto* add : {RegisterSimulate, RegisterUneven, RegisterEquilibria, RegisterSeparatrix,
                    RegisterBasin, RegisterSweep, RegisterRh, RegisterDigital, RegisterMap, RegisterTune,
                    RegisterCycle, RegisterContinue, RegisterIdentify, RegisterReport, RegisterDerive,
                    RegisterMargins}) {
    add(app, &runner);
  }
  // Every exit checks the standard output's flush: `wip --help > /dev/full` is a failed write too.
  if (const std::optional<int> refused = RefusedArguments(app, argc, argv)) return FlushedStatus(*refused);
  if (const std::optional<int> status = Parse(app, argc, argv)) return FlushedStatus(*status);
#ifdef WIP_MPI
  // A distributed subcommand (its registration's flag) shares its loops over the ranks; any other
  // runs on rank 0 alone.
  if (mpi && runner.distributed) {
    wip::SetDistribution(mpi->distribution());
  } else if (mpi && mpi->rank() != 0) {
    return 0;
  }
#endif
  try {
    return FlushedStatus(runner.run ? runner.run() : 2);
  } catch (const wip::invalid_argument& e) {
    const std::string message = LibraryMessage(e);
    PrintError(OptionName(e.field()) + ": " + message + GivenAs(argc, argv, OptionName(e.field()), message));
    return FlushedStatus(2);
  } catch (const std::exception& e) {
    PrintError(e.what());
    return FlushedStatus(1);
  }
}
