#include "io/qdr_file.hpp"

#include "common/limits.hpp"
#include "common/text.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "io/inp_file.hpp"

namespace fs = std::filesystem;

namespace maxq {

namespace {

const char* const kSystemKeyword = "STATE-SPACE SYSTEM";
const char* const kMatrixKeyword = "MATRIX";
const char* const kSeparator =
    "---------------------------------------------------------------------------";
constexpr int kValuesPerLine = 5;

std::string oneLine(const std::string& s) {
  std::string out = s;
  for (auto& c : out)
    if (c == '\n' || c == '\r') c = ' ';
  return trimCopy(out);
}

std::vector<std::string> tokens(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream is(s);
  std::string t;
  while (is >> t) out.push_back(t);
  return out;
}

void writeMatrixRows(std::string& out, const Eigen::MatrixXd& m) {
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      std::string v = formatDouble17(m(r, c));
      out.append(v.size() < 24 ? 25 - v.size() : 1, ' ');  // at least one blank between values
      out += v;
      if ((c + 1) % kValuesPerLine == 0 || c + 1 == m.cols()) out += '\n';
    }
  }
}

void writeDefinitions(std::string& out, const char* what, const std::vector<Signal>& list) {
  out += std::string("Definitions of ") + what + " = " + std::to_string(list.size()) + "\n";
  for (size_t k = 0; k < list.size(); ++k) {
    std::string idx = std::to_string(k + 1);
    out += std::string(idx.size() < 5 ? 5 - idx.size() : 0, ' ') + idx + "  " +
           formatSignalDefinition(list[k]) + "\n";
  }
}

void writeNames(std::string& out, const char* what, const std::vector<std::string>& list) {
  out += std::string(what) + " = " + std::to_string(list.size()) + "\n";
  for (size_t k = 0; k < list.size(); ++k) {
    std::string idx = std::to_string(k + 1);
    out += std::string(idx.size() < 5 ? 5 - idx.size() : 0, ' ') + idx + "  " + oneLine(list[k]) +
           "\n";
  }
}

// Line-oriented parser with recovery: each entry that fails reports and skips to its separator.
class QdrParser {
 public:
  QdrParser(const std::string& text, const std::string& file, Diagnostics& diag)
      : m_file(file), m_diag(diag), m_textSize(static_cast<long>(text.size())) {
    std::string t = text;
    if (normalizeTextEncoding(t, file, diag))
      splitLinesChecked(t, file, limits::kMaxFileLines, limits::kMaxDataLineLength, diag, m_lines);
  }

  void run(std::vector<QdrFile::Entry>& entries) {
    std::map<std::string, int> systems, matrices;
    while (m_i < m_lines.size()) {
      const std::string t = trimCopy(m_lines[m_i]);
      if (t.empty() || t[0] == '!' || isSeparatorLine(t)) {
        ++m_i;
        continue;
      }
      const std::string kw = headerKeyword(m_lines[m_i]);
      if (kw == kSystemKeyword || kw == kMatrixKeyword) {
        const size_t titleIndex = m_i + 1;
        bool ok = true;
        StateSpace sys;
        NamedMatrix mat;
        ++m_i;
        if (kw == kSystemKeyword)
          ok = parseSystem(sys);
        else
          ok = parseMatrix(mat);
        if (!ok) {
          skipToSeparator();
          continue;
        }
        const std::string& key = kw == kSystemKeyword ? sys.title : mat.name;
        auto& seen = kw == kSystemKeyword ? systems : matrices;
        auto it = seen.find(key);
        if (it != seen.end()) {
          error(titleIndex, std::string("duplicate ") +
                                (kw == kSystemKeyword ? "system title '" : "matrix name '") + key +
                                "': already defined at line " + std::to_string(it->second) +
                                "; this entry is ignored");
          continue;
        }
        seen[key] = static_cast<int>(titleIndex + 1);
        if (kw == kSystemKeyword)
          entries.emplace_back(std::move(sys));
        else
          entries.emplace_back(std::move(mat));
        continue;
      }
      error(m_i,
            "expected an entry header 'STATE-SPACE SYSTEM ......' or 'MATRIX ......', found '" + t +
                "'");
      ++m_i;
      skipToSeparator();
    }
  }

