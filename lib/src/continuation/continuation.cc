// Continue: the equilibrium branch in one parameter, and fold and Hopf curves in two, each a
// curve of F(z) = 0 traced by engine.cc with its test functions (continuation.h).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "../roots.h"
#include "continuation_internal.h"
#include "wip/error.h"
#include "wip/field_mention.h"
#include "wip/limits.h"

namespace wip {

std::string_view ToString(ContinuationStart start) { return NameIn(kContinuationStartNames, start); }
std::string_view ToString(SpecialKind kind) { return NameIn(kSpecialKindNames, kind); }
std::string_view ToString(CurveKind kind) { return NameIn(kCurveKindNames, kind); }

std::string HopfVerdict(double l1) {
  if (l1 < 0.0) return "supercritical (l1 < 0): a small stable cycle is born, the robot wobbles";
  if (l1 > 0.0) return "subcritical (l1 > 0): an unstable cycle shrinks onto it, the robot falls";
  return "degenerate (l1 = 0)";
}

namespace {

// A k3 range must not contain 0 (the PID equilibrium A* = h*/k3 leaves to infinity there).
void RequireK3Range(const std::string& field, double lo, double hi) {
  if (std::min(lo, hi) <= 0.0 && std::max(lo, hi) >= 0.0) {
    throw invalid_argument(field, fmt::format("{} range [{:g}, {:g}] of k3 contains 0, where the "
                                              "PID equilibrium A* = h*/k3 is lost: allowed a range "
                                              "of one sign", field, lo, hi));
  }
}

}  // namespace

void ContinuationOptions::Validate() const {
  if (parameter == Parameter::kNu && start != ContinuationStart::kStickSlip) {
    throw invalid_choice("param", fmt::format("param = nu with start = {}: nu enters only the "
                                              "soft ground's stick-slip: allowed {}, or {} one of {}",
                                              ToString(start), FieldMention("start", {"stick-slip"}),
                                              FieldMention("param"), AllowedNames(kSmoothParameterNames)));
  }
  RequireModelParameter("param", parameter, "a continuation (the continuous law's branches)");
  if (parameter == Parameter::kEps && start == ContinuationStart::kStickSlip) {
    throw invalid_argument("param", "param = eps with start = stick-slip: soft ground is flat: "
                                    "allowed nu, k1, k2, k3, h0, zeta, rho");
  }
  RequireParameterValue(parameter, "from", from);
  RequireParameterValue(parameter, "to", to);
  if (from == to) {
    throw invalid_argument("to", fmt::format("to = {:g} equals from: allowed a range FROM != TO", to));
  }
  if (parameter == Parameter::kK3) RequireK3Range("from", from, to);
  const bool curve = start == ContinuationStart::kFold || start == ContinuationStart::kHopf;
  if (parameter2.has_value() != curve) {
    throw invalid_choice("param2", curve ? fmt::format("start = {} continues a curve in two "
                                                       "parameters: allowed {}", ToString(start),
                                                       Together({FieldMention("param2", {"NAME2"}),
                                                                 NumberMention("from2", "X2"),
                                                                 NumberMention("to2", "Y2")}))
                                           : fmt::format("param2 is given with start = {}: "
                                                         "allowed only with {}", ToString(start),
                                                         FieldMention("start", {"fold", "hopf"})));
  }
  if (parameter == Parameter::kNu && (!(from > 0.0) || !(to > 0.0))) {
    throw invalid_argument(from > 0.0 ? "to" : "from",
                           fmt::format("nu range [{:g}, {:g}] reaches 0, where the stick-slip "
                                       "cycle's friction margins divide by nu: allowed (0, 100]",
                                       from, to));
  }
  if (parameter2) {
    RequireModelParameter("param2", *parameter2, "a continuation (the continuous law's branches)");
    RequireSmoothParameter("param2", *parameter2);
    if (*parameter2 == parameter) {
      throw invalid_argument("param2", fmt::format("param2 = {} equals param: allowed another of "
                                                   "{}", ToString(parameter),
                                                   AllowedNames(kSmoothParameterNames)));
    }
    RequireParameterValue(*parameter2, "from2", from2);
    RequireParameterValue(*parameter2, "to2", to2);
    if (from2 == to2) {
      throw invalid_argument("to2", fmt::format("to2 = {:g} equals from2: allowed FROM2 != TO2", to2));
    }
    if (*parameter2 == Parameter::kK3) RequireK3Range("from2", from2, to2);
  }
  RequireInRange("alpha", alpha, -M_PI, M_PI, true, true);
  RequireInRange("max_step", max_step, 0.0, 1.0, false, true);
  RequireInRange("min_step", min_step, 0.0, max_step, false, true);
  limits::RequireCount("max_points", max_points, 2, 1'000'000);
  RequireInRange("rtol", rtol, 1e-13, 1e-6, true, true);
}

namespace detail {

Setting SettingOf(const Model& model, const Gains& gains, Parameter p1,
                  std::optional<Parameter> p2) {
  Setting s;
  s.preset = model.preset();
  const Controller c = ControllerWith(gains);
  for (int i = 0; i < kParameterCount; ++i) s.base[i] = Get(static_cast<Parameter>(i), model, c);
  s.p1 = p1;
  s.p2 = p2;
  s.pid = gains.k3 != 0.0 || p1 == Parameter::kK3 || p2 == Parameter::kK3;
  return s;
}

namespace {

template <int N>
using Jet = ceres::Jet<double, N>;

// Equilibria in one parameter: F(u, lambda) = G (EquilibriumTaylor), its gradient by Jets.
CurveSystem EquilibriumSystem(const Setting& s) {
  return {1, [s](const Vec& z, Vec* f, Mat* j) {
            const Jet<2> zj[2] = {Jet<2>(z[0], 0), Jet<2>(z[1], 1)};
            const Jet<2> g = EquilibriumTaylor(s, zj).value;
            (*f)[0] = g.a;
            j->row(0) = g.v.transpose();
          }};
}

// Fold (F2 = G_u) or Hopf (F2 = H, the Hurwitz test) points in two parameters, by Jets.
CurveSystem CodimOneSystem(const Setting& s, CurveKind kind) {
  return {2, [s, kind](const Vec& z, Vec* f, Mat* j) {
            const Jet<3> zj[3] = {Jet<3>(z[0], 0), Jet<3>(z[1], 1), Jet<3>(z[2], 2)};
            const SecondOrder<Jet<3>> g = EquilibriumTaylor(s, zj);
            const Jet<3> second = kind == CurveKind::kFolds ? g.first : HopfTestAt(s, zj).h;
            (*f)[0] = g.value.a;
            (*f)[1] = second.a;
            j->row(0) = g.value.v.transpose();
            j->row(1) = second.v.transpose();
          }};
}

Eigen::Matrix3d JacobianAt(const Setting& s, const Vec& z) {
  return FlowJacobian(FlowAt(s, z.data()), StateAt(s, z.data()));
}

std::vector<std::complex<double>> EigenvaluesAt(const Setting& s, const Vec& z) {
  const int n = s.dim();
  const Mat j = JacobianAt(s, z).topLeftCorner(n, n);
  Eigen::EigenSolver<Mat> solver(j, false);
  std::vector<std::complex<double>> out;
  for (int i = 0; i < n; ++i) out.push_back(solver.eigenvalues()[i]);
  std::sort(out.begin(), out.end(), [](const auto& x, const auto& y) {
    return x.real() != y.real() ? x.real() > y.real() : x.imag() > y.imag();
  });
  return out;
}

// l1 at z where the Hopf test vanishes with omega^2 > 0; empty elsewhere.
std::optional<double> LyapunovAt(const Setting& s, const Vec& z) {
  if (!(HopfTestAt(s, z.data()).omega_squared > 0.0)) return std::nullopt;
  return HopfNormalFormOf(FlowAt(s, z.data()), StateAt(s, z.data()), s.dim()).lyapunov_coefficient;
}

ContinuationPoint PointOf(const Setting& s, const CurveSample& c) {
  ContinuationPoint p;
  p.parameter = c.z[1];
  if (s.p2) p.parameter2 = c.z[2];
  const std::array<double, 3> x = StateAt(s, c.z.data());
  p.alpha = x[0];
  p.A = x[2];
  p.eigenvalues = EigenvaluesAt(s, c.z);
  double scale = 1.0;
  for (const auto& e : p.eigenvalues) scale = std::max(scale, std::abs(e));
  p.type = ClassifyByEigenvalues(p.eigenvalues, scale);
  p.special = c.special;
  return p;
}

std::vector<TestFunction> EquilibriumTests(const Setting& s, const CurveSystem& system) {
  return {
      // Fold: dlambda/ds = 0 (G_u = 0 with G_lambda != 0).
      {SpecialKind::kFold, [](const Vec&, const Vec& t) { return t[1]; }},
      // Branch point: det [G_u G_lambda; t] changes sign where the gradient of G passes through 0.
      {SpecialKind::kBranchPoint,
       [system](const Vec& z, const Vec& t) {
         Vec f(1);
         Mat j(1, 2);
         system.evaluate(z, &f, &j);
         return j(0, 0) * t[1] - j(0, 1) * t[0];
       }},
      // Hopf: the Hurwitz determinant (checked for omega^2 > 0 when found).
      {SpecialKind::kHopf, [s](const Vec& z, const Vec&) { return HopfTestAt(s, z.data()).h; }},
  };
}

std::vector<TestFunction> CurveTests(const Setting& s, CurveKind kind) {
  if (kind == CurveKind::kFolds) {
    return {
        // Cusp: G_uu = 0 on the fold curve.
        {SpecialKind::kCusp,
         [s](const Vec& z, const Vec&) { return EquilibriumTaylor(s, z.data()).second; }},
        // Bogdanov-Takens: the zero eigenvalue of the fold is double, the trace vanishes.
        {SpecialKind::kBogdanovTakens,
         [s](const Vec& z, const Vec&) { return HopfTestAt(s, z.data()).trace; }},
    };
  }
  return {
      {SpecialKind::kGeneralisedHopf,
       [s](const Vec& z, const Vec&) { return LyapunovAt(s, z).value_or(NAN); }},
      // Bogdanov-Takens: omega^2 -> 0, the pair +-i omega becomes a double zero.
      {SpecialKind::kBogdanovTakens,
       [s](const Vec& z, const Vec&) { return HopfTestAt(s, z.data()).omega_squared; }},
  };
}


// Turns the traced samples into the Branch's points and special points, checking each Hopf
// candidate: a real pair +-lambda (omega^2 <= 0) or a zero eigenvalue is no Hopf point.
void Collect(const Setting& s, const Trace& trace, Branch* b) {
  for (const CurveSample& c : trace.samples) {
    ContinuationPoint p = PointOf(s, c);
    if (b->curve == CurveKind::kHopf) p.lyapunov_coefficient = LyapunovAt(s, c.z);
    if (c.special) {
      SpecialPoint sp;
      sp.kind = *c.special;
      const HopfTest<double> test = HopfTestAt(s, c.z.data());
      switch (sp.kind) {
        case SpecialKind::kHopf:
          if (!(test.omega_squared > 0.0) || test.det == 0.0) {
            ++b->rejected_neutral_saddles;
            p.special.reset();
            b->points.push_back(p);
            continue;
          }
          sp.frequency = std::sqrt(test.omega_squared);
          sp.lyapunov_coefficient = LyapunovAt(s, c.z);
          p.lyapunov_coefficient = sp.lyapunov_coefficient;
          sp.note = HopfVerdict(*sp.lyapunov_coefficient);
          break;
        case SpecialKind::kFold:
          sp.note = "limit point: two equilibria meet (G = G_alpha = 0), the branch turns back";
          break;
        case SpecialKind::kBranchPoint:
          sp.note = "branch point: G = G_alpha = G_parameter = 0, a pitchfork of the symmetric case";
          break;
        case SpecialKind::kGeneralisedHopf:
          sp.lyapunov_coefficient = 0.0;
          sp.frequency = std::sqrt(std::max(test.omega_squared, 0.0));
          sp.note = "the first Lyapunov coefficient changes sign: sub- and supercritical meet";
          break;
        case SpecialKind::kBogdanovTakens:
          sp.note = "double zero eigenvalue: fold and Hopf (or neutral saddle) curves meet";
          break;
        case SpecialKind::kCusp:
          sp.note = "G = G_alpha = G_alpha_alpha = 0: two fold curves meet in a cusp";
          break;
        case SpecialKind::kEnd:
          sp.note = "the branch left the range";
          break;
        case SpecialKind::kFoldOfCycles:
        case SpecialKind::kPeriodDoubling:
        case SpecialKind::kStructureChange:
          sp.note = "a cycle's special point (not on an equilibrium curve)";
          break;
      }
      sp.point = p;
      b->special_points.push_back(sp);
    }
    b->points.push_back(p);
  }
}

// The starting equilibrium at parameter = from: Newton on G from the guess (roots.h).
Vec StartingPoint(const Setting& s, const ContinuationOptions& o) {
  const double guess = s.pid ? 0.0 : o.alpha;
  const double bound = s.pid ? 1e6 : M_PI;
  const auto g = [&](double u) {
    const double z[2] = {u, o.from};
    const SecondOrder<double> t = EquilibriumTaylor(s, z);
    return std::pair<double, double>{t.value, t.first};
  };
  const NewtonResult r = NewtonRoot(g, guess, -bound, bound);
  if (!r.converged && s.pid) {  // the integral state A solves a linear equation: k3 N(0) = 0
    throw invalid_argument("from", fmt::format("no PID equilibrium (alpha = 0, |A| <= 1e6) at "
                                               "{} = {:g}: allowed a value where the integral "
                                               "state A* = h*/k3 is finite",
                                               ToString(o.parameter), o.from));
  }
  if (!r.converged) {
    throw invalid_argument("alpha", fmt::format("no equilibrium found from alpha = {:g} at {} = "
                                                "{:g}: allowed a guess near an equilibrium in "
                                                "[-pi, pi]", o.alpha, ToString(o.parameter),
                                                o.from));
  }
  Vec z(2);
  z << r.x, o.from;
  return z;
}

TraceOptions BoxOf(const Setting& s, const ContinuationOptions& o) {
  TraceOptions t;
  t.max_step = o.max_step;
  t.initial_step = std::min(1e-3, o.max_step);
  t.min_step = o.min_step;
  t.max_points = o.max_points;
  const int n = s.unknowns();
  t.lo.resize(n);
  t.hi.resize(n);
  const double bound = s.pid ? 1e6 : M_PI;
  t.lo[0] = -bound;
  t.hi[0] = bound;
  t.lo[1] = std::min(o.from, o.to);
  t.hi[1] = std::max(o.from, o.to);
  if (n == 3) {
    t.lo[2] = std::min(o.from2, o.to2);
    t.hi[2] = std::max(o.from2, o.to2);
    t.stop_when_closed = true;
  }
  return t;
}

}  // namespace

Branch EquilibriumBranch(const Setting& s, const ContinuationOptions& o) {
  Branch b;
  b.curve = CurveKind::kEquilibria;
  b.parameter = o.parameter;
  b.pid = s.pid;
  const CurveSystem system = EquilibriumSystem(s);
  Vec orient = Vec::Zero(2);
  orient[1] = o.to > o.from ? 1.0 : -1.0;
  const Trace trace =
      TraceCurve(system, StartingPoint(s, o), orient, EquilibriumTests(s, system), BoxOf(s, o));
  Collect(s, trace, &b);
  b.message = trace.message;
  return b;
}

const SpecialPoint& RequireSpecialPoint(const Branch& branch, SpecialKind wanted,
                                        const ContinuationOptions& o, std::string_view at) {
  const SpecialPoint* found = FirstSpecialPoint(branch, wanted);
  if (!found) {
    throw invalid_argument("start", fmt::format("no {} point on the {} branch from {:g} to {:g}{}: "
                                                "allowed a range that crosses one",
                                                ToString(wanted), ToString(o.parameter), o.from,
                                                o.to, at));
  }
  return *found;
}

namespace {

// A fold or Hopf curve from the first such point on the branch at parameter2 = from2, both ways.
Branch CodimOneCurve(const Model& model, const Gains& gains, const ContinuationOptions& o) {
  const CurveKind kind =
      o.start == ContinuationStart::kFold ? CurveKind::kFolds : CurveKind::kHopf;
  const SpecialKind wanted = kind == CurveKind::kFolds ? SpecialKind::kFold : SpecialKind::kHopf;
  Setting one = SettingOf(model, gains, o.parameter, std::nullopt);
  one.base[static_cast<int>(*o.parameter2)] = o.from2;
  one.pid = one.pid || *o.parameter2 == Parameter::kK3;
  const Branch first = EquilibriumBranch(one, o);
  const SpecialPoint& start = RequireSpecialPoint(
      first, wanted, o, fmt::format(" at {} = {:g}", ToString(*o.parameter2), o.from2));
  Setting s = one;
  s.p2 = o.parameter2;
  Vec z0(3);
  z0 << (s.pid ? start.point.A : start.point.alpha), start.point.parameter, o.from2;
  const CurveSystem system = CodimOneSystem(s, kind);
  const std::vector<TestFunction> tests = CurveTests(s, kind);
  const TraceOptions box = BoxOf(s, o);
  Vec orient = Vec::Zero(3);
  orient[2] = o.to2 > o.from2 ? 1.0 : -1.0;
  Trace forward = TraceCurve(system, z0, orient, tests, box);
  Trace backward = TraceCurve(system, z0, -orient, tests, box);
  Trace whole;
  for (auto i = backward.samples.rbegin(); i != backward.samples.rend(); ++i) {
    whole.samples.push_back(*i);
  }
  if (!whole.samples.empty()) whole.samples.pop_back();  // the start, again first in forward
  for (const CurveSample& c : forward.samples) whole.samples.push_back(c);
  Branch b;
  b.curve = kind;
  b.parameter = o.parameter;
  b.parameter2 = o.parameter2;
  b.pid = s.pid;
  Collect(s, whole, &b);
  b.message = fmt::format("one way: {}; the other: {}", forward.message, backward.message);
  return b;
}

}  // namespace
}  // namespace detail

Branch Continue(const Model& model, const Gains& gains, const ContinuationOptions& options) {
  options.Validate();
  if (options.start == ContinuationStart::kStickSlip) {
    if (!model.is_soft()) {
      throw invalid_argument("surface", fmt::format("surface = {}: the stick-slip cycle lives on "
                                                    "soft ground: allowed soft",
                                                    SurfaceName(model.surface())));
    }
    return detail::StickSlipBranch(model, gains, options);
  }
  if (!model.is_straight() || model.is_soft()) {
    throw invalid_argument("surface", fmt::format("surface = {}: continuation of equilibria needs "
                                                  "a straight rigid path: allowed flat, incline",
                                                  SurfaceName(model.surface())));
  }
  if (options.start == ContinuationStart::kEquilibrium) {
    return detail::EquilibriumBranch(
        detail::SettingOf(model, gains, options.parameter, std::nullopt), options);
  }
  if (options.start == ContinuationStart::kCycle) return detail::CycleBranch(model, gains, options);
  return detail::CodimOneCurve(model, gains, options);
}

}  // namespace wip
