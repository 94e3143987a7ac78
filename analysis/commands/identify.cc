// `wip identify`: the model fitted to a robot's logged runs (CLI.md; identify.h).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <system_error>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.h"
#include "common.h"
#include "wip/error.h"
#include "wip/front/json.h"
#include "wip/identify.h"
#include "wip/io.h"
#include "wip/parse.h"

namespace wip::cli {
using namespace front;  // the JSON of every result (wip/front/json.h)
namespace {

struct IdentifyArgs {
  ModelOptions model;
  std::vector<std::string> data;
  std::string fit;
  std::string loss = "squared";
  // As typed, so that a refusal of any form states the range (CLI11's would not).
  std::string segments = "0", max_iterations = "200", lags = "20";
  std::string step = fmt::format("{:g}", IdentifyOptions{}.step),
              significance = fmt::format("{:g}", IdentifyOptions{}.significance);
  IdentifyOptions options;
};

// CLI.md's exit statuses: 2 for bad input; a fit that did not converge (its iteration budget spent,
// or its residuals not evaluable) prints its result, JSON included, and exits 3.
constexpr int kNotConverged = 3;

// `text` as an integer in [lo, hi] (parse.h's form: no blank); a refusal, of a
// non-integer too, states `allowed`.
int WholeIn(const std::string& field, const std::string& text, long lo, long hi, const std::string& allowed) {
  long v = 0;
  bool integer = !text.empty();
  if (integer) {
    try {
      v = ParseInteger(field, text);
    } catch (const invalid_argument&) {
      integer = false;
    }
  }
  if (!integer || v < lo || v > hi) {
    throw invalid_argument(field, fmt::format("{} = '{}' is {}: allowed {}", field, text,
                                              integer ? "out of range" : "not an integer", allowed));
  }
  return static_cast<int>(v);
}

// A real option as typed (parse.h's form), refused with its range `allowed`; the value's domain is
// judged by IdentifyOptions::Validate, which states the same range.
double RealOf(const std::string& field, const std::string& text, const std::string& allowed) {
  try {
    const double v = ParseReal(field, text);
    if (std::isfinite(v)) return v;
  } catch (const invalid_argument&) {
  }
  throw invalid_argument(field, fmt::format("{} = '{}' is not a finite number: allowed {}", field, text, allowed));
}

// The options as typed into IdentifyOptions, their ranges in every refusal.
void ReadCounts(IdentifyArgs* a) {
  a->options.segments = WholeIn("segments", a->segments, 0, 100000,
                                "0 (one per 50 samples, at most 32) or an integer in [1, 100000]");
  a->options.step = RealOf("step", a->step, "(0, 1]");
  a->options.significance = RealOf("significance", a->significance, "(0, 0.5)");
  a->options.max_iterations = WholeIn("max_iterations", a->max_iterations, 1, 10000, "an integer in [1, 10000]");
  a->options.lags = WholeIn("lags", a->lags, 1, 200, "an integer in [1, 200]");
}

// An output that is also an input (the same file, however named: links, ./, ..) is refused, so
// that --out never overwrites a log or the robot file.
void RefuseOutputOverInput(const IdentifyArgs& a) {
  if (a.model.out.empty()) return;
  std::vector<std::pair<std::string, std::string>> inputs;
  for (const std::string& d : a.data) inputs.push_back({"--data", d});
  if (!a.model.params_file.empty()) inputs.push_back({"--params", a.model.params_file});
  for (const auto& [option, path] : inputs) {
    std::error_code ec;
    if (std::filesystem::equivalent(a.model.out, path, ec) && !ec) {
      throw invalid_argument("out", fmt::format("out = {} is the same file as {} {}: allowed an output "
                                                "that is not an input", a.model.out, option, path));
    }
  }
}

// The residual table: the log (1, 2, ...), its own time (t in s or tau), model - data of alpha and
// beta in rad, and the robust loss's weight of the sample.
void WriteResiduals(const IdentifyArgs& a, const Resolved& r, const std::vector<RunLog>& raw,
                    const IdentifySummary& result) {
  const bool seconds = !raw.front().dimensionless;
  CsvTable t({"log", seconds ? "t" : "tau", "alpha_residual", "beta_residual", "weight"},
             {CommandProvenance(r, "identify") + fmt::format(" fit {} loss {}", a.fit, a.loss)});
  // A residual that is not finite (a failed fit) is written as none (README "Limits"), not nan.
  const auto cell = [](double v) { return std::isfinite(v) ? FormatNumber(v) : std::string(kNone); };
  for (const ResidualRow& row : result.residuals) {  // the time in the logs' own units (InLogUnits)
    t.AddTextRow({FormatNumber(row.log + 1), FormatNumber(row.time), cell(row.alpha), cell(row.beta),
                  cell(row.weight)});
  }
  t.Write(a.model.out);
}

int RunIdentify(IdentifyArgs a) {
  RefuseOutputOverInput(a);
  const Resolved r = Resolve(a.model, GainCase::kPhasePlane);
  RequireIdealTorque(r.controller, "identify");  // its fits assume an ideal torque source
  ReadCounts(&a);
  a.options.fit = ParseFitList(a.fit);
  a.options.loss = ParseFitLoss(a.loss);
  a.options.Validate();
  if (r.si) UseRobotUnits(*r.si, &a.options);
  // Every log is read and checked before any work.
  std::vector<RunLog> raw;
  for (const std::string& path : a.data) raw.push_back(ReadRunLog(path));
  const SiUnits* units = r.si ? &*r.si : nullptr;
  const std::vector<RunLog> logs = ToDimensionless(raw, units);
  const IdentifySummary result =
      InLogUnits(Identify(r.model, r.controller, logs, a.options), units, !raw.front().dimensionless);
  if (!a.model.out.empty()) WriteResiduals(a, r, raw, result);
  const ModelAndController fitted{*result.model, result.controller, r.si, r.digital};
  if (a.model.json) {
    json j = Envelope(fitted, IdentifyJson(result, a.fit, a.loss));
    if (r.si) j["si"] = IdentifySiBlock(*r.si, fitted.model, fitted.controller, result);
    PrintJson(j);
    return result.converged() ? 0 : kNotConverged;
  }
  std::printf("wip identify: model %s on %s ground, %zu log(s), fit %s, loss %s\n",
              std::string(ToString(r.model.preset())).c_str(),
              std::string(SurfaceName(r.model.surface())).c_str(), logs.size(), a.fit.c_str(),
              a.loss.c_str());
  std::printf("  %s after %d iterations (%d segment(s) per log, %.3f s)\n",
              std::string(ToString(result.termination)).c_str(), result.iterations, result.segments,
              result.seconds);
  const json si = r.si ? SiJson(*r.si, result) : json::object();
  for (const Estimate& e : result.estimates) {
    if (e.std) {
      std::printf("  %-14s = %.10g +- %.3g\n", e.name.c_str(), e.value, *e.std);
    } else {
      std::printf("  %-14s = %.10g (no std)\n", e.name.c_str(), e.value);
    }
  }
  for (const auto& [name, v] : si.items()) {
    std::printf("  SI %-22s = %.6g +- %s\n", name.c_str(), v["value"].get<double>(),
                v["std"].is_null() ? "?" : fmt::format("{:.3g}", v["std"].get<double>()).c_str());
  }
  for (const SignalRms& s : result.residual_rms) {
    const std::string rms = s.rms ? fmt::format("{:.4g}", *s.rms) : "none (not finite)";
    std::printf("  residual rms %-9s = %s\n", s.signal.c_str(), rms.c_str());
  }
  const Whiteness& w = result.whiteness;
  if (w.p_value && w.statistic) {
    std::printf("  whiteness: %s (Ljung-Box Q = %.4g over %d lags, p = %.3g, worst %s)\n",
                w.passed ? "passed" : "FAILED", *w.statistic, w.lags, *w.p_value, w.worst.c_str());
  } else {
    std::printf("  whiteness: not tested (the residuals are not finite)\n");
  }
  if (r.si) PrintSi(fitted);
  for (const std::string& w : result.warnings) std::printf("  warning: %s\n", w.c_str());
  if (!a.model.out.empty()) std::printf("  residuals: %s\n", a.model.out.c_str());
  return result.converged() ? 0 : kNotConverged;
}

}  // namespace

void RegisterIdentify(CLI::App& app, Runner* runner) {
  auto args = std::make_shared<IdentifyArgs>();
  CLI::App* sub = AddModelCommand(
      app, "identify", "fit the model to logged runs (Ceres multiple shooting, covariance, whiteness)",
      &args->model);
  sub->add_option("--data", args->data,
                  "a CSV log: t (s) or tau, alpha, beta (rad), optional alpha_dot, beta_dot, torque; "
                  "repeat for several")
      ->required();
  sub->add_option("--fit", args->fit,
                  "what to estimate, comma-separated: zeta, rho, nu, motor_gain, k1, k2, k3, h0, "
                  "initial_state")
      ->required();
  sub->add_option("--loss", args->loss, "squared, huber or cauchy (robust, in sigma units)");
  sub->add_option("--segments", args->segments,
                  "shooting segments per log (0: one per 50 samples, at most 32), [0, 100000]");
  sub->add_option("--step", args->step, "largest Runge-Kutta 4 step in tau, (0, 1]");
  sub->add_option("--max-iterations", args->max_iterations, "per Ceres solve, [1, 10000]");
  sub->add_option("--significance", args->significance, "of the whiteness test, (0, 0.5)");
  sub->add_option("--lags", args->lags, "autocorrelation lags of the whiteness test, [1, 200]");
  sub->callback([runner, args] {
    *runner = {[args] { return RunIdentify(*args); }, /*distributed=*/false};
  });
}

}  // namespace wip::cli
