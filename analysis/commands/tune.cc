// `wip tune`: the gains optimised with NLopt (CLI.md).
#include <cmath>
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "wip/error.h"
#include "wip/front/json.h"
#include "wip/io.h"
#include "wip/tuning.h"

namespace wip::cli {
using namespace front;  // the JSON of every result (wip/front/json.h)
namespace {

struct TuneArgs {
  ModelOptions model;
  TuneOptions options;  // the library's defaults; --seed, --damping-floor, ... bind into it
  std::string objective{ToString(options.objective)};
  std::vector<std::string> bounds;
  std::string algorithm = "isres+cobyla";  // the one there is (CLI.md); the library has no choice
  std::string history = "tune_history.csv";
};

// The tuning: the --history table and the --out gains (written together), the JSON document (the
// summary, the objective's name, the history file and the seed) or the text summary.
int RunTune(const TuneArgs& a) {
  const Resolved r = Resolve(a.model, GainCase::kPid);
  if (!a.history.empty()) RequireWritableFile("history", a.history);
  RequireDistinctOutputs({{"out", a.model.out}, {"history", a.history}});
  if (a.algorithm != "isres+cobyla") {
    throw invalid_argument("algorithm", "algorithm = '" + a.algorithm +
                           "' is unknown: allowed isres+cobyla");
  }
  TuneOptions o = a.options;
  o.objective = ParseTuneObjective(a.objective);
  for (const std::string& b : a.bounds) o.bounds.push_back(ParseGainBound(b));
  o.Validate();
  TuneSummary s;
  {
    ProgressBar bar("tune");
    s = Tune(r.model, r.controller, o, bar.callback());
  }
  std::vector<std::pair<std::string, std::string>> outputs;  // written together: all or none
  if (!a.history.empty()) outputs.emplace_back(a.history, s.HistoryTable().ToString());
  if (!a.model.out.empty()) {  // the tuned gains, one row
    CsvTable t({"k1", "k2", "k3", "h0", "objective", "feasible", "paper_objective", "evaluations",
                "status"},
               {CommandProvenance(r, "tune") + " objective " + a.objective});
    t.AddTextRow({FormatNumber(s.gains.k1), FormatNumber(s.gains.k2), FormatNumber(s.gains.k3),
                  FormatNumber(s.gains.h0), s.feasible ? FormatNumber(s.objective) : kNone,
                  s.feasible ? "1" : "0",
                  FormatNumber(s.paper_objective), std::to_string(s.evaluations),
                  std::string(ToString(s.status))});
    outputs.emplace_back(a.model.out, t.ToString());
  }
  WriteFilesAtomically(outputs);
  if (a.model.json) {
    json j = Envelope(r, TuneJson(s, o));
    if (r.si) j["si"] = TuneSiBlock(*r.si, r.model, r.controller, s);
    j["history_csv"] = a.history;  // the CLI's history file (Python returns the history itself)
    PrintJson(j);
    return 0;
  }
  std::printf("wip tune: %s\n", s.message.c_str());
  if (r.si) {
    PrintSi(r);
    std::printf("  firmware gains (tuned, SI): Kp = %.6g N·m/rad, Kd = %.6g N·m·s/rad, "
                "Ki = %.6g N·m/(rad·s), mu0 = %.6g N·m\n", r.si->Kp(s.gains.k1),
                r.si->Kd(s.gains.k2), r.si->Ki(s.gains.k3), r.si->Torque(s.gains.h0));
  }
  if (!a.history.empty()) std::printf("  history: %s\n", a.history.c_str());
  return 0;
}

}  // namespace

void RegisterTune(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<TuneArgs>();
  CLI::App* sub = AddModelCommand(app, "tune", "optimise the gains with NLopt", &args->model);
  sub->add_option("--objective", args->objective, AllowedNames(kTuneObjectiveNames, " | "))
      ->capture_default_str();
  sub->add_option("--bound", args->bounds, "NAME:LO:HI, NAME in " + AllowedNames(kGainNames) + " (repeat)");
  sub->add_option("--seed", args->options.seed, "seed of the global phase")
      ->check(SeedRange(4294967295ull))
      ->capture_default_str();
  sub->add_option("--algorithm", args->algorithm, "isres+cobyla")->capture_default_str();
  sub->add_option("--global-evaluations", args->options.global_evaluations, "0 = the objective's default");
  sub->add_option("--local-evaluations", args->options.local_evaluations, "0 = the objective's default");
  sub->add_option("--damping-floor", args->options.damping_floor, "decay: min damping ratio")
      ->capture_default_str();
  sub->add_option("--history", args->history, "CSV of every evaluation ('' for none)")
      ->capture_default_str();
  sub->callback([runner, args] {
    *runner = {[args] { return RunTune(*args); }, /*distributed=*/false};
  });
}

}  // namespace wip::cli
