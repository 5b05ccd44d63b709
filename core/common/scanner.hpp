// A cursor over one line of text for hand-written parsers (no std::regex: its recursive
// executor overflows the stack on long lines, one frame per character of ".*" or "\s+").
// Every step is linear in the characters it looks at; nothing recurses.
//
//   Scanner sc("  Input 3 Name ");
//   std::string_view k;
//   bool ok = sc.word("input") && sc.blanks() && sc.digits(k) && sc.blanks() && sc.word("name") && sc.end();
#pragma once

#include <cctype>
#include <string_view>

namespace maxq {

class Scanner {
 public:
  explicit Scanner(std::string_view text) : m_s(text) { skipBlanks(); }

  // Skips blanks and tabs (never fails).
  void skipBlanks() {
    while (m_i < m_s.size() && (m_s[m_i] == ' ' || m_s[m_i] == '\t' || m_s[m_i] == '\r')) ++m_i;
  }
  // One or more blanks or tabs, skipped.
  bool blanks() {
    const size_t i = m_i;
    skipBlanks();
    return m_i > i;
  }
  // `w` (case-insensitive), not followed by a letter or digit.
  bool word(std::string_view w) {
    if (m_s.size() - m_i < w.size()) return false;
    for (size_t k = 0; k < w.size(); ++k)
      if (std::tolower(static_cast<unsigned char>(m_s[m_i + k])) !=
          std::tolower(static_cast<unsigned char>(w[k])))
        return false;
    const size_t e = m_i + w.size();
    if (e < m_s.size() && std::isalnum(static_cast<unsigned char>(m_s[e]))) return false;
    m_i = e;
    return true;
  }
  // One or more decimal digits.
  bool digits(std::string_view& out) {
    const size_t i = m_i;
    while (m_i < m_s.size() && std::isdigit(static_cast<unsigned char>(m_s[m_i]))) ++m_i;
    out = m_s.substr(i, m_i - i);
    return m_i > i;
  }
  // One or more characters that are not blanks.
  bool nonBlank(std::string_view& out) {
    const size_t i = m_i;
    while (m_i < m_s.size() && m_s[m_i] != ' ' && m_s[m_i] != '\t' && m_s[m_i] != '\r') ++m_i;
    out = m_s.substr(i, m_i - i);
    return m_i > i;
  }
  // The character `c`.
  bool literal(char c) {
    if (m_i >= m_s.size() || m_s[m_i] != c) return false;
    ++m_i;
    return true;
  }
  // Everything up to (not including) the next `c`; fails (consuming nothing) without one.
  bool until(char c, std::string_view& out) {
    const size_t e = m_s.find(c, m_i);
    if (e == std::string_view::npos) return false;
    out = m_s.substr(m_i, e - m_i);
    m_i = e;
    return true;
  }
  // Only blanks are left.
  bool end() {
    skipBlanks();
    return m_i == m_s.size();
  }
  std::string_view rest() const { return m_s.substr(m_i); }

 private:
  std::string_view m_s;
  size_t m_i = 0;
};

// True when `text`, after leading blanks, starts with `prefix` (case-insensitive).
inline bool startsWithWordIgnoreCase(std::string_view text, std::string_view prefix) {
  size_t i = 0;
  while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
  if (text.size() - i < prefix.size()) return false;
  for (size_t k = 0; k < prefix.size(); ++k)
    if (std::tolower(static_cast<unsigned char>(text[i + k])) !=
        std::tolower(static_cast<unsigned char>(prefix[k])))
      return false;
  return true;
}

}  // namespace maxq
