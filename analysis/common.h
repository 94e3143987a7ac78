// Wiring shared by every subcommand: the model options of CLI.md, their resolution into a
// wip::Model and wip::Controller, CSV provenance, and the error channel (exit status 2); the JSON
// of the results is in front/ (wip/front/json.h).
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "wip/control.h"
#include "wip/digital.h"
#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/model.h"
#include "wip/model_choice.h"
#include "wip/parameter.h"
#include "wip/parallel.h"
#include "wip/params.h"
#include "wip/parse.h"
#include "wip/version.h"

namespace wip::cli {

// The library's model options (model_choice.h), bound to --zeta, --rho, --model, ..., and the two
// output options every command has.
struct ModelOptions : ModelChoice {
  bool json = false;
  std::string out;
  // --derivative and --anti-windup by name (AddControllerOptions), parsed into `digital` by Resolve.
  std::optional<std::string> derivative_name, anti_windup_name;
};

void AddModelOptions(CLI::App* app, ModelOptions* options);
// A subcommand of `app` with the model options bound into `model`.
CLI::App* AddModelCommand(CLI::App& app, const std::string& name, const std::string& help,
                          ModelOptions* model);

// The digital controller's options (CLI.md's third round), bound into `model->digital`, on every
// subcommand that runs the controller they describe: --sample-period, --delay, --delay-fraction,
// --derivative, --derivative-filter, --anti-windup (digital.h's semantics; tau units).
void AddControllerOptions(CLI::App* sub, ModelOptions* model);

// Refuses (wip::invalid_argument naming the first given) any of `options` given on the command
// line of `sub` when `used` is false: "OPTION is given but has no effect: allowed only WHEN".
void RequireUsed(const CLI::App* sub, const std::vector<std::string>& options, bool used,
                 const std::string& when);

// A seed option's check: a whole number in [0, max], else "seed = 'TEXT' is out of range: allowed
// a whole number in [0, MAX]".
CLI::Validator SeedRange(unsigned long long max);

using Resolved = ModelAndController;
// Builds the model and controller; the library validates (wip::invalid_argument). The digital
// controller's settings given are validated first (a bad value given is named before the model's).
Resolved Resolve(const ModelOptions& options, GainCase gain_case);

// The first line of every CSV a command writes: version, command and the options that change results.
std::string CommandProvenance(const Resolved& r, const std::string& command);
// The sampled loop's part of it: ", sample period T, delay D, ..." (empty for the continuous loop).
std::string SampledProvenance(const DigitalController& digital);

// With a robot file, the SI lines of every text summary (si.h): the units, the gains and limits.
void PrintSi(const Resolved& r);

// The option that names a library field: zeta -> --zeta, alpha_dot0 -> --alpha-dot0.
std::string OptionName(const std::string& field);

// A mention in a library message (field_mention.h) spelled for the command line: a field as its
// option and values ("surface = flat or incline" reads "--surface flat or incline"), an analysis as
// its subcommand ("wip uneven").
std::string MentionText(const Mention& mention);
// A library refusal's message, the mentions it holds spelled by MentionText.
std::string LibraryMessage(const invalid_argument& error);

// Whether this process writes the output: true, except on the ranks other than 0 of a run under
// an MPI launcher (mpi_session.h), which compute their share and write nothing (no files, no
// stdout, no error lines, no progress).
bool IsOutputRank();
void SetOutputRank(bool output);

// Prints `message` as one line on stderr, prefixed "wip: error: " (on the output rank only).
void PrintError(const std::string& message);
// A command's exit status once its standard output is flushed: a write that failed (a full disk,
// `> /dev/full`) is an error like any other output's, one line and status 1, never a silent 0.
int FlushedStatus(int status);

// Whether stderr is a terminal (progress bars are shown only then); on rank 0 under an MPI
// launcher, whose stderr is a pipe to it, whether the launcher's is (SetLauncherTerminal).
bool StderrIsTerminal();
void SetLauncherTerminal(bool terminal);

// A progress bar on stderr, shown only when stderr is a terminal ("label [#####     ] 45%").
class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();
  void operator()(size_t done, size_t total);
  bool enabled() const { return enabled_; }
  // What a library call reports its progress to: this bar, or nothing where it is not shown.
  ProgressCallback callback() { return enabled_ ? ProgressCallback(std::ref(*this)) : ProgressCallback(); }

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
};

}  // namespace wip::cli
