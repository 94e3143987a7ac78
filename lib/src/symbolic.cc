// The symbolic layer (symbolic.h). The only file that includes GiNaC.
#include "wip/symbolic.h"

#include <ginac/ginac.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <tuple>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "wip/dynamics.h"
#include "wip/error.h"
#include "wip/invariants.h"
#include "wip/io.h"
#include "wip/linearize.h"

namespace wip::detail {
extern const char kPaperEquationsToml[];  // generated from lib/data/paper_equations.toml
}  // namespace wip::detail

// The path z(beta) of the wheel centre and its height Y(beta), Y' = rho sin z, as functions GiNaC
// differentiates by the chain rule.
namespace wip::path_functions {
DECLARE_FUNCTION_1P(path_z)
DECLARE_FUNCTION_1P(path_z1)
DECLARE_FUNCTION_1P(path_z2)
DECLARE_FUNCTION_1P(path_height)
}  // namespace wip::path_functions

namespace wip {
namespace {

using GiNaC::ex;
using GiNaC::exmap;
using GiNaC::lst;
using GiNaC::numeric;
using GiNaC::symbol;
using path_functions::path_height;
using path_functions::path_z;
using path_functions::path_z1;
using path_functions::path_z2;

struct Symbols {
  symbol alpha{"alpha", "\\alpha"}, alpha_dot{"alpha_dot", "\\dot\\alpha"},
      alpha_ddot{"alpha_ddot", "\\ddot\\alpha"};
  symbol beta{"beta", "\\beta"}, beta_dot{"beta_dot", "\\dot\\beta"},
      beta_ddot{"beta_ddot", "\\ddot\\beta"};
  symbol A{"A", "A"};
  symbol zeta{"zeta", "\\zeta"}, rho{"rho", "\\rho"}, eps{"eps", "\\varepsilon"};
  symbol h{"h", "h"}, k1{"k1", "k_1"}, k2{"k2", "k_2"}, k3{"k3", "k_3"}, h0{"h0", "h_0"};
  symbol nu{"nu", "\\nu"}, sgn{"sgn", "\\operatorname{sgn}\\dot\\beta"},
      lambda{"lambda", "\\lambda"};
  symbol z{"z", "z"}, z1{"z1", "z'"};
  symbol a{"a", "a"}, a_dot{"a_dot", "\\dot a"}, a_ddot{"a_ddot", "\\ddot a"},
      I{"int_a", "\\textstyle\\int a"};

  GiNaC::symtab Table() const {
    GiNaC::symtab t;
    for (const symbol* s : {&alpha, &alpha_dot, &alpha_ddot, &beta, &beta_dot, &beta_ddot, &A,
                            &zeta, &rho, &eps, &h, &k1, &k2, &k3, &h0, &nu, &sgn, &lambda, &z, &z1,
                            &a, &a_dot, &a_ddot, &I}) {
      t[s->get_name()] = *s;
    }
    return t;
  }
};

const Symbols& Sym() {
  static const Symbols s;
  return s;
}

}  // namespace
}  // namespace wip

namespace wip::path_functions {
static GiNaC::ex path_z_deriv(const GiNaC::ex& x, unsigned) { return path_z1(x); }
static GiNaC::ex path_z1_deriv(const GiNaC::ex& x, unsigned) { return path_z2(x); }
static GiNaC::ex path_height_deriv(const GiNaC::ex& x, unsigned) {
  return wip::Sym().rho * GiNaC::sin(path_z(x));  // Y'(beta) = rho sin z(beta)
}
REGISTER_FUNCTION(path_z, derivative_func(path_z_deriv).latex_name("z"))
REGISTER_FUNCTION(path_z1, derivative_func(path_z1_deriv).latex_name("z'"))
REGISTER_FUNCTION(path_z2, latex_name("z''"))
REGISTER_FUNCTION(path_height, derivative_func(path_height_deriv).latex_name("Y"))
}  // namespace wip::path_functions

// The library's right-hand sides read a curved path through detail::PathSlope; for expressions the
// path is the symbolic z(beta) and z'(beta).
namespace wip::detail {
template <>
void PathSlope<GiNaC::ex>(const Curve&, const GiNaC::ex& beta, GiNaC::ex* z, GiNaC::ex* z_prime) {
  *z = path_functions::path_z(beta);
  *z_prime = path_functions::path_z1(beta);
}
}  // namespace wip::detail

namespace wip {
namespace {

// e with f applied to each operand.
ex Map(const ex& e, std::function<ex(const ex&)> f) {
  struct Function : GiNaC::map_function {
    std::function<ex(const ex&)> f;
    ex operator()(const ex& x) override { return f(x); }
  } function;
  function.f = std::move(f);
  return e.map(function);
}

// ---------------------------------------------------------------------------------------------
// Simplification. Expressions are rational in polynomial symbols and in sines and cosines of
// linear combinations of base angles. Sines and cosines of sums and integer multiples are expanded
// into s_x = sin x, c_x = cos x of the bases; the numerator is then reduced modulo
// c_x^2 = 1 - s_x^2, which leaves a canonical form of degree <= 1 in every c_x. The difference of
// two expressions is zero exactly when that reduced numerator is.

std::string Text(const ex& e);

class Canonical {
 public:
  // Returns the canonical numerator and denominator of e.
  std::pair<ex, ex> Reduce(const ex& e) {
    const ex r = GiNaC::normal(Replace(ToSymbols(e)));
    const ex nd = r.numer_denom();
    return {ReducePolynomial(nd.op(0)), ReducePolynomial(nd.op(1))};
  }
  bool IsZero(const ex& e) { return Reduce(e).first.is_zero(); }
  // The canonical form with sines and cosines written back, for display.
  ex Display(const ex& e) {
    const auto [n, d] = Reduce(e);
    exmap back;
    for (const auto& [base, sc] : bases_) {
      back[sc.first] = GiNaC::sin(base);
      back[sc.second] = GiNaC::cos(base);
    }
    return GiNaC::normal(n / d).subs(back);
  }

  // z(beta), z'(beta), z''(beta) to the plain symbols z, z1 of printed equations.
  static ex ToSymbols(const ex& e) {
    const Symbols& s = Sym();
    return e.subs(lst{path_z2(s.beta) == 0 * s.z, path_z1(s.beta) == s.z1, path_z(s.beta) == s.z},
                  GiNaC::subs_options::no_pattern);
  }

 private:
  std::pair<ex, ex> Base(const ex& x) {
    auto it = bases_.find(x);
    if (it == bases_.end()) {
      const std::string n = Text(x);  // the canonical printer: a name independent of hash order
      it = bases_.emplace(x, std::make_pair(symbol("sin(" + n + ")"), symbol("cos(" + n + ")")))
               .first;
      order_.push_back(x);
    }
    return {it->second.first, it->second.second};
  }

  // (sin arg, cos arg) in the base symbols.
  std::pair<ex, ex> SinCos(const ex& argument) {
    const ex arg = argument.expand();
    if (arg.is_zero()) return {0, 1};
    if (GiNaC::is_a<GiNaC::add>(arg)) {
      const ex first = arg.op(0);
      const auto [s1, c1] = SinCos(first);
      const auto [s2, c2] = SinCos(arg - first);
      return {(s1 * c2 + c1 * s2).expand(), (c1 * c2 - s1 * s2).expand()};
    }
    if (GiNaC::is_a<GiNaC::mul>(arg)) {
      numeric coefficient = 1;
      ex rest = 1;
      for (size_t i = 0; i < arg.nops(); ++i) {
        if (GiNaC::is_a<numeric>(arg.op(i))) {
          coefficient *= GiNaC::ex_to<numeric>(arg.op(i));
        } else {
          rest *= arg.op(i);
        }
      }
      if (coefficient.is_integer() && coefficient != 1) {
        if (coefficient.is_negative()) {
          const auto [s, c] = SinCos(-arg);
          return {-s, c};
        }
        const auto [s1, c1] = SinCos(rest * (coefficient - 1));
        const auto [s2, c2] = SinCos(rest);
        return {(s1 * c2 + c1 * s2).expand(), (c1 * c2 - s1 * s2).expand()};
      }
    }
    return Base(arg);
  }

  ex Replace(const ex& e) {
    if (GiNaC::is_a<GiNaC::function>(e)) {
      const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
      if (name == "sin" || name == "cos" || name == "tan") {
        const auto [s, c] = SinCos(Replace(e.op(0)));
        if (name == "sin") return s;
        if (name == "cos") return c;
        return s / c;
      }
    }
    if (e.nops() == 0) return e;
    return Map(e, [this](const ex& x) { return Replace(x); });
  }

  ex ReducePolynomial(ex p) {
    p = p.expand();
    for (const ex& base : order_) {
      const symbol& s = GiNaC::ex_to<symbol>(bases_.at(base).first);
      const symbol& c = GiNaC::ex_to<symbol>(bases_.at(base).second);
      if (!p.has(c)) continue;
      const int degree = p.degree(c);
      ex reduced = 0;
      for (int k = 0; k <= degree; ++k) {
        reduced += p.coeff(c, k) * GiNaC::pow(c, k % 2) * GiNaC::pow(1 - s * s, k / 2);
      }
      p = reduced.expand();
    }
    return p;
  }

