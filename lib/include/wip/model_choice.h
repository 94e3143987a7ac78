// The model options every analysis takes (CLI.md's model options, the Python keywords): a preset on
// a ground with its parameter, the gains and the limits, as given by name; Resolve turns them into a
// Model and a Controller by the library's rules, the same for the command line and for Python.
#pragma once

#include <optional>
#include <string>

#include "wip/control.h"
#include "wip/model.h"
#include "wip/parameter.h"
#include "wip/si.h"

namespace wip {

// The zeta and rho of the paper's figures, where neither they nor a robot file is given.
inline constexpr double kDefaultZeta = 10.0;
inline constexpr double kDefaultRho = 0.2;

struct ModelChoice {
  // kDefaultZeta, kDefaultRho where not given; a robot file sets them, and refuses them beside it.
  std::optional<double> zeta, rho;
  // A preset name (kPresetNames); empty: "physical" with a robot file (params_file), else "paper".
  std::string model;
  std::string surface = "flat";     // a ground name (kSurfaceKindNames)
  std::optional<double> eps;        // only on an incline; 0 where not given
  std::optional<double> nu;         // only on soft ground; kDefaultNu where not given
  std::string curve;                // only on a curve, and needed there: bumps:AMP,WAVENUMBER
  std::optional<double> k1, k2, k3;  // DefaultGains(gain case, ground) where not given
  double h0 = 0.0;
  std::string params_file;          // a robot file (robot_file.h): zeta, rho, limits and SI gains
  std::optional<double> torque_limit, wheel_speed_limit;  // over a robot file's
  DigitalChoice digital;            // over a robot file's (Resolve says how); see Resolve for its readers
};

// The rolling resistance of soft ground where none is given (the paper's nu, section 6).
inline constexpr double kDefaultNu = 0.1;

struct ModelAndController {
  Model model;
  Controller controller;
  std::optional<SiUnits> si;  // the robot file's units under the model's preset, where one is given
  DigitalChoice digital;      // choice.digital over the robot file's (Resolve)
};

// The preset `choice` names, or its default (ModelChoice::model).
Preset PresetOf(const ModelChoice& choice);

// The model and controller `choice` names, with the robot file's SI units (`si`) where one is given.
// With a robot file, the gains its [controller] gives in SI are converted with the preset's units
// (si.h) where k1, k2, k3 are not given, and a zeta or rho beside it is refused, not ignored ("zeta
// is given but params sets zeta from the robot file: allowed one of them ..."). The digital
// controller follows the gains' rule: each setting given in `choice.digital` wins over the file's,
// and the file's (its times converted with its time unit, tau = t / sqrt(l/g)) fill the rest; the
// delay is one setting, so a delay or delay_fraction given replaces both of the file's delay_s and
// delay_fraction. `wip digital`, `wip simulate` (the hybrid loop, simulation.h), `wip basin` (the
// ensemble under sampling), `wip map`, `wip sweep` and `wip margins` read it, and their Python
// functions (DigitalOverRobotFile): the other analyses run the continuous law and ignore it. An option the chosen ground does not use is refused rather than ignored ("eps is
// given but surface = 'flat' does not use it: allowed only with surface = 'incline'"); every value
// is validated by the library (wip::invalid_argument naming it).
ModelAndController Resolve(const ModelChoice& choice, GainCase gain_case);

// Resolve's rule for the digital controller alone: `given` over the robot file's at `path` (its
// times in tau with its time unit), for a face that resolves the model apart (wip.digital).
DigitalChoice DigitalOverRobotFile(const DigitalChoice& given, const std::string& path);

// The controller `choice` names for a model already built (its ground decides the default gains):
// the gains and limits of `choice`; its model fields are not read.
Controller ResolveController(const ModelChoice& choice, const Model& model, GainCase gain_case);

// "Option X is used only on ground Y" (CLI.md), a function of the request: an analysis' option
// given where the model's ground does not use it is refused, naming it, not ignored. The messages
// name the fields they mention (field_mention.h): each face spells its own. (Simulate's are
// simulation.h's RequireSimulateOptionsUsed, beside RequireSoftGround.)

// Equilibria: `branch` (0: not given, both) is -1 or +1, and is used on soft ground only ("branch
// is given but surface flat does not use it: allowed only with surface soft").
void RequireEquilibriaOptionsUsed(const Model& model, int branch);

}  // namespace wip
