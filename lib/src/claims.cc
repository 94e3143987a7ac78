// The paper's claims as computations (claims.h). Each Claim... function compares numbers that the
// library computes independently of the paper's formula under test, and names them.
#include "wip/claims.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "wip/dynamics.h"
#include "wip/equilibria.h"
#include "wip/limits.h"
#include "wip/linearize.h"
#include "wip/routh_hurwitz.h"
#include "wip/simulate.h"
#include "wip/soft_equilibria.h"
#include "wip/study_results.h"

namespace wip {

std::string_view ToString(ClaimVerdict verdict) { return NameIn(kClaimVerdictNames, verdict); }

namespace {

// A claim not yet decided: "does not apply" until a computation decides it.
Claim NewClaim(std::string id, std::string statement) {
  Claim c;
  c.id = std::move(id);
  c.statement = std::move(statement);
  return c;
}

// The soft-ground runs a claim rests on; nullptr, with the claim's reason saying so, where a
// study built in code has none (ComputeStudy always computes them).
const SoftSection* SoftRuns(const StudyResults& r, Claim* c) {
  if (!r.soft) c->reason = "no run on soft ground in this study";
  return r.soft ? &*r.soft : nullptr;
}

// The premise of a claim about what a soft-ground run does: that the run lasted. Where it ended
// early (a fall, above all) the claim's reason says how and when, its evidence is that time, and
// the answer is true: the caller gives the verdict the fall calls for (it refutes a claim that the
// robot is stabilised and supports one that it is not); any other early end decides nothing.
bool EndedEarly(const char* run, Termination end, double tau, Claim* c) {
  if (end == Termination::kReachedEnd) return false;
  if (end == Termination::kFell) {
    c->reason = fmt::format("the {} run falls at $\\tau={:.4g}$", run, tau);
    c->evidence = {{"tau_fall", "\\tau_{\\mathrm{fall}}", tau}};
  } else {
    std::string why(ToString(end));
    std::replace(why.begin(), why.end(), '_', ' ');  // "motor limit"
    c->reason = fmt::format("the {} run ends at $\\tau={:.4g}$ ({})", run, tau, why);
    c->evidence = {{"tau_end", "\\tau_{\\mathrm{end}}", tau}};
  }
  return true;
}

// The PID run's fate on soft ground: the report's run where it ended early, else that of the
// (longer) run its cycle was measured on.
std::pair<Termination, double> PidFate(const SoftSection& s) {
  if (s.pid.termination != Termination::kReachedEnd) return {s.pid.termination, s.pid.tau_final};
  return {s.cycle.termination, s.cycle.tau_final};
}

// Two computed numbers agree: relative 1e-9 (every quantity compared is a root or a closed form
// computed to near machine precision).
bool Agree(double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max(1.0, std::fabs(b)); }

Controller Gained(double k1, double k2, double k3 = 0.0) {
  Controller c;
  c.gains = {k1, k2, k3, 0.0};
  return c;
}

double MaxRealPart(const std::vector<std::complex<double>>& roots) {
  double m = -INFINITY;
  for (const auto& r : roots) m = std::max(m, r.real());
  return m;
}

// The flat-ground equilibria of a preset under PD (k1, k2): the flat section's where it has them
// at these gains (its damped ones, or its conservative ones for k2 = 0), else searched.
std::vector<Equilibrium> FlatEquilibria(const StudyResults& r, Preset preset, double k1, double k2) {
  for (const FlatPreset& f : r.flat.presets) {
    if (f.preset != preset || f.k1 != k1) continue;
    if (f.k2 == k2) return f.damped;
    if (k2 == 0.0) return f.conservative;
  }
  return FindEquilibria(Model(r.study.params(), preset), Gained(k1, k2)).equilibria;
}

// The equilibrium at alpha = 0 of a flat-ground model (always one there with h0 = 0).
const Equilibrium* Upright(const std::vector<Equilibrium>& all) {
  for (const Equilibrium& e : all) {
    if (e.certified && e.enclosure.contains(0.0)) return &e;
  }
  return nullptr;
}

Claim ThreeEquilibriaAboveThreshold(const StudyResults& r) {
  Claim c = NewClaim("flat_three_equilibria", "three equilibria above $k_1^*$ on flat ground");
  const Model m(r.study.params(), Preset::kPaper);
  // The paper's (zeta + 2)/(2(p + q)), from the model section.
  const double k1_star = CoefficientsOf(r.model, Preset::kPaper).k1_threshold;
  const auto below = FindEquilibria(m, Gained(k1_star * (1 - 1e-6), 0.0), {-M_PI / 2, M_PI / 2});
  const auto above = FindEquilibria(m, Gained(k1_star * (1 + 1e-6), 0.0), {-M_PI / 2, M_PI / 2});
  c.evidence = {{"k1_threshold", "k_1^*", k1_star},
                {"equilibria_below", "n(k_1^*(1-10^{-6}))", double(below.equilibria.size())},
                {"equilibria_above", "n(k_1^*(1+10^{-6}))", double(above.equilibria.size())}};
  if (!below.certified || !above.certified) {
    c.reason = "the equilibrium counts are not certified here";
    return c;
  }
  const bool holds = below.equilibria.size() == 1 && above.equilibria.size() == 3;
  c.verdict = holds ? ClaimVerdict::kCorrect : ClaimVerdict::kWrong;
  c.reason = "certified equilibria in $|\\alpha|<\\pi/2$ just below and above the printed $k_1^*$";
  return c;
}

Claim UprightIsACenter(const StudyResults& r) {
  const Study& in = r.study;
  Claim c = NewClaim("center_for_k2", "$\\alpha_0$ is a center for $k_2>0$");
  c.evidence = {{"k2", "k_2", in.k2}};
  if (!(in.k2 > 0.0)) {
    c.reason = "the study's $k_2$ is not positive";
    return c;
  }
  // The premise: alpha_0 is the centre of the undamped flow (k1 above the flat threshold); where
  // the upright is a saddle at k2 = 0 the claim is about no centre at all.
  const auto conservative = FlatEquilibria(r, Preset::kPaper, in.k1, 0.0);
  const Equilibrium* undamped = Upright(conservative);
  if (undamped == nullptr || undamped->type != EquilibriumType::kCenter) {
    std::string type(undamped ? ToString(undamped->type) : "");
    std::replace(type.begin(), type.end(), '_', ' ');
    c.reason = undamped ? fmt::format("at $k_2=0$ the upright is a {}, no centre", type)
                        : std::string("no equilibrium at $\\alpha=0$ for $k_2=0$");
    return c;
  }
  const auto all = FlatEquilibria(r, Preset::kPaper, in.k1, in.k2);
  const Equilibrium* e = Upright(all);
  if (e == nullptr) {
    c.reason = "no equilibrium at $\\alpha=0$";
    return c;
  }
  const double re = MaxRealPart(e->eigenvalues);
  c.verdict = e->type == EquilibriumType::kCenter ? ClaimVerdict::kCorrect : ClaimVerdict::kWrong;
  c.qualifier = std::string(ToString(e->type));
  std::replace(c.qualifier.begin(), c.qualifier.end(), '_', ' ');  // "stable focus"
  c.reason = "type from the eigenvalues of the exact Jacobian at $\\alpha=0$";
  c.evidence.push_back({"max_real_part", "\\max\\mathrm{Re}\\,\\lambda", re});
  return c;
}

Claim InclineRestTilt(const StudyResults& r) {
  Claim c = NewClaim("alpha_s_sign", "$\\alpha_s=+\\arctan(\\dots)$ on the incline");
  const Params params = r.study.params();
  const double zeta = params.zeta(), eps = r.study.eps;
  const double printed = std::atan(std::sin(2 * eps) / (2 * (2 + zeta + std::pow(std::sin(eps), 2))));
  c.evidence = {{"eps", "\\varepsilon", eps}, {"printed", "\\alpha_s^{\\mathrm{paper}}", printed}};
  if (eps == 0.0) {
    c.reason = "flat ground: both are 0";
    return c;
  }
  const Model m(params, Preset::kPaper, Incline{eps});
  const double root = NearestEquilibrium(m, Gains{0, 0, 0, 0});
  c.evidence.push_back({"root", "\\alpha_s", root});
  c.reason = "the root of the uncontrolled incline equation nearest upright";
  if (Agree(printed, root)) {
    c.verdict = ClaimVerdict::kCorrect;
  } else {
    c.verdict = ClaimVerdict::kWrong;
    if (Agree(-printed, root)) c.qualifier = "sign";
  }
  return c;
}

Claim WheelAtRestOnIncline(const StudyResults& r) {
  const Study& in = r.study;
  Claim c = NewClaim("theorem_3", "Theorem 3: the wheel is at rest at $(\\alpha_0,0)$");
  if (in.eps == 0.0) {
    c.reason = "flat ground: the theorem is about the incline";
    return c;
  }
  const Model m(in.params(), Preset::kPaper, Incline{in.eps});
  const Linearization l = Linearize(m, Gained(in.k1, in.k2));
  c.evidence = {{"beta_ddot", "\\ddot\\beta", l.beta_ddot}, {"holding_h0", "h_0", l.holding_h0}};
  c.reason = "$\\ddot\\beta$ at the equilibrium; $h_0$ is the offset that would hold the wheel";
  c.verdict = std::fabs(l.beta_ddot) <= 1e-12 ? ClaimVerdict::kCorrect : ClaimVerdict::kWrong;
  return c;
}

// Inside the loop a damped trajectory is caught; just outside, the conservative one falls. The
// claim's premises: a homoclinic loop (the incline's; the flat loop is the heteroclinic pair) and
// k2 > 0 (without damping nothing is caught).
Claim LoopBoundsCaughtRegion(const StudyResults& r) {
  const Study& in = r.study;
  Claim c = NewClaim("loop_bounds_caught", "the smaller homoclinic loop bounds the caught region");
  const SeparatrixSummary& sep = r.incline.paper_loop;
  std::vector<std::string> failed;
  if (sep.kind != SeparatrixKind::kHomoclinic) {
    failed.push_back(!sep.found() ? std::string("there is no loop at these gains")
                                  : fmt::format("at $\\varepsilon={:g}$ the loop is the heteroclinic one "
                                                "(flat ground), no homoclinic loop", in.eps));
  }
  if (!(in.k2 > 0.0)) failed.push_back("$k_2=0$: without damping nothing is caught");
  if (!failed.empty()) {
    c.reason = failed.size() == 1 ? failed[0] : failed[0] + "; " + failed[1];
    c.evidence = {{"eps", "\\varepsilon", in.eps}, {"k2", "k_2", in.k2}};
    return c;
  }
  const Model m(in.params(), Preset::kPaper, Incline{in.eps});
  auto run = [&](double k2, double scale) {
    SimulateOptions so;
    so.equations = Equations::kReduced;
    so.method = Method::kRk78;
    so.rtol = 1e-10;
    so.atol = 1e-12;
    so.tau_end = 400.0;
    so.stop_when_caught = k2 > 0.0;
    so.caught_radius = 1e-4;
    so.dt_out = so.tau_end;
    State s0;
    s0.alpha = sep.center;
    s0.alpha_dot = scale * sep.alpha_dot_max;
    return Simulate(m, Gained(in.k1, k2), s0, so).termination;
  };
  const bool inside_caught = run(in.k2, 0.95) == Termination::kCaught;
  const bool outside_falls = run(0.0, 1.05) == Termination::kFell;
  c.verdict = inside_caught && outside_falls ? ClaimVerdict::kCorrect : ClaimVerdict::kWrong;
  c.reason = fmt::format("from $0.95\\,\\dot\\alpha_{{\\max}}$ inside the trajectory is {}; from "
                         "$1.05\\,\\dot\\alpha_{{\\max}}$ outside the $k_2=0$ one {}",
                         inside_caught ? "caught" : "lost", outside_falls ? "falls" : "does not fall");
  c.evidence = {{"area", "\\text{area}", sep.area}, {"alpha_dot_max", "\\dot\\alpha_{\\max}", sep.alpha_dot_max}};
  return c;
}

// The exact bound and the paper's; where they differ, a k3 between them separates the verdicts,
// decided by the eigenvalues of the linearization (not by either bound).
Claim PidCondition(const StudyResults& r) {
  Claim c = NewClaim("pid_condition", "PID stable iff $0<k_3<k_2S$");
  const Model m(r.study.params(), Preset::kPaper);
  const auto& g = r.study.pid_gains;
  // The PID section's conditions where it ran the paper's preset at these gains.
  const bool computed = !r.pid.rows.empty() && r.pid.preset == Preset::kPaper && r.pid.gains == g;
  const PidConditions pc =
      computed ? r.pid.conditions : PidStabilityConditions(m, {g[0], g[1], g[2], 0.0});
  c.evidence = {{"k3_max_exact", "k_2(k_1S-\\zeta/2-1)", pc.k3_max}, {"k3_max_paper", "k_2S", pc.paper_k3_max}};
  const double hi = std::max(pc.k3_max, pc.paper_k3_max);
  const double lo = std::max(0.0, std::min(pc.k3_max, pc.paper_k3_max));
  if (Agree(pc.k3_max, pc.paper_k3_max) || !(g[1] > 0.0) || !(hi > lo)) {
    c.reason = "the two bounds agree at these gains (or neither admits a $k_3>0$)";
    return c;
  }
  // The counterexample is a gain of the controller's domain |k3| <= kMaxGain: with large study
  // gains (pid.gains = [2000, 2000, 2000]: bounds 1.048e4 and 2.09e7) the midpoint of the bounds
  // lies outside it, and Linearize would refuse a k3 the user never wrote.
  if (!(lo < limits::kMaxGain)) {
    c.reason = fmt::format("both bounds lie above the gains' domain $|k_3|\\le{:g}$ at these gains",
                           limits::kMaxGain);
    return c;
  }
  const double k3 = 0.5 * (lo + std::min(hi, limits::kMaxGain));
  const Linearization l = Linearize(m, Gained(g[0], g[1], k3));
  const bool stable = l.spectral_abscissa < 0.0;
  const bool paper_stable = k3 > 0.0 && k3 < pc.paper_k3_max;
  c.verdict = stable == paper_stable ? ClaimVerdict::kCorrect : ClaimVerdict::kWrong;
  c.reason = fmt::format("at $k_3$ between the bounds the eigenvalues say {}, the paper {}",
                         stable ? "stable" : "unstable", paper_stable ? "stable" : "unstable");
  c.evidence.push_back({"k3_counterexample", "k_3", k3});
  c.evidence.push_back({"spectral_abscissa", "\\max\\mathrm{Re}\\,\\lambda", l.spectral_abscissa});
  return c;
}

Claim GainStabilisesTheRobot(const StudyResults& r) {
  const Study& in = r.study;
  Claim c = NewClaim("k1_stabilises_physical",
          fmt::format("$k_1={:g}$ stabilises the robot ($\\mu=2Mrgh$)", in.k1));
  const auto all = FlatEquilibria(r, Preset::kPhysical, in.k1, in.k2);
  const Equilibrium* e = Upright(all);
  const double re = e ? MaxRealPart(e->eigenvalues) : NAN;
  c.evidence = {{"k1", "k_1", in.k1},
                {"k1_threshold_physical", "k_1^*", CoefficientsOf(r.model, Preset::kPhysical).k1_threshold}};
  if (e == nullptr || !(in.k2 > 0.0)) {
    c.reason = "needs $k_2>0$ and the upright equilibrium";
    return c;
  }
  c.evidence.push_back({"max_real_part", "\\max\\mathrm{Re}\\,\\lambda", re});
  c.reason = "eigenvalues of the upright of \\texttt{physical} at the paper's gains";
  c.verdict = re < 0.0 ? ClaimVerdict::kCorrect : ClaimVerdict::kWrong;
  if (c.verdict == ClaimVerdict::kWrong) c.qualifier = "for the physics";
  return c;
}

Claim SoftPdSettles(const StudyResults& r) {
  Claim c = NewClaim("soft_pd", "PD on soft ground: $\\alpha$ settles, the wheel accelerates");
  const SoftSection* soft = SoftRuns(r, &c);
  if (soft == nullptr) return c;
  const SoftSummary& pd = soft->pd;
  if (EndedEarly("PD", pd.termination, pd.tau_final, &c)) {  // a fall: alpha does not settle
    if (pd.termination == Termination::kFell) {
      c.verdict = ClaimVerdict::kWrong;
      c.qualifier = "falls";
      c.reason += ": $\\alpha$ does not settle";
    }
    return c;
  }
  // beta'' on the slip branch the run ends on; 0 in stick, where the wheel is held.
  const double beta_ddot = pd.final_mode != 0 ? soft->pd_beta_ddot : 0.0;
  c.evidence = {{"alpha_dot_final", "\\dot\\alpha(\\tau_{\\mathrm{end}})", pd.final.alpha_dot},
                {"beta_ddot", "\\ddot\\beta", beta_ddot}};
  c.evidence.push_back({"final_mode", "\\mathrm{mode}(\\tau_{\\mathrm{end}})", double(pd.final_mode)});
  const bool settles = std::fabs(pd.final.alpha_dot) < 1e-6;
  const bool accelerates = pd.final_mode != 0 && std::fabs(beta_ddot) > 1e-9;
  c.verdict = settles && accelerates ? ClaimVerdict::kCorrect : ClaimVerdict::kWrong;
  c.reason = fmt::format("$\\alpha$ {}; the wheel {}", settles ? "settles" : "does not settle",
                         accelerates ? "accelerates" : "does not accelerate");
  return c;
}

// Least-squares fits of beta(tau) of degree 1 and 2 on the window; their largest misfits.
std::pair<double, double> FitMisfits(const std::vector<std::pair<double, double>>& points) {
  const int n = static_cast<int>(points.size());
  double misfit[2] = {0.0, 0.0};
  for (int degree = 1; degree <= 2; ++degree) {
    Eigen::MatrixXd a(n, degree + 1);
    Eigen::VectorXd b(n);
    const double t0 = points.front().first, scale = std::max(1.0, points.back().first - t0);
    for (int i = 0; i < n; ++i) {
      const double t = (points[i].first - t0) / scale;
      for (int d = 0; d <= degree; ++d) a(i, d) = std::pow(t, d);
      b(i) = points[i].second;
    }
    const Eigen::VectorXd x = a.colPivHouseholderQr().solve(b);
    misfit[degree - 1] = (a * x - b).cwiseAbs().maxCoeff();
  }
  return {misfit[0], misfit[1]};
}

Claim BetaIsLinear(const StudyResults& r) {
  Claim c = NewClaim("beta_linear", "$\\beta(\\tau)$ is linear for large $\\tau$ (caption)");
  const SoftSection* soft = SoftRuns(r, &c);
  if (soft == nullptr) return c;
  if (EndedEarly("PD", soft->pd.termination, soft->pd.tau_final, &c)) {
    c.reason += ": no large-$\\tau$ motion to fit";
    return c;
  }
  if (soft->pd_beta_window.size() < 4) {
    c.reason = "too few samples on the window";
    return c;
  }
  const auto& window = soft->pd_beta_window;
  const auto [linear, quadratic] = FitMisfits(window);
  c.evidence = {{"line_misfit", "\\max|\\beta-\\text{line}|", linear},
                {"parabola_misfit", "\\max|\\beta-\\text{parabola}|", quadratic}};
  // Linear unless a parabola fits a thousand times better and the line misses visibly.
  const bool linear_fits = !(linear > 1e3 * quadratic && linear > 1e-6);
  c.verdict = linear_fits ? ClaimVerdict::kCorrect : ClaimVerdict::kWrong;
  c.reason = fmt::format("best line and parabola on $\\tau\\in[{:g},{:g}]$",
                         window.front().first, window.back().first);
  return c;
}

// The blocked upright's stability threshold in k1, located from its eigenvalues by bisection.
Claim BlockedWheelThreshold(const StudyResults& r) {
  const Study& in = r.study;
  const Params params = in.params();
  Claim c = NewClaim("blocked_wheel_threshold", "blocked wheel stable iff $k_1>\\zeta/\\rho$");
  const Model m(params, Preset::kPaper, Soft{in.nu_pid});
  const double k2 = in.k2 > 0.0 ? in.k2 : 0.05;  // the threshold in k1 needs some damping
  auto stable = [&](double k1) {  // the blocked upright alpha = 0, from its eigenvalues
    return MaxRealPart(BlockedWheelEigenvalues(m, Gained(k1, k2), 0.0)) < 0.0;
  };
  const double printed = params.zeta() / params.rho();
  double lo = 0.0, hi = 4.0 * printed;
  c.evidence = {{"printed", "\\zeta/\\rho", printed}, {"k2", "k_2", k2}};
  if (stable(lo) || !stable(hi)) {
    c.reason = "the blocked upright does not change stability in $[0, 4\\zeta/\\rho]$";
    return c;
  }
  for (int i = 0; i < 200 && hi - lo > 1e-13 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (stable(mid) ? hi : lo) = mid;
  }
  const double threshold = 0.5 * (lo + hi);
  c.evidence.push_back({"threshold", "k_1^{\\mathrm{blocked}}", threshold});
  c.reason = "stability of the blocked upright from its eigenvalues, bisected in $k_1$";
  if (Agree(threshold, printed)) {
    c.verdict = ClaimVerdict::kCorrect;
  } else {
    c.verdict = ClaimVerdict::kWrong;
    const double ratio = printed / threshold;
    if (std::fabs(ratio - std::round(ratio)) < 1e-9 && std::round(ratio) > 1) {
      c.qualifier = fmt::format("factor {:g}", std::round(ratio));
    }
  }
  return c;
}

// A^+ as the paper prints it (ERRATA.md row 45), zeta nu rho / ((2 k3 zeta + 4 k3) rho^2 +
// 2 k3 zeta) at the gain k3 of the study's soft-ground model, against that model's own A^+: the
// zero of the slip branch's alpha'' at (0, 0, A), from the library's right-hand side (alpha'' is
// affine in A). The printed formula is the paper preset's; another preset has its own A^+.
Claim BranchIntegralState(const StudyResults& r) {
  Claim c = NewClaim("a_plus", "$A^\\pm$ formula");
  const auto& g = r.study.soft_pid_gains;
  const double nu = r.study.nu_pid;
  if (!r.soft || !(g[2] != 0.0) || !(nu > 0.0)) {
    c.reason = "needs the PID run on soft ground, $k_3\\neq0$ and $\\nu>0$";
    return c;
  }
  const double s = r.soft->gain_scale, k3 = g[2] * s;
  const Params params = r.study.params();
  const double zeta = params.zeta(), rho = params.rho();
  const double printed = zeta * nu * rho / ((2 * k3 * zeta + 4 * k3) * rho * rho + 2 * k3 * zeta);
  const Model m(params, r.soft->preset, Soft{nu});
  const Controller pid = Gained(g[0] * s, g[1] * s, k3);
  auto alpha_ddot = [&](double A) {
    const double y[kReducedDim] = {0.0, 0.0, A};
    double f[kReducedDim];
    ReducedRhs<double>(m, pid, y, f, -nu);  // slip branch s = +1: phi = -nu
    return f[1];
  };
  const double f0 = alpha_ddot(0.0), f1 = alpha_ddot(1.0);
  const double root = -f0 / (f1 - f0);
  c.evidence = {{"A_plus_printed", "A^+_{\\mathrm{paper}}", printed}, {"A_plus_root", "A:\\ddot\\alpha=0", root}};
  c.reason = fmt::format("the printed formula at $k_3={:g}$ against the zero of the slip branch's "
                         "$\\ddot\\alpha(0,0,A)$ of \\texttt{{{}}}", k3, ToString(r.soft->preset));
  c.verdict = Agree(printed, root) ? ClaimVerdict::kCorrect : ClaimVerdict::kWrong;
  if (c.verdict == ClaimVerdict::kWrong && r.soft->preset != Preset::kPaper) c.qualifier = "for the physics";
  return c;
}

Claim BranchPointIsStationary(const StudyResults& r) {
  Claim c = NewClaim("a_plus_stationary",
          "$(\\alpha,\\dot\\beta,A)=(0,0,A^\\pm)$ is a semistable stationary solution");
  const SoftSection* soft = SoftRuns(r, &c);
  if (soft == nullptr) return c;
  const InclusionCheck& ic = soft->inclusion;
  c.evidence = {{"slip_beta_ddot", "\\ddot\\beta_{\\mathrm{slip}}", ic.slip_beta_ddot},
                {"stick_alpha_ddot", "\\ddot\\alpha_{\\mathrm{stick}}", ic.stick_alpha_ddot}};
  // The library's test (CheckBranchFixedPoint): both accelerations zero to 1e-14.
  c.verdict = ic.equilibrium_of_inclusion ? ClaimVerdict::kCorrect : ClaimVerdict::kWrong;
  c.reason = "a stationary point of the inclusion needs both accelerations zero there";
  return c;
}

Claim SwitchingIsRounding(const StudyResults& r) {
  Claim c = NewClaim("switching_random", "switching comes from rounding errors; the period is random");
  const SoftSection* soft = SoftRuns(r, &c);
  if (soft == nullptr) return c;
  const CycleSummary& cy = soft->cycle;
  const auto [end, tau] = PidFate(*soft);
  if (EndedEarly("PID", end, tau, &c)) {  // the claim explains a cycle: a run that falls has none
    c.reason += ": no stick--slip cycle whose switching the claim explains";
    return c;
  }
  if (cy.switch_times.empty()) {
    c.reason = "the exact solution never switches";
    return c;
  }
  // Only what was measured: the period of a cycle found, the spread of noisy runs that switched.
  if (cy.periodic) c.evidence.push_back({"period", "T", cy.period});
  if (cy.noise_runs > 0 && std::isfinite(cy.switch_time_std)) {
    c.evidence.push_back({"noise_switch_time_std", "\\sigma_{\\mathrm{switch}}", cy.switch_time_std});
  }
  c.verdict = ClaimVerdict::kWrong;
  c.reason = cy.periodic ? "the exact event-driven solution switches, periodically"
                         : "the exact event-driven solution switches without any noise";
  return c;
}

// Stabilised means coming to rest at the upright. A fall is the plainest failure; a stick-slip
// cycle that persists is one too (the wheel is never regulated: SOFT.md section 5).
Claim PidCannotStabiliseSoft(const StudyResults& r) {
  Claim c = NewClaim("pid_soft", "the PID cannot stabilise the WIP on soft ground");
  const SoftSection* soft = SoftRuns(r, &c);
  if (soft == nullptr) return c;
  const CycleSummary& cy = soft->cycle;
  const auto [end, tau] = PidFate(*soft);
  if (EndedEarly("PID", end, tau, &c)) {
    if (end == Termination::kFell) {
      c.verdict = ClaimVerdict::kCorrect;
      c.qualifier = "falls";
      c.reason += ": the PID does not hold the robot up";
    }
    return c;
  }
  if (cy.periodic) {  // the cycle's ranges exist only where it has one
    c.evidence = {{"alpha_max", "\\max|\\alpha|", cy.alpha.hi}, {"beta_dot_max", "\\max|\\dot\\beta|", cy.beta_dot.hi}};
    c.verdict = ClaimVerdict::kCorrect;
    c.qualifier = fmt::format("in substance: a stick-slip cycle with |alpha| <= {:.3g}", cy.alpha.hi);
    c.reason = "a stick--slip cycle persists: the robot never comes to rest";
    return c;
  }
  // No fall and no cycle: stabilised where the run ends at rest, stuck at the upright.
  const State& f = soft->pid.final;
  c.evidence = {{"final_alpha", "\\alpha(\\tau_{\\mathrm{end}})", f.alpha},
                {"final_alpha_dot", "\\dot\\alpha(\\tau_{\\mathrm{end}})", f.alpha_dot},
                {"final_A", "A(\\tau_{\\mathrm{end}})", f.A},
                {"final_mode", "\\mathrm{mode}(\\tau_{\\mathrm{end}})", double(soft->pid.final_mode)}};
  // At rest in stick at the upright: alpha'' = sin alpha - c_a h vanishes, so the torque does
  // (the report's soft PID has h0 = 0: h = k3 A).
  const double k3 = r.study.soft_pid_gains[2] * soft->gain_scale;
  const bool at_rest = soft->pid.final_mode == 0 && std::fabs(f.alpha) < 1e-6 &&
                       std::fabs(f.alpha_dot) < 1e-6 && std::fabs(k3 * f.A) < 1e-6;
  if (at_rest) {
    c.verdict = ClaimVerdict::kWrong;
    c.reason = "the run comes to rest at the upright with the wheel stuck";
  } else {
    c.reason = "the run neither falls, nor settles into a cycle, nor comes to rest";
  }
  return c;
}

}  // namespace

std::vector<Claim> EvaluateClaims(const StudyResults& r) {
  return {ThreeEquilibriaAboveThreshold(r), UprightIsACenter(r),     InclineRestTilt(r),
          WheelAtRestOnIncline(r),          LoopBoundsCaughtRegion(r), PidCondition(r),
          GainStabilisesTheRobot(r),        SoftPdSettles(r),        BetaIsLinear(r),
          BlockedWheelThreshold(r),         BranchIntegralState(r),  BranchPointIsStationary(r),
          SwitchingIsRounding(r),           PidCannotStabiliseSoft(r)};
}

}  // namespace wip
