// `wip derive [--model M] [--surface S] [--check-paper] [--latex FILE] [--json]`: the equations of
// motion derived from the Lagrangian, the library proved against them, the paper checked (CLI.md).
#include <cstdio>
#include <memory>

#include "commands.h"
#include "common.h"
#include "wip/front/json.h"
#include "wip/io.h"
#include "wip/report.h"
#include "wip/symbolic.h"

namespace wip::cli {
using namespace front;  // the JSON of every result (wip/front/json.h)
namespace {

struct DeriveArgs {
  DeriveOptions options;  // the library's defaults; --states, --seed, --check-paper bind into it
  std::string model{ToString(options.preset)}, surface{ToString(options.surface)}, latex;
  bool json = false, all = false;
};

// The derivations: the --latex document, the JSON document (one derivation, or "derivations" with
// --all, and "paper" with --check-paper) or the text: equations, properties, checks, verdicts.
int RunDerive(const DeriveArgs& a) {
  if (!a.latex.empty()) RequireWritableFile("latex", a.latex);  // judged before any work
  std::vector<std::pair<Preset, SurfaceKind>> cases;
  if (a.all) {
    for (Preset p : {Preset::kPaper, Preset::kPhysical, Preset::kPhysicalL}) {
      for (SurfaceKind s : {SurfaceKind::kFlat, SurfaceKind::kIncline,
                            SurfaceKind::kSoft, SurfaceKind::kCurve}) {
        cases.emplace_back(p, s);
      }
    }
  } else {
    cases.emplace_back(ParsePreset(a.model), ParseSurfaceKind(a.surface));
  }
  std::vector<Derivation> derivations;
  for (size_t i = 0; i < cases.size(); ++i) {
    DeriveOptions o = a.options;
    o.preset = cases[i].first;
    o.surface = cases[i].second;
    o.check_paper = a.options.check_paper && i == 0;  // the paper once, for the first case
    derivations.push_back(Derive(o));
  }
  const std::vector<PaperVerdict>& paper = derivations.front().paper;
  bool passed = true;
  for (const Derivation& d : derivations) passed = passed && d.all_passed();
  if (!a.latex.empty()) {
    const std::string tex = DerivationDocument(derivations, a.options.check_paper ? &paper : nullptr);
    WriteFileAtomically(a.latex, tex);
  }
  if (a.json) {
    json j = {{"wip_version", LibraryVersion()}, {"all_passed", passed}};
    if (a.all) {
      j["derivations"] = ToJson(derivations);
    } else {
      j.update(ToJson(derivations.front()));
    }
    if (a.options.check_paper) j["paper"] = ToJson(paper);
    PrintJson(j);
  } else {
    for (const Derivation& d : derivations) {
      std::printf("model %s, surface %s\n", ToString(d.preset).data(), ToString(d.surface).data());
      for (const DerivedEquation& e : d.equations) {
        std::printf("  %s = %s\n", e.name.c_str(), e.expression.c_str());
      }
      for (const SymbolicCheck& c : d.properties) {
        std::printf("  [%s] %s%s\n", c.passed ? "holds" : "does not hold", c.name.c_str(),
                    c.passed ? "" : (": " + c.difference).c_str());
      }
      for (const SymbolicCheck& c : d.checks) {
        std::printf("  [%s] %s%s\n", c.passed ? "proved" : "FAILED", c.name.c_str(),
                    c.passed ? "" : (": difference " + c.difference).c_str());
      }
    }
    for (const PaperVerdict& v : paper) {
      std::printf("%-14s %-58s %s%s%s\n", ToString(v.verdict).data(), v.name().c_str(),
                  v.errata.c_str(), v.fix.empty() ? "" : ": ", v.fix.c_str());
    }
  }
  return passed ? 0 : 1;
}

}  // namespace

void RegisterDerive(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<DeriveArgs>();
  CLI::App* sub = app.add_subcommand(
      "derive", "derive the equations from the Lagrangian, prove the library, check the paper");
  sub->add_option("--model", args->model, "paper, physical, physical-l")->capture_default_str();
  sub->add_option("--surface", args->surface, "flat, incline, soft, curve")->capture_default_str();
  sub->add_flag("--all", args->all, "every model on every surface");
  sub->add_flag("--check-paper", args->options.check_paper, "check the paper's printed equations");
  sub->add_option("--latex", args->latex, "write the derivation and checks as a LaTeX document");
  sub->add_option("--states", args->options.random_states, "random states per right-hand side [0, 1e6]")
      ->capture_default_str();
  sub->add_option("--seed", args->options.seed, "seed of the random states")
      ->check(SeedRange(18446744073709551615ull))
      ->capture_default_str();
  sub->add_flag("--json", args->json, "print JSON");
  sub->callback([runner, args] {
    *runner = {[args] { return RunDerive(*args); }, /*distributed=*/false};
  });
}

}  // namespace wip::cli