 private:
  void error(size_t index, const std::string& message) {
    m_diag.error({m_file, static_cast<int>(index + 1)}, message);
  }
  int lineNo() const { return static_cast<int>(m_i + 1); }

  void skipToSeparator() {
    while (m_i < m_lines.size()) {
      if (isSeparatorLine(m_lines[m_i])) {
        ++m_i;
        return;
      }
      if (!headerKeyword(m_lines[m_i]).empty()) return;
      ++m_i;
    }
  }

  // Next line that is not blank and not a comment; false (with an error) at the end of the file.
  bool nextContent(const std::string& expected, std::string& out) {
    while (m_i < m_lines.size()) {
      std::string t = trimCopy(m_lines[m_i]);
      if (!t.empty() && t[0] != '!') {
        out = t;
        return true;
      }
      ++m_i;
    }
    m_diag.error({m_file, static_cast<int>(m_lines.size())},
                 "unexpected end of file: expected " + expected);
    return false;
  }

  bool title(std::string& out, const char* what) {
    if (m_i >= m_lines.size()) {
      error(m_lines.size() - 1, std::string("unexpected end of file: expected the ") + what);
      return false;
    }
    std::string t = trimCopy(m_lines[m_i]);
    if (t.empty() || isSeparatorLine(t) || !headerKeyword(m_lines[m_i]).empty()) {
      error(m_i, std::string("missing ") + what + " on the line after the header");
      return false;
    }
    out = t;
    ++m_i;
    return true;
  }

