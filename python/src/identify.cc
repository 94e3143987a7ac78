// identify (Identify, identify.h): front's document of `wip identify` walked into a dict, the
// residuals as NumPy arrays; logs in seconds are converted with the robot file's units, as the CLI does.
#include <optional>
#include <string>
#include <vector>

#include "bindings.h"
#include "wip/front/json.h"
#include "wip/identify.h"
#include "wip/si.h"

namespace wip::python {
namespace {

py::dict RunIdentify(const Model& model, const Controller& controller,
                     const std::vector<std::string>& data, const std::string& fit,
                     const std::string& loss, int segments, double step, int max_iterations,
                     double significance, int lags, const std::optional<SiUnits>& si) {
  RequireIdealTorque(controller, "identify");  // as the CLI: no motor here
  IdentifyOptions o;
  o.fit = ParseFitList(fit);
  o.loss = ParseFitLoss(loss);
  o.segments = segments;
  o.step = step;
  o.max_iterations = max_iterations;
  o.significance = significance;
  o.lags = lags;
  o.Validate();
  if (si) UseRobotUnits(*si, &o);
  // Ctrl-C is seen at each Ceres iteration and about ten times a second during an evaluation
  // (Identify's progress): KeyboardInterrupt once the fit has stopped.
  const IdentifySummary r = Compute(py::none(), [&](const ProgressCallback& progress) {
    std::vector<RunLog> raw;
    for (const std::string& path : data) raw.push_back(ReadRunLog(path));
    const SiUnits* units = si ? &*si : nullptr;
    return InLogUnits(Identify(model, controller, ToDimensionless(raw, units), o, progress), units,
                      !raw.empty() && !raw.front().dimensionless);
  });
  py::dict d = JsonDict(front::IdentifyJson(r, fit, loss));
  // The estimates in the fit's order, the order of the correlation's rows (JSON's are sorted).
  py::dict in_order;
  const py::dict sorted = d["estimates"];
  for (const Estimate& e : r.estimates) in_order[py::str(e.name)] = sorted[py::str(e.name)];
  d["estimates"] = in_order;
  std::vector<double> log, time, alpha, beta, weight;
  for (const ResidualRow& row : r.residuals) {
    log.push_back(row.log + 1);
    time.push_back(row.time);
    alpha.push_back(row.alpha);
    beta.push_back(row.beta);
    weight.push_back(row.weight);
  }
  if (si) d["si"] = JsonTree(front::IdentifySiBlock(*si, *r.model, r.controller, r));
  d["residuals"] = py::dict(py::arg("log") = Array(log), py::arg("time") = Array(time),
                            py::arg("alpha") = Array(alpha), py::arg("beta") = Array(beta),
                            py::arg("weight") = Array(weight));
  return d;
}

}  // namespace

void BindIdentify(py::module_& m) {
  m.def("identify", &RunIdentify, py::arg("model"), py::arg("controller"), py::arg("data"),
        py::arg("fit"), py::arg("loss"), py::arg("segments"), py::arg("step"),
        py::arg("max_iterations"), py::arg("significance"), py::arg("lags"), py::arg("si") = py::none());
}

}  // namespace wip::python
