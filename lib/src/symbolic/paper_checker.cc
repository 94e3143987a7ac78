// CheckPaper (symbolic.h): the paper's printed equations checked against the derived systems.
#include "symbolic_internal.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "wip/error.h"
#include "wip/io.h"

namespace wip::symbolic_detail {

Ground ParseGround(const std::string& name, const std::string& where) {
  if (name == "stick") return {SurfaceKind::kSoft, true, false};
  if (name == "pendulum") return {SurfaceKind::kFlat, false, true};
  try {
    return {ParseSurfaceKind(name), false, false};
  } catch (const invalid_argument&) {
    throw invalid_argument("surface", fmt::format("{}: surface = '{}' is unknown: allowed flat, "
                                                  "incline, soft, curve, stick, pendulum",
                                                  where, name));
  }
}

namespace {

// The paper's parameter point (sections 4-6): zeta = 10, rho = 0.2, eps = 0.2, k = (1.5, 0.05),
// k3 = 0.05, nu = 0.1 on the + branch, and a fixed state for residuals.
exmap PaperPoint() {
  const Symbols& s = Sym();
  const numeric r(1, 5);
  return {{s.zeta, 10}, {s.rho, r}, {s.eps, r}, {s.k1, numeric(3, 2)}, {s.k2, numeric(1, 20)},
          {s.k3, numeric(1, 20)}, {s.h0, 0}, {s.nu, numeric(1, 10)}, {s.sgn, 1},
          {s.alpha, numeric(3, 10)}, {s.alpha_dot, r}, {s.beta_dot, numeric(2, 5)},
          {s.A, numeric(1, 10)}, {s.z, numeric(1, 10)}, {s.z1, numeric(3, 10)},
          {s.h, numeric(7, 10)}, {s.beta, numeric(1, 2)}, {s.lambda, numeric(1, 3)},
          {s.a, numeric(1, 4)}, {s.a_dot, numeric(1, 3)}, {s.I, numeric(1, 7)}};
}

// The derived systems the paper is checked against, computed once per (reference, ground).
class References {
 public:
  const LagrangeSystem& Get(PaperReference reference, SurfaceKind surface) {
    const auto key = std::make_pair(reference, static_cast<int>(surface));
    auto it = cache_.find(key);
    if (it == cache_.end()) {
      const Coupling k =
          reference == PaperReference::kPaper ? CouplingOf(Preset::kPaper) : PhysicsInPaperLook();
      it = cache_.emplace(key, DeriveLagrange(k, surface)).first;
    }
    return it->second;
  }