  // "<prefix> = a b c" (case-insensitive prefix) with `count` non-negative integers.
  bool countsLine(const std::string& prefix, size_t count, std::vector<long>& out) {
    std::string t;
    if (!nextContent("'" + prefix + " = ...'", t)) return false;
    size_t eq = t.find('=');
    if (eq == std::string::npos || !equalsIgnoreCase(trimCopy(t.substr(0, eq)), prefix)) {
      error(m_i, "expected '" + prefix + " = ...', found '" + t + "'");
      return false;
    }
    std::string rest = t.substr(eq + 1);
    for (auto& c : rest)
      if (c == ',' || c == 'X' || c == 'x') c = ' ';
    auto tok = tokens(rest);
    out.clear();
    for (const auto& s : tok) {
      long v = -1;
      auto r = std::from_chars(s.data(), s.data() + s.size(), v);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size() || v < 0) {
        error(m_i, "expected a non-negative integer in '" + t + "', found '" + s + "'");
        return false;
      }
      out.push_back(v);
    }
    if (out.size() != count) {
      error(m_i, "expected " + std::to_string(count) + " integers after '" + prefix +
                     " =', found " + std::to_string(out.size()));
      return false;
    }
    ++m_i;
    return true;
  }

  bool values(long rows, long cols, Eigen::MatrixXd& m, const std::string& what) {
    // Each value needs at least two characters: a size beyond that cannot be in the file
    // (and must not make us allocate it).
    if (rows > 0 && cols > 0 && (rows > m_textSize / 2 || cols > m_textSize / 2 / rows)) {
      error(m_i - 1, what + ": size " + std::to_string(rows) + " X " + std::to_string(cols) +
                         " is larger than the file could hold");
      return false;
    }
    // An empty matrix needs no values, but its sizes still bound what later steps allocate.
    if (rows > limits::kMaxSignals || cols > limits::kMaxSignals) {
      error(m_i - 1, what + ": size " + std::to_string(rows) + " X " + std::to_string(cols) +
                         " is beyond the limit of " + std::to_string(limits::kMaxSignals) +
                         " rows and columns (docs/limits.md)");
      return false;
    }
    m.resize(rows, cols);
    const long total = rows * cols;
    long got = 0;
    while (got < total) {
      if (m_i >= m_lines.size()) {
        error(m_lines.size() - 1, what + ": expected " + std::to_string(total) + " values, found " +
                                      std::to_string(got) + " before the end of the file");
        return false;
      }
      const std::string& line = m_lines[m_i];
      const char* c = line.data();
      const char* end = c + line.size();
      while (c < end && (*c == ' ' || *c == '\t')) ++c;
      if (c == end || *c == '!') {
        ++m_i;
        continue;
      }
      bool firstToken = true;
      while (c < end) {
        const char* t0 = c;
        while (c < end && *c != ' ' && *c != '\t') ++c;
        double v = 0.0;
        // Fast path: what formatDouble17 writes; anything else goes through parseQdrNumber.
        auto r = std::from_chars(t0, c, v);
        if (r.ec != std::errc() || r.ptr != c || !std::isfinite(v)) {
          if (!parseQdrNumber(std::string(t0, c), v)) {
            if (firstToken)
              error(m_i, what + ": expected " + std::to_string(total) + " values, found " +
                             std::to_string(got) + " before '" + trimCopy(line) + "'");
            else
              error(m_i, what + ": expected a number, found '" + std::string(t0, c) + "'");
            return false;
          }
        }
        if (got >= total) {
          error(m_i, what + ": expected " + std::to_string(total) + " values, found more");
          return false;
        }
        m(got / cols, got % cols) = v;
        ++got;
        firstToken = false;
        while (c < end && (*c == ' ' || *c == '\t')) ++c;
      }
      ++m_i;
    }
    return true;
  }

  bool matrixBlock(const char* name, long rows, long cols, Eigen::MatrixXd& m) {
    std::string t;
    const std::string prefix = std::string("Matrix ") + name;
    if (!nextContent("'" + prefix + "   Size = r X c'", t)) return false;
    size_t eq = t.find('=');
    std::string head = eq == std::string::npos ? t : trimCopy(t.substr(0, eq));
    auto ht = tokens(head);
    if (eq == std::string::npos || ht.size() != 3 || !equalsIgnoreCase(ht[0], "Matrix") ||
        ht[1] != name || !equalsIgnoreCase(ht[2], "Size")) {
      error(m_i, "expected '" + prefix + "   Size = " + std::to_string(rows) + " X " +
                     std::to_string(cols) + "', found '" + t + "'");
      return false;
    }
    std::string rest = t.substr(eq + 1);
    for (auto& c : rest)
      if (c == 'X' || c == 'x') c = ' ';
    auto tok = tokens(rest);
    long r = -1, c = -1;
    if (tok.size() == 2) {
      std::from_chars(tok[0].data(), tok[0].data() + tok[0].size(), r);
      std::from_chars(tok[1].data(), tok[1].data() + tok[1].size(), c);
    }
    if (r != rows || c != cols) {
      error(m_i, "matrix " + std::string(name) + " has size '" + trimCopy(t.substr(eq + 1)) +
                     "', expected " + std::to_string(rows) + " X " + std::to_string(cols) +
                     " (from 'Number of Inputs, Outputs, States')");
      return false;
    }
    ++m_i;
    return values(rows, cols, m, "matrix " + std::string(name));
  }

  bool definitions(const char* what, long count, std::vector<Signal>& out) {
    std::vector<long> n;
    if (!countsLine(std::string("Definitions of ") + what, 1, n)) return false;
    if (n[0] != count) {
      error(m_i - 1, std::string("expected ") + std::to_string(count) + " definitions of " + what +
                         ", found " + std::to_string(n[0]));
      return false;
    }
    std::vector<std::string> texts;
    if (!indexedLines(count, std::string("definition of ") + what, texts)) return false;
    out.clear();
    for (const auto& s : texts) out.push_back(parseSignalDefinition(s));
    return true;
  }

  bool indexedLines(long count, const std::string& what, std::vector<std::string>& out) {
    for (long k = 1; k <= count; ++k) {
      if (m_i >= m_lines.size()) {
        error(m_lines.size() - 1,
              "unexpected end of file: expected " + what + " " + std::to_string(k));
        return false;
      }
      std::string t = trimCopy(m_lines[m_i]);
      size_t sp = 0;
      while (sp < t.size() && std::isdigit(static_cast<unsigned char>(t[sp]))) ++sp;
      long idx = -1;
      if (sp > 0) std::from_chars(t.data(), t.data() + sp, idx);
      if (idx != k || (sp < t.size() && t[sp] != ' ' && t[sp] != '\t')) {
        error(m_i, "expected " + what + " " + std::to_string(k) + " ('" + std::to_string(k) +
                       "  name (unit)'), found '" + t + "'");
        return false;
      }
      out.push_back(trimCopy(t.substr(sp)));
      ++m_i;
    }
    return true;
  }

  bool separator(const std::string& what) {
    std::string t;
    if (!nextContent("a line of dashes ending the " + what, t)) return false;
    if (!isSeparatorLine(t)) {
      error(m_i, "expected a line of dashes ending the " + what + ", found '" + t + "'");
      return false;
    }
    ++m_i;
    return true;
  }

  bool parseSystem(StateSpace& s) {
    if (!title(s.title, "system title")) return false;
    std::vector<long> n;
    if (!countsLine("Number of Inputs, Outputs, States", 3, n)) return false;
    const long ni = n[0], no = n[1], ns = n[2];
    if (ns > limits::kMaxStates || ni > limits::kMaxSignals || no > limits::kMaxSignals) {
      error(m_i - 1, "system '" + s.title + "' has " + std::to_string(ni) + " inputs, " +
                         std::to_string(no) + " outputs and " + std::to_string(ns) +
                         " states; the limits are " + std::to_string(limits::kMaxSignals) +
                         " inputs, " + std::to_string(limits::kMaxSignals) + " outputs and " +
                         std::to_string(limits::kMaxStates) + " states (docs/limits.md)");
      return false;
    }
    if (!matrixBlock("A", ns, ns, s.A) || !matrixBlock("B", ns, ni, s.B) ||
        !matrixBlock("C", no, ns, s.C) || !matrixBlock("D", no, ni, s.D))
      return false;
    if (!definitions("States", ns, s.states) || !definitions("Inputs", ni, s.inputs) ||
        !definitions("Outputs", no, s.outputs))
      return false;
    return separator("system '" + s.title + "'");
  }

  bool parseMatrix(NamedMatrix& m) {
    if (!title(m.name, "matrix name")) return false;
    // The first comment line right after the name is the description.
    if (m_i < m_lines.size()) {
      std::string t = trimCopy(m_lines[m_i]);
      if (!t.empty() && t[0] == '!') {
        m.description = trimCopy(t.substr(1));
        ++m_i;
      }
    }
    std::vector<long> n;
    if (!countsLine("Size", 2, n)) return false;
    if (!values(n[0], n[1], m.value, "matrix '" + m.name + "'")) return false;
    std::string t;
    if (!nextContent("a line of dashes ending the matrix '" + m.name + "'", t)) return false;
    if (t.rfind("Row Names", 0) == 0) {
      std::vector<long> c;
      if (!countsLine("Row Names", 1, c)) return false;
      if (c[0] != n[0]) {
        error(m_i - 1,
              "expected " + std::to_string(n[0]) + " row names, found " + std::to_string(c[0]));
        return false;
      }
      if (!indexedLines(c[0], "row name", m.rowNames)) return false;
      if (!nextContent("a line of dashes ending the matrix '" + m.name + "'", t)) return false;
    }
    if (t.rfind("Column Names", 0) == 0) {
      std::vector<long> c;
      if (!countsLine("Column Names", 1, c)) return false;
      if (c[0] != n[1]) {
        error(m_i - 1,
              "expected " + std::to_string(n[1]) + " column names, found " + std::to_string(c[0]));
        return false;
      }
      if (!indexedLines(c[0], "column name", m.colNames)) return false;
    }
    return separator("matrix '" + m.name + "'");
  }

  std::vector<std::string> m_lines;
  std::string m_file;
  Diagnostics& m_diag;
  long m_textSize = 0;
  size_t m_i = 0;
};