  struct Less {
    bool operator()(const ex& a, const ex& b) const { return GiNaC::ex_is_less()(a, b); }
  };
  std::map<ex, std::pair<ex, ex>, Less> bases_;
  std::vector<ex> order_;
};

// ---------------------------------------------------------------------------------------------
// Printing. GiNaC keeps the operands of sums and products in the order of hash values that move
// with address randomisation, so its own printers differ from process to process. This printer
// visits the tree and orders them itself: a product's coefficient first, then its factors by kind
// (number, symbol, function, sum) and canonical text; a sum's terms by the power of its main
// variable, then degree, then canonical text, a positive term first; a sum in a product leads with
// a positive term. Text is GiNaC syntax (it parses back). LaTeX has no \left..\right, so that TeX
// may break a long formula after any + or - at any depth of parentheses.

enum class Style { kText, kLatex };

// A decimal in LaTeX: 1.5e-13 as 1.5\cdot 10^{-13}.
std::string LatexDecimal(const std::string& s) {
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  return s.substr(0, e) + "\\cdot 10^{" + std::to_string(std::stoi(s.substr(e + 1))) + "}";
}

class Printer {
 public:
  explicit Printer(Style style)
      : latex_(style == Style::kLatex), keys_(std::make_shared<Keys>()) {}

  std::string Print(const ex& e) const {
    if (GiNaC::is_a<GiNaC::add>(e)) return Sum(e);
    const Term t = Split(e);
    return (Negative(t.coefficient) ? "-" : "") + Unsigned(t);
  }

 private:
  struct Factor {
    ex base, exponent;
  };
  // coefficient * prod(up) / prod(down), every exponent positive.
  struct Term {
    numeric coefficient = 1;
    std::vector<Factor> up, down;
  };

  // The canonical text of subexpressions, computed once per Print.
  using Keys = std::map<ex, std::string, GiNaC::ex_is_less>;
  Printer(bool latex, std::shared_ptr<Keys> keys) : latex_(latex), keys_(std::move(keys)) {}
  const std::string& Key(const ex& e) const {
    auto it = keys_->find(e);
    if (it == keys_->end()) it = keys_->emplace(e, Printer(false, keys_).Print(e)).first;
    return it->second;
  }

  static bool Negative(const numeric& n) { return n.is_real() && n.is_negative(); }

  // The degree of a term: symbols and functions count 1, powers their exponent, sums (factors in
  // parentheses) 0, so that lambda^3 + lambda^2 (k2 s) + ... reads as a polynomial in lambda.
  static double Degree(const ex& e) {
    if (GiNaC::is_a<numeric>(e)) return 0.0;
    if (GiNaC::is_a<GiNaC::power>(e)) {
      const ex n = e.op(1);
      return GiNaC::is_a<numeric>(n) ? GiNaC::ex_to<numeric>(n).to_double() * Degree(e.op(0))
                                     : Degree(e.op(0));
    }
    if (GiNaC::is_a<GiNaC::add>(e)) return 0.0;
    double d = 0.0;
    if (GiNaC::is_a<GiNaC::mul>(e)) {
      for (size_t i = 0; i < e.nops(); ++i) d += Degree(e.op(i));
    } else {
      d = 1.0;
    }
    return d;
  }

