// ComputeStudy (study_results.h): the report's sections in order, and the two that read the
// others (the presets side by side) or none (the derivation and the paper checked).
#include <functional>

#include "report_internal.h"
#include "wip/error.h"
#include "wip/parallel.h"

namespace wip {

namespace report {

// Each preset at the study's gains times its scale: the flat PID linearisation (the PID section's
// where it ran the same preset and gains) and the soft-ground PID cycle (the soft section's for
// its own preset, whose deterministic cycle this is).
ComparedSection ComputeCompared(const Study& study, const PidSection& pid, const SoftSection& soft,
                                int threads) {
  const Params params = study.params();
  ComparedSection s;
  for (Preset p : study.presets) {
    const double g = GainScale(p, params.rho());
    ComparedPreset c;
    c.preset = p;
    c.k1 = study.k1 * g;
    const auto& pg = study.pid_gains;
    c.pid_gains = {pg[0] * g, pg[1] * g, pg[2] * g};
    c.linearization =
        p == pid.preset && c.pid_gains == pid.gains
            ? pid.linearization
            : Linearize(Model(params, p), Pd(c.pid_gains[0], c.pid_gains[1], c.pid_gains[2]));
    c.hurwitz = RouthHurwitz(c.linearization.coefficients).hurwitz;
    if (p == soft.preset) {
      c.cycle = soft.cycle;
    } else {
      CycleOptions co;
      co.threads = threads;
      co.soft.max_steps = kSoftRunMaxSteps;
      const auto& sg = study.soft_pid_gains;
      c.cycle = AnalyseCycle(Model(params, p, Soft{study.nu_pid}),
                             Pd(sg[0] * g, sg[1] * g, sg[2] * g), SoftPidStart(), co);
    }
    s.presets.push_back(c);
  }
  return s;
}

// The library proved against the derivation from the Lagrangian (paper and physical, flat and
// incline), and the paper's printed equations checked (symbolic.h).
ErrataSection ComputeErrata() {
  ErrataSection s;
  for (Preset preset : {Preset::kPaper, Preset::kPhysical}) {
    for (SymbolicSurface surface : {SymbolicSurface::kFlat, SymbolicSurface::kIncline}) {
      DeriveOptions o;
      o.preset = preset;
      o.surface = surface;
      o.random_states = kDerivationStates;
      s.derivations.push_back(Derive(o));
      for (const SymbolicCheck& c : s.derivations.back().checks) {
        ++s.checks;
        s.checks_passed += c.passed ? 1 : 0;
      }
    }
  }
  s.verdicts = CheckPaper();
  for (const PaperVerdict& v : s.verdicts) s.flagged += v.verdict == Verdict::kAgrees ? 0 : 1;
  return s;
}

}  // namespace report

StudyResults ComputeStudy(const Study& study, int threads, const ProgressCallback& progress) {
  ValidateThreads(threads);
  ValidateStudy(study);
  StudyResults r;
  r.study = study;
  // A robot study: the robot's section, then the paper's sections where the study asks for them.
  std::vector<std::function<void()>> sections;
  if (study.robot) sections.push_back([&] { r.robot = report::ComputeRobot(study, threads); });
  const std::vector<std::function<void()>> paper = {
      [&] { r.model = ComputeModelSection(study); },
      [&] { r.flat = report::ComputeFlat(study); },
      [&] { r.incline = report::ComputeIncline(study); },
      [&] { r.pid = report::ComputePid(study, threads); },
      [&] { r.soft = report::ComputeSoft(study, threads); },
      [&] { r.compared = report::ComputeCompared(study, r.pid, *r.soft, threads); },
      [&] { r.tuning = report::ComputeTuning(study); },
      [&] { r.continuation = report::ComputeContinuation(study); },
      [&] { r.errata = report::ComputeErrata(); },
      [&] { r.claims = EvaluateClaims(r); }};
  if (study.PaperSections()) sections.insert(sections.end(), paper.begin(), paper.end());
  for (size_t i = 0; i < sections.size(); ++i) {
    sections[i]();
    if (progress) progress(i + 1, sections.size());
  }
  return r;
}

}  // namespace wip