WriteFaultHook& faultHook() {
  static WriteFaultHook hook;
  return hook;
}
bool injected(const char* step) { return faultHook() && faultHook()(step); }

}  // namespace

// ---------------------------------------------------------------------------------------------

std::string formatDouble17(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific, 16);
  return std::string(buf, r.ptr);
}

bool parseQdrNumber(const std::string& text, double& value) {
  std::string t = trimCopy(text);
  if (t == "nan" || t == "-nan" || t == "NaN" || t == "+nan") {
    value = std::nan("");
    return true;
  }
  if (t == "inf" || t == "+inf" || t == "Inf") {
    value = INFINITY;
    return true;
  }
  if (t == "-inf" || t == "-Inf") {
    value = -INFINITY;
    return true;
  }
  return parseNumber(t, value);
}

std::string formatSignalDefinition(const Signal& s) {
  std::string name = oneLine(s.name);
  std::string unit = oneLine(s.unit);
  if (!unit.empty()) return name + " (" + unit + ")";
  if (!name.empty() && name.back() == ')') return name + " ()";
  return name;
}

Signal parseSignalDefinition(const std::string& text) {
  std::string t = trimCopy(text);
  Signal s;
  if (!t.empty() && t.back() == ')') {
    int depth = 0;
    for (size_t k = t.size(); k-- > 0;) {
      if (t[k] == ')') ++depth;
      if (t[k] == '(' && --depth == 0) {
        s.name = trimCopy(t.substr(0, k));
        s.unit = trimCopy(t.substr(k + 1, t.size() - k - 2));
        return s;
      }
    }
  }
  s.name = t;
  return s;
}