  // Numbers first, then symbols, functions, sums; within a kind by canonical text.
  static int Rank(const ex& base) {
    if (GiNaC::is_a<numeric>(base)) return 0;
    if (GiNaC::is_a<symbol>(base)) return 1;
    if (GiNaC::is_a<GiNaC::function>(base)) return 2;
    if (GiNaC::is_a<GiNaC::add>(base)) return 3;
    return 4;
  }
  void SortFactors(std::vector<Factor>* factors) const {
    if (factors->size() < 2) return;
    std::vector<std::pair<std::pair<int, std::string>, Factor>> keyed;
    for (const Factor& f : *factors) {
      keyed.push_back({{Rank(f.base), Key(GiNaC::pow(f.base, f.exponent))}, f});
    }
    std::sort(keyed.begin(), keyed.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    factors->clear();
    for (const auto& k : keyed) factors->push_back(k.second);
  }

  static void AddFactor(const ex& f, Term* t) {
    if (GiNaC::is_a<numeric>(f)) {
      t->coefficient *= GiNaC::ex_to<numeric>(f);
    } else if (GiNaC::is_a<GiNaC::power>(f) && GiNaC::is_a<numeric>(f.op(1)) &&
               Negative(GiNaC::ex_to<numeric>(f.op(1)))) {
      t->down.push_back({f.op(0), -f.op(1)});
    } else if (GiNaC::is_a<GiNaC::power>(f)) {
      t->up.push_back({f.op(0), f.op(1)});
    } else {
      t->up.push_back({f, 1});
    }
  }
  Term Split(const ex& e) const {
    Term t;
    if (GiNaC::is_a<GiNaC::mul>(e)) {
      for (size_t i = 0; i < e.nops(); ++i) AddFactor(e.op(i), &t);
    } else {
      AddFactor(e, &t);
    }
    for (std::vector<Factor>* factors : {&t.up, &t.down}) {
      for (Factor& f : *factors) LeadPositive(&f, &t.coefficient);
      SortFactors(factors);
    }
    return t;
  }

  // The integer power of the symbol x among the factors of a term (not inside sums or functions).
  static int PowerOf(const ex& term, const ex& x) {
    const auto power = [&x](const ex& f) {
      if (f.is_equal(x)) return 1;
      if (GiNaC::is_a<GiNaC::power>(f) && f.op(0).is_equal(x) && GiNaC::is_a<numeric>(f.op(1)) &&
          GiNaC::ex_to<numeric>(f.op(1)).is_integer()) {
        return GiNaC::ex_to<numeric>(f.op(1)).to_int();
      }
      return 0;
    };
    if (!GiNaC::is_a<GiNaC::mul>(term)) return power(term);
    int n = 0;
    for (size_t i = 0; i < term.nops(); ++i) n += power(term.op(i));
    return n;
  }
  // The main variable of a sum: the symbol with the highest power in a term, ties by name.
  static ex MainSymbol(const ex& sum) {
    ex main = 0;
    int highest = 0;
    for (size_t i = 0; i < sum.nops(); ++i) {
      const ex term = sum.op(i);
      for (size_t j = 0; j < (GiNaC::is_a<GiNaC::mul>(term) ? term.nops() : 1); ++j) {
        const ex f = GiNaC::is_a<GiNaC::mul>(term) ? term.op(j) : term;
        const ex base = GiNaC::is_a<GiNaC::power>(f) ? f.op(0) : f;
        if (!GiNaC::is_a<symbol>(base)) continue;
        const int n = PowerOf(f, base);
        const bool first_name = GiNaC::is_a<symbol>(main) &&
                                GiNaC::ex_to<symbol>(base).get_name() <
                                    GiNaC::ex_to<symbol>(main).get_name();
        if (n > highest || (n == highest && n > 0 && first_name)) {
          highest = n;
          main = base;
        }
      }
    }
    return main;
  }

  // A sum's terms in canonical order: a polynomial in its main variable, highest power first;
  // then degree, highest first; then text without the sign.
  std::vector<ex> SortedTerms(const ex& sum) const {
    const ex main = MainSymbol(sum);
    std::vector<std::pair<std::tuple<int, double, std::string>, ex>> keyed;
    for (size_t i = 0; i < sum.nops(); ++i) {
      const ex& term = sum.op(i);
      const std::string& text = Key(term);
      keyed.push_back({{-PowerOf(term, main), -Degree(term), text.substr(text.front() == '-')},
                       term});
    }
    std::sort(keyed.begin(), keyed.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<ex> terms;
    for (const auto& k : keyed) terms.push_back(k.second);
    return terms;
  }

  // A sum raised to an integer power leads with a positive term: (b - a)^n = (-1)^n (a - b)^n
  // when a comes first. GiNaC keeps either sign, differently in different processes.
  void LeadPositive(Factor* f, numeric* coefficient) const {
    if (!GiNaC::is_a<GiNaC::add>(f->base) || !GiNaC::is_a<numeric>(f->exponent)) return;
    const numeric& n = GiNaC::ex_to<numeric>(f->exponent);
    if (!n.is_integer() || Key(SortedTerms(f->base).front()).front() != '-') return;
    ex negated = 0;
    for (size_t i = 0; i < f->base.nops(); ++i) negated += -f->base.op(i);
    f->base = negated;
    if (n.is_odd()) *coefficient = -*coefficient;
  }

  // a - b rather than -b + a: the first positive term in canonical order leads.
  std::string Sum(const ex& e) const {
    std::vector<ex> terms = SortedTerms(e);
    const auto positive = std::find_if(terms.begin(), terms.end(),
                                       [this](const ex& t) { return Key(t).front() != '-'; });
    if (positive != terms.end()) std::rotate(terms.begin(), positive, positive + 1);
    std::string out;
    for (const ex& term : terms) {
      const Term t = Split(term);
      const bool minus = Negative(t.coefficient);
      if (out.empty()) {
        out = minus ? "-" : "";
      } else {
        out += latex_ ? (minus ? " - " : " + ") : (minus ? "-" : "+");
      }
      out += Unsigned(t);
    }
    return out;
  }

  // |coefficient| times the factors: a/b up / down as a fraction.
  std::string Unsigned(const Term& t) const {
    const numeric c = Negative(t.coefficient) ? numeric(-t.coefficient) : t.coefficient;
    numeric up = c, down = 1;
    if (c.is_rational()) {
      up = c.numer();
      down = c.denom();
    }
    const std::string numerator = Product(up, t.up), denominator = Product(down, t.down);
    if (denominator == "1") return numerator;
    if (!latex_) {
      const bool single = t.down.size() + (down != 1 ? 1 : 0) == 1;
      return numerator + "/" + (single ? denominator : "(" + denominator + ")");
    }
    const std::string over = "}{" + Bare(down, t.down, denominator) + "}";
    // A wide numerator stays breakable: 1/den times it.
    if (Width(numerator) > kWideNumerator) return "\\frac{1" + over + " " + numerator;
    return "\\frac{" + Bare(up, t.up, numerator) + over;
  }

  // A numerator or denominator that is one sum needs no parentheses in \frac.
  std::string Bare(const numeric& n, const std::vector<Factor>& factors,
                   const std::string& product) const {
    if (n == 1 && factors.size() == 1 && factors[0].exponent.is_equal(1) &&
        GiNaC::is_a<GiNaC::add>(factors[0].base)) {
      return Print(factors[0].base);
    }
    return product;
  }

  std::string Product(const numeric& n, const std::vector<Factor>& factors) const {
    std::string out = n == 1 && !factors.empty() ? "" : Number(n);
    for (const Factor& f : factors) {
      const std::string p = Power(f);
      if (!out.empty()) {
        const bool digit = std::isdigit(static_cast<unsigned char>(p.front())) != 0;
        out += latex_ ? (digit ? " \\cdot " : " ") : "*";
      }
      out += p;
    }
    return out;
  }

  std::string Power(const Factor& f) const {
    const ex& n = f.exponent;
    if (n.is_equal(1)) return Atom(f.base);
    if (n.is_equal(numeric(1, 2))) {
      return latex_ ? "\\sqrt{" + Print(f.base) + "}" : "sqrt(" + Print(f.base) + ")";
    }
    const bool integer = GiNaC::is_a<numeric>(n) && GiNaC::ex_to<numeric>(n).is_pos_integer();
    if (!latex_) return Atom(f.base) + "^" + (integer ? Print(n) : "(" + Print(n) + ")");
    if (integer && GiNaC::is_a<GiNaC::function>(f.base)) {
      const std::string name = FunctionName(f.base);
      if (name.rfind("\\", 0) == 0 && name != "\\operatorname") {  // \sin^{2}\alpha
        return name + "^{" + Print(n) + "}" + Arguments(f.base, true);
      }
    }
    const std::string base = Atom(f.base);
    const bool grouped = base.front() == '{' && base.back() == '}';
    return (grouped ? base : "{" + base + "}") + "^{" + Print(n) + "}";
  }

  // A factor: symbols, numbers and functions as they are, anything else in parentheses.
  std::string Atom(const ex& e) const {
    if (GiNaC::is_a<symbol>(e)) return SymbolName(GiNaC::ex_to<symbol>(e));
    if (GiNaC::is_a<numeric>(e)) {
      const numeric& n = GiNaC::ex_to<numeric>(e);
      if (n.is_nonneg_integer()) return Number(n);
      return Parenthesised(Print(e));
    }
    if (GiNaC::is_a<GiNaC::function>(e) && !GiNaC::is_a<GiNaC::fderivative>(e)) return Function(e);
    if (GiNaC::is_a<GiNaC::add>(e) || GiNaC::is_a<GiNaC::mul>(e) ||
        GiNaC::is_a<GiNaC::power>(e)) {
      return Parenthesised(Print(e));
    }
    // Other classes (derivatives of unknown functions, ...) do not occur in the derivation; GiNaC's
    // own printer would bring its hash order back, so they are refused.
    throw std::logic_error("canonical printer: unexpected expression class " +
                           std::string(GiNaC::ex_to<GiNaC::basic>(e).class_name()));
  }

  std::string Parenthesised(const std::string& s) const {
    if (latex_ && s.find("\\frac") != std::string::npos) return "\\Bigl(" + s + "\\Bigr)";
    return "(" + s + ")";
  }

  static std::string Integer(const numeric& n) {
    std::ostringstream out;
    out << n;
    return out.str();
  }
  std::string Number(const numeric& n) const {
    if (n.is_integer()) return Integer(n);
    if (n.is_rational()) {
      const numeric a = n.numer(), b = n.denom();
      if (!latex_) return Integer(a) + "/" + Integer(b);
      return (a.is_negative() ? "-\\frac{" + Integer(-a) : "\\frac{" + Integer(a)) + "}{" +
             Integer(b) + "}";
    }
    if (!n.is_real()) return "(" + Integer(n) + ")";  // complex numbers do not occur
    const std::string s = fmt::format("{:.17g}", n.to_double());
    return latex_ ? LatexDecimal(s) : s;
  }

  std::string SymbolName(const symbol& s) const {
    if (!latex_) return s.get_name();
    const std::string tex = s.get_TeX_name();
    if (tex.empty()) return "\\mathit{" + TexEscaped(s.get_name()) + "}";
    // One letter or one control word as it is; a compound name (\dot\alpha) as one group.
    const auto letter = [](char ch) { return std::isalpha(static_cast<unsigned char>(ch)) != 0; };
    const bool word =
        tex.size() > 1 && tex[0] == '\\' && std::all_of(tex.begin() + 1, tex.end(), letter);
    return tex.size() == 1 || word ? tex : "{" + tex + "}";
  }

  // sin, cos, ... as LaTeX operators; the path functions by their names in the paper.
  static std::string FunctionName(const ex& e) {
    static const std::map<std::string, std::string> kNames = {
        {"sin", "\\sin"},       {"cos", "\\cos"},      {"tan", "\\tan"},     {"exp", "\\exp"},
        {"log", "\\ln"},        {"asin", "\\arcsin"},  {"acos", "\\arccos"}, {"atan", "\\arctan"},
        {"sinh", "\\sinh"},     {"cosh", "\\cosh"},    {"tanh", "\\tanh"},   {"path_z", "z"},
        {"path_z1", "z'"},      {"path_z2", "z''"},    {"path_height", "Y"}};
    const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
    const auto it = kNames.find(name);
    return it == kNames.end() ? "\\operatorname" : it->second;
  }
  std::string Arguments(const ex& e, bool operator_like) const {
    std::string args;
    for (size_t i = 0; i < e.nops(); ++i) args += (i > 0 ? ", " : "") + Print(e.op(i));
    if (operator_like && e.nops() == 1 && GiNaC::is_a<symbol>(e.op(0))) return " " + args;
    return "(" + args + ")";
  }
  std::string Function(const ex& e) const {
    const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
    if (!latex_) {
      std::string args;
      for (size_t i = 0; i < e.nops(); ++i) args += (i > 0 ? "," : "") + Print(e.op(i));
      return name + "(" + args + ")";
    }
    if (name == "abs") return "\\lvert " + Print(e.op(0)) + "\\rvert";
    const std::string tex = FunctionName(e);
    if (tex == "\\operatorname") {
      return "\\operatorname{" + TexEscaped(name) + "}" + Arguments(e, false);
    }
    return tex + Arguments(e, tex.front() == '\\');
  }

  static std::string TexEscaped(const std::string& s) {
    std::string out;
    for (char ch : s) out += ch == '_' ? std::string("\\_") : std::string(1, ch);
    return out;
  }

  // Glyphs a LaTeX string sets, roughly: a control word or a character is one, braces, scripts
  // and sizing none.
  static int Width(const std::string& tex) {
    int glyphs = 0;
    for (size_t i = 0; i < tex.size(); ++i) {
      if (tex[i] == '\\') {
        size_t j = i + 1;
        while (j < tex.size() && std::isalpha(static_cast<unsigned char>(tex[j]))) ++j;
        const std::string word = tex.substr(i + 1, j - i - 1);
        glyphs += word == "frac" || word == "Bigl" || word == "Bigr" || word == "dot" ||
                          word == "ddot" || word == "sqrt" || word == "mathrm"
                      ? 0
                      : 1;
        i = j > i + 1 ? j - 1 : i + 1;
      } else if (tex[i] != '{' && tex[i] != '}' && tex[i] != '^' && tex[i] != '_' &&
                 tex[i] != ' ') {
        ++glyphs;
      }
    }
    return glyphs;
  }
  static constexpr int kWideNumerator = 40;

  bool latex_;
  std::shared_ptr<Keys> keys_;
};

std::string Text(const ex& e) { return Printer(Style::kText).Print(e); }
std::string Latex(const ex& e) { return Printer(Style::kLatex).Print(e); }

// Doubles in the library's expressions (2.0, 0.5) become the exact rationals they are.
ex Exact(const ex& e) {
  if (GiNaC::is_a<numeric>(e)) {
    const numeric& n = GiNaC::ex_to<numeric>(e);
    if (n.is_real() && !n.is_rational()) {
      int exponent = 0;
      const double fraction = std::frexp(n.to_double(), &exponent);  // d = fraction 2^exponent
      const long mantissa = static_cast<long>(std::ldexp(fraction, 53));
      return numeric(mantissa) * GiNaC::pow(numeric(2), exponent - 53);
    }
    return e;
  }
  if (e.nops() == 0) return e;
  return Map(e, [](const ex& x) { return Exact(x); });
}

// ---------------------------------------------------------------------------------------------
// The model as symbolic data.

struct Coupling {
  ex sigma, gamma, c_a, c_b;
  std::string name;
};

// The presets' (sigma, gamma, c_a, c_b), model.cc CoefficientsOf with zeta and rho as symbols.
Coupling CouplingOf(Preset preset) {
  const Symbols& s = Sym();
  switch (preset) {
    case Preset::kPaper: return {1, 1, 2 * s.rho / s.zeta, 2 / s.rho, "paper"};
    case Preset::kPhysical: return {-1, 1 + s.zeta, 2 * s.rho / s.zeta, 2, "physical"};
    case Preset::kPhysicalL: return {-1, 1 + s.zeta, 2 / s.zeta, 2 / s.rho, "physical-l"};
  }
  return {};
}

// The section-2 Lagrangian in the cos(alpha - z) look of the paper's printed equations (z -> -z of
// the S-convention), with one motor torque mu = 2 M r g h acting on the wheel and -mu on the body:
// the reference the paper's displays are checked against for physics.
Coupling PhysicsInPaperLook() {
  const Symbols& s = Sym();
  return {1, -(1 + s.zeta), 2 * s.rho / s.zeta, 2, "physics"};
}

struct LagrangeSystem {
  ex T, Pi, Q_alpha, Q_beta;
  ex eq_alpha, eq_beta;      // d/dtau dL/dq' - dL/dq - Q_q, linear in alpha'', beta''
  ex alpha_ddot, beta_ddot;  // solved, torque h symbolic
};

// d/dtau along the full state (alpha, alpha', beta, beta', A), A' = alpha.
ex TimeDerivative(const ex& f) {
  const Symbols& s = Sym();
  return f.diff(s.alpha) * s.alpha_dot + f.diff(s.alpha_dot) * s.alpha_ddot +
         f.diff(s.beta) * s.beta_dot + f.diff(s.beta_dot) * s.beta_ddot + f.diff(s.A) * s.alpha;
}

// The rolling resistance torque of the ground: on a soft slip branch phi = -nu sgn(beta')
// (SOFT.md section 1), elsewhere 0.
ex PhiOf(SymbolicSurface surface) {
  return surface == SymbolicSurface::kSoft ? ex(-Sym().nu * Sym().sgn) : ex(0);
}

// z(beta) of the surface: the path function on a curve, eps on an incline, 0 on flat ground.
ex Specialise(const ex& e, SymbolicSurface surface) {
  const Symbols& s = Sym();
  if (surface == SymbolicSurface::kCurve) return e;
  const ex eps = surface == SymbolicSurface::kIncline ? ex(s.eps) : ex(0);
  return e.subs(lst{path_z2(s.beta) == 0, path_z1(s.beta) == 0, path_z(s.beta) == eps,
                    path_height(s.beta) == s.rho * GiNaC::sin(eps) * s.beta},
                GiNaC::subs_options::no_pattern);
}

LagrangeSystem DeriveLagrange(const Coupling& k, SymbolicSurface surface) {
  const Symbols& s = Sym();
  const ex z = path_z(s.beta);
  // Kinematics of section 2 in units of l: x = u + sin a, y = v + cos a (ERRATA rows 1, 4, 5).
  const ex u_dot = s.rho * s.beta_dot * GiNaC::cos(z);
  const ex v_dot = -k.sigma * s.rho * s.beta_dot * GiNaC::sin(z);
  const ex x_dot = u_dot + GiNaC::cos(s.alpha) * s.alpha_dot;
  const ex y_dot = v_dot - GiNaC::sin(s.alpha) * s.alpha_dot;
  LagrangeSystem L;
  // T = (m/2)(x'^2 + y'^2) + (M/2)(r^2 beta'^2 + u'^2 + v'^2), in units of M g l (rim wheel).
  L.T = s.zeta / 2 * (x_dot * x_dot + y_dot * y_dot) +
        (s.rho * s.rho * s.beta_dot * s.beta_dot + u_dot * u_dot + v_dot * v_dot) / 2;
  // Pi = g v M + g m y: zeta cos a for the pendulum, gamma Y(beta) for the path.
  L.Pi = s.zeta * GiNaC::cos(s.alpha) + k.gamma * path_height(s.beta);
  const ex phi = PhiOf(surface);
  L.Q_alpha = -s.zeta * k.c_a * s.h;
  L.Q_beta = s.rho * (k.c_b * s.h + phi);
  const ex lagrangian = L.T - L.Pi;
  L.eq_alpha = Specialise(TimeDerivative(lagrangian.diff(s.alpha_dot)) - lagrangian.diff(s.alpha) -
                              L.Q_alpha,
                          surface);
  L.eq_beta = Specialise(TimeDerivative(lagrangian.diff(s.beta_dot)) - lagrangian.diff(s.beta) -
                             L.Q_beta,
                         surface);
  const ex solution = GiNaC::lsolve(lst{L.eq_alpha == 0, L.eq_beta == 0},
                                    lst{s.alpha_ddot, s.beta_ddot});
  L.alpha_ddot = GiNaC::normal(solution.op(0).rhs());
  L.beta_ddot = GiNaC::normal(solution.op(1).rhs());
  L.T = Specialise(L.T, surface);
  L.Pi = Specialise(L.Pi, surface);
  return L;
}

// The control laws of the paper: none, a free torque h, PD, PID (with h0 where it is kept).
enum class Control { kNone, kTorque, kPd, kPid, kPdH0 };
Control ParseControl(const std::string& name, const std::string& where) {
  if (name == "none") return Control::kNone;
  if (name == "h") return Control::kTorque;
  if (name == "pd") return Control::kPd;
  if (name == "pid") return Control::kPid;
  if (name == "pd+h0") return Control::kPdH0;
  throw invalid_argument("control", fmt::format("{}: control = '{}' is unknown: allowed none, h, "
                                                "pd, pd+h0, pid", where, name));
}
ex TorqueOf(Control c) {
  const Symbols& s = Sym();
  switch (c) {
    case Control::kNone: return 0;
    case Control::kTorque: return s.h;
    case Control::kPd: return s.k1 * s.alpha + s.k2 * s.alpha_dot;
    case Control::kPdH0: return s.h0 + s.k1 * s.alpha + s.k2 * s.alpha_dot;
    case Control::kPid: return s.k1 * s.alpha + s.k2 * s.alpha_dot + s.k3 * s.A;
  }
  return 0;
}
ex WithControl(const ex& e, Control c) { return e.subs(Sym().h == TorqueOf(c)); }

// zeta -> 0 of an uncontrolled acceleration (ERRATA row 8). The common factor zeta of numerator
// and denominator cancels only once the torque is gone, so simplify before the limit.
ex PendulumLimit(const ex& alpha_ddot) {
  return GiNaC::normal(GiNaC::normal(alpha_ddot).subs(Sym().zeta == 0));
}

// A BasicFlow of expressions: the library's right-hand sides and laws instantiated on it are the
// library's own code, in symbols.
const Curve& SymbolicCurve() {
  static const Curve curve{};
  return curve;
}
BasicFlow<ex> SymbolicFlow(Preset preset, SymbolicSurface surface, Control control) {
  const Symbols& s = Sym();
  const Coupling k = CouplingOf(preset);
  const ex eps = surface == SymbolicSurface::kIncline ? ex(s.eps) : ex(0);
  const bool pid = control == Control::kPid;
  const bool none = control == Control::kNone;
  BasicFlow<ex> f{s.zeta, s.rho, 1 / s.rho, k.sigma, k.gamma, k.c_a, k.c_b, k.c_b / 2,
                  (s.zeta + 2) * k.c_a / 2, eps, GiNaC::sin(eps),
                  none ? ex(0) : ex(s.k1), none ? ex(0) : ex(s.k2), pid ? ex(s.k3) : ex(0),
                  control == Control::kPdH0 ? ex(s.h0) : ex(0), false, 0,
                  surface == SymbolicSurface::kCurve ? &SymbolicCurve() : nullptr};
  return f;
}

// ---------------------------------------------------------------------------------------------
// Numbers.

// GiNaC's working precision for evalf, restored on every exit path.
class ScopedDigits {
 public:
  explicit ScopedDigits(long digits) : saved_(GiNaC::Digits) { GiNaC::Digits = digits; }
  ~ScopedDigits() { GiNaC::Digits = saved_; }
  ScopedDigits(const ScopedDigits&) = delete;
  ScopedDigits& operator=(const ScopedDigits&) = delete;

 private:
  long saved_;
};

double ToDouble(const ex& e) {
  const ex v = e.evalf();
  if (!GiNaC::is_a<numeric>(v)) {
    throw std::runtime_error("symbolic: expression did not evaluate to a number: " + Text(e));
  }
  const numeric& n = GiNaC::ex_to<numeric>(v);
  return GiNaC::real(n).to_double();
}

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

}  // namespace

std::string_view ToString(SymbolicSurface surface) {
  switch (surface) {
    case SymbolicSurface::kFlat: return "flat";
    case SymbolicSurface::kIncline: return "incline";
    case SymbolicSurface::kSoft: return "soft";
    case SymbolicSurface::kCurve: return "curve";
  }
  return "?";
}

SymbolicSurface ParseSymbolicSurface(std::string_view name) {
  if (name == "flat") return SymbolicSurface::kFlat;
  if (name == "incline") return SymbolicSurface::kIncline;
  if (name == "soft") return SymbolicSurface::kSoft;
  if (name == "curve") return SymbolicSurface::kCurve;
  throw invalid_argument("surface", fmt::format("surface = '{}' is unknown: allowed flat, incline, "
                                                "soft, curve", name));
}

std::string_view ToString(Verdict verdict) {
  switch (verdict) {
    case Verdict::kAgrees: return "agrees";
    case Verdict::kTypo: return "typo";
    case Verdict::kWrong: return "wrong";
    case Verdict::kInconsistent: return "inconsistent";
    case Verdict::kNotConserved: return "not_conserved";
  }
  return "?";
}

bool Derivation::all_passed() const {
  return std::all_of(checks.begin(), checks.end(), [](const SymbolicCheck& c) { return c.passed; });
}

namespace {

ex Parse(const std::string& text, const GiNaC::symtab& table, const std::string& where) {
  try {
    GiNaC::parser reader(table, true);
    return reader(text);
  } catch (const std::exception& e) {
    throw invalid_argument("equation", fmt::format("{}: cannot parse '{}': {}", where, text,
                                                   e.what()));
  }
}
ex Parse(std::string_view text, const std::string& where) {
  return Parse(std::string(text), Sym().Table(), where);
}

// lhs = rhs as the expression lhs - rhs; a text without '=' is the expression itself.
ex ParseEquation(const std::string& text, const GiNaC::symtab& table, const std::string& where) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) return Parse(text, table, where);
  if (text.find('=', eq + 1) != std::string::npos) {
    throw invalid_argument("equation", fmt::format("{}: '{}' has more than one '='", where, text));
  }
  return Parse(text.substr(0, eq), table, where) - Parse(text.substr(eq + 1), table, where);
}

// A name or what the checker says, as plain text and as LaTeX text (mathematics in $...$).
struct Said {
  std::string text, latex;
  bool empty() const { return text.empty(); }
};

// A comparison at `states` random points: passes when the worst difference is within tolerance.
SymbolicCheck NumericCheck(Said name, double worst, int states, double tolerance) {
  SymbolicCheck c;
  c.name = std::move(name.text);
  c.name_latex = std::move(name.latex);
  c.numeric_difference = worst;
  c.states = states;
  c.passed = worst <= tolerance;
  c.difference = fmt::format("{:.3g}", worst);
  c.difference_latex = LatexDecimal(c.difference);
  return c;
}

SymbolicCheck ExactCheck(Said name, const ex& difference) {
  Canonical canonical;
  SymbolicCheck c;
  c.name = std::move(name.text);
  c.name_latex = std::move(name.latex);
  const ex shown = canonical.Display(difference);
  c.passed = shown.is_zero();
  c.difference = Text(shown);
  c.difference_latex = Latex(shown);
  return c;
}

// Random states and parameters; the symbolic expression against the library's double code.
struct NumericCase {
  Model model;
  Controller controller;
  exmap values;  // parameter symbols to the model's values
  double amplitude = 0.0, wavenumber = 0.0;
};

Surface NumericGround(SymbolicSurface surface, double eps, double nu, double amplitude,
                      double wave) {
  switch (surface) {
    case SymbolicSurface::kIncline: return Incline{eps};
    case SymbolicSurface::kSoft: return Soft{nu};
    case SymbolicSurface::kCurve: return BumpsCurve(amplitude, wave);
    case SymbolicSurface::kFlat: break;
  }
  return Flat{};
}

NumericCase RandomCase(Preset preset, SymbolicSurface surface, std::mt19937_64& rng) {
  const Symbols& s = Sym();
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const double zeta = uniform(0.5, 20.0), rho = uniform(0.05, 1.0), eps = uniform(-0.6, 0.6);
  const double nu = uniform(0.01, 0.5), amplitude = uniform(0.05, 0.4), wave = uniform(0.2, 2.0);
  const Gains g{uniform(0.0, 5.0), uniform(0.0, 2.0), uniform(0.0, 1.0), uniform(-0.5, 0.5)};
  NumericCase c{Model(Params(zeta, rho), preset, NumericGround(surface, eps, nu, amplitude, wave)),
                Controller{g, {}, {}}, {}, amplitude, wave};
  c.values = {{s.zeta, zeta}, {s.rho, rho}, {s.eps, eps}, {s.nu, nu}, {s.k1, g.k1},
              {s.k2, g.k2}, {s.k3, g.k3}, {s.h0, g.h0}};
  return c;
}

// Full and reduced right-hand sides: derived from the Lagrangian, and the library's templates
// instantiated on expressions; both the simplified difference and random states.
void CheckRightHandSides(Preset preset, SymbolicSurface surface, const LagrangeSystem& L,
                         int states, std::uint64_t seed, std::vector<SymbolicCheck>* checks) {
  const Symbols& s = Sym();
  const BasicFlow<ex> flow = SymbolicFlow(preset, surface, Control::kPdH0);
  // h0 + k1 a + k2 a' + k3 A: the library's torque with every gain symbolic.
  BasicFlow<ex> pid = flow;
  pid.k3 = s.k3;
  const ex torque = s.h0 + s.k1 * s.alpha + s.k2 * s.alpha_dot + s.k3 * s.A;
  const ex phi = PhiOf(surface);
  const ex derived_alpha = L.alpha_ddot.subs(s.h == torque);
  const ex derived_beta = L.beta_ddot.subs(s.h == torque);

  ex y[kFullDim] = {s.alpha, s.alpha_dot, s.beta, s.beta_dot, s.A};
  ex dydt[kFullDim];
  FullRhs(pid, y, dydt, phi);
  const ex library_alpha = Exact(dydt[kAlphaDot]), library_beta = Exact(dydt[kBetaDot]);
  const std::string where = fmt::format("{} {}", ToString(preset), ToString(surface));
  checks->push_back(
      ExactCheck({fmt::format("FullRhs alpha'' = Lagrange ({})", where),
                  fmt::format("\\texttt{{FullRhs}} $\\ddot\\alpha$ = Lagrange ({})", where)},
                 derived_alpha - library_alpha));
  checks->push_back(
      ExactCheck({fmt::format("FullRhs beta'' = Lagrange ({})", where),
                  fmt::format("\\texttt{{FullRhs}} $\\ddot\\beta$ = Lagrange ({})", where)},
                 derived_beta - library_beta));
  ex reduced_alpha, reduced_beta;
  const bool straight = surface != SymbolicSurface::kCurve;
  if (straight) {
    reduced_alpha = Exact(ReducedAlphaDdot(pid, ex(s.alpha), ex(s.alpha_dot), ex(s.A), phi));
    reduced_beta =
        Exact(ReducedWheelAcceleration(pid, ex(s.alpha), ex(s.alpha_dot), ex(s.A), phi));
    checks->push_back(
        ExactCheck({fmt::format("ReducedAlphaDdot = Lagrange ({})", where),
                    fmt::format("\\texttt{{ReducedAlphaDdot}} = Lagrange ({})", where)},
                   derived_alpha - reduced_alpha));
    checks->push_back(ExactCheck(
        {fmt::format("ReducedWheelAcceleration = Lagrange ({})", where),
         fmt::format("\\texttt{{ReducedWheelAcceleration}} = Lagrange ({})", where)},
        derived_beta - reduced_beta));
  }

  // Random states: the derived expressions evaluated in 30 digits against the library in doubles.
  std::mt19937_64 rng(seed);
  double worst_full = 0.0, worst_reduced = 0.0;
  const ScopedDigits digits(30);
  auto uniform = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  constexpr int kCases = 10;  // parameter sets; the states are spread over them
  for (int c = 0; c < kCases && states > 0; ++c) {
    NumericCase nc = RandomCase(preset, surface, rng);
    exmap values = nc.values;
    ex alpha_expr = derived_alpha.subs(values), beta_expr = derived_beta.subs(values);
    if (surface == SymbolicSurface::kCurve) {
      const ex zb = nc.amplitude * GiNaC::sin(nc.wavenumber * s.beta);
      const exmap path = {{path_z(s.beta), zb}, {path_z1(s.beta), zb.diff(s.beta)}};
      alpha_expr = alpha_expr.subs(path);
      beta_expr = beta_expr.subs(path);
    }
    const double nu = ToDouble(ex(s.nu).subs(values));
    const double phi_value = surface == SymbolicSurface::kSoft ? -nu : 0.0;  // sgn = +1
    const Flow numeric_flow = Flow::Of(nc.model, nc.controller);
    const int per_case = states / kCases + (c < states % kCases ? 1 : 0);
    for (int i = 0; i < per_case; ++i) {
      const double state[kFullDim] = {uniform(-3.0, 3.0), uniform(-3.0, 3.0), uniform(-10, 10),
                                      uniform(-3.0, 3.0), uniform(-2.0, 2.0)};
      double rates[kFullDim];
      FullRhs(numeric_flow, state, rates, phi_value);
      const exmap at = {{s.alpha, state[0]}, {s.alpha_dot, state[1]}, {s.beta, state[2]},
                        {s.beta_dot, state[3]}, {s.A, state[4]}, {s.sgn, 1}};
      const double a = ToDouble(alpha_expr.subs(at)), b = ToDouble(beta_expr.subs(at));
      worst_full = std::max({worst_full, std::fabs(a - rates[kAlphaDot]) / (1 + std::fabs(a)),
                             std::fabs(b - rates[kBetaDot]) / (1 + std::fabs(b))});
      if (straight) {
        const double ra =
            ReducedAlphaDdot(numeric_flow, state[0], state[1], state[4], phi_value);
        const double rb =
            ReducedWheelAcceleration(numeric_flow, state[0], state[1], state[4], phi_value);
        worst_reduced = std::max({worst_reduced, std::fabs(a - ra) / (1 + std::fabs(a)),
                                  std::fabs(b - rb) / (1 + std::fabs(b))});
      }
    }
  }
  if (states > 0) {
    checks->push_back(NumericCheck(
        {fmt::format("FullRhs at {} random states ({}), relative 1e-13", states, where),
         fmt::format("\\texttt{{FullRhs}} at {} random states ({}), relative $10^{{-13}}$", states,
                     where)},
        worst_full, states, 1e-13));
    if (straight) {
      checks->push_back(NumericCheck(
          {fmt::format("Reduced right-hand side at {} random states ({}), relative 1e-13", states,
                       where),
           fmt::format("Reduced right-hand side at {} random states ({}), relative $10^{{-13}}$",
                       states, where)},
          worst_reduced, states, 1e-13));
    }
  }
}

// dE/dtau of a law E(alpha, alpha') along a reduced alpha''.
ex AlongFlow(const ex& law, const ex& alpha_ddot) {
  const Symbols& s = Sym();
  return law.diff(s.alpha) * s.alpha_dot + law.diff(s.alpha_dot) * alpha_ddot +
         law.diff(s.A) * s.alpha;
}

void CheckLaws(Preset preset, SymbolicSurface surface, const LagrangeSystem& L,
               std::vector<SymbolicCheck>* checks) {
  const Symbols& s = Sym();
  const std::string where = fmt::format("{} {}", ToString(preset), ToString(surface));
  const ex phi = PhiOf(surface);
  if (surface != SymbolicSurface::kCurve) {
    // The uncontrolled law (E_0 flat, E_eps incline, calE_nu with k = 0 on soft ground).
    const BasicFlow<ex> none = SymbolicFlow(preset, surface, Control::kNone);
    const ex e_none = Exact(ConservationLaw(none, ex(s.alpha), ex(s.alpha_dot), phi));
    const bool incline = surface == SymbolicSurface::kIncline;
    const bool soft = surface == SymbolicSurface::kSoft;
    const std::string name0 = incline ? "E_eps" : soft ? "E_nu (k = 0)" : "E_0";
    const std::string tex0 = incline ? "dE_\\varepsilon/d\\tau = 0$"
                             : soft  ? "dE_\\nu/d\\tau = 0$ ($k = 0$)"
                                     : "dE_0/d\\tau = 0$";
    checks->push_back(ExactCheck(
        {fmt::format("d{}/dtau = 0 uncontrolled ({})", name0, where),
         fmt::format("${} uncontrolled ({})", tex0, where)},
        AlongFlow(e_none, L.alpha_ddot.subs(s.h == 0))));
    // The PD law with h0 and its rate -2 k2 f alpha'^2.
    const BasicFlow<ex> pd = SymbolicFlow(preset, surface, Control::kPdH0);
    const ex law = Exact(ConservationLaw(pd, ex(s.alpha), ex(s.alpha_dot), phi));
    const ex rate = Exact(ConservationLawRate(pd, ex(s.alpha), ex(s.alpha_dot)));
    const std::string name = incline ? "calE_eps" : soft ? "calE_nu (branch sgn)" : "calE_0";
    const std::string tex = incline ? "\\mathcal{E}_\\varepsilon"
                            : soft  ? "\\mathcal{E}_\\nu"
                                    : "\\mathcal{E}_0";
    const std::string branch = soft ? " (branch $\\operatorname{sgn}\\dot\\beta$)" : "";
    const ex along = AlongFlow(law, WithControl(L.alpha_ddot, Control::kPdH0));
    checks->push_back(ExactCheck(
        {fmt::format("d{}/dtau = ConservationLawRate, PD + h0 ({})", name, where),
         fmt::format("$d{}/d\\tau$ = \\texttt{{ConservationLawRate}}, PD $+\\,h_0${} ({})", tex,
                     branch, where)},
        along - rate));
    checks->push_back(ExactCheck({fmt::format("{} conserved for k2 = 0 ({})", name, where),
                                  fmt::format("${}${} conserved for $k_2 = 0$ ({})", tex, branch,
                                              where)},
                                 along.subs(s.k2 == 0)));
    // G(alpha) = -V'(alpha): the equilibria of the library are the stationary points of the law.
    const ex potential = Exact(Potential(pd, ex(s.alpha), phi));
    const ex a_coeff = 2 + s.zeta * GiNaC::pow(GiNaC::sin(s.alpha - pd.sigma * pd.eps), 2);
    checks->push_back(ExactCheck(
        {fmt::format("-V'(alpha) = a(alpha) alpha''|alpha'=0 ({})", where),
         fmt::format("$-V'(\\alpha) = a(\\alpha)\\,\\ddot\\alpha|_{{\\dot\\alpha=0}}$ ({})",
                     where)},
        -potential.diff(s.alpha) -
            a_coeff * WithControl(L.alpha_ddot, Control::kPdH0).subs(s.alpha_dot == 0)));
  }
  // The full-model energy H: dH/dtau = motor power (+ rho phi beta', the friction's power).
  const BasicFlow<ex> full = SymbolicFlow(preset, surface, Control::kNone);
  ex y[kFullDim] = {s.alpha, s.alpha_dot, s.beta, s.beta_dot, s.A};
  const ex height = Specialise(path_height(s.beta), surface);
  const ex H = Exact(FullEnergy(full, y, height));
  const ex dH = TimeDerivative(H).subs(lst{s.alpha_ddot == L.alpha_ddot, s.beta_ddot == L.beta_ddot});
  const ex power = Exact(MotorPower(full, ex(s.h), ex(s.alpha_dot), ex(s.beta_dot))) +
                   s.rho * phi * s.beta_dot;
  checks->push_back(ExactCheck(
      {fmt::format("dH/dtau = MotorPower + rho phi beta' ({})", where),
       fmt::format("$dH/d\\tau$ = \\texttt{{MotorPower}} $+\\,\\rho\\varphi\\dot\\beta$ ({})",
                   where)},
      dH - power));
  checks->push_back(ExactCheck({fmt::format("H = T + Pi of the Lagrangian ({})", where),
                                fmt::format("$H = T + \\Pi$ of the Lagrangian ({})", where)},
                               H - L.T - L.Pi));
}

// d alpha''/d(alpha, alpha', A) under PID at the upright, A = 0: the middle row of the Jacobian
// of the (alpha, alpha', A) flow.
std::array<ex, 3> PidJacobianRow(const LagrangeSystem& L) {
  const Symbols& s = Sym();
  const ex f = WithControl(L.alpha_ddot, Control::kPid);
  const exmap origin = {{s.alpha, 0}, {s.alpha_dot, 0}, {s.A, 0}};
  return {GiNaC::normal(f.diff(s.alpha).subs(origin)),
          GiNaC::normal(f.diff(s.alpha_dot).subs(origin)), GiNaC::normal(f.diff(s.A).subs(origin))};
}

// The PID cubic on flat ground: det(lambda I - J) of the (alpha, alpha', A) flow at 0.
ex PidPolynomial(const LagrangeSystem& L) {
  const Symbols& s = Sym();
  const auto [j10, j11, j12] = PidJacobianRow(L);
  const GiNaC::matrix J = {{0, 1, 0}, {j10, j11, j12}, {1, 0, 0}};
  GiNaC::matrix M = J.mul_scalar(-1);
  for (unsigned i = 0; i < 3; ++i) M(i, i) += s.lambda;
  return GiNaC::normal(M.determinant()).expand();
}

void CheckPid(Preset preset, const LagrangeSystem& L, std::uint64_t seed,
              std::vector<SymbolicCheck>* checks) {
  const Symbols& s = Sym();
  const ex cubic = PidPolynomial(L);
  const Coupling k = CouplingOf(preset);
  const ex S = k.c_b / 2 + (s.zeta + 2) * k.c_a / 2;  // s = p + q (ERRATA.md 2.5)
  const ex closed = GiNaC::pow(s.lambda, 3) + s.k2 * S * GiNaC::pow(s.lambda, 2) +
                    (s.k1 * S - s.zeta / 2 - 1) * s.lambda + s.k3 * S;
  checks->push_back(ExactCheck(
      {fmt::format("PID cubic det(lambda I - J) = lambda^3 + k2 s lambda^2 + (k1 s - zeta/2 - 1) "
                   "lambda + k3 s ({})", ToString(preset)),
       fmt::format("PID cubic $\\det(\\lambda I - J) = \\lambda^3 + k_2 s\\lambda^2 + (k_1 s - "
                   "\\zeta/2 - 1)\\lambda + k_3 s$ ({})", ToString(preset))},
      cubic - closed));
  // Against the closed form `wip rh` uses and the Jet linearisation, at random gains.
  std::mt19937_64 rng(seed + 7);
  double worst = 0.0;
  for (int i = 0; i < 50; ++i) {
    NumericCase nc = RandomCase(preset, SymbolicSurface::kFlat, rng);
    nc.controller.gains.h0 = 0.0;
    const std::vector<double> closed_form = PidCharacteristicPolynomial(nc.model, nc.controller.gains);
    const Linearization lin = Linearize(nc.model, nc.controller);
    const ex c = cubic.subs(nc.values);
    for (int d = 0; d <= 3; ++d) {
      const double coefficient = ToDouble(c.coeff(s.lambda, 3 - d));
      worst = std::max(worst, std::fabs(coefficient - closed_form[d]) / (1 + std::fabs(coefficient)));
      if (lin.found && lin.coefficients.size() == 4) {
        worst = std::max(worst, std::fabs(coefficient - lin.coefficients[d]) /
                                    (1 + std::fabs(coefficient)));
      }
    }
  }
  checks->push_back(NumericCheck(
      {fmt::format("PID cubic = PidCharacteristicPolynomial and Linearize at 50 random gain sets "
                   "({}), relative 1e-12", ToString(preset)),
       fmt::format("PID cubic = \\texttt{{PidCharacteristicPolynomial}} and \\texttt{{Linearize}} "
                   "at 50 random gain sets ({}), relative $10^{{-12}}$", ToString(preset))},
      worst, 50, 1e-12));
}

}  // namespace

Derivation Derive(const DeriveOptions& o) {
  if (o.random_states < 0 || o.random_states > 1000000) {
    throw invalid_argument("states", fmt::format("states = {} is out of range: allowed [0, 1e6]",
                                                 o.random_states));
  }
  const Symbols& s = Sym();
  Derivation d;
  d.preset = o.preset;
  d.surface = o.surface;
  const Coupling k = CouplingOf(o.preset);
  const LagrangeSystem L = DeriveLagrange(k, o.surface);
  auto add = [&](std::string name, const ex& e) {
    const ex shown = Canonical::ToSymbols(e);
    d.equations.push_back({std::move(name), Text(shown), Latex(shown)});
  };
  add("T", L.T);
  add("Pi", L.Pi);
  add("Q_alpha", L.Q_alpha);
  add("Q_beta", L.Q_beta);
  Canonical simplify;
  add("lagrange_alpha", GiNaC::collect(simplify.Display(L.eq_alpha).expand(),
                                       lst{s.alpha_ddot, s.beta_ddot}));
  add("lagrange_beta", GiNaC::collect(simplify.Display(L.eq_beta).expand(),
                                      lst{s.beta_ddot, s.alpha_ddot}));
  add("alpha_ddot", GiNaC::collect(simplify.Display(L.alpha_ddot), lst{s.h, s.alpha_dot}));
  add("beta_ddot", GiNaC::collect(simplify.Display(L.beta_ddot), lst{s.h, s.alpha_dot}));
  {
    // The same accelerations in the library's compact form (proved equal below), torque h.
    BasicFlow<ex> torque = SymbolicFlow(o.preset, o.surface, Control::kNone);
    torque.h0 = s.h;
    const ex phi = PhiOf(o.surface);
    ex y[kFullDim] = {s.alpha, s.alpha_dot, s.beta, s.beta_dot, s.A};
    ex dydt[kFullDim];
    FullRhs(torque, y, dydt, phi);
    add("alpha_ddot_library_form", Exact(dydt[kAlphaDot]));
    add("beta_ddot_library_form", Exact(dydt[kBetaDot]));
  }
  if (o.surface != SymbolicSurface::kCurve) {
    const ex phi = PhiOf(o.surface);
    const BasicFlow<ex> pd = SymbolicFlow(o.preset, o.surface, Control::kPdH0);
    add("conservation_law", Exact(ConservationLaw(pd, ex(s.alpha), ex(s.alpha_dot), phi)));
    add("conservation_law_rate", Exact(ConservationLawRate(pd, ex(s.alpha), ex(s.alpha_dot))));
  }
  if (o.surface == SymbolicSurface::kFlat) {
    add("pid_characteristic_polynomial", GiNaC::collect(PidPolynomial(L), s.lambda));
  }

  // The Lagrangian is the section-2 one only if the potential's path is the kinetic path and
  // carries both masses (gamma = -sigma (1 + zeta)); the paper's own model fails this (row 7).
  {
    d.properties.push_back(ExactCheck(
        {"potential path = kinetic path, both masses (gamma = -sigma(1+zeta))",
         "potential path = kinetic path, both masses ($\\gamma = -\\sigma(1+\\zeta)$)"},
        k.gamma + k.sigma * (1 + s.zeta)));
  }
  {
    // An internal motor torque does no work on the whole robot: Q_alpha + Q_beta = 0 (row 19).
    d.properties.push_back(ExactCheck(
        {"action-reaction: Q_alpha + Q_beta = 0 for phi = 0",
         "action--reaction: $Q_\\alpha + Q_\\beta = 0$ for $\\varphi = 0$"},
        (L.Q_alpha + L.Q_beta).subs(s.nu == 0)));
  }
  CheckRightHandSides(o.preset, o.surface, L, o.random_states, o.seed, &d.checks);
  CheckLaws(o.preset, o.surface, L, &d.checks);
  if (o.surface == SymbolicSurface::kFlat) {
    // The pendulum limit zeta -> 0 (ERRATA row 8): alpha'' = sin alpha, E = alpha'^2/2 + cos alpha.
    const ex pendulum = PendulumLimit(L.alpha_ddot.subs(s.h == 0));
    d.checks.push_back(ExactCheck({"zeta -> 0: alpha'' = sin(alpha) (EqPendulum)",
                                   "$\\zeta \\to 0$: $\\ddot\\alpha = \\sin\\alpha$ (EqPendulum)"},
                                  pendulum - GiNaC::sin(s.alpha)));
    d.checks.push_back(ExactCheck(
        {"dE/dtau = 0 for E = alpha'^2/2 + cos(alpha) along EqPendulum",
         "$dE/d\\tau = 0$ for $E = \\dot\\alpha^2/2 + \\cos\\alpha$ along EqPendulum"},
        AlongFlow(s.alpha_dot * s.alpha_dot / 2 + GiNaC::cos(s.alpha), pendulum)));
    CheckPid(o.preset, L, o.seed, &d.checks);
  }
  if (o.check_paper) d.paper = CheckPaper();
  return d;
}

std::string SimplifiedDifference(std::string_view a, std::string_view b) {
  Canonical canonical;
  return Text(canonical.Display(Parse(a, "a") - Parse(b, "b")));
}

std::string DerivedDifference(Preset preset, SymbolicSurface surface, std::string_view quantity,
                              std::string_view expected) {
  const LagrangeSystem L = DeriveLagrange(CouplingOf(preset), surface);
  ex derived;
  if (quantity == "alpha_ddot") {
    derived = L.alpha_ddot;
  } else if (quantity == "beta_ddot") {
    derived = L.beta_ddot;
  } else {
    throw invalid_argument("quantity", fmt::format("quantity = '{}' is unknown: allowed "
                                                   "alpha_ddot, beta_ddot", quantity));
  }
  Canonical canonical;
  return Text(canonical.Display(derived - Parse(expected, "expected")));
}

std::string ConservationLawDifference(Preset preset, SymbolicSurface surface,
                                      std::string_view law, std::string_view rate) {
  if (surface == SymbolicSurface::kCurve) {
    throw invalid_argument("surface", "a conservation law of the reduced flow needs a straight "
                                      "path: allowed flat, incline, soft");
  }
  const LagrangeSystem L = DeriveLagrange(CouplingOf(preset), surface);
  const ex along = AlongFlow(Parse(law, "law"), WithControl(L.alpha_ddot, Control::kPdH0));
  Canonical canonical;
  return Text(canonical.Display(along - Parse(rate, "rate")));
}

// =============================================================================================
// The paper, checked as printed.

namespace {

struct Entry {
  std::string label, part, section, errata, kind, reference, surface, control, printed, rate, follows,
      quantity, alpha_torque, beta_torque, note;
  std::string label_latex, part_latex, note_latex;  // LaTeX where the plain text has mathematics
  std::vector<std::string> readings;  // other readings of an unbalanced bracket
  GiNaC::symtab table;                // the symbols, with the entry's abbreviations (where)
  std::string where;                  // source:line for messages
};

// The derived systems the paper is checked against, computed once per (reference, ground).
class References {
 public:
  const LagrangeSystem& Get(const std::string& reference, SymbolicSurface surface) {
    const auto key = std::make_pair(reference, static_cast<int>(surface));
    auto it = cache_.find(key);
    if (it == cache_.end()) {
      const Coupling k = reference == "paper" ? CouplingOf(Preset::kPaper) : PhysicsInPaperLook();
      it = cache_.emplace(key, DeriveLagrange(k, surface)).first;
    }
    return it->second;
  }

