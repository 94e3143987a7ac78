// simulate (simulation.h's request: Simulate, or SimulateSoft on soft ground, as the library
// chooses) and cycle (AnalyseCycle): their options as classes whose fields keep the library's
// defaults, their results front's documents (SimulateJson, CycleJson) walked into dicts, plus the
// trajectory as NumPy arrays.
#include <algorithm>
#include <cmath>
#include <variant>

#include "bindings.h"
#include "wip/dynamics.h"
#include "wip/digital_controller.h"
#include "wip/error.h"
#include "wip/model_choice.h"
#include "wip/front/json.h"
#include "wip/parse.h"
#include "wip/simulate.h"
#include "wip/simulation.h"
#include "wip/soft_cycle.h"
#include "wip/soft_simulate.h"

namespace wip::python {
namespace {

State StateOf(const std::array<double, 5>& s) { return {s[0], s[1], s[2], s[3], s[4]}; }

// The trajectory: tau (n,) and states (n, 5) in the order alpha, alpha', beta, beta', A.
void AddTrajectory(const std::vector<Sample>& samples, py::dict* d) {
  py::array_t<double> tau(static_cast<py::ssize_t>(samples.size()));
  py::array_t<double> states({samples.size(), size_t{5}});
  auto t = tau.mutable_unchecked<1>();
  auto x = states.mutable_unchecked<2>();
  for (size_t i = 0; i < samples.size(); ++i) {
    const State& s = samples[i].state;
    t(i) = samples[i].tau;
    x(i, 0) = s.alpha;
    x(i, 1) = s.alpha_dot;
    x(i, 2) = s.beta;
    x(i, 3) = s.beta_dot;
    x(i, 4) = s.A;
  }
  (*d)["tau"] = tau;
  (*d)["states"] = states;
}

// The run's dict: the document, the message and the trajectory, and on soft ground its modes.
py::dict SimulationDict(const SimulationResult& r, const SimulationPlan& plan, const Model& model,
                        const Controller& controller, const std::optional<SiUnits>& si) {
  py::dict d = JsonDict(front::SimulateJson(r, plan));
  if (const auto* s = std::get_if<SoftSummary>(&r.summary)) {
    d["message"] = s->message;
    AddTrajectory(s->trajectory, &d);
    py::array_t<int> modes(static_cast<py::ssize_t>(s->trajectory_modes.size()));
    std::copy(s->trajectory_modes.begin(), s->trajectory_modes.end(), modes.mutable_data());
    d["modes"] = modes;
  } else {
    const SimulateSummary& rigid = std::get<SimulateSummary>(r.summary);
    d["message"] = rigid.BriefReport();
    AddTrajectory(rigid.trajectory, &d);
  }
  if (!plan.digital.continuous()) d["commands"] = Array(r.commands);  // the held command, (n,)
  d["controller"] = JsonTree(front::ToJson(plan.digital));  // the CLI's model echo's "controller"
  if (si) d["si"] = JsonTree(front::SiBlock(*si, model, controller, r));
  return d;
}

// The digital controller's keywords by name, as the CLI's options (None: not given), over a robot
// file's [controller] where `params` names one.
DigitalController DigitalOf(const py::dict& kw, const std::optional<std::string>& params) {
  auto real = [&kw](const char* k) {
    return kw.contains(k) && !kw[k].is_none() ? std::optional<double>(kw[k].cast<double>())
                                              : std::nullopt;
  };
  auto name = [&kw](const char* k) {
    return kw.contains(k) && !kw[k].is_none() ? std::optional<std::string>(kw[k].cast<std::string>())
                                              : std::nullopt;
  };
  return DigitalFromKeywords(real("sample_period"), real("delay"), real("delay_fraction"),
                             name("derivative"), real("derivative_filter"), name("anti_windup"),
                             params);
}

py::dict RunSimulate(const Model& model, const Controller& controller,
                     const std::array<double, 5>& initial, SimulationRequest request,
                     const std::optional<SiUnits>& si, const py::dict& digital,
                     const std::optional<std::string>& params) {
  request.digital = DigitalOf(digital, params);
  const SimulationPlan plan = PlanSimulation(model, request);
  const SimulationResult r =
      Released([&] { return wip::RunSimulation(model, controller, StateOf(initial), plan); });
  return SimulationDict(r, plan, model, controller, si);
}

py::dict RunCycle(const Model& model, const Controller& controller,
                  const std::array<double, 5>& initial, const CycleOptions& o,
                  const py::object& progress,
    const std::optional<SiUnits>& si) {
  const CycleSummary s = Compute(progress, [&](const ProgressCallback& p) {
    return AnalyseCycle(model, controller, StateOf(initial), o, p);
  });
  py::dict d = JsonDict(front::CycleJson(s, o));
  d["switch_times"] = Array(s.switch_times);  // as NumPy arrays
  d["stick_entries"] = Array(s.stick_entries);
  d["message"] = s.message;
  if (si) d["si"] = JsonTree(front::SiBlock(*si, model, controller, s));
  return d;
}

}  // namespace

void BindSimulate(py::module_& m) {
  py::class_<SimulateOptions>(m, "SimulateOptions", "wip::SimulateOptions, the library's defaults")
      .def(py::init<>())
      .def_readwrite("method", &SimulateOptions::method)
      .def_readwrite("equations", &SimulateOptions::equations)
      .def_readwrite("tau_end", &SimulateOptions::tau_end)
      .def_readwrite("rtol", &SimulateOptions::rtol)
      .def_readwrite("atol", &SimulateOptions::atol)
      .def_readwrite("step", &SimulateOptions::step)
      .def_readwrite("fixed_step", &SimulateOptions::fixed_step)
      .def_readwrite("dt_out", &SimulateOptions::dt_out)
      .def_readwrite("fall_angle", &SimulateOptions::fall_angle)
      .def_readwrite("detect_fall", &SimulateOptions::detect_fall)
      .def_readwrite("caught_radius", &SimulateOptions::caught_radius)
      .def_readwrite("target_alpha", &SimulateOptions::target_alpha)
      .def_readwrite("stop_when_caught", &SimulateOptions::stop_when_caught)
      .def_readwrite("max_steps", &SimulateOptions::max_steps);
  py::class_<Kicks>(m, "Kicks", "wip::Kicks: noise on soft ground")
      .def(py::init<>())
      .def_readwrite("amplitude", &Kicks::amplitude)
      .def_readwrite("interval", &Kicks::interval)
      .def_readwrite("start", &Kicks::start)
      .def_readwrite("on_alpha_dot", &Kicks::on_alpha_dot)
      .def_readwrite("on_beta_dot", &Kicks::on_beta_dot)
      .def_readwrite("seed", &Kicks::seed);
  py::class_<SoftOptions>(m, "SoftOptions", "wip::SoftOptions, the library's defaults")
      .def(py::init<>())
      .def_readwrite("method", &SoftOptions::method)
      .def_readwrite("tau_end", &SoftOptions::tau_end)
      .def_readwrite("rtol", &SoftOptions::rtol)
      .def_readwrite("atol", &SoftOptions::atol)
      .def_readwrite("step", &SoftOptions::step)
      .def_readwrite("delta", &SoftOptions::delta)
      .def_readwrite("dt_out", &SoftOptions::dt_out)
      .def_readwrite("fall_angle", &SoftOptions::fall_angle)
      .def_readwrite("detect_fall", &SoftOptions::detect_fall)
      .def_readwrite("hysteresis", &SoftOptions::hysteresis)
      .def_readwrite("zeno_switches", &SoftOptions::zeno_switches)
      .def_readwrite("zeno_window", &SoftOptions::zeno_window)
      .def_readwrite("kicks", &SoftOptions::kicks)
      .def_readwrite("max_steps", &SoftOptions::max_steps);
  py::class_<SimulationRequest>(m, "SimulationRequest",
                                "wip::SimulationRequest: the method (None, a name, a Method or a "
                                "SoftMethod) and both grounds' options; the library's defaults")
      .def(py::init<>())
      .def_readwrite("method", &SimulationRequest::method)
      .def_readwrite("tau_end", &SimulationRequest::tau_end)
      .def_readwrite("rtol", &SimulationRequest::rtol)
      .def_readwrite("atol", &SimulationRequest::atol)
      .def_readwrite("step", &SimulationRequest::step)
      .def_readwrite("fall_angle", &SimulationRequest::fall_angle)
      .def_readwrite("detect_fall", &SimulationRequest::detect_fall)
      .def_readwrite("max_steps", &SimulationRequest::max_steps)
      .def_readwrite("rigid", &SimulationRequest::rigid)
      .def_readwrite("soft", &SimulationRequest::soft)
      .def_readwrite("equations", &SimulationRequest::equations)
      .def_readwrite("threshold", &SimulationRequest::threshold)
      .def_readwrite("noise", &SimulationRequest::noise)
      .def_readwrite("seed", &SimulationRequest::seed)
      .def_readwrite("given", &SimulationRequest::given);
  py::class_<CycleOptions>(m, "CycleOptions", "wip::CycleOptions, the library's defaults")
      .def(py::init<>())
      .def_readwrite("soft", &CycleOptions::soft)
      .def_readwrite("cycles", &CycleOptions::cycles)
      .def_readwrite("noise", &CycleOptions::noise)
      .def_readwrite("noise_runs", &CycleOptions::noise_runs)
      .def_readwrite("seed", &CycleOptions::seed)
      .def_readwrite("noise_start", &CycleOptions::noise_start)
      .def_readwrite("noise_horizon", &CycleOptions::noise_horizon)
      .def_readwrite("threads", &CycleOptions::threads);
  m.def("simulate", &RunSimulate, py::arg("model"), py::arg("controller"), py::arg("initial"),
        py::arg("request"), py::arg("si") = py::none(), py::arg("digital") = py::dict(),
        py::arg("params") = py::none(),
        "the run of the request on the model's ground (simulation.h: the library chooses the "
        "integrator and the method, and refuses an option that ground does not use)");
  m.def("cycle", &RunCycle, py::arg("model"), py::arg("controller"), py::arg("initial"),
        py::arg("options"), py::arg("progress"), py::arg("si") = py::none());
}

}  // namespace wip::python
