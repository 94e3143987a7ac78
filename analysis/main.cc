// The `wip` command line (CLI.md): wiring and output only; the numerics live in lib/.
#include <cstdio>
#include <exception>

#include "commands.h"
#include "common.h"
#include "wip/error.h"

int main(int argc, char** argv) {
  using namespace wip::cli;
  CLI::App app{"wip: symbolic-numeric analysis of the wheeled inverted pendulum"};
  app.set_version_flag("--version", Version());
  app.require_subcommand(1);
  Runner runner;
  RegisterSimulate(app, &runner);
  RegisterPhaseCommands(app, &runner);
  RegisterPidCommands(app, &runner);
  RegisterSoftCommands(app, &runner);
  RegisterReportCommand(app, &runner);
  RegisterDeriveCommand(app, &runner);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    PrintError(e.what());
    return 2;
  } catch (const wip::invalid_argument& e) {
    PrintError(OptionName(e.field()) + ": " + e.what());
    return 2;
  }
  try {
    return runner ? runner() : 2;
  } catch (const wip::invalid_argument& e) {
    PrintError(OptionName(e.field()) + ": " + e.what());
    return 2;
  } catch (const std::exception& e) {
    PrintError(e.what());
    return 1;
  }
}
