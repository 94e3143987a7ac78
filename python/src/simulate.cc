// simulate (Simulate, SimulateSoft on soft ground) and cycle (AnalyseCycle): their options as
// classes whose fields keep the library's defaults, their results as the CLI's JSON fields plus
// the trajectory as NumPy arrays.
#include <cmath>

#include "bindings.h"
#include "wip/dynamics.h"
#include "wip/error.h"
#include "wip/front/json.h"
#include "wip/parse.h"
#include "wip/simulate.h"
#include "wip/soft.h"

namespace wip::python {
namespace {

State StateOf(const std::array<double, 5>& s) { return {s[0], s[1], s[2], s[3], s[4]}; }

py::dict StateDict(const State& s) {
  py::dict d;
  d["alpha"] = s.alpha;
  d["alpha_dot"] = s.alpha_dot;
  d["beta"] = s.beta;
  d["beta_dot"] = s.beta_dot;
  d["A"] = s.A;
  return d;
}

py::list EventList(const std::vector<Event>& events) {
  py::list out;
  for (const Event& e : events) {
    py::dict d;
    d["tau"] = e.tau;
    d["kind"] = std::string(ToString(e.kind));
    d["mode_after"] = e.mode_after;
    d["state"] = StateDict(e.state);
    out.append(d);
  }
  return out;
}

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

py::dict RunSimulate(const Model& model, const Controller& controller,
                     const std::array<double, 5>& initial, SimulateOptions o,
                     const std::optional<std::string>& threshold,
    const std::optional<SiUnits>& si) {
  if (threshold) o.thresholds.push_back(ParseThreshold(*threshold));
  const SimulateSummary s = Released([&] { return Simulate(model, controller, StateOf(initial), o); });
  py::dict d;
  py::dict final = StateDict(s.final);
  final["tau"] = s.tau_final;
  final["mode"] = 1;
  d["final"] = final;
  d["events"] = EventList(s.events);
  d["steps"] = s.steps;
  d["rejected"] = s.rejected;
  d["rhs_evaluations"] = s.rhs_evaluations;
  d["termination"] = std::string(ToString(s.termination));
  d["method"] = std::string(ToString(o.method));
  d["equations"] = std::string(ToString(o.equations));
  d["message"] = s.BriefReport();
  AddTrajectory(s.trajectory, &d);
  if (si) d["si"] = JsonObject(front::SiBlock(*si, model, controller, s));
  return d;
}

py::dict RunSimulateSoft(const Model& model, const Controller& controller,
                         const std::array<double, 5>& initial, const SoftOptions& o,
    const std::optional<SiUnits>& si) {
  const SoftSummary s = Released([&] { return SimulateSoft(model, controller, StateOf(initial), o); });
  py::dict d;
  py::dict final = StateDict(s.final);
  final["tau"] = s.tau_final;
  final["mode"] = s.final_mode;
  d["final"] = final;
  d["events"] = EventList(s.events);
  py::list switches;
  for (const auto& [tau, dir] : s.switches) {
    switches.append(py::dict(py::arg("tau") = tau, py::arg("direction") = dir));
  }
  d["switches"] = switches;
  d["steps"] = s.steps;
  d["rejected"] = s.rejected;
  d["rhs_evaluations"] = s.rhs_evaluations;
  d["zeno_fallbacks"] = s.zeno_fallbacks;
  d["termination"] = std::string(ToString(s.termination));
  d["method"] = std::string(ToString(o.method));
  d["message"] = s.message;
  AddTrajectory(s.trajectory, &d);
  py::array_t<int> modes(static_cast<py::ssize_t>(s.trajectory_modes.size()));
  std::copy(s.trajectory_modes.begin(), s.trajectory_modes.end(), modes.mutable_data());
  d["modes"] = modes;
  if (si) d["si"] = JsonObject(front::SiBlock(*si, model, controller, s));
  return d;
}

py::list Range(const CycleSummary::Range& r) {
  py::list out;
  out.append(r.lo);
  out.append(r.hi);
  return out;
}

py::dict RunCycle(const Model& model, const Controller& controller,
                  const std::array<double, 5>& initial, const CycleOptions& o,
                  const py::object& progress,
    const std::optional<SiUnits>& si) {
  const CycleSummary s = Compute(progress, [&](const ProgressCallback& p) {
    return AnalyseCycle(model, controller, StateOf(initial), o, p);
  });
  py::dict d;
  d["periodic"] = s.periodic;
  d["period"] = s.period;
  d["half_period"] = s.half_period;
  d["stick_dwell"] = s.stick_dwell;
  d["first_stick_entry"] = s.first_stick_entry;
  d["first_switch"] = s.first_switch;
  d["switch_times"] = Array(s.switch_times);
  d["stick_entries"] = Array(s.stick_entries);
  d["amplitude"] = py::dict(py::arg("alpha") = Range(s.alpha), py::arg("alpha_dot") = Range(s.alpha_dot),
                            py::arg("A") = Range(s.A), py::arg("beta_dot") = Range(s.beta_dot),
                            py::arg("beta") = Range(s.beta));
  d["contraction"] = s.contraction;
  py::dict noise;
  noise["amplitude"] = o.noise;
  noise["runs"] = s.noise_runs;
  noise["switch_time_mean"] = s.switch_time_mean;
  noise["switch_time_std"] = s.switch_time_std;
  noise["period_mean"] = s.period_mean;
  noise["period_std"] = s.period_std;
  noise["wrong_way_fraction"] = s.wrong_way_fraction;
  noise["switching_runs"] = s.noise_switching_runs;
  noise["half_periods"] = s.noise_half_periods;
  noise["status"] = std::string(ToString(s.noise_status));
  d["noise"] = noise;
  d["message"] = s.message;
  if (si) d["si"] = JsonObject(front::SiBlock(*si, model, controller, s));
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
        py::arg("options"), py::arg("threshold"), py::arg("si") = py::none());
  m.def("simulate_soft", &RunSimulateSoft, py::arg("model"), py::arg("controller"),
        py::arg("initial"), py::arg("options"), py::arg("si") = py::none());
  m.def("cycle", &RunCycle, py::arg("model"), py::arg("controller"), py::arg("initial"),
        py::arg("options"), py::arg("progress"), py::arg("si") = py::none());
}

}  // namespace wip::python
