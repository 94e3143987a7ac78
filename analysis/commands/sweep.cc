// `wip sweep`: one-parameter continuation, the bifurcation diagram (CLI.md).
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "wip/front/json.h"
#include "wip/io.h"
#include "wip/sweep.h"

namespace wip::cli {
using namespace front;  // the JSON of every result (wip/front/json.h)
namespace {

struct SweepArgs {
  ModelOptions model;
  SweepOptions options;  // the library's defaults; --from, --to, --steps, --threads bind into it
  std::string param{ToString(options.parameter)}, quantity{ToString(options.quantity)};
};

// The --out table of a sweep: a row per equilibrium (quantity equilibria) or per value; "none"
// where there is no separatrix, fold or eps limit.
CsvTable SweepTable(const Resolved& r, const SweepSummary& s, const SweepOptions& o,
                    const std::string& quantity) {
  const std::string p(ToString(o.parameter));
  std::vector<std::string> columns;
  if (o.quantity == SweepQuantity::kEquilibria) columns = {p, "alpha", "type", "energy", "beta_ddot"};
  if (o.quantity == SweepQuantity::kArea) columns = {p, "kind", "area", "level", "alpha_dot_max", "n_equilibria"};
  if (o.quantity == SweepQuantity::kThreshold) columns = {p, "k1_threshold", "k1_fold", "eps_max"};
  if (o.quantity == SweepQuantity::kSpectralRadius) {
    columns = {p, "spectral_radius", "radius_excess", "stable"};
  }
  CsvTable t(columns, {CommandProvenance(r, "sweep") + fmt::format(", param {}, quantity {}", p, quantity)});
  for (const SweepRow& row : s.rows) {
    if (o.quantity == SweepQuantity::kEquilibria) {
      for (const Equilibrium& e : row.equilibria) {
        t.AddTextRow({FormatNumber(row.value), FormatNumber(e.alpha),
                      std::string(ToString(e.type)), FormatNumber(e.energy),
                      FormatNumber(e.beta_ddot)});
      }
    } else if (o.quantity == SweepQuantity::kArea) {
      // No bounding separatrix: no area, level or speed (none in CSV), not zeros.
      const bool found = row.kind != SeparatrixKind::kNone;
      auto cell = [&](double v) { return found ? FormatNumber(v) : std::string(kNone); };
      t.AddTextRow({FormatNumber(row.value), std::string(ToString(row.kind)), cell(row.area),
                    cell(row.level), cell(row.alpha_dot_max), std::to_string(row.equilibria.size())});
    } else if (o.quantity == SweepQuantity::kSpectralRadius) {
      const DigitalVerdict& l = row.loop;  // "none" where there is no equilibrium near upright
      t.AddTextRow({FormatNumber(row.value), l.classified ? FormatNumber(l.spectral_radius) : kNone,
                    l.classified ? FormatNumber(l.radius_excess) : kNone,
                    l.classified ? std::to_string(l.stable ? 1 : 0) : kNone});
    } else {
      t.AddTextRow({FormatNumber(row.value), FormatNumber(row.k1_threshold),
                    row.has_k1_fold ? FormatNumber(row.k1_fold) : kNone,
                    row.has_eps_max ? FormatNumber(row.eps_max) : kNone});
    }
  }
  return t;
}

// The sweep: the --out table, the JSON document (the summary, "param" and "quantity") or the
// text summary with every fold.
int RunSweep(const SweepArgs& a, const CLI::App* sub) {
  const Resolved r = Resolve(a.model, GainCase::kPhasePlane);
  SweepOptions o = a.options;
  o.parameter = ParseParameter("param", a.param);
  o.quantity = ParseSweepQuantity(a.quantity);
  o.digital = DigitalController::Of(r.digital);
  if (IsDigital(o.parameter) && o.quantity == SweepQuantity::kSpectralRadius) {
    // The setting swept is the sweep's: given beside it, it would be overridden, so it is refused.
    const bool delay = o.parameter != Parameter::kSamplePeriod;
    for (const char* field : {"sample_period", "delay", "delay_fraction"}) {
      const bool varied = delay ? std::string(field) != "sample_period"
                                : std::string(field) == "sample_period";
      if (varied && sub->count(OptionName(field)) > 0) {
        throw invalid_argument(field, fmt::format("{} is given but the sweep varies it (the delay "
                                                  "is one setting, D = R T): allowed only the "
                                                  "digital settings not swept", field));
      }
    }
  }
  SweepSummary s;
  {
    ProgressBar bar("sweep");
    s = Sweep(r.model, r.controller, o, bar.callback());
  }
  if (!IsOutputRank()) return 0;  // under MPI, rank 0 alone writes
  const std::string p(ToString(o.parameter));
  if (!a.model.out.empty()) SweepTable(r, s, o, a.quantity).Write(a.model.out);
  if (a.model.json) {
    json j = Envelope(r, SweepJson(s, o));
    if (r.si) j["si"] = SiBlock(*r.si, r.model, r.controller, s, o.parameter, o.quantity);
    PrintJson(j);
    return 0;
  }
  std::printf("wip sweep: %s\n", s.message.c_str());
  PrintSi(r);
  for (const Fold& f : s.folds) {
    std::printf("  fold at %s = %.10f, alpha = %.10f\n", p.c_str(), f.parameter, f.alpha);
  }
  if (!a.model.out.empty()) std::printf("  table: %s\n", a.model.out.c_str());
  return 0;
}

}  // namespace

void RegisterSweep(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* sub = AddModelCommand(app, "sweep",
                                 "one-parameter continuation (bifurcation diagram)", &args->model);
  sub->add_option("--param", args->param, AllowedNames(kMapParameterNames, " | "))->capture_default_str();
  sub->add_option("--from", args->options.from)->capture_default_str();
  sub->add_option("--to", args->options.to)->capture_default_str();
  sub->add_option("--steps", args->options.steps, "number of values, >= 2")->capture_default_str();
  sub->add_option("--quantity", args->quantity, AllowedNames(kSweepQuantityNames, " | "))
      ->capture_default_str();
  sub->add_option("--threads", args->options.threads, "0 = all cores")->capture_default_str();
  AddControllerOptions(sub, &args->model);
  sub->callback([runner, args, sub] {
    *runner = {[args, sub] { return RunSweep(*args, sub); }, /*distributed=*/true};
  });
}

}  // namespace wip::cli
