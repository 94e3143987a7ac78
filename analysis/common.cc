#include "common.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <fmt/format.h>

#include "wip/digital.h"
#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/io.h"
#include "wip/robot_file.h"

namespace wip::cli {

void AddModelOptions(CLI::App* app, ModelOptions* o) {
  app->add_option("--zeta", o->zeta, "zeta = m/M, pendulum mass over wheel-rim mass, > 0")
      ->default_str(fmt::format("{:g}", kDefaultZeta));
  app->add_option("--rho", o->rho, "rho = r/l, wheel radius over pendulum length, > 0")
      ->default_str(fmt::format("{:g}", kDefaultRho));
  app->add_option("--model", o->model,
                  "paper (model P, the paper's system) | physical (model A, mu = 2Mrgh) | "
                  "physical-l (model B, mu = 2Mlgh); default physical with --params, else paper");
  app->add_option("--surface", o->surface, AllowedNames(kSurfaceKindNames, " | "))->capture_default_str();
  app->add_option("--eps", o->eps, "incline angle in radians, |eps| < pi/2 (incline; default 0)");
  app->add_option("--nu", o->nu, fmt::format("rolling-resistance torque in units of M g r, in [0, 100] (soft; "
                              "default {:g})", kDefaultNu));
  app->add_option("--curve", o->curve, "bumps:AMP,WAVENUMBER, z(beta) = AMP sin(WAVENUMBER beta)");
  app->add_option("--k1", o->k1, "proportional gain of h = k1 alpha + k2 alpha' + k3 A");
  app->add_option("--k2", o->k2, "derivative gain");
  app->add_option("--k3", o->k3, "integral gain");
  app->add_option("--h0", o->h0, "constant torque added to h")->capture_default_str();
  app->add_option("--params", o->params_file, "physical robot (TOML, SI: [robot], optional [controller] kp, kd, ki "
                  "and the digital controller's sample_period_s, delay_s, ...); sets zeta, rho (not with --zeta, "
                  "--rho); adds the SI quantities to the output");
  app->add_option("--torque-limit", o->torque_limit, "saturation |h| <= LIMIT (dimensionless)");
  app->add_option("--wheel-speed-limit", o->wheel_speed_limit,
                  "|beta'| limit (dimensionless); a run ends with a motor_limit event");
  app->add_flag("--json", o->json, "print one JSON document instead of the summary");
  app->add_option("--out", o->out, "write the table as CSV");
}

CLI::App* AddModelCommand(CLI::App& app, const std::string& name, const std::string& help,
                          ModelOptions* model) {
  CLI::App* sub = app.add_subcommand(name, help);
  AddModelOptions(sub, model);
  return sub;
}

void RequireUsed(const CLI::App* sub, const std::vector<std::string>& options, bool used,
                 const std::string& when) {
  if (used) return;
  for (const std::string& option : options) {
    if (sub->count(option) > 0) {
      throw invalid_argument(option.substr(2), fmt::format("{} is given but has no effect here: "
                                                           "allowed only {}", option.substr(2), when));
    }
  }
}

CLI::Validator SeedRange(unsigned long long max) {
  return CLI::Validator(
      [max](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.size() <= 20 &&
                            text.find_first_not_of("0123456789") == std::string::npos;
        if (digits && (text.size() < 20 || text <= "18446744073709551615") &&
            std::stoull(text) <= max) {
          return "";
        }
        return fmt::format("seed = '{}' is out of range: allowed a whole number in [0, {}]", text, max);
      },
      "SEED");
}

void AddControllerOptions(CLI::App* sub, ModelOptions* model) {
  DigitalChoice& c = model->digital;
  sub->add_option("--sample-period", c.sample_period,
                  "sample period T (tau units), 0 = continuous (default: a robot file's, or 0)");
  sub->add_option("--delay", c.delay, "delay D >= 0 of each command (tau units), also > T");
  sub->add_option("--delay-fraction", c.delay_fraction, "the delay as a fraction R of T (D = R T)");
  sub->add_option("--derivative", model->derivative_name,
                  AllowedNames(kDerivativeSourceNames, " | ") + " (default: gyro)");
  sub->add_option("--derivative-filter", c.derivative_filter,
                  "time constant TF >= 0 of the derivative's low-pass (tau units; default 0)");
  sub->add_option("--anti-windup", model->anti_windup_name,
                  AllowedNames(kAntiWindupNames, " | ") + " (default: none)");
}

Resolved Resolve(const ModelOptions& o, GainCase gain_case) {
  ModelOptions given = o;
  DigitalChoice& d = given.digital;
  if (o.derivative_name) d.derivative = ValueIn(kDerivativeSourceNames, "derivative", *o.derivative_name);
  if (o.anti_windup_name) d.anti_windup = ValueIn(kAntiWindupNames, "anti_windup", *o.anti_windup_name);
  // Before the model: a bad controller value given is named first (the defaults, T = 0, refuse
  // nothing that a robot file's T would allow).
  DigitalController::Of(d).Validate();
  if (!o.out.empty()) RequireWritableFile("out", o.out);  // judged before any work
  return wip::Resolve(given, gain_case);  // the library's rules (model_choice.h)
}

std::string CommandProvenance(const Resolved& r, const std::string& command) {
  const auto& g = r.controller.gains;
  return fmt::format("wip {} {}: model {}, surface {}, zeta {:g}, rho {:g}, eps {:g}, nu {:g}, k1 {:g}, "
                     "k2 {:g}, k3 {:g}, h0 {:g}", LibraryVersion(), command,
                     ToString(r.model.preset()),
                     SurfaceName(r.model.surface()), r.model.zeta(), r.model.rho(), r.model.eps(),
                     r.model.nu(), g.k1, g.k2, g.k3, g.h0);
}

std::string SampledProvenance(const DigitalController& d) {
  if (d.continuous()) return {};
  return fmt::format(", sample period {:g}, delay {:g}, derivative {}, derivative filter {:g}, "
                     "anti-windup {}", d.sample_period, d.Delay(), ToString(d.derivative),
                     d.derivative_filter, ToString(d.anti_windup));
}

void PrintSi(const Resolved& r) {
  if (!r.si || !IsOutputRank()) return;
  const SiUnits& si = *r.si;
  const Gains& g = r.controller.gains;
  std::printf("  SI (%s%s): T = sqrt(l/g) = %.6g s, U = %s = %.6g N·m\n",
              std::string(ToString(si.preset())).c_str(),
              si.physical() ? "" : ", not physical: no action-reaction torque",
              si.time_scale(), TorqueScaleOf(si.preset()) == TorqueScale::kWheelRadius ? "2 M r g"
                                                                                       : "2 M l g",
              si.torque_unit());
  std::printf("  SI gains: Kp = %.6g N·m/rad, Kd = %.6g N·m·s/rad, Ki = %.6g N·m/(rad·s), "
              "mu0 = %.6g N·m\n", si.Kp(g.k1), si.Kd(g.k2), si.Ki(g.k3), si.Torque(g.h0));
  const Controller& c = r.controller;
  if (c.torque_limit || c.wheel_speed_limit) {
    std::printf("  SI limits: torque %s, wheel speed %s\n",
                c.torque_limit ? fmt::format("{:.6g} N·m", si.Torque(*c.torque_limit)).c_str() : "none",
                c.wheel_speed_limit ? fmt::format("{:.6g} rad/s ({:.6g} m/s)",
                                                  si.RatePerSecond(*c.wheel_speed_limit),
                                                  si.GroundSpeed(*c.wheel_speed_limit)).c_str()
                                    : "none");
  }
  if (std::holds_alternative<Soft>(r.model.surface())) {
    std::printf("  SI rolling resistance: nu M g r = %.6g N·m\n", si.RollingResistance(r.model.nu()));
  }
  if (c.motor && c.motor->si) {
    const SiMotor& m = *c.motor->si;
    std::printf("  SI motor: kt = %.6g N·m/A, R = %.6g ohm, ke = %.6g V·s/rad, gear %.6g, supply "
                "%.6g V, back-EMF compensation %s; stall torque %.6g N·m (h_s = %.6g), no-load "
                "speed %.6g rad/s (c_m = %.6g)\n",
                m.torque_constant, m.resistance, m.back_emf, m.gear_ratio, m.supply_voltage,
                m.compensation ? "on" : "off", m.StallTorque(), c.motor->stall_torque,
                m.NoLoadSpeed(), c.motor->damping);
  }
}

std::string OptionName(const std::string& field) {
  // Library fields whose option is spelled otherwise.
  if (field == "noise_runs") return "--runs";
  if (field == "motor") return "--params";  // a robot file's [motor]: no option of its own
  std::string name = field.substr(0, field.find(' '));
  for (char& ch : name) {
    if (ch == '_') ch = '-';
  }
  return "--" + name;
}

std::string MentionText(const Mention& mention) {
  if (mention.kind == Mention::Kind::kAnalysis) return "wip " + mention.name;
  if (mention.kind == Mention::Kind::kJoin) return " ";  // options given together
  return AsFlagText(OptionName(mention.name), mention);
}

std::string LibraryMessage(const invalid_argument& error) { return SpelledMessage(error, MentionText); }

namespace {
bool output_rank = true;
}  // namespace

bool IsOutputRank() { return output_rank; }
void SetOutputRank(bool output) { output_rank = output; }

void PrintError(const std::string& message) {
  if (!output_rank) return;
  std::string line = message;
  for (char& ch : line) {
    if (ch == '\n') ch = ' ';
  }
  std::fprintf(stderr, "wip: error: %s\n", line.c_str());
}

int FlushedStatus(int status) {
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  const int error = errno;
  if (flushed && !std::ferror(stdout)) return status;
  PrintError(std::string("cannot write the standard output") +
             (error != 0 ? std::string(": ") + std::strerror(error) : std::string()));
  return status == 0 ? 1 : status;
}

namespace {
bool launcher_terminal = false;
}  // namespace

bool StderrIsTerminal() { return launcher_terminal || ::isatty(STDERR_FILENO) != 0; }
void SetLauncherTerminal(bool terminal) { launcher_terminal = terminal; }

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)), enabled_(StderrIsTerminal() && IsOutputRank()) {}

ProgressBar::~ProgressBar() {
  if (drawn_) std::fprintf(stderr, "\n");
}

void ProgressBar::operator()(size_t done, size_t total) {
  if (!enabled_ || total == 0) return;
  const int width = 30;
  const double f = static_cast<double>(done) / static_cast<double>(total);
  const int filled = static_cast<int>(f * width + 0.5);
  std::fprintf(stderr, "\r%s [%s%s] %3d%% %zu/%zu", label_.c_str(), std::string(filled, '#').c_str(),
               std::string(width - filled, ' ').c_str(), static_cast<int>(100 * f + 0.5), done,
               total);
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace wip::cli
