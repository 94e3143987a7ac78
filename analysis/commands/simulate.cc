// `wip simulate`: one trajectory, its events and its cost (CLI.md).
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "wip/enum_names.h"
#include "wip/front/json.h"
#include "wip/digital_controller.h"
#include "wip/io.h"
#include "wip/model.h"
#include "wip/simulate.h"
#include "wip/simulation.h"
#include "wip/soft_simulate.h"
#include "wip/version.h"

namespace wip::cli {
using namespace front;  // the JSON of every result (wip/front/json.h)
namespace {

// Each option set's trajectory spacing with --out when --dt-out is not given (CLI.md); without
// --out the library's default, which records no trajectory.
constexpr double kOutSpacing = 0.01, kSoftOutSpacing = 0.1;

struct SimulateArgs {
  ModelOptions model;
  State initial{0.5, 0.0, 0.0, 0.0, 0.0};
  // The library's request (simulation.h) with its defaults: the options bind here, and the
  // library chooses the integrator, the method and what the ground uses.
  SimulationRequest request;
  std::string method{ToString(request.rigid.method)}, equations{ToString(request.rigid.equations)};
  bool method_given = false;  // else the ground's default method (the library's)
  std::optional<double> dt_out;
  std::vector<std::string> given;  // the ground-bound options given, by field (SimulateChoice)
};

// The --out table's columns: tau, the state and the mode (+1 off soft ground), and under the
// sampled loop (T > 0) the held command; its format follows the file's extension (io.h
// TableWriter: .npy, else CSV). A is the plant's integral of alpha (simulation.h SimulateSampled).
std::vector<std::string> TrajectoryColumns(bool sampled) {
  std::vector<std::string> c = {"tau", "alpha", "alpha_dot", "beta", "beta_dot", "A", "mode"};
  if (sampled) c.push_back("command");
  return c;
}

void AddSample(TableWriter* table, const Sample& p, int mode, const double* command = nullptr) {
  const double row[] = {p.tau,        p.state.alpha, p.state.alpha_dot,       p.state.beta,
                        p.state.beta_dot, p.state.A, static_cast<double>(mode),
                        command ? *command : 0.0};
  table->AddRow(row);  // the table's columns: the first 7 without a command
}

// With a robot file, the SI lines of the text summary: the units and gains, the final state.
void PrintSiFinal(const Resolved& r, double tau, const State& x) {
  if (!r.si) return;
  PrintSi(r);
  const SiUnits& si = *r.si;
  std::printf("  SI final: t = %.6g s  alpha = %.6g rad  d alpha/dt = %.6g rad/s  "
              "d beta/dt = %.6g rad/s  ground speed %.6g m/s\n", si.Seconds(tau), x.alpha,
              si.RatePerSecond(x.alpha_dot), si.RatePerSecond(x.beta_dot), si.GroundSpeed(x.beta_dot));
}

// OutHeader's model, ground, method and tolerances.
std::string OutHead(const Resolved& r, const SimulationPlan& plan) {
  if (const auto* o = std::get_if<SoftOptions>(&plan.options)) {
    return fmt::format("wip {} simulate: model {}, surface soft, nu {:g}, method {}, rtol {:g}, "
                       "atol {:g}, step {:g}", LibraryVersion(), ToString(r.model.preset()),
                       r.model.nu(), ToString(o->method), o->rtol, o->atol, o->step);
  }
  const SimulateOptions& o = std::get<SimulateOptions>(plan.options);
  return fmt::format("wip {} simulate: model {}, surface {}, method {}, rtol {:g}, atol {:g}",
                     LibraryVersion(), ToString(r.model.preset()), SurfaceName(r.model.surface()),
                     ToString(o.method), o.rtol, o.atol);
}

// The --out table's header: the run's model, ground, method and tolerances, and the sampled
// loop's period and delay where T > 0.
std::string OutHeader(const Resolved& r, const SimulationPlan& plan) {
  const DigitalController& d = plan.digital;
  const std::string sampled = d.continuous() ? "" : fmt::format(", sample period {:g}, delay {:g}",
                                                                d.sample_period, d.Delay());
  return OutHead(r, plan) + sampled;
}

// Under the sampled loop, its settings (the --json echo's "controller").
void PrintSampled(const Resolved& r) {
  const DigitalController d = DigitalController::Of(r.digital);
  if (d.continuous()) return;
  std::printf("  sampled loop: T = %g, D = %g, derivative %s, filter %g, anti-windup %s\n",
              d.sample_period, d.Delay(), std::string(ToString(d.derivative)).c_str(),
              d.derivative_filter, std::string(ToString(d.anti_windup)).c_str());
}

// The text summary of a run on soft ground, with at most 12 events.
void PrintSoft(const Resolved& r, const SoftOptions& o, const SoftSummary& s) {
  std::printf("wip simulate: model %s on soft ground (nu = %g), method %s, k1 = %g, k2 = %g, k3 = %g\n",
              std::string(ToString(r.model.preset())).c_str(), r.model.nu(),
              std::string(ToString(o.method)).c_str(), r.controller.gains.k1, r.controller.gains.k2,
              r.controller.gains.k3);
  std::printf("  %s\n", s.message.c_str());
  PrintSampled(r);
  std::printf("  final: tau = %.10g  alpha = %.12g  alpha' = %.12g  beta = %.12g  beta' = %.12g  "
              "A = %.12g  mode %+d\n", s.tau_final, s.final.alpha, s.final.alpha_dot, s.final.beta,
              s.final.beta_dot, s.final.A, s.final_mode);
  PrintSiFinal(r, s.tau_final, s.final);
  size_t shown = 0;
  for (const Event& e : s.events) {
    if (++shown > 12) {
      std::printf("  ... %zu more events (--json lists all)\n", s.events.size() - 12);
      break;
    }
    std::printf("  event %-6s at tau = %.10f -> mode %+d\n", std::string(ToString(e.kind)).c_str(),
                e.tau, e.mode_after);
  }
}

// The text summary of a run off soft ground, with every event.
void PrintRigid(const Resolved& r, const std::string& out, const SimulateSummary& s) {
  std::printf("wip simulate: model %s on %s ground, k1 = %g, k2 = %g, k3 = %g, h0 = %g\n",
              std::string(ToString(r.model.preset())).c_str(),
              std::string(SurfaceName(r.model.surface())).c_str(), r.controller.gains.k1,
              r.controller.gains.k2, r.controller.gains.k3, r.controller.gains.h0);
  std::printf("  %s\n", s.BriefReport().c_str());
  PrintSampled(r);
  std::printf("  final: tau = %.10g  alpha = %.12g  alpha' = %.12g  beta = %.12g  "
              "beta' = %.12g  A = %.12g\n", s.tau_final, s.final.alpha, s.final.alpha_dot,
              s.final.beta, s.final.beta_dot, s.final.A);
  PrintSiFinal(r, s.tau_final, s.final);
  for (const Event& e : s.events) {
    std::printf("  event %-11s at tau = %.10g  alpha = %.8g  alpha' = %.8g\n",
                std::string(ToString(e.kind)).c_str(), e.tau, e.state.alpha, e.state.alpha_dot);
  }
  if (!out.empty()) std::printf("  trajectory: %s\n", out.c_str());
}

// One run: the options bound into the library's request, which plans it (the integrator of the
// model's ground, validated before the output file is opened) and runs it; then the --out table,
// the JSON document or the text summary.
int Run(const SimulateArgs& a) {
  const Resolved r = Resolve(a.model, GainCase::kPhasePlane);
  SimulationRequest q = a.request;
  q.digital = DigitalController::Of(r.digital);
  const bool sampled = !q.digital.continuous();
  if (a.method_given) q.method = a.method;
  q.equations = a.equations;
  q.given = a.given;
  const bool out = !a.model.out.empty();
  q.rigid.dt_out = a.dt_out.value_or(out ? kOutSpacing : q.rigid.dt_out);
  q.soft.dt_out = a.dt_out.value_or(out ? kSoftOutSpacing : q.soft.dt_out);
  // The trajectory streams to the file's temporary as it is produced (constant memory); the file
  // appears, by rename, only once the run is whole.
  std::unique_ptr<TableWriter> table;
  std::pair<Sample, int> pending{};  // a sample waiting for its held command (sampled loop)
  if (out && sampled) {
    q.on_sample = [&pending](const Sample& p, int mode) { pending = {p, mode}; };
    q.on_command = [&](double u) { AddSample(table.get(), pending.first, pending.second, &u); };
  } else if (out) {
    q.on_sample = [&table](const Sample& p, int mode) { AddSample(table.get(), p, mode); };
  }
  const SimulationPlan plan = PlanSimulation(r.model, q);
  if (out) {
    table = std::make_unique<TableWriter>(a.model.out, TrajectoryColumns(sampled),
                                          std::vector<std::string>{OutHeader(r, plan)});
  }
  const SimulationResult result = RunSimulation(r.model, r.controller, a.initial, plan);
  if (table) table->Commit();
  if (a.model.json) {
    json j = SimulateDocument(r, result, plan);
    if (r.si) j["si"] = SiBlock(*r.si, r.model, r.controller, result);
    std::printf("%s\n", j.dump(1).c_str());
  } else if (const auto* s = std::get_if<SoftSummary>(&result.summary)) {
    PrintSoft(r, std::get<SoftOptions>(plan.options), *s);
  } else {
    PrintRigid(r, a.model.out, std::get<SimulateSummary>(result.summary));
  }
  return 0;
}

}  // namespace

void RegisterSimulate(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* sub = AddModelCommand(app, "simulate",
                                 "integrate one trajectory of the controlled WIP", &args->model);
  sub->add_option("--alpha0", args->initial.alpha, "initial tilt alpha")->capture_default_str();
  sub->add_option("--alpha-dot0", args->initial.alpha_dot, "initial alpha'")->capture_default_str();
  sub->add_option("--beta0", args->initial.beta, "initial wheel angle beta");
  sub->add_option("--beta-dot0", args->initial.beta_dot, "initial beta'");
  sub->add_option("--A0", args->initial.A, "initial integral state A");
  AddControllerOptions(sub, &args->model);
  SimulationRequest& o = args->request;
  sub->add_option("--tau", o.tau_end, "end time in tau = sqrt(g/l) t")->capture_default_str();
  sub->add_option("--dt-out", args->dt_out,
                  fmt::format("trajectory spacing (default {:g} with --out)", kOutSpacing));
  sub->add_option("--method", args->method,
                  AllowedNames(kMethodNames, " | ") + "; on soft ground " +
                      AllowedNames(kSoftMethodNames, " | "))
      ->capture_default_str()
      ->each([args](const std::string&) { args->method_given = true; });
  sub->add_option("--equations", args->equations, "full (2-DOF) | reduced (straight paths)")
      ->capture_default_str();
  sub->add_option("--rtol", o.rtol, "relative tolerance")->capture_default_str();
  sub->add_option("--atol", o.atol, "absolute tolerance")->capture_default_str();
  sub->add_option("--step", o.step, "fixed step (rk4), initial step (adaptive)")
      ->capture_default_str();
  sub->add_option("--fall-angle", o.fall_angle, "the run ends when |alpha| reaches it")
      ->capture_default_str();
  sub->add_option("--caught-radius", o.rigid.caught_radius, "radius of the catch ball")
      ->capture_default_str();
  sub->add_flag("--stop-when-caught", o.rigid.stop_when_caught, "end the run when caught");
  sub->add_option("--threshold", o.threshold, "NAME:VALUE[:up|down]: stop when crossed");
  sub->add_option("--delta", o.soft.delta, "tanh regularisation width (soft)")
      ->capture_default_str();
  sub->add_option("--noise", o.noise, fmt::format("kicks noise*U(-1,1) on alpha' and beta' "
                                                  "every {:g} (soft)", Kicks{}.interval));
  sub->add_option("--seed", o.seed, "seed of the kicks")->check(SeedRange(4294967295ull));
  sub->callback([runner, args, sub] {
    for (const char* field : {"delta", "seed", "equations", "caught_radius", "stop_when_caught",
                              "threshold"}) {
      if (sub->count(OptionName(field)) > 0) args->given.push_back(field);
    }
    *runner = {[args] { return Run(*args); }, /*distributed=*/false};
  });
}

}  // namespace wip::cli