QdrFile QdrFile::parseText(const std::string& text, const std::string& fileName,
                           Diagnostics& diag) {
  QdrFile f;
  QdrParser(text, fileName, diag).run(f.m_entries);
  return f;
}

QdrFile QdrFile::load(const std::string& path, Diagnostics& diag) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return QdrFile{};
  if (fs::is_directory(path, ec)) {
    diag.error({path, 0}, "is a folder, not a systems file");
    return QdrFile{};
  }
  std::string text;
  if (!readTextFile(path, text, diag, {}, "systems file")) return QdrFile{};
  return parseText(text, path, diag);
}

std::string QdrFile::toText() const {
  std::string out;
  for (const auto& e : m_entries) {
    if (const auto* s = std::get_if<StateSpace>(&e)) {
      out += std::string(kSystemKeyword) + " ......\n";
      out += oneLine(s->title) + "\n";
      out += "Number of Inputs, Outputs, States = " + std::to_string(s->ninputs()) + " " +
             std::to_string(s->noutputs()) + " " + std::to_string(s->nstates()) + "\n";
      const std::pair<const char*, const Eigen::MatrixXd*> ms[] = {
          {"A", &s->A}, {"B", &s->B}, {"C", &s->C}, {"D", &s->D}};
      for (const auto& [name, m] : ms) {
        out += std::string("Matrix ") + name + "   Size = " + std::to_string(m->rows()) + " X " +
               std::to_string(m->cols()) + "\n";
        writeMatrixRows(out, *m);
      }
      writeDefinitions(out, "States", s->states);
      writeDefinitions(out, "Inputs", s->inputs);
      writeDefinitions(out, "Outputs", s->outputs);
    } else {
      const auto& m = std::get<NamedMatrix>(e);
      out += std::string(kMatrixKeyword) + " ......\n";
      out += oneLine(m.name) + "\n";
      if (!oneLine(m.description).empty()) out += "! " + oneLine(m.description) + "\n";
      out += "Size = " + std::to_string(m.value.rows()) + " X " + std::to_string(m.value.cols()) +
             "\n";
      writeMatrixRows(out, m.value);
      if (!m.rowNames.empty()) writeNames(out, "Row Names", m.rowNames);
      if (!m.colNames.empty()) writeNames(out, "Column Names", m.colNames);
    }
    out += std::string(kSeparator) + "\n";
  }
  return out;
}

