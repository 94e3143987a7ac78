// The report's section on continuation (study_results.h ContinuationSection): the Hopf point of
// the PID loop in k3 with its first Lyapunov coefficient, the fold and Hopf curves in (k1, eps),
// the cycles born at the Hopf points, and the stick-slip cycle in nu. Computation only.
#include <algorithm>
#include <functional>

#include "report_internal.h"
#include "wip/error.h"

namespace wip::report {
namespace {

ContinuationOptions Range(Parameter p, double from, double to, ContinuationStart start) {
  ContinuationOptions o;
  o.parameter = p;
  o.from = from;
  o.to = to;
  o.start = start;
  o.max_step = kContinuationStep;
  o.max_points = kContinuationPoints;
  return o;
}

// A run that finds no starting point in its range (a study whose gains have no Hopf point, say)
// is reported as such, not as a failed report.
ContinuationRun Run(const std::function<Branch()>& run) {
  ContinuationRun r;
  try {
    r.branch = run();
    r.message = r.branch->message;
  } catch (const invalid_argument& e) {
    r.message = e.what();
  }
  return r;
}

}  // namespace

ContinuationSection ComputeContinuation(const Study& study) {
  const Params params = study.params();
  ContinuationSection s;
  s.preset = study.presets.front();
  s.gains = study.pid_gains;
  const Gains pid{s.gains[0], s.gains[1], s.gains[2], 0.0};
  const Gains pd{study.k1, study.k2, 0.0, 0.0};
  s.k1_from = kK1From * study.k1;
  s.k1_to = kK1To * study.k1;
  s.fold_eps = kFoldEps;
  s.hopf_eps = kHopfEps;
  s.cycle_eps = kCycleEps;
  s.nu_to = kNuTo * study.nu_pid;
  const Model flat(params, s.preset);
  s.k3_bound = PidStabilityConditions(flat, pid).k3_max;
  // k3 from the study's to 2 (or twice the study's): the exact Hopf bound k2 (k1 S - zeta/2 - 1)
  // of the paper's gains is 0.372.
  const double k3_lo = s.gains[2], k3_hi = 2.0 * std::max(1.0, s.gains[2]);
  s.equilibria_k3 = Run([&] {
    return Continue(flat, pid, Range(Parameter::kK3, k3_lo, k3_hi, ContinuationStart::kEquilibrium));
  });
  s.cycles_flat = Run([&] {
    return Continue(flat, pid, Range(Parameter::kK3, k3_lo, k3_hi, ContinuationStart::kCycle));
  });
  s.cycles_incline = Run([&] {
    return Continue(Model(params, s.preset, Incline{s.cycle_eps}), pid,
                    Range(Parameter::kK3, k3_lo, k3_hi, ContinuationStart::kCycle));
  });
  // A curve in (k1, eps) from the first `start` point of the k1 branch at eps, to -eps.
  const auto curve = [&](ContinuationStart start, double eps, const Gains& gains) {
    return Run([&] {
      ContinuationOptions o = Range(Parameter::kK1, s.k1_from, s.k1_to, start);
      o.parameter2 = Parameter::kEps;
      o.from2 = eps;
      o.to2 = -eps;
      return Continue(Model(params, s.preset, Incline{eps}), gains, o);
    });
  };
  s.fold_curve = curve(ContinuationStart::kFold, s.fold_eps, pd);
  s.hopf_curve = curve(ContinuationStart::kHopf, s.hopf_eps, pid);
  const auto& sg = study.soft_pid_gains;
  s.stick_slip = Run([&] {
    ContinuationOptions o =
        Range(Parameter::kNu, study.nu_pid, s.nu_to, ContinuationStart::kStickSlip);
    o.max_step = kStickSlipStep;
    return Continue(Model(params, s.preset, Soft{study.nu_pid}), Gains{sg[0], sg[1], sg[2], 0.0}, o);
  });
  return s;
}

}  // namespace wip::report