 private:
  std::map<std::pair<std::string, int>, LagrangeSystem> cache_;
};

// Ground of an entry: flat, incline, soft, curve; stick (soft ground, wheel held: beta' = beta'' =
// 0) and pendulum (flat, zeta -> 0) are the paper's special cases.
struct Ground {
  SymbolicSurface surface = SymbolicSurface::kFlat;
  bool stick = false, pendulum = false;
};
Ground ParseGround(const std::string& name, const std::string& where) {
  if (name == "stick") return {SymbolicSurface::kSoft, true, false};
  if (name == "pendulum") return {SymbolicSurface::kFlat, false, true};
  try {
    return {ParseSymbolicSurface(name), false, false};
  } catch (const invalid_argument&) {
    throw invalid_argument("surface", fmt::format("{}: surface = '{}' is unknown: allowed flat, "
                                                  "incline, soft, curve, stick, pendulum",
                                                  where, name));
  }
}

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
    const bool law = e.kind == "law";
    Outcome mine, other;
    bool torque_paper = false, torque_physics = false;  // torque_pair: row terms of each model
    const std::string other_reference = e.reference == "paper" ? "physics" : "paper";
    if (e.kind == "equation" || e.kind == "polynomial" || e.kind == "linearization") {
      mine = CheckEquation(e, e.reference);
      other = CheckEquation(e, other_reference);
    } else if (law) {
      mine = CheckLaw(e, e.reference);
      other = CheckLaw(e, other_reference);
    } else if (e.kind == "quantity") {
      mine = CheckQuantity(e, e.reference);
      other = CheckQuantity(e, other_reference);
    } else if (e.kind == "torque_pair") {
      mine = CheckTorquePair(e);
      torque_paper = TorquesAre(e, CouplingOf(Preset::kPaper));
      torque_physics = TorquesAre(e, PhysicsInPaperLook());
    } else {
      throw invalid_argument("kind", fmt::format("{}: kind = '{}' is unknown: allowed equation, "
                                                 "law, polynomial, linearization, quantity, "
                                                 "torque_pair", e.where, e.kind));
    }
    if (e.kind == "torque_pair") {
      v.agrees_with_paper_model = torque_paper;
      v.agrees_with_physics = torque_physics;
    } else {
      v.agrees_with_paper_model = e.reference == "paper" ? mine.agrees : other.agrees;
      v.agrees_with_physics = e.reference == "paper" ? other.agrees : mine.agrees;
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
      v.verdict = e.kind == "torque_pair" ? Verdict::kInconsistent : Verdict::kTypo;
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

  const LagrangeSystem& System(const std::string& reference) {
    return refs_.Get(reference, ground_.surface);
  }

  // alpha'' and beta'' of the reference, with the entry's control; the stick and pendulum cases.
  std::pair<ex, ex> Accelerations(const std::string& reference) {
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
  std::function<ex(const ex&)> Residual(const Entry& e, const std::string& reference,
                                        const std::pair<ex, ex>& acc) {
    const Symbols& s = Sym();
    if (e.kind == "polynomial") {
      const ex cubic = PidPolynomial(refs_.Get(reference, SymbolicSurface::kFlat));
      return [cubic](const ex& printed) {
        const ex p = printed.expand();
        const int degree = p.degree(Sym().lambda);
        return cubic - p / p.coeff(Sym().lambda, degree);
      };
    }
    if (e.kind == "linearization") {
      const auto [j10, j11, j12] = PidJacobianRow(refs_.Get(reference, SymbolicSurface::kFlat));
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

  Outcome CheckEquation(const Entry& e, const std::string& reference) {
    Outcome o;
    const ex printed = ParseEquation(e.printed, e.table, e.where);
    const auto acc = e.kind == "equation" ? Accelerations(reference) : std::pair<ex, ex>{0, 0};
    const auto residual = Residual(e, reference, acc);
    const ex r = residual(printed);
    o.printed_latex = Latex(printed) + " = 0";
    Canonical canonical;
    o.difference = canonical.Display(r);
    o.agrees = o.difference.is_zero();
    o.numeric = std::fabs(ToDouble(Canonical::ToSymbols(o.difference).subs(PaperPoint())));
    if (!o.agrees) o.fix = FindTypo(printed, residual);
    if (e.kind == "equation") {
      o.derived_latex = "\\ddot\\alpha = " + Latex(Canonical::ToSymbols(GiNaC::collect(
                                                   GiNaC::normal(acc.first),
                                                   lst{Sym().alpha_dot, Sym().h})));
    }
    return o;
  }

  // dE/dtau along the reference flow minus the printed rate (0 when none is printed: then k2 = 0).
  Outcome CheckLaw(const Entry& e, const std::string& reference) {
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
  Outcome CheckQuantity(const Entry& e, const std::string& reference) {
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
      const ex cubic = PidPolynomial(refs_.Get(reference, SymbolicSurface::kFlat));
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

std::string Str(const toml::table& t, const char* key, const std::string& where, bool required,
                const std::string& fallback = "") {
  const auto* node = t.get(key);
  if (node == nullptr) {
    if (required) {
      throw invalid_argument(key, fmt::format("{}: '{}' is missing", where, key));
    }
    return fallback;
  }
  const auto value = node->value<std::string>();
  if (!value) throw invalid_argument(key, fmt::format("{}: '{}' must be a string", where, key));
  return *value;
}

std::vector<Entry> ParseEntries(std::string_view text, std::string_view source) {
  toml::table doc;
  try {
    doc = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw invalid_argument("equation", fmt::format("{}:{}: {}", source, e.source().begin.line,
                                                   e.description()));
  }
  const toml::array* list = doc["equation"].as_array();
  if (list == nullptr || list->empty()) {
    throw invalid_argument("equation", fmt::format("{}: no [[equation]] entries", source));
  }
  static const std::vector<std::string> kKeys = {
      "label", "part", "section", "errata", "kind", "reference", "surface", "control", "printed", "rate",
      "follows", "quantity", "alpha_torque", "beta_torque", "note", "readings", "where", "latex",
      "label_latex", "part_latex", "note_latex"};
  std::vector<Entry> entries;
  for (const toml::node& node : *list) {
    const toml::table* t = node.as_table();
    const std::string where =
        fmt::format("{}:{}", source, node.source().begin.line);
    if (t == nullptr) throw invalid_argument("equation", where + ": an entry must be a table");
    for (const auto& [key, value] : *t) {
      if (std::find(kKeys.begin(), kKeys.end(), std::string(key.str())) == kKeys.end()) {
        throw invalid_argument(std::string(key.str()),
                               fmt::format("{}: unknown key '{}'", where, key.str()));
      }
    }
    Entry e;
    e.where = where;
    e.label = Str(*t, "label", where, true);
    e.part = Str(*t, "part", where, false);
    e.section = Str(*t, "section", where, false);
    e.errata = Str(*t, "errata", where, false);
    e.kind = Str(*t, "kind", where, true);
    e.reference = Str(*t, "reference", where, false, "paper");
    if (e.reference != "paper" && e.reference != "physics") {
      throw invalid_argument("reference", fmt::format("{}: reference = '{}' is unknown: allowed "
                                                      "paper, physics", where, e.reference));
    }
    e.surface = Str(*t, "surface", where, false, "flat");
    e.control = Str(*t, "control", where, false, "none");
    e.printed = Str(*t, "printed", where, e.kind != "torque_pair");
    e.rate = Str(*t, "rate", where, false);
    e.follows = Str(*t, "follows", where, false);
    e.quantity = Str(*t, "quantity", where, e.kind == "quantity");
    e.alpha_torque = Str(*t, "alpha_torque", where, e.kind == "torque_pair");
    e.beta_torque = Str(*t, "beta_torque", where, e.kind == "torque_pair");
    e.note = Str(*t, "note", where, false);
    e.label_latex = Str(*t, "label_latex", where, false);
    e.part_latex = Str(*t, "part_latex", where, false);
    e.note_latex = Str(*t, "note_latex", where, false);
    e.table = Sym().Table();
    if (const toml::table* abbreviations = (*t)["where"].as_table()) {
      for (const auto& [name, value] : *abbreviations) {
        const auto text = value.value<std::string>();
        if (!text) throw invalid_argument("where", where + ": abbreviations must be strings");
        e.table[std::string(name.str())] = Parse(*text, e.table, where);
      }
    }
    if (const toml::array* readings = (*t)["readings"].as_array()) {
      for (const toml::node& r : *readings) {
        const auto text = r.value<std::string>();
        if (!text) throw invalid_argument("readings", where + ": readings must be strings");
        e.readings.push_back(*text);
      }
    }
    ParseGround(e.surface, where);
    ParseControl(e.control, where);
    entries.push_back(std::move(e));
  }
  return entries;
}

}  // namespace

std::string_view PaperEquationsData() { return detail::kPaperEquationsToml; }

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
