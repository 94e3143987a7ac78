// The symbols, the path functions z(beta), Y(beta) GiNaC differentiates, parsing and evaluation.
#include "symbolic_internal.h"

#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "wip/error.h"

namespace wip::symbolic_detail {

const Symbols& Sym() {
  static const Symbols s;
  return s;
}

}  // namespace wip::symbolic_detail

namespace wip::path_functions {
static GiNaC::ex path_z_deriv(const GiNaC::ex& x, unsigned) { return path_z1(x); }
static GiNaC::ex path_z1_deriv(const GiNaC::ex& x, unsigned) { return path_z2(x); }
static GiNaC::ex path_height_deriv(const GiNaC::ex& x, unsigned) {
  return wip::symbolic_detail::Sym().rho * GiNaC::sin(path_z(x));  // Y'(beta) = rho sin z(beta)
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

namespace wip::symbolic_detail {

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

double ToDouble(const ex& e) {
  const ex v = e.evalf();
  if (!GiNaC::is_a<numeric>(v)) {
    throw std::runtime_error("symbolic: expression did not evaluate to a number: " + Text(e));
  }
  const numeric& n = GiNaC::ex_to<numeric>(v);
  return GiNaC::real(n).to_double();
}

}  // namespace wip::symbolic_detail
