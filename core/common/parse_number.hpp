// Number parsing for every input of MaxQ, in one place: std::from_chars in the C locale with
// range checks, so that no value of an input file or of the command line can overflow, wrap
// ("4294967297" read as 1) or become infinite. Every failure says why in words that quote the
// value and the range:
//
//   parseInteger("4294967297", 1, 1000, v, &why)
//     why = "'4294967297' is out of range: expected an integer from 1 to 1000"
//   parseInteger("1.9", 1, 1000, v, &why)
//     why = "'1.9' is not an integer: expected an integer from 1 to 1000"
//   parseReal("1e400", x, &why)
//     why = "'1e400' is out of range: numbers must be finite, at most 1.7976931348623157e+308 in magnitude"
//
// Reals: optional sign, digits, '.', an exponent 'e'/'E' or Fortran's 'd'/'D' ("1.0d3"); no
// "inf", "nan" or hex. Subnormal values (4.9e-324) are accepted; values that round to zero
// underflow to 0. The text is trimmed of blanks, tabs and '\r' first.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace maxq {

// An integer (optional sign, decimal digits only) in [minValue, maxValue].
bool parseInteger(std::string_view text, long long minValue, long long maxValue, long long& out,
                  std::string* why = nullptr);
bool parseInteger(std::string_view text, int minValue, int maxValue, int& out,
                  std::string* why = nullptr);

// A finite real number.
bool parseReal(std::string_view text, double& out, std::string* why = nullptr);

// A real that is a whole number in [minValue, maxValue] ("12", "12.0", "1.2e1"); for counts
// written as reals in the input formats.
bool parseWholeNumber(std::string_view text, long long minValue, long long maxValue, long long& out,
                      std::string* why = nullptr);

// The integer value of a double, when it is finite, whole and in [minValue, maxValue]; the
// checked replacement for static_cast<int/long>(double) on input values.
bool wholeNumberInRange(double value, long long minValue, long long maxValue, long long& out);

// "from 1 to 1000" / "of at least 2" / "of at most 7" style range text used by the messages.
std::string rangeText(long long minValue, long long maxValue);

}  // namespace maxq