 private:
  std::map<std::pair<PaperReference, int>, LagrangeSystem> cache_;
};

class PaperChecker {
 public:
  PaperVerdict Check(const Entry& e, const std::map<std::string, bool>& agreed) {
    PaperVerdict v;
    v.label = e.label;
    v.part = e.part;
    v.label_latex = e.label_latex;
    v.part_latex = e.part_latex;
    v.section = e.section;
    v.errata = e.errata;
    v.reference = e.reference;
    v.printed = e.printed;
    ground_ = ParseGround(e.surface, e.where);
    control_ = ParseControl(e.control, e.where);
    const bool law = e.kind == EntryKind::kLaw;
    Outcome mine, other;
    bool torque_paper = false, torque_physics = false;  // torque_pair: row terms of each model
    const PaperReference other_reference =
        e.reference == PaperReference::kPaper ? PaperReference::kPhysics : PaperReference::kPaper;
    const bool torque_pair = e.kind == EntryKind::kTorquePair;
    if (e.kind == EntryKind::kEquation || e.kind == EntryKind::kPolynomial ||
        e.kind == EntryKind::kLinearization) {
      mine = CheckEquation(e, e.reference);
      other = CheckEquation(e, other_reference);
    } else if (law) {
      mine = CheckLaw(e, e.reference);
      other = CheckLaw(e, other_reference);
    } else if (e.kind == EntryKind::kQuantity) {
      mine = CheckQuantity(e, e.reference);
      other = CheckQuantity(e, other_reference);
    } else {  // EntryKind::kTorquePair
      mine = CheckTorquePair(e);
      torque_paper = TorquesAre(e, CouplingOf(Preset::kPaper));
      torque_physics = TorquesAre(e, PhysicsInPaperLook());
    }
    if (torque_pair) {
      v.agrees_with_paper_model = torque_paper;
      v.agrees_with_physics = torque_physics;
    } else {
      const bool paper = e.reference == PaperReference::kPaper;
      v.agrees_with_paper_model = paper ? mine.agrees : other.agrees;
      v.agrees_with_physics = paper ? other.agrees : mine.agrees;
    }
    v.difference = Text(mine.difference);
    v.difference_latex = Latex(mine.difference);
    v.numeric_difference = mine.numeric;
    v.printed_latex = mine.printed_latex;
    v.derived_latex = mine.derived_latex;
    Said fix = mine.fix;
    if (mine.agrees) {
      v.verdict = Verdict::kAgrees;
    } else if (!mine.fix.empty() && !law) {
      v.verdict = torque_pair ? Verdict::kInconsistent : Verdict::kTypo;
    } else if (law) {
      // The rule of equations holds for laws too: a law that one corrected term (or another
      // reading of a bracket) makes conserved is a typo; not_conserved only when none does.
      v.verdict = mine.reading_fix || !mine.fix.empty() ? Verdict::kTypo : Verdict::kNotConserved;
    } else if (!e.follows.empty() && agreed.count(e.follows) && agreed.at(e.follows)) {
      v.verdict = Verdict::kInconsistent;
      fix = {fmt::format("contradicts {}, which agrees with the derivation", e.follows),
             fmt::format("contradicts {}, which agrees with the derivation", TexText(e.follows))};
    } else {
      v.verdict = Verdict::kWrong;
    }
    if (!e.note.empty()) {
      const Said note{e.note, e.note_latex.empty() ? TexText(e.note) : e.note_latex};
      fix = fix.empty() ? note : Said{fix.text + "; " + note.text, fix.latex + "; " + note.latex};
    }
    v.fix = fix.text;
    v.fix_latex = fix.latex;
    return v;
  }

 private:
  struct Outcome {
    bool agrees = false;
    bool reading_fix = false;
    ex difference = 0;
    double numeric = 0.0;
    Said fix;
    std::string printed_latex, derived_latex;
  };

  const LagrangeSystem& System(PaperReference reference) {
    return refs_.Get(reference, ground_.surface);
  }

  // alpha'' and beta'' of the reference, with the entry's control; the stick and pendulum cases.
  std::pair<ex, ex> Accelerations(PaperReference reference) {
    const Symbols& s = Sym();
    const LagrangeSystem& L = System(reference);
    if (ground_.stick) {
      const ex row = L.eq_alpha.subs(lst{s.beta_ddot == 0, s.beta_dot == 0});
      const ex alpha_ddot = GiNaC::lsolve(row == 0, s.alpha_ddot);
      return {WithControl(alpha_ddot, control_), 0};
    }
    ex a = WithControl(L.alpha_ddot, control_), b = WithControl(L.beta_ddot, control_);
    if (ground_.pendulum) {
      a = PendulumLimit(a);
      b = 0;
    }
    return {a, b};
  }

  ex Substitute(const ex& e, const std::pair<ex, ex>& acc) {
    const Symbols& s = Sym();
    return e.subs(lst{s.alpha_ddot == acc.first, s.beta_ddot == acc.second});
  }

  // The residual of a printed relation once the reference's accelerations `acc` are put in.
  std::function<ex(const ex&)> Residual(const Entry& e, PaperReference reference,
                                        const std::pair<ex, ex>& acc) {
    const Symbols& s = Sym();
    if (e.kind == EntryKind::kPolynomial) {
      const ex cubic = PidPolynomial(refs_.Get(reference, SurfaceKind::kFlat));
      return [cubic](const ex& printed) {
        const ex p = printed.expand();
        const int degree = p.degree(Sym().lambda);
        return cubic - p / p.coeff(Sym().lambda, degree);
      };
    }
    if (e.kind == EntryKind::kLinearization) {
      const auto [j10, j11, j12] = PidJacobianRow(refs_.Get(reference, SurfaceKind::kFlat));
      const ex linear = j10 * s.a + j11 * s.a_dot + j12 * s.I;
      return [linear](const ex& printed) { return printed.subs(Sym().a_ddot == linear); };
    }
    return [this, acc](const ex& printed) { return Substitute(printed, acc); };
  }

