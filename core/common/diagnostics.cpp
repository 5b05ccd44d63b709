#include "common/diagnostics.hpp"

#include <sstream>

#include "common/limits.hpp"

namespace maxq {

namespace {
const char* severityName(Severity s) {
  switch (s) {
    case Severity::Note: return "note";
    case Severity::Warning: return "warning";
    case Severity::Error: return "error";
  }
  return "error";
}

std::string formatWith(const SourceLocation& where, Severity s, const std::string& message) {
  std::ostringstream os;
  if (where.known()) {
    os << where.file << ':';
    if (where.line > 0) os << where.line << ':';
    os << ' ';
  }
  os << severityName(s) << ": " << message;
  return os.str();
}

OptionHintFn g_optionHints = nullptr;
}  // namespace

void setOptionHints(OptionHintFn hints) { g_optionHints = hints; }

std::string Diagnostic::format() const {
  std::string text = formatWith(where, severity, message);
  if (!option.empty() && g_optionHints) {
    const std::string hint = g_optionHints(option);
    if (!hint.empty()) text += "; " + hint;
  }
  return text;
}

void Diagnostics::error(const SourceLocation& where, std::string message, std::string option) {
  add({Severity::Error, where, std::move(message), std::move(option)});
}

void Diagnostics::error(const SourceLocation& where, std::string message) {
  add({Severity::Error, where, std::move(message)});
}
void Diagnostics::warning(const SourceLocation& where, std::string message) {
  add({Severity::Warning, where, std::move(message)});
}
void Diagnostics::note(const SourceLocation& where, std::string message) {
  add({Severity::Note, where, std::move(message)});
}
void Diagnostics::add(Diagnostic d) {
  const bool full = m_errorCount - m_suppressed >= limits::kMaxErrorsShown;
  if (d.severity == Severity::Error) {
    ++m_errorCount;
    if (full) {
      ++m_suppressed;
      return;
    }
  } else {
    if (full) return;
    // A warning or note about the same line with the same text is said once (a vehicle dataset
    // is read again by every dataset that uses it: mixing logic, actuators, trim). Only the last
    // 256 diagnostics are compared, so a run with very many warnings stays linear in time.
    const size_t from = m_items.size() > 256 ? m_items.size() - 256 : 0;
    for (size_t k = from; k < m_items.size(); ++k) {
      const Diagnostic& e = m_items[k];
      if (e.severity == d.severity && e.where.line == d.where.line &&
          e.where.file == d.where.file && e.message == d.message)
        return;
    }
  }
  m_items.push_back(std::move(d));
}
void Diagnostics::append(const Diagnostics& other) {
  for (const auto& d : other.m_items) add(d);
  m_errorCount += other.m_suppressed;
  m_suppressed += other.m_suppressed;
}
void Diagnostics::clear() {
  m_items.clear();
  m_errorCount = 0;
  m_suppressed = 0;
}
void Diagnostics::print(std::ostream& os) const {
  for (const auto& d : m_items) os << d.format() << '\n';
  if (m_suppressed > 0)
    os << "and " << m_suppressed << " more error" << (m_suppressed == 1 ? "" : "s")
       << " (only the first " << limits::kMaxErrorsShown << " are listed, docs/limits.md)\n";
}
std::string Diagnostics::toString() const {
  std::ostringstream os;
  print(os);
  return os.str();
}

MaxqError::MaxqError(std::string message, SourceLocation where)
    : m_message(std::move(message)), m_where(std::move(where)) {
  m_formatted = formatWith(m_where, Severity::Error, m_message);
}
Diagnostic MaxqError::toDiagnostic() const { return {Severity::Error, m_where, m_message}; }

}  // namespace maxq
