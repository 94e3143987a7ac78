// The canonical simplifier and printer: one form and one text of an expression in every process.
#include "symbolic_internal.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <fmt/format.h>

namespace wip::symbolic_detail {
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

}  // namespace

// ---------------------------------------------------------------------------------------------
// Simplification: the canonical form of symbolic_internal.h.

std::pair<ex, ex> Canonical::Reduce(const ex& e) {
  const ex r = GiNaC::normal(Replace(ToSymbols(e)));
  const ex nd = r.numer_denom();
  return {ReducePolynomial(nd.op(0)), ReducePolynomial(nd.op(1))};
}

ex Canonical::Display(const ex& e) {
  const auto [n, d] = Reduce(e);
  exmap back;
  for (const auto& [base, sc] : bases_) {
    back[sc.first] = GiNaC::sin(base);
    back[sc.second] = GiNaC::cos(base);
  }
  return GiNaC::normal(n / d).subs(back);
}

ex Canonical::ToSymbols(const ex& e) {
  const Symbols& s = Sym();
  return e.subs(lst{path_z2(s.beta) == 0 * s.z, path_z1(s.beta) == s.z1, path_z(s.beta) == s.z},
                GiNaC::subs_options::no_pattern);
}

std::pair<ex, ex> Canonical::Base(const ex& x) {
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
std::pair<ex, ex> Canonical::SinCos(const ex& argument) {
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

ex Canonical::Replace(const ex& e) {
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

ex Canonical::ReducePolynomial(ex p) {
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

// ---------------------------------------------------------------------------------------------
// Printing. GiNaC keeps the operands of sums and products in the order of hash values that move
// with address randomisation, so its own printers differ from process to process. This printer
// visits the tree and orders them itself: a product's coefficient first, then its factors by kind
// (number, symbol, function, sum) and canonical text; a sum's terms by the power of its main
// variable, then degree, then canonical text, a positive term first; a sum in a product leads with
// a positive term. Text is GiNaC syntax (it parses back). LaTeX has no \left..\right, so that TeX
// may break a long formula after any + or - at any depth of parentheses.

// A decimal in LaTeX: 1.5e-13 as 1.5\cdot 10^{-13}.
std::string LatexDecimal(const std::string& s) {
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  return s.substr(0, e) + "\\cdot 10^{" + std::to_string(std::stoi(s.substr(e + 1))) + "}";
}

namespace {

enum class Style { kText, kLatex };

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

}  // namespace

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

}  // namespace wip::symbolic_detail
