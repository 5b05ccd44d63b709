// One convention for the options and spec structs of the core: `void validate() const` checks
// every field against its rule and throws MaxqError for the first one that breaks it, with the
// message
//     <Type>.<field> = <value>: <rule>        e.g. "FreqOptions.threads = -2: must be >= 0"
// so that it quotes the struct, the field, the value and the rule. MAXQ_CHECK_OPTION is that
// check; MAXQ_CHECK_OPTION_AT also gives the source location (an input-file line) the struct came
// from. Values are written in the C locale, doubles in their shortest round-trip form, strings
// quoted, vectors as their size ("[3 values]"), enums as their number.
// A dialog that shows the problem in place calls validationProblem(options) below.
// (Input errors found while parsing a dataset are diagnostics at their line instead; a broken
// internal invariant is MAXQ_DEMAND, common/demand.hpp.)
#pragma once

#include <charconv>
#include <string>
#include <type_traits>
#include <vector>

#include "common/diagnostics.hpp"

namespace maxq {

inline std::string optionValueText(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
inline std::string optionValueText(bool v) { return v ? "true" : "false"; }
inline std::string optionValueText(const std::string& v) { return "'" + v + "'"; }
inline std::string optionValueText(const char* v) { return optionValueText(std::string(v)); }
template <class T>
requires(std::is_integral_v<T> && !std::is_same_v<T, bool>) std::string optionValueText(T v) {
  return std::to_string(v);
}
template <class E>
requires std::is_enum_v<E> std::string optionValueText(E v) {
  return std::to_string(static_cast<long long>(v));
}
template <class T>
std::string optionValueText(const std::vector<T>& v) {
  return "[" + std::to_string(v.size()) + (v.size() == 1 ? " value]" : " values]");
}

[[noreturn]] inline void throwOptionError(const char* type, const char* field,
                                          const std::string& value, const std::string& rule,
                                          const SourceLocation& where = {}) {
  throw MaxqError(std::string(type) + "." + field + " = " + value + ": " + rule, where);
}

// For a front end that shows a problem in place (a dialog's error line) rather than stopping:
// "" when options.validate() passes, else its message without the "<Type>." prefix, e.g.
// "wmin = -1: must be > 0 rad/s and finite". The one convention stays validate() throwing.
std::string withoutTypePrefix(const std::string& message);
template <class T>
std::string validationProblem(const T& options) {
  try {
    options.validate();
  } catch (const MaxqError& e) {
    return withoutTypePrefix(e.message());
  }
  return {};
}

}  // namespace maxq

#define MAXQ_CHECK_OPTION(condition, Type, field, rule)                              \
  do {                                                                               \
    if (!(condition))                                                                \
      ::maxq::throwOptionError(#Type, #field, ::maxq::optionValueText(field), rule); \
  } while (false)

#define MAXQ_CHECK_OPTION_AT(condition, Type, field, rule, where)                           \
  do {                                                                                      \
    if (!(condition))                                                                       \
      ::maxq::throwOptionError(#Type, #field, ::maxq::optionValueText(field), rule, where); \
  } while (false)