bool QdrFile::save(const std::string& path, Diagnostics& diag) const {
  for (const auto& e : m_entries) {
    if (const auto* s = std::get_if<StateSpace>(&e)) {
      if (!s->consistent()) {
        diag.error({path, 0}, "system '" + s->title +
                                  "' has inconsistent matrix or signal sizes; nothing was written");
        return false;
      }
    } else {
      const auto& m = std::get<NamedMatrix>(e);
      if ((!m.rowNames.empty() && static_cast<long>(m.rowNames.size()) != m.value.rows()) ||
          (!m.colNames.empty() && static_cast<long>(m.colNames.size()) != m.value.cols())) {
        diag.error({path, 0},
                   "matrix '" + m.name +
                       "' has a wrong number of row or column names; nothing was written");
        return false;
      }
    }
  }
  return writeFileAtomically(path, toText(), diag);
}

const StateSpace* QdrFile::findSystem(const std::string& title) const {
  for (const auto& e : m_entries)
    if (const auto* s = std::get_if<StateSpace>(&e); s && s->title == title) return s;
  return nullptr;
}

const NamedMatrix* QdrFile::findMatrix(const std::string& name) const {
  for (const auto& e : m_entries)
    if (const auto* m = std::get_if<NamedMatrix>(&e); m && m->name == name) return m;
  return nullptr;
}

QdrFile::PutResult QdrFile::putSystem(StateSpace system, bool overwrite) {
  for (auto& e : m_entries) {
    if (auto* s = std::get_if<StateSpace>(&e); s && s->title == system.title) {
      if (!overwrite) return PutResult::Exists;
      *s = std::move(system);
      return PutResult::Replaced;
    }
  }
  m_entries.emplace_back(std::move(system));
  return PutResult::Added;
}

QdrFile::PutResult QdrFile::putMatrix(NamedMatrix matrix, bool overwrite) {
  for (auto& e : m_entries) {
    if (auto* m = std::get_if<NamedMatrix>(&e); m && m->name == matrix.name) {
      if (!overwrite) return PutResult::Exists;
      *m = std::move(matrix);
      return PutResult::Replaced;
    }
  }
  m_entries.emplace_back(std::move(matrix));
  return PutResult::Added;
}

bool QdrFile::removeSystem(const std::string& title) {
  for (auto it = m_entries.begin(); it != m_entries.end(); ++it)
    if (auto* s = std::get_if<StateSpace>(&*it); s && s->title == title) {
      m_entries.erase(it);
      return true;
    }
  return false;
}

bool QdrFile::removeMatrix(const std::string& name) {
  for (auto it = m_entries.begin(); it != m_entries.end(); ++it)
    if (auto* m = std::get_if<NamedMatrix>(&*it); m && m->name == name) {
      m_entries.erase(it);
      return true;
    }
  return false;
}

std::vector<std::string> QdrFile::systemTitles() const {
  std::vector<std::string> out;
  for (const auto& e : m_entries)
    if (const auto* s = std::get_if<StateSpace>(&e)) out.push_back(s->title);
  return out;
}

