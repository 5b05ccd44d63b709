// Diagnostics: messages that point at a file and a line, collected rather than thrown one at a time.
//
// Every parsed item keeps a SourceLocation, so a check that runs much later (a connection of the
// wrong size, a title not found in the systems file) can still name the line it came from.
// Formatted like a compiler: "file.Inp:42: error: expected 3 values after ':', found 2".
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace maxq {

struct SourceLocation {
  std::string file;  // as the user named it (path or file name); empty when not from a file
  int line = 0;      // 1-based; 0 when unknown
  bool known() const { return !file.empty(); }
};

enum class Severity { Note, Warning, Error };

struct Diagnostic {
  Severity severity = Severity::Error;
  SourceLocation where;
  std::string message;
  // The option (a field of an options struct, e.g. "overwrite", "allowOutsideProject") that
  // would change this outcome, or empty. The core speaks of options, never of a front end's
  // spelling of them: each front end registers its own wording with setOptionHints().
  std::string option = {};
  // "file:line: error: message" (or "error: message" without a location), then "; <hint>" when
  // `option` is set and the front end has a hint for it.
  std::string format() const;
};

// A front end's wording of an option ("overwrite" -> "use --overwrite to replace it"); an empty
// result adds nothing. Set once at start-up, before any thread formats a diagnostic.
using OptionHintFn = std::string (*)(const std::string& option);
void setOptionHints(OptionHintFn hints);

// Collects diagnostics; never throws, never prints; drops a repeated identical warning/note.
class Diagnostics {
 public:
  void error(const SourceLocation& where, std::string message);
  void warning(const SourceLocation& where, std::string message);
  void note(const SourceLocation& where, std::string message);
  // An error that the option `option` would avoid (see Diagnostic::option).
  void error(const SourceLocation& where, std::string message, std::string option);
  void add(Diagnostic d);
  void append(const Diagnostics& other);

  bool hasErrors() const { return m_errorCount > 0; }
  // All errors reported, including those not kept (see suppressedErrors).
  int errorCount() const { return m_errorCount; }
  // Errors beyond the first limits::kMaxErrorsShown are counted, not kept: 500,000 bad lines
  // give 100 messages and "and 499900 more errors". Notes and warnings after that are dropped.
  int suppressedErrors() const { return m_suppressed; }
  const std::vector<Diagnostic>& all() const { return m_items; }
  bool empty() const { return m_items.empty(); }
  void clear();
  // One formatted diagnostic per line, then "and N more errors ..." when errors were dropped.
  void print(std::ostream& os) const;
  std::string toString() const;

 private:
  std::vector<Diagnostic> m_items;
  int m_errorCount = 0;
  int m_suppressed = 0;
};

// Thrown by core functions on bad input that has a location (file:line) or names both ends of a
// bad connection. The message is complete and ready to show; what() is formatted like a diagnostic.
class MaxqError : public std::exception {
 public:
  explicit MaxqError(std::string message, SourceLocation where = {});
  const char* what() const noexcept override { return m_formatted.c_str(); }
  const std::string& message() const { return m_message; }
  const SourceLocation& where() const { return m_where; }
  Diagnostic toDiagnostic() const;

 private:
  std::string m_message;
  SourceLocation m_where;
  std::string m_formatted;
};

}  // namespace maxq
