// wip.Model, wip.Controller and the CLI's model options resolved into them by the library's one
// Resolve (model_choice.h), with the options' names spelled '-' -> '_'.
#include <tuple>
#include <vector>

#include <fmt/format.h>

#include "bindings.h"

#include "wip/control.h"
#include "wip/equilibria.h"
#include "wip/error.h"
#include "wip/front/json.h"
#include "wip/model.h"
#include "wip/model_choice.h"
#include "wip/parameter.h"

namespace wip::python {

namespace {

// The library's model options (model_choice.h) from the keywords; `model` a name or a wip.Preset.
ModelChoice ChoiceOf(std::optional<double> zeta, std::optional<double> rho, const py::handle& model, const std::string& surface,
                     std::optional<double> eps, std::optional<double> nu,
                     std::optional<std::string> curve, std::optional<std::string> params) {
  ModelChoice c;
  c.zeta = zeta;
  c.rho = rho;
  c.model = py::isinstance<py::str>(model) ? model.cast<std::string>()
                                           : std::string(ToString(model.cast<Preset>()));
  c.surface = surface;
  c.eps = eps;
  c.nu = nu;
  c.curve = curve.value_or("");
  c.params_file = params.value_or("");
  return c;
}

// The controller keywords into `c`: the gains (None: the analysis' default) and the limits.
void SetControl(ModelChoice* c, std::optional<double> k1, std::optional<double> k2,
                std::optional<double> k3, double h0, std::optional<double> torque_limit,
                std::optional<double> wheel_speed_limit) {
  c->k1 = k1;
  c->k2 = k2;
  c->k3 = k3;
  c->h0 = h0;
  c->torque_limit = torque_limit;
  c->wheel_speed_limit = wheel_speed_limit;
}

// (Model, Controller, SiUnits or None) from the CLI's model options; `gain_case` "phase_plane" or
// "pid" decides the gains not given, as the CLI's subcommands do (simulate, equilibria, separatrix,
// basin, sweep: phase_plane; rh, map, tune, cycle: pid). The library's Resolve, as the CLI's; the
// SI units are the robot file's, read once.
std::tuple<Model, Controller, std::optional<SiUnits>> ResolveTriple(
    std::optional<double> zeta, std::optional<double> rho, const py::handle& model,
    const std::string& surface, std::optional<double> eps, std::optional<double> nu,
    std::optional<std::string> curve, std::optional<double> k1, std::optional<double> k2,
    std::optional<double> k3, double h0, std::optional<std::string> params,
    std::optional<double> torque_limit, std::optional<double> wheel_speed_limit,
    const std::string& gain_case) {
  ModelChoice c = ChoiceOf(zeta, rho, model, surface, eps, nu, std::move(curve), std::move(params));
  SetControl(&c, k1, k2, k3, h0, torque_limit, wheel_speed_limit);
  ModelAndController r = Resolve(c, ValueIn(kGainCaseNames, "gain_case", gain_case));
  return {std::move(r.model), r.controller, r.si};
}

// The CLI's model echo without the gains, and the gains with the limits (front's two halves of it).
py::dict ModelDict(const Model& m) { return JsonDict(front::ToJson(m)); }
py::dict ControllerDict(const Controller& c) { return JsonDict(front::ToJson(c)); }

}  // namespace

void BindModel(py::module_& m) {
  py::class_<Model>(m, "Model", "The model: a preset on a ground with zeta = m/M and rho = r/l")
      .def(py::init([](std::optional<double> zeta, std::optional<double> rho, const py::object& preset, const std::string& surface,
                       std::optional<double> eps, std::optional<double> nu,
                       std::optional<std::string> curve, std::optional<std::string> params) {
             return Resolve(ChoiceOf(zeta, rho, preset, surface, eps, nu, std::move(curve),
                                     std::move(params)), GainCase::kPhasePlane).model;
           }),
           py::kw_only(), py::arg("zeta") = py::none(), py::arg("rho") = py::none(),
           py::arg("preset") = "paper", py::arg("surface") = "flat", py::arg("eps") = py::none(),
           py::arg("nu") = py::none(), py::arg("curve") = py::none(),
           py::arg("params") = py::none(),
           "Model(*, zeta=None, rho=None, preset='paper', surface='flat', eps=None, nu=None, "
           "curve=None, params=None): as the CLI's --zeta --rho --model --surface --eps --nu "
           "--curve --params (zeta, rho: 10.0, 0.2, or the robot file's, refused beside it); "
           "ValueError naming the field for a bad value")
      .def_property_readonly("zeta", &Model::zeta)
      .def_property_readonly("rho", &Model::rho)
      .def_property_readonly("preset", &Model::preset)
      .def_property_readonly("surface", [](const Model& x) { return std::string(SurfaceName(x.surface())); })
      .def_property_readonly("eps", &Model::eps)
      .def_property_readonly("nu", &Model::nu)
      .def_property_readonly("curve", [](const Model& x) -> std::optional<std::string> {
        if (const Curve* c = x.curve()) return c->description;
        return std::nullopt;
      })
      .def_property_readonly("k1_threshold", &K1Threshold,
                             "the flat-ground pitchfork threshold k1* = (zeta + 2) / (2 (p + q))")
      .def("to_dict", &ModelDict, "the CLI's JSON model echo (without the gains)")
      .def("__repr__", [](const Model& x) {
        return fmt::format("Model(zeta={}, rho={}, preset='{}', surface='{}', eps={}, nu={})",
                           x.zeta(), x.rho(), ToString(x.preset()), SurfaceName(x.surface()),
                           x.eps(), x.nu());
      });

  py::class_<Controller>(m, "Controller", "h = h0 + k1 alpha + k2 alpha' + k3 A, with limits")
      .def(py::init([](double k1, double k2, double k3, double h0, std::optional<double> torque_limit,
                       std::optional<double> wheel_speed_limit) {
             Controller c;
             c.gains = {k1, k2, k3, h0};
             c.torque_limit = torque_limit;
             c.wheel_speed_limit = wheel_speed_limit;
             c.Validate();
             return c;
           }),
           py::kw_only(), py::arg("k1") = Gains().k1, py::arg("k2") = Gains().k2,
           py::arg("k3") = Gains().k3, py::arg("h0") = Gains().h0,
           py::arg("torque_limit") = py::none(), py::arg("wheel_speed_limit") = py::none(),
           "Controller(*, k1=1.5, k2=0.05, k3=0.0, h0=0.0, torque_limit=None, "
           "wheel_speed_limit=None): ValueError naming the field for a bad value")
      .def_property_readonly("k1", [](const Controller& c) { return c.gains.k1; })
      .def_property_readonly("k2", [](const Controller& c) { return c.gains.k2; })
      .def_property_readonly("k3", [](const Controller& c) { return c.gains.k3; })
      .def_property_readonly("h0", [](const Controller& c) { return c.gains.h0; })
      .def_readonly("torque_limit", &Controller::torque_limit)
      .def_readonly("wheel_speed_limit", &Controller::wheel_speed_limit)
      .def_property_readonly("is_pid", &Controller::is_pid)
      .def("to_dict", &ControllerDict, "the gains and limits, as the CLI's JSON echoes them")
      .def("__repr__", [](const Controller& c) {
        return fmt::format("Controller(k1={}, k2={}, k3={}, h0={})", c.gains.k1, c.gains.k2,
                           c.gains.k3, c.gains.h0);
      });

  py::class_<SiUnits>(m, "SiUnits",
                      "the SI units of a robot file under a preset (si.h): time_scale T = sqrt(l/g) "
                      "in s, torque_unit U in N m")
      .def_property_readonly("time_scale", &SiUnits::time_scale)
      .def_property_readonly("torque_unit", &SiUnits::torque_unit)
      .def_property_readonly("physical", &SiUnits::physical);
  m.def("resolve", &ResolveTriple, py::kw_only(), py::arg("zeta"), py::arg("rho"), py::arg("model"),
        py::arg("surface"), py::arg("eps"), py::arg("nu"), py::arg("curve"), py::arg("k1"),
        py::arg("k2"), py::arg("k3"), py::arg("h0"), py::arg("params"), py::arg("torque_limit"),
        py::arg("wheel_speed_limit"), py::arg("gain_case"),
        "(Model, Controller, SiUnits or None) from the CLI's model options, its rules and its "
        "default gains; zeta, rho None where not given");
  m.def("resolve_controller",
        [](const Model& model, std::optional<double> k1, std::optional<double> k2,
           std::optional<double> k3, double h0, std::optional<double> torque_limit,
           std::optional<double> wheel_speed_limit, const std::string& gain_case) {
          ModelChoice c;
          SetControl(&c, k1, k2, k3, h0, torque_limit, wheel_speed_limit);
          return ResolveController(c, model, ValueIn(kGainCaseNames, "gain_case", gain_case));
        },
        py::kw_only(), py::arg("model"), py::arg("k1"), py::arg("k2"), py::arg("k3"), py::arg("h0"),
        py::arg("torque_limit"), py::arg("wheel_speed_limit"), py::arg("gain_case"),
        "the Controller for a wip.Model, as it is (its ground decides the default gains)");
}

}  // namespace wip::python
