// Error channel for bad caller input (STYLE.md practice 4): user input that is out of range throws
// wip::invalid_argument naming the field, the value and the allowed range. Numerical outcomes (no
// convergence, a fall, a caught pendulum) are statuses in a Summary, never exceptions.
#pragma once

#include <stdexcept>
#include <string>

namespace wip {

class invalid_argument : public std::invalid_argument {
 public:
  // `field` is the parameter's name as the paper spells it (zeta, rho, alpha_dot0, ...). The message
  // is kept to one line: control characters of echoed input (a newline in a file) are escaped.
  invalid_argument(std::string field, const std::string& message);
  const std::string& field() const noexcept { return field_; }

 private:
  std::string field_;
};

// Throws wip::invalid_argument unless `value` is finite and lo < value < hi (open bounds) or
// lo <= value <= hi (closed bounds). `range` is the human description used in the message.
void RequireFinite(const std::string& field, double value);
void RequireInRange(const std::string& field, double value, double lo, double hi, bool lo_closed,
                    bool hi_closed);
void RequirePositive(const std::string& field, double value);     // (0, inf)
void RequireNonNegative(const std::string& field, double value);  // [0, inf)
void RequireMagnitude(const std::string& field, double value, double max);  // [-max, max]

}  // namespace wip