std::vector<std::string> QdrFile::matrixNames() const {
  std::vector<std::string> out;
  for (const auto& e : m_entries)
    if (const auto* m = std::get_if<NamedMatrix>(&e)) out.push_back(m->name);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Atomic write

void setWriteFaultHookForTesting(WriteFaultHook hook) { faultHook() = std::move(hook); }

namespace {
// "XXXXXX" as mkstemp fills it: 6 letters or digits.
bool isMkstempSuffix(const std::string& s) {
  return s.size() == 6 &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isalnum(c) != 0; });
}
}  // namespace

int removeStaleTemporaryFiles(const std::string& path, double maxAgeSeconds) {
  const fs::path target(path);
  fs::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  const std::string prefix = "." + target.filename().string() + ".tmp-";
  if (target.filename().empty()) return 0;
  int removed = 0;
  std::error_code ec;
  fs::directory_iterator it(dir, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    long pid = 0;  // 0: the older pattern without a pid
    if (!isMkstempSuffix(rest)) {
      const auto dash = rest.find('-');
      if (dash == std::string::npos || dash == 0 || dash > 9 ||
          !isMkstempSuffix(rest.substr(dash + 1)))
        continue;
      const std::string digits = rest.substr(0, dash);
      if (!std::all_of(digits.begin(), digits.end(),
                       [](unsigned char c) { return std::isdigit(c) != 0; }))
        continue;
      pid = std::stol(digits);  // at most 9 digits: in range
      if (pid <= 0) continue;
    }
    struct stat st {};
    const std::string full = it->path().string();
    if (::lstat(full.c_str(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_uid != ::geteuid())
      continue;
    const double age = std::difftime(std::time(nullptr), st.st_mtime);
    const bool writerGone = pid > 0 && pid != static_cast<long>(::getpid()) &&
                            ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
    if (writerGone || age > maxAgeSeconds) {
      if (::unlink(full.c_str()) == 0) ++removed;
    }
  }
  return removed;
}

bool writeFileAtomically(const std::string& path, const std::string& text, Diagnostics& diag,
                         FileDurability durability) {
  const fs::path target(path);
  fs::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  removeStaleTemporaryFiles(path);
  std::string tmpl =
      (dir / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-XXXXXX"))
          .string();
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');

  auto fail = [&](const char* step, int err) {
    diag.error({path, 0}, std::string("cannot write the file (") + step + " failed: " +
                              std::strerror(err) + "); any existing file was left unchanged");
    return false;
  };

  int fd = -1;
  if (injected("create")) return fail("creating a temporary file in the same folder", EIO);
  fd = mkstemp(name.data());
  if (fd < 0) return fail("creating a temporary file in the same folder", errno);
  const std::string tmpPath(name.data());
  auto abort = [&](const char* step, int err) {
    if (fd >= 0) ::close(fd);
    ::unlink(tmpPath.c_str());
    return fail(step, err);
  };

  // Keep the permissions of the file being replaced; new files get 0644.
  struct stat st {};
  mode_t mode = 0644;
  if (::stat(path.c_str(), &st) == 0) mode = st.st_mode & 07777;
  ::fchmod(fd, mode);

  const bool faultWrite = injected("write");
  size_t toWrite = faultWrite ? text.size() / 2 : text.size();
  size_t done = 0;
  while (done < toWrite) {
    ssize_t n = ::write(fd, text.data() + done, toWrite - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return abort("writing", errno);
    }
    done += static_cast<size_t>(n);
  }
  if (faultWrite) return abort("writing", ENOSPC);
  const bool durable = durability == FileDurability::Durable;
  if (durable && injected("fsync")) return abort("flushing to disk", EIO);
  if (durable && ::fsync(fd) != 0) return abort("flushing to disk", errno);
  if (::close(fd) != 0) {
    fd = -1;
    return abort("closing", errno);
  }
  fd = -1;
  if (injected("rename")) return abort("renaming the temporary file over the target", EACCES);
  if (::rename(tmpPath.c_str(), path.c_str()) != 0)
    return abort("renaming the temporary file over the target", errno);
  if (!durable) return true;
  // Make the rename durable (best effort).
  int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return true;
}

}  // namespace maxq
