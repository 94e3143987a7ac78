// `wip cycle`: the PID stick-slip limit cycle on soft ground, and its noise statistics (CLI.md).
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "wip/error.h"
#include "wip/front/json.h"
#include "wip/io.h"
#include "wip/soft_cycle.h"
#include "wip/soft_simulate.h"

namespace wip::cli {
using namespace front;  // the JSON of every result (wip/front/json.h)
namespace {

struct CycleArgs {
  ModelOptions model;
  State initial{-0.1, -0.1, 0.0, 0.0, 0.0};
  CycleOptions options;  // the library's defaults; --noise, --cycles, --rtol, ... bind into it
};

// The limit cycle: the --out switch times, the JSON document (the summary and the noise
// amplitude) or the text summary.
int RunCycle(const CycleArgs& a) {
  ModelOptions mo = a.model;
  mo.surface = "soft";
  const Resolved r = Resolve(mo, GainCase::kPid);
  RequireIdealTorque(r.controller, "cycle");  // the reduced flow: no motor
  const CycleOptions& o = a.options;
  CycleSummary s;
  {
    ProgressBar bar("cycle");
    s = AnalyseCycle(r.model, r.controller, a.initial, o, bar.callback());
  }
  if (!IsOutputRank()) return 0;  // under MPI, rank 0 alone writes
  if (!a.model.out.empty()) {
    CsvTable t({"switch", "tau"}, {fmt::format("wip {} cycle: model {}, nu {:g}, k1 {:g}, k2 {:g}, "
                                               "k3 {:g}, rtol {:g}", LibraryVersion(),
                                               ToString(r.model.preset()), r.model.nu(),
                                               r.controller.gains.k1, r.controller.gains.k2,
                                               r.controller.gains.k3, o.soft.rtol)});
    for (size_t i = 0; i < s.switch_times.size(); ++i) t.AddRow({static_cast<double>(i), s.switch_times[i]});
    t.Write(a.model.out);
  }
  if (a.model.json) {
    json j = Envelope(r, CycleJson(s, o));
    if (r.si) j["si"] = SiBlock(*r.si, r.model, r.controller, s);
    PrintJson(j);
    return 0;
  }
  std::printf("wip cycle: %s\n", s.message.c_str());
  PrintSi(r);
  if (r.si && s.periodic) {
    std::printf("  SI: period %.6g s, half period %.6g s, stick dwell %.6g s, |beta'| <= %.6g rad/s "
                "(%.6g m/s)\n", r.si->Seconds(s.period), r.si->Seconds(s.half_period),
                r.si->Seconds(s.stick_dwell), r.si->RatePerSecond(s.beta_dot.hi),
                r.si->GroundSpeed(s.beta_dot.hi));
  }
  if (s.periodic) {
    std::printf("  first stick entry %.10f, contraction between cycles %.3g\n", s.first_stick_entry,
                s.contraction);
    std::printf("  |alpha| <= %.6g, |alpha'| <= %.6g, |A| <= %.6g, |beta'| <= %.6g\n", s.alpha.hi,
                s.alpha_dot.hi, s.A.hi, s.beta_dot.hi);
  }
  if (o.noise > 0 && s.noise_status == NoiseStatus::kMeasured) {
    std::printf("  noise %g (%d runs): first switch %.6f +- %.3g, period %.6f +- %.3g, wrong way "
                "%.3f\n", o.noise, s.noise_runs, s.switch_time_mean, s.switch_time_std,
                s.period_mean, s.period_std, s.wrong_way_fraction);
  } else if (o.noise > 0) {
    std::printf("  noise %g (%d runs): statistics not computed: %s (%d runs switched, %d half "
                "periods)\n", o.noise, s.noise_runs, std::string(ToString(s.noise_status)).c_str(),
                s.noise_switching_runs, s.noise_half_periods);
  }
  return 0;
}

}  // namespace

void RegisterCycle(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<CycleArgs>();
  CLI::App* sub = AddModelCommand(app, "cycle",
                                 "the stick-slip limit cycle on soft ground (PID)", &args->model);
  sub->add_option("--alpha0", args->initial.alpha)->capture_default_str();
  sub->add_option("--alpha-dot0", args->initial.alpha_dot)->capture_default_str();
  sub->add_option("--beta0", args->initial.beta)->capture_default_str();
  sub->add_option("--beta-dot0", args->initial.beta_dot)->capture_default_str();
  sub->add_option("--A0", args->initial.A)->capture_default_str();
  CycleOptions& o = args->options;
  sub->add_option("--noise", o.noise, fmt::format("kick amplitude on alpha' and beta' every {:g}",
                                                  Kicks{}.interval))
      ->capture_default_str();
  sub->add_option("--seed", o.seed, "seed of the noise runs")
      ->check(SeedRange(4294967295ull))
      ->capture_default_str();
  sub->add_option("--cycles", o.cycles, "full periods to measure")->capture_default_str();
  sub->add_option("--runs", o.noise_runs, "noisy runs")->capture_default_str();
  sub->add_option("--noise-start", o.noise_start)->capture_default_str();
  sub->add_option("--noise-horizon", o.noise_horizon)->capture_default_str();
  sub->add_option("--threads", o.threads, "0 = all cores")->capture_default_str();
  sub->add_option("--rtol", o.soft.rtol)->capture_default_str();
  sub->add_option("--atol", o.soft.atol)->capture_default_str();
  sub->callback([runner, args, sub] {
    RequireUsed(sub, {"--seed", "--runs", "--noise-start", "--noise-horizon"}, args->options.noise != 0.0,
                "with --noise > 0 (the noisy runs)");
    *runner = {[args] { return RunCycle(*args); }, /*distributed=*/true};
  });
}

}  // namespace wip::cli
