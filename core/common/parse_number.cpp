#include "common/parse_number.hpp"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <clocale>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <locale.h>

#include "common/text.hpp"

namespace maxq {

namespace {

std::string_view trimView(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

void say(std::string* why, std::string text) {
  if (why) *why = std::move(text);
}

// strtod in the C locale whatever the process locale is (for the out-of-range cases only).
double strtodC(const std::string& s, char** end) {
  static locale_t c = newlocale(LC_NUMERIC_MASK, "C", static_cast<locale_t>(nullptr));
  return strtod_l(s.c_str(), end, c);
}

}  // namespace

std::string rangeText(long long minValue, long long maxValue) {
  if (minValue == std::numeric_limits<long long>::min())
    return "of at most " + std::to_string(maxValue);
  if (maxValue == std::numeric_limits<long long>::max())
    return "of at least " + std::to_string(minValue);
  return "from " + std::to_string(minValue) + " to " + std::to_string(maxValue);
}

bool parseInteger(std::string_view textIn, long long minValue, long long maxValue, long long& out,
                  std::string* why) {
  const std::string_view t = trimView(textIn);
  // The message is built only on failure (this runs for every integer of every input).
  auto fail = [&](const char* what) {
    if (why)
      *why = (t.empty() ? std::string("nothing") : quoteForMessage(t)) + what +
             "expected an integer " + rangeText(minValue, maxValue);
    return false;
  };
  std::string_view digits = t;
  if (!digits.empty() && digits[0] == '+') digits.remove_prefix(1);
  if (digits.empty() || digits[0] == '+') return fail(" is not an integer: ");
  long long v = 0;
  const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), v, 10);
  if (r.ptr != digits.data() + digits.size() ||
      (r.ec != std::errc() && r.ec != std::errc::result_out_of_range))
    return fail(" is not an integer: ");
  if (r.ec == std::errc::result_out_of_range || v < minValue || v > maxValue)
    return fail(" is out of range: ");
  out = v;
  return true;
}

bool parseInteger(std::string_view text, int minValue, int maxValue, int& out, std::string* why) {
  long long v = 0;
  if (!parseInteger(text, static_cast<long long>(minValue), static_cast<long long>(maxValue), v,
                    why))
    return false;
  out = static_cast<int>(v);  // in [minValue, maxValue]
  return true;
}

bool parseReal(std::string_view textIn, double& out, std::string* why) {
  const std::string_view t = trimView(textIn);
  if (t.empty()) {
    say(why, "nothing is not a number");
    return false;
  }
  std::string s(t);
  size_t start = 0;
  if (s[0] == '+') {
    start = 1;
    if (s.size() == 1 || s[1] == '-' || s[1] == '+') {
      say(why, quoteForMessage(t) + " is not a number");
      return false;
    }
  }
  s.erase(0, start);
  // Fortran exponent: a 'd' or 'D' after a digit or '.', followed by a sign or a digit.
  for (size_t i = 1; i < s.size(); ++i) {
    if ((s[i] == 'd' || s[i] == 'D') &&
        (std::isdigit(static_cast<unsigned char>(s[i - 1])) || s[i - 1] == '.')) {
      s[i] = 'e';
      break;
    }
  }
  for (char c : s) {
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' ||
          c == '+' || c == '-')) {
      say(why, quoteForMessage(t) + " is not a number");  // rejects "inf", "nan", hex
      return false;
    }
  }
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::general);
  if (r.ptr != s.data() + s.size() ||
      (r.ec != std::errc() && r.ec != std::errc::result_out_of_range)) {
    say(why, quoteForMessage(t) + " is not a number");
    return false;
  }
  if (r.ec == std::errc::result_out_of_range) {
    // Underflow (subnormal or zero) is a valid value; overflow is not.
    char* end = nullptr;
    v = strtodC(s, &end);
    if (end != s.c_str() + s.size() || !std::isfinite(v)) {
      say(why,
          quoteForMessage(t) +
              " is out of range: numbers must be finite, at most 1.7976931348623157e+308 in magnitude");
      return false;
    }
  }
  if (!std::isfinite(v)) {
    say(why,
        quoteForMessage(t) +
            " is out of range: numbers must be finite, at most 1.7976931348623157e+308 in magnitude");
    return false;
  }
  out = v;
  return true;
}

bool wholeNumberInRange(double value, long long minValue, long long maxValue, long long& out) {
  if (!std::isfinite(value) || value != std::floor(value)) return false;
  // Compare as doubles first: the cast is defined only for values inside long long's range.
  if (value < static_cast<double>(minValue) || value > static_cast<double>(maxValue)) return false;
  if (std::abs(value) >= 9.2e18) return false;
  const long long v = static_cast<long long>(value);
  if (v < minValue || v > maxValue) return false;
  out = v;
  return true;
}

bool parseWholeNumber(std::string_view text, long long minValue, long long maxValue, long long& out,
                      std::string* why) {
  auto fail = [&](const char* what) {
    say(why, quoteForMessage(trimView(text)) + what + "expected an integer " +
                 rangeText(minValue, maxValue));
    return false;
  };
  double v = 0.0;
  if (!parseReal(text, v, nullptr) || v != std::floor(v)) return fail(" is not an integer: ");
  if (!wholeNumberInRange(v, minValue, maxValue, out)) return fail(" is out of range: ");
  return true;
}

}  // namespace maxq