  bool Zero(const ex& e) {
    if (!NumericallyZero(e)) return false;
    Canonical canonical;
    return canonical.IsZero(e);
  }

  // A quick screen before simplification: the expression at two random points.
  static bool NumericallyZero(const ex& e) {
    const Symbols& s = Sym();
    static const std::vector<std::pair<const symbol*, std::pair<double, double>>> ranges = {
        {&s.alpha, {-1, 1}}, {&s.alpha_dot, {-1, 1}}, {&s.beta, {-1, 1}}, {&s.beta_dot, {-1, 1}},
        {&s.A, {-1, 1}}, {&s.zeta, {1, 10}}, {&s.rho, {0.1, 0.9}}, {&s.eps, {-0.5, 0.5}},
        {&s.h, {-1, 1}}, {&s.k1, {0.5, 3}}, {&s.k2, {0.1, 1}}, {&s.k3, {0.1, 1}},
        {&s.h0, {-1, 1}}, {&s.nu, {0.1, 0.5}}, {&s.sgn, {1, 1}}, {&s.lambda, {-1, 1}},
        {&s.z, {-0.5, 0.5}}, {&s.z1, {-1, 1}}, {&s.a, {-1, 1}}, {&s.a_dot, {-1, 1}},
        {&s.a_ddot, {-1, 1}}, {&s.I, {-1, 1}}, {&s.alpha_ddot, {-1, 1}},
        {&s.beta_ddot, {-1, 1}}};
    std::mt19937_64 rng(12345);
    const ex plain = Canonical::ToSymbols(e);
    for (int trial = 0; trial < 2; ++trial) {
      exmap values;
      for (const auto& [sym, range] : ranges) {
        values[*sym] = std::uniform_real_distribution<double>(range.first, range.second)(rng);
      }
      const ex v = plain.subs(values).evalf();
      if (!GiNaC::is_a<numeric>(v)) return true;  // leave it to the exact test
      if (std::abs(GiNaC::ex_to<numeric>(v).to_double()) > 1e-9) return false;
    }
    return true;
  }

