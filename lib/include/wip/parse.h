// Text forms of the command line and the study files: numbers, LO:HI ranges, NxM grids. Each parser
// throws wip::invalid_argument(field) naming the field, the text as given and the form allowed; the
// values' domains are judged by the Options' Validate (limits.h).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace wip {

// A real number in C's strtod syntax (subnormals kept); the whole text must be used.
double ParseReal(const std::string& field, const std::string& text);
// A base-10 integer; the whole text must be used and fit a long.
long ParseInteger(const std::string& field, const std::string& text);
// "LO:HI" with finite LO < HI (a leading '-' of LO is not a separator).
std::pair<double, double> ParseRange(const std::string& field, const std::string& text);
// "NxM" with 1 <= N, M <= max_side.
std::pair<int, int> ParseGrid(const std::string& field, const std::string& text, int max_side);
// Splits at every `separator` (empty pieces kept).
std::vector<std::string> SplitAt(const std::string& text, char separator);

// The value to the decimals its error leaves correct: the most decimals d (at most 15 significant
// digits) with error <= half a unit of the last, 10^-d / 2, the value rounded there (2.10567112
// for 2.105671124 with error 3e-9). A non-finite or non-positive error gives the shortest
// round-trip form.
std::string FormatWithError(double value, double error);

}  // namespace wip