  // Single-term typos: one term of the printed expression with its sign flipped, doubled or
  // halved. Returns the description of the first, in canonical order, that makes `residual`
  // vanish.
  Said FindTypo(const ex& printed, const std::function<ex(const ex&)>& residual) {
    const ex expanded = printed.expand();
    std::vector<std::pair<std::string, ex>> terms;  // canonical text, term
    if (GiNaC::is_a<GiNaC::add>(expanded)) {
      for (size_t i = 0; i < expanded.nops(); ++i) {
        terms.push_back({Text(expanded.op(i)), expanded.op(i)});
      }
    } else if (!expanded.is_zero()) {
      terms.push_back({Text(expanded), expanded});
    }
    std::sort(terms.begin(), terms.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    const std::vector<std::pair<numeric, std::string>> changes = {
        {-1, "the sign of"}, {2, "a factor 2 missing in"}, {numeric(1, 2), "a spurious factor 2 in"}};
    for (const auto& [text, term] : terms) {
      for (const auto& [factor, what] : changes) {
        if (Zero(residual(expanded + (factor - 1) * term))) {
          const ex shown = Canonical::ToSymbols(term);
          return {fmt::format("{} the term {}", what, Text(shown)),
                  fmt::format("{} the term ${}$", what, Latex(shown))};
        }
      }
    }
    return {};
  }

  Outcome CheckEquation(const Entry& e, PaperReference reference) {
    Outcome o;
    const ex printed = ParseEquation(e.printed, e.table, e.where);
    const auto acc = e.kind == EntryKind::kEquation ? Accelerations(reference) : std::pair<ex, ex>{0, 0};
    const auto residual = Residual(e, reference, acc);
    const ex r = residual(printed);
    o.printed_latex = Latex(printed) + " = 0";
    Canonical canonical;
    o.difference = canonical.Display(r);
    o.agrees = o.difference.is_zero();
    o.numeric = std::fabs(ToDouble(Canonical::ToSymbols(o.difference).subs(PaperPoint())));
    if (!o.agrees) o.fix = FindTypo(printed, residual);
    if (e.kind == EntryKind::kEquation) {
      o.derived_latex = "\\ddot\\alpha = " + Latex(Canonical::ToSymbols(GiNaC::collect(
                                                   GiNaC::normal(acc.first),
                                                   lst{Sym().alpha_dot, Sym().h})));
    }
    return o;
  }

  // dE/dtau along the reference flow minus the printed rate (0 when none is printed: then k2 = 0).
  Outcome CheckLaw(const Entry& e, PaperReference reference) {
    const Symbols& s = Sym();
    Outcome o;
    const auto acc = Accelerations(reference);
    const ex rate = e.rate.empty() ? ex(0) : Parse(e.rate, e.table, e.where);
    auto residual = [&](const ex& law) {
      const ex along = AlongFlow(law, acc.first) - rate;
      return e.rate.empty() ? along.subs(lst{s.k2 == 0, s.k3 == 0}) : along;
    };
    const ex printed = Parse(e.printed, e.table, e.where);
    o.printed_latex = Latex(printed);
    Canonical canonical;
    o.difference = canonical.Display(residual(printed));
    o.agrees = o.difference.is_zero();
    o.numeric = std::fabs(ToDouble(Canonical::ToSymbols(o.difference).subs(PaperPoint())));
    if (o.agrees) return o;
    for (const std::string& reading : e.readings) {
      if (Zero(residual(Parse(reading, e.table, e.where)))) {
        o.reading_fix = true;
        o.fix = {"conserved when the unbalanced bracket is read as " + reading,
                 "conserved when the unbalanced bracket is read as $" +
                     Latex(Parse(reading, e.table, e.where)) + "$"};
        return o;
      }
    }
    const Said typo = FindTypo(printed, residual);
    if (!typo.empty()) {
      o.fix = {"conserved with " + typo.text + " corrected",
               "conserved with " + typo.latex + " corrected"};
    }
    return o;
  }

  // The printed row terms are -c_a h (alpha row) and +c_b h (beta row) of the coupling.
  bool TorquesAre(const Entry& e, const Coupling& k) {
    const Symbols& s = Sym();
    Canonical canonical;
    return canonical.IsZero(Parse(e.alpha_torque, e.table, e.where) + k.c_a * s.h) &&
           canonical.IsZero(Parse(e.beta_torque, e.table, e.where) - k.c_b * s.h);
  }

  Outcome CheckTorquePair(const Entry& e) {
    const Symbols& s = Sym();
    Outcome o;
    const ex qa = s.zeta * Parse(e.alpha_torque, e.table, e.where);  // Q_alpha / zeta is the row term
    const ex qb = s.rho * Parse(e.beta_torque, e.table, e.where);    // Q_beta / rho likewise
    o.printed_latex = fmt::format("Q_\\alpha = {},\\ Q_\\beta = {}", Latex(qa), Latex(qb));
    o.derived_latex = "Q_\\alpha + Q_\\beta = 0";
    Canonical canonical;
    o.difference = canonical.Display(qa + qb);
    o.agrees = o.difference.is_zero();
    o.numeric = std::fabs(ToDouble(o.difference.subs(PaperPoint())));
    if (!o.agrees) {
      o.fix = {fmt::format("net torque Q_alpha + Q_beta = {} acts from nowhere; one motor torque "
                           "mu = 2 M r g h gives Q_alpha = -Q_beta", Text(o.difference)),
               fmt::format("net torque $Q_\\alpha + Q_\\beta = {}$ acts from nowhere; one motor "
                           "torque $\\mu = 2Mrgh$ gives $Q_\\alpha = -Q_\\beta$",
                           Latex(o.difference))};
    }
    return o;
  }

  // Derived quantities of the paper's sections 3-6.
  Outcome CheckQuantity(const Entry& e, PaperReference reference) {
    const Symbols& s = Sym();
    Outcome o;
    const LagrangeSystem& L = System(reference);
    const auto acc = Accelerations(reference);
    const ex printed = ParseEquation(e.printed, e.table, e.where);
    o.printed_latex = Latex(printed);
    Canonical canonical;
    auto compare = [&](const ex& derived) {
      o.derived_latex = Latex(Canonical::ToSymbols(GiNaC::normal(derived)));
      o.difference = canonical.Display(derived - printed);
      o.agrees = o.difference.is_zero();
      o.numeric = std::fabs(ToDouble(Canonical::ToSymbols(o.difference).subs(PaperPoint())));
      if (!o.agrees) {
        o.fix = FindTypo(printed, [&](const ex& p) { return derived - p; });
      }
    };
    const ex static_alpha = acc.first.subs(s.alpha_dot == 0);  // alpha''(alpha) at rest
    if (e.quantity == "k1_threshold") {
      // G'(0) = 0: the k1 at which the upright equilibrium changes type (pitchfork).
      const ex slope = GiNaC::normal(static_alpha.diff(s.alpha).subs(s.alpha == 0)).numer();
      compare(GiNaC::lsolve(slope == 0, s.k1));
    } else if (e.quantity == "k1_min_pid" || e.quantity == "k3_max") {
      const ex cubic = PidPolynomial(refs_.Get(reference, SurfaceKind::kFlat));
      const ex a1 = cubic.coeff(s.lambda, 2), a2 = cubic.coeff(s.lambda, 1), a3 = cubic.coeff(s.lambda, 0);
      if (e.quantity == "k1_min_pid") {
        compare(GiNaC::lsolve(a2 == 0, s.k1));  // a2 > 0 <=> k1 > k1_min
      } else {
        compare(GiNaC::lsolve(a1 * a2 - a3 == 0, s.k3));  // Hurwitz: a1 a2 > a3
      }
    } else if (e.quantity == "A_branch") {
      // The fixed point of the (alpha, alpha', A) branch flow: alpha = alpha' = 0, alpha'' = 0.
      const ex at_rest = GiNaC::normal(acc.first.subs(lst{s.alpha == 0, s.alpha_dot == 0})).numer();
      compare(GiNaC::lsolve(at_rest == 0, s.A));
    } else if (e.quantity == "damping_weight") {
      // f(alpha): alpha'' a(alpha) = ... - 2 f(alpha) h, the weight of the torque.
      const ex a = 2 + s.zeta * GiNaC::pow(GiNaC::sin(s.alpha - s.eps), 2);
      compare(GiNaC::normal(-(a * L.alpha_ddot).diff(s.h) / 2));
    } else if (e.quantity == "beta_ddot_stationary") {
      // The wheel acceleration with the body at rest: the beta row with alpha'' = alpha' = 0 and
      // the entry's control.
      const ex row =
          WithControl(L.eq_beta, control_).subs(lst{s.alpha_ddot == 0, s.alpha_dot == 0});
      compare(GiNaC::lsolve(row == 0, s.beta_ddot));
    } else if (e.quantity == "stick_friction_at_rest") {
      // The friction f = -phi that holds the wheel with the body at rest (SOFT.md section 1): the
      // beta row with alpha'' = alpha' = beta'' = beta' = 0 solved for phi = -nu sgn.
      const ex row = WithControl(L.eq_beta, control_)
                         .subs(lst{s.alpha_ddot == 0, s.alpha_dot == 0, s.beta_ddot == 0,
                                   s.beta_dot == 0});
      compare(GiNaC::normal(s.nu * GiNaC::lsolve(row == 0, s.sgn)));
    } else if (e.quantity == "stationary") {
      // Same zero set as alpha''|alpha'=0: the numerators differ by a factor free of alpha (a
      // printed fraction is equivalent where its denominator does not vanish).
      const ex derived = GiNaC::normal(static_alpha).numer();
      const ex printed_numerator = GiNaC::normal(printed).numer();
      o.derived_latex = Latex(derived) + " = 0";
      auto wronskian = [&](const ex& p) {
        const ex n = GiNaC::normal(p).numer();
        return n.diff(s.alpha) * derived - n * derived.diff(s.alpha);
      };
      o.difference = canonical.Display(wronskian(printed));
      o.agrees = o.difference.is_zero() && !printed_numerator.is_zero();
      o.numeric = std::fabs(ToDouble(o.difference.subs(PaperPoint())));
      if (!o.agrees) {
        o.fix = FindTypo(printed, wronskian);
      } else {
        const ex factor = canonical.Display(printed_numerator / derived);
        o.fix = {"the same zero set: its numerator is the derived one times " + Text(factor),
                 "the same zero set: its numerator is the derived one times $" + Latex(factor) +
                     "$"};
      }
    } else if (e.quantity == "alpha_s_root") {
      // The printed root must solve alpha''(alpha) = 0 (uncontrolled); checked in 30 digits at 20
      // random (zeta, eps), since arctan does not simplify.
      CheckRoot(e, static_alpha, printed, &o);
    } else if (e.quantity == "beta_ddot_at_equilibrium") {
      // beta'' at the equilibrium near upright, at the paper's parameters (alpha_0 by Newton).
      exmap point = PaperPoint();
      point.erase(s.alpha);
      point.erase(s.alpha_dot);
      const ex g = static_alpha.subs(point);
      double alpha0 = 0.0;
      for (int i = 0; i < 60; ++i) {
        const double value = ToDouble(g.subs(s.alpha == alpha0));
        const double slope = ToDouble(g.diff(s.alpha).subs(s.alpha == alpha0));
        alpha0 -= value / slope;
      }
      const ex at = acc.second.subs(point).subs(lst{s.alpha == alpha0, s.alpha_dot == 0});
      const double beta_ddot = ToDouble(at);
      const double printed_value = ToDouble(printed.subs(point));
      o.numeric = std::fabs(beta_ddot - printed_value);
      o.agrees = o.numeric < 1e-12;
      o.difference = numeric(beta_ddot - printed_value);
      o.derived_latex = fmt::format("\\ddot\\beta(\\alpha_0={:.10f}) = {:.10f}", alpha0, beta_ddot);
    } else {
      throw invalid_argument("quantity", fmt::format("{}: quantity = '{}' is unknown", e.where,
                                                     e.quantity));
    }
    return o;
  }

  void CheckRoot(const Entry& e, const ex& g, const ex& printed, Outcome* o) {
    const Symbols& s = Sym();
    std::mt19937_64 rng(99);
    double worst = 0.0, worst_negated = 0.0;
    const ScopedDigits digits(30);
    for (int i = 0; i < 20; ++i) {
      const exmap point = {{s.zeta, std::uniform_real_distribution<double>(1, 20)(rng)},
                           {s.eps, std::uniform_real_distribution<double>(0.05, 1.0)(rng)},
                           {s.rho, 0.2}};
      const ex root = printed.subs(point);
      worst = std::max(worst, std::fabs(ToDouble(g.subs(point).subs(s.alpha == root))));
      worst_negated =
          std::max(worst_negated, std::fabs(ToDouble(g.subs(point).subs(s.alpha == -root))));
    }
    o->agrees = worst < 1e-20;
    o->numeric = worst;
    o->difference = numeric(worst);
    o->derived_latex = "\\ddot\\alpha(\\alpha_s)|_{\\dot\\alpha=0} = 0";
    if (!o->agrees && worst_negated < 1e-20) {
      o->fix = {"the sign: -(" + e.printed + ") solves it",
                "the sign: $" + Latex(-printed) + "$ solves it"};
    }
  }

  References refs_;
  Ground ground_;
  Control control_ = Control::kNone;
};

}  // namespace
}  // namespace wip::symbolic_detail

namespace wip {

using namespace symbolic_detail;  // the layer's shared parts (symbolic_internal.h)

std::string_view ToString(Verdict verdict) { return NameIn(kVerdictNames, verdict); }

std::string PaperVerdict::name() const { return part.empty() ? label : label + " (" + part + ")"; }

std::vector<PaperVerdict> CheckPaper(std::string_view toml_text, std::string_view source) {
  const std::vector<Entry> entries = ParseEntries(toml_text, source);
  PaperChecker checker;
  std::vector<PaperVerdict> verdicts;
  std::map<std::string, bool> agreed;  // label -> agrees with its reference
  for (const Entry& e : entries) {
    verdicts.push_back(checker.Check(e, agreed));
    agreed[verdicts.back().name()] = verdicts.back().verdict == Verdict::kAgrees;
  }
  return verdicts;
}

std::vector<PaperVerdict> CheckPaper() {
  return CheckPaper(PaperEquationsData(), "paper_equations.toml");
}

}  // namespace wip
