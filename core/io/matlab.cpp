#include "io/matlab.hpp"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/limits.hpp"
#include "common/parse_number.hpp"
#include "common/text.hpp"
#include "io/inp_file.hpp"

namespace fs = std::filesystem;

namespace maxq {

namespace {

constexpr int kMValuesPerLine = 8;

// %.17g in the C locale, whatever the process locale is.
std::string g17(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  std::string s(buf, r.ptr);
  if (s == "inf") return "Inf";
  if (s == "-inf") return "-Inf";
  if (s == "nan" || s == "-nan") return "NaN";
  return s;
}

std::string sizeText(Eigen::Index r, Eigen::Index c) {
  return std::to_string(r) + "x" + std::to_string(c);
}

void mMatrix(std::string& out, const std::string& name, const Eigen::MatrixXd& m) {
  if (m.size() == 0) {
    out += name + " = zeros(" + std::to_string(m.rows()) + "," + std::to_string(m.cols()) + ");\n";
    return;
  }
  out += name + " = [\n";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    out += " ";
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      out += ' ';
      out += g17(m(r, c));
      if ((c + 1) % kMValuesPerLine == 0 && c + 1 < m.cols()) out += " ...\n ";
    }
    out += '\n';
  }
  out += "];\n";
}

std::string commentLine(const std::string& s) {
  std::string out = s;
  for (auto& c : out)
    if (c == '\n' || c == '\r') c = ' ';
  return out;
}

void mSignals(std::string& out, const char* what, const std::vector<Signal>& list) {
  out += std::string("% ") + what + " (" + std::to_string(list.size()) + "):\n";
  for (size_t k = 0; k < list.size(); ++k) {
    std::string idx = std::to_string(k + 1);
    out += "%" + std::string(idx.size() < 6 ? 6 - idx.size() : 0, ' ') + idx + "  " +
           commentLine(formatSignalDefinition(list[k])) + "\n";
  }
}

bool readText(const std::string& path, std::string& text, Diagnostics& diag) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    diag.error({path, 0},
               std::string("cannot open the file for reading: ") + std::strerror(ENOENT));
    return false;
  }
  return readTextFile(path, text, diag);
}

// ---- MAT v5 helpers ----
void put32(std::string& b, uint32_t v) {
  for (int k = 0; k < 4; ++k) b += static_cast<char>((v >> (8 * k)) & 0xff);
}
void put16(std::string& b, uint16_t v) {
  b += static_cast<char>(v & 0xff);
  b += static_cast<char>((v >> 8) & 0xff);
}
void pad8(std::string& b) {
  while (b.size() % 8) b += '\0';
}
void putDouble(std::string& b, double v) {
  uint64_t bits;
  std::memcpy(&bits, &v, 8);
  for (int k = 0; k < 8; ++k) b += static_cast<char>((bits >> (8 * k)) & 0xff);
}

constexpr uint32_t miINT8 = 1, miINT32 = 5, miUINT32 = 6, miDOUBLE = 9, miMATRIX = 14;
constexpr uint32_t mxDOUBLE_CLASS = 6;

}  // namespace

// ---------------------------------------------------------------------------------------------

bool isMatlabIdentifier(const std::string& name, std::string* why) {
  auto no = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  if (name.empty()) return no("it is empty");
  if (name.size() > 63)
    return no("it has " + std::to_string(name.size()) + " characters, at most 63 are allowed");
  if (!std::isalpha(static_cast<unsigned char>(name[0])) ||
      static_cast<unsigned char>(name[0]) > 127)
    return no("it must start with a letter");
  for (char c : name) {
    unsigned char u = static_cast<unsigned char>(c);
    if (u > 127 || !(std::isalnum(u) || c == '_'))
      return no(std::string("it contains '") + c + "'; only letters, digits and '_' are allowed");
  }
  return true;
}

bool mFileFunctionName(const std::string& path, std::string& name, Diagnostics& diag,
                       const SourceLocation& where) {
  fs::path p(path);
  SourceLocation at = where.known() ? where : SourceLocation{path, 0};
  if (p.extension() != ".m") {
    diag.error(at, "m-file name '" + p.filename().string() + "' must end in '.m'");
    return false;
  }
  std::string stem = p.stem().string();
  std::string why;
  if (!isMatlabIdentifier(stem, &why)) {
    diag.error(at, "bad m-file name '" + p.filename().string() + "': the function name '" + stem +
                       "' is not a Matlab identifier (" + why + ")");
    return false;
  }
  name = stem;
  return true;
}

std::string systemMFileText(const StateSpace& s, const std::string& functionName,
                            const std::string& source) {
  std::string out = "function [A,B,C,D] = " + functionName + "\n";
  out += "% System: " + commentLine(s.title) + "\n";
  out += "% Exported by MaxQ" + (source.empty() ? std::string() : " from " + commentLine(source)) +
         "\n";
  out += "%   dx/dt = A x + B u,  y = C x + D u;  sys = ss(A,B,C,D)\n";
  out += "%   A " + sizeText(s.A.rows(), s.A.cols()) + ", B " + sizeText(s.B.rows(), s.B.cols()) +
         ", C " + sizeText(s.C.rows(), s.C.cols()) + ", D " + sizeText(s.D.rows(), s.D.cols()) +
         "\n";
  mSignals(out, "States", s.states);
  mSignals(out, "Inputs", s.inputs);
  mSignals(out, "Outputs", s.outputs);
  mMatrix(out, "A", s.A);
  mMatrix(out, "B", s.B);
  mMatrix(out, "C", s.C);
  mMatrix(out, "D", s.D);
  out += "end\n";
  return out;
}

std::string matrixMFileText(const NamedMatrix& m, const std::string& functionName,
                            const std::string& source) {
  std::string out = "function K = " + functionName + "\n";
  out +=
      "% Matrix: " + commentLine(m.name) + " (" + sizeText(m.value.rows(), m.value.cols()) + ")\n";
  if (!m.description.empty()) out += "% " + commentLine(m.description) + "\n";
  out += "% Exported by MaxQ" + (source.empty() ? std::string() : " from " + commentLine(source)) +
         "\n";
  if (!m.rowNames.empty()) {
    out += "% Rows (" + std::to_string(m.rowNames.size()) + "):\n";
    for (size_t k = 0; k < m.rowNames.size(); ++k)
      out += "%     " + std::to_string(k + 1) + "  " + commentLine(m.rowNames[k]) + "\n";
  }
  if (!m.colNames.empty()) {
    out += "% Columns (" + std::to_string(m.colNames.size()) + "):\n";
    for (size_t k = 0; k < m.colNames.size(); ++k)
      out += "%     " + std::to_string(k + 1) + "  " + commentLine(m.colNames[k]) + "\n";
  }
  mMatrix(out, "K", m.value);
  out += "end\n";
  return out;
}

bool exportSystemMFile(const StateSpace& system, const std::string& path, Diagnostics& diag,
                       const SourceLocation& where, const std::string& source) {
  std::string fn;
  if (!mFileFunctionName(path, fn, diag, where)) return false;
  if (!system.consistent()) {
    diag.error(where.known() ? where : SourceLocation{path, 0},
               "system '" + system.title + "' has inconsistent sizes; not exported");
    return false;
  }
  return writeFileAtomically(path, systemMFileText(system, fn, source), diag);
}

bool exportMatrixMFile(const NamedMatrix& matrix, const std::string& path, Diagnostics& diag,
                       const SourceLocation& where, const std::string& source) {
  std::string fn;
  if (!mFileFunctionName(path, fn, diag, where)) return false;
  return writeFileAtomically(path, matrixMFileText(matrix, fn, source), diag);
}

std::string asciiMatrixText(const Eigen::MatrixXd& m) {
  std::string out;
  if (m.cols() == 0) return out;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      out += ' ';
      out += formatDouble17(m(r, c));
    }
    out += '\n';
  }
  return out;
}

bool exportMatrixAscii(const Eigen::MatrixXd& m, const std::string& path, Diagnostics& diag) {
  return writeFileAtomically(path, asciiMatrixText(m), diag);
}

std::optional<Eigen::MatrixXd> parseAsciiMatrix(const std::string& text,
                                                const std::string& fileName, Diagnostics& diag) {
  std::vector<std::vector<double>> rows;
  std::string normalized = text;
  std::vector<std::string> lines;
  bool ok = normalizeTextEncoding(normalized, fileName, diag) &&
            splitLinesChecked(normalized, fileName, limits::kMaxFileLines,
                              limits::kMaxDataLineLength, diag, lines);
  if (!ok) return std::nullopt;
  normalized.clear();
  int lineNo = 0, firstRowLine = 0;
  for (std::string& line : lines) {
    ++lineNo;
    size_t cm = line.find_first_of("%#");
    if (cm != std::string::npos) line.resize(cm);
    for (auto& c : line)
      if (c == ',' || c == '\t' || c == ';') c = ' ';
    std::istringstream ls(line);
    std::string tok;
    std::vector<double> row;
    while (ls >> tok) {
      double v = 0.0;
      if (!parseQdrNumber(tok, v)) {
        diag.error({fileName, lineNo}, "expected a number, found " + quoteForMessage(tok));
        ok = false;
      }
      row.push_back(v);
    }
    if (row.empty()) continue;
    if (rows.empty()) firstRowLine = lineNo;
    if (!rows.empty() && row.size() != rows[0].size()) {
      diag.error({fileName, lineNo}, "row " + std::to_string(rows.size() + 1) + " has " +
                                         std::to_string(row.size()) + " values, expected " +
                                         std::to_string(rows[0].size()) + " (as in row 1 at line " +
                                         std::to_string(firstRowLine) + ")");
      ok = false;
      continue;
    }
    rows.push_back(std::move(row));
  }
  if (!ok) return std::nullopt;
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()),
                    rows.empty() ? 0 : static_cast<Eigen::Index>(rows[0].size()));
  for (size_t r = 0; r < rows.size(); ++r)
    for (size_t c = 0; c < rows[r].size(); ++c)
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
  return m;
}

std::optional<Eigen::MatrixXd> readAsciiMatrixFile(const std::string& path, Diagnostics& diag) {
  std::string text;
  if (!readText(path, text, diag)) return std::nullopt;
  return parseAsciiMatrix(text, path, diag);
}

std::string mat5Bytes(const std::vector<MatVariable>& variables) {
  std::string b;
  std::string header = "MATLAB 5.0 MAT-file, Platform: GLNXA64, Created by: MaxQ";
  header.resize(116, ' ');
  b += header;
  b.append(8, '\0');  // subsystem data offset: none
  put16(b, 0x0100);   // version
  b += "IM";          // endian indicator: 'M''I' as a 16-bit value, written little endian
  for (const auto& [name, m] : variables) {
    std::string e;
    put32(e, miUINT32);  // array flags
    put32(e, 8);
    put32(e, mxDOUBLE_CLASS);
    put32(e, 0);
    put32(e, miINT32);  // dimensions
    put32(e, 8);
    put32(e, static_cast<uint32_t>(m.rows()));
    put32(e, static_cast<uint32_t>(m.cols()));
    put32(e, miINT8);  // array name
    put32(e, static_cast<uint32_t>(name.size()));
    e += name;
    pad8(e);
    put32(e, miDOUBLE);  // real part, column major
    put32(e, static_cast<uint32_t>(8 * m.size()));
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      for (Eigen::Index r = 0; r < m.rows(); ++r) putDouble(e, m(r, c));
    pad8(e);
    put32(b, miMATRIX);
    put32(b, static_cast<uint32_t>(e.size()));
    b += e;
  }
  return b;
}

bool exportMat5(const std::vector<MatVariable>& variables, const std::string& path,
                Diagnostics& diag, const SourceLocation& where) {
  SourceLocation at = where.known() ? where : SourceLocation{path, 0};
  for (const auto& v : variables) {
    if (v.second.rows() > INT32_MAX || v.second.cols() > INT32_MAX ||
        static_cast<double>(v.second.size()) * 8.0 > static_cast<double>(UINT32_MAX) - 1024.0) {
      diag.error(at, "MAT-file variable '" + v.first + "' is " +
                         sizeText(v.second.rows(), v.second.cols()) +
                         ", too large for a MAT v5 file (at most 4 GB of data per variable)");
      return false;
    }
    std::string why;
    if (!isMatlabIdentifier(v.first, &why)) {
      diag.error(
          at, "MAT-file variable name '" + v.first + "' is not a Matlab identifier (" + why + ")");
      return false;
    }
  }
  return writeFileAtomically(path, mat5Bytes(variables), diag);
}

// ---------------------------------------------------------------------------------------------
// Import

namespace {

// `where` holds the location of A, B, C and D (their file, and the line of their first row or
// of their assignment), so that a wrong size is reported at the matrix that has it.
bool sizesFromParts(Eigen::MatrixXd& A, Eigen::MatrixXd& B, Eigen::MatrixXd& C, Eigen::MatrixXd& D,
                    const SourceLocation (&where)[4], Diagnostics& diag) {
  // Empty matrices (0x0 from an empty file or "[]") take their size from the others.
  auto dim = [](const Eigen::MatrixXd& m, bool rows) -> long {
    if (m.size() == 0 && m.rows() == 0 && m.cols() == 0) return -1;
    return rows ? m.rows() : m.cols();
  };
  long n = dim(A, true);
  if (n < 0) n = dim(B, true);
  if (n < 0) n = dim(C, false);
  if (n < 0) n = 0;
  long m = dim(B, false);
  if (m < 0) m = dim(D, false);
  if (m < 0) m = 0;
  long p = dim(C, true);
  if (p < 0) p = dim(D, true);
  if (p < 0) p = 0;
  auto fix = [](Eigen::MatrixXd& M, long r, long c) {
    if (M.rows() == 0 && M.cols() == 0 && r * c == 0) M.resize(r, c);
  };
  fix(A, n, n);
  fix(B, n, m);
  fix(C, p, n);
  fix(D, p, m);
  if (n > limits::kMaxStates) {
    diag.error(where[0], "matrix A is " + sizeText(A.rows(), A.cols()) +
                             ": the system would have " + std::to_string(n) +
                             " states; the limit is " + std::to_string(limits::kMaxStates) +
                             " states (docs/limits.md)");
    return false;
  }
  auto check = [&](const char* name, const Eigen::MatrixXd& M, long r, long c) {
    if (M.rows() == r && M.cols() == c) return true;
    diag.error(where[name[0] - 'A'],
               std::string("matrix ") + name + " is " + sizeText(M.rows(), M.cols()) +
                   ", expected " + sizeText(r, c) + " (states " + std::to_string(n) + ", inputs " +
                   std::to_string(m) + ", outputs " + std::to_string(p) + ")");
    return false;
  };
  bool ok = check("A", A, n, n);
  ok = check("B", B, n, m) && ok;
  ok = check("C", C, p, n) && ok;
  ok = check("D", D, p, m) && ok;
  return ok;
}

struct MStatement {
  int line = 0;
  std::string text;
};

std::optional<Eigen::MatrixXd> parseMExpression(const std::string& exprIn, const SourceLocation& at,
                                                Diagnostics& diag) {
  std::string expr = trimCopy(exprIn);
  if (expr.empty()) {
    diag.error(at, "expected a matrix after '='");
    return std::nullopt;
  }
  if (expr.front() == '[') {
    if (expr.back() != ']') {
      diag.error(at, "expected ']' closing the matrix");
      return std::nullopt;
    }
    std::string body = expr.substr(1, expr.size() - 2);
    std::vector<std::vector<double>> rows;
    std::string rowText;
    std::istringstream rs(body);
    while (std::getline(rs, rowText, ';')) {
      for (auto& c : rowText)
        if (c == ',' || c == '\t') c = ' ';
      std::istringstream vs(rowText);
      std::string tok;
      std::vector<double> row;
      while (vs >> tok) {
        double v = 0.0;
        if (!parseQdrNumber(tok, v) && !(tok == "Inf" || tok == "-Inf" || tok == "NaN")) {
          diag.error(at, "expected a number in the matrix, found " + quoteForMessage(tok));
          return std::nullopt;
        }
        if (tok == "Inf") v = INFINITY;
        if (tok == "-Inf") v = -INFINITY;
        if (tok == "NaN") v = std::nan("");
        row.push_back(v);
      }
      if (row.empty()) continue;
      if (!rows.empty() && row.size() != rows[0].size()) {
        diag.error(at, "matrix row " + std::to_string(rows.size() + 1) + " has " +
                           std::to_string(row.size()) + " values, expected " +
                           std::to_string(rows[0].size()));
        return std::nullopt;
      }
      rows.push_back(std::move(row));
    }
    Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()),
                      rows.empty() ? 0 : static_cast<Eigen::Index>(rows[0].size()));
    for (size_t r = 0; r < rows.size(); ++r)
      for (size_t c = 0; c < rows[r].size(); ++c)
        m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
    return m;
  }
  for (const char* fn : {"zeros", "eye"}) {
    std::string f = fn;
    if (expr.rfind(f + "(", 0) == 0 && expr.back() == ')') {
      std::string args = expr.substr(f.size() + 1, expr.size() - f.size() - 2);
      for (auto& c : args)
        if (c == ',') c = ' ';
      std::istringstream as(args);
      std::vector<long> dims;
      std::string tok;
      while (as >> tok) {
        long long v = -1;
        std::string why;
        if (!parseWholeNumber(tok, 0, limits::kMaxSignals, v, &why)) {
          diag.error(at, "size in " + f + "(...): " + why);
          return std::nullopt;
        }
        dims.push_back(static_cast<long>(v));
      }
      if (dims.size() == 1) dims.push_back(dims[0]);
      if (dims.size() == 2 && dims[0] * dims[1] > limits::kMaxGeneratedElements) {
        diag.error(at, f + "(" + std::to_string(dims[0]) + "," + std::to_string(dims[1]) +
                           ") has " + std::to_string(dims[0] * dims[1]) +
                           " elements; the limit for zeros(...) and eye(...) is " +
                           std::to_string(limits::kMaxGeneratedElements) +
                           " elements (docs/limits.md)");
        return std::nullopt;
      }
      if (dims.size() != 2) {
        diag.error(at, "expected " + f + "(n) or " + f + "(r,c)");
        return std::nullopt;
      }
      if (f == "zeros") return Eigen::MatrixXd::Zero(dims[0], dims[1]);
      return Eigen::MatrixXd::Identity(dims[0], dims[1]);
    }
  }
  double v = 0.0;
  if (parseQdrNumber(expr, v)) return Eigen::MatrixXd::Constant(1, 1, v);
  diag.error(at, "unsupported expression " + quoteForMessage(expr) +
                     ": expected [ ... ], zeros(r,c), eye(n) or a number");
  return std::nullopt;
}

}  // namespace

std::optional<StateSpace> importSystemAscii(const std::string& pathA, const std::string& pathB,
                                            const std::string& pathC, const std::string& pathD,
                                            const std::string& title, Diagnostics& diag) {
  auto A = readAsciiMatrixFile(pathA, diag);
  auto B = readAsciiMatrixFile(pathB, diag);
  auto C = readAsciiMatrixFile(pathC, diag);
  auto D = readAsciiMatrixFile(pathD, diag);
  if (!A || !B || !C || !D) return std::nullopt;
  const SourceLocation where[4] = {{pathA, 1}, {pathB, 1}, {pathC, 1}, {pathD, 1}};
  if (!sizesFromParts(*A, *B, *C, *D, where, diag)) return std::nullopt;
  StateSpace s;
  s.title = title;
  s.A = *A;
  s.B = *B;
  s.C = *C;
  s.D = *D;
  s.validate();
  return s;
}

std::optional<StateSpace> parseSystemMFile(const std::string& text, const std::string& fileName,
                                           const std::string& titleIn, Diagnostics& diag) {
  std::string normalized = text;
  std::vector<std::string> textLines;
  if (!normalizeTextEncoding(normalized, fileName, diag) ||
      !splitLinesChecked(normalized, fileName, limits::kMaxFileLines, limits::kMaxDataLineLength,
                         diag, textLines))
    return std::nullopt;
  normalized.clear();
  int lineNo = 0;
  std::vector<std::string> outNames = {"A", "B", "C", "D"};
  std::string functionName, commentTitle;
  std::map<std::string, std::vector<Signal>> signals;
  std::string section;  // "States", "Inputs", "Outputs" while reading our comment lists
  std::vector<MStatement> stmts;
  std::string acc;
  int accLine = 0, depth = 0;
  bool ok = true;

  auto flush = [&]() {
    // Split the accumulated text at ';' or ',' outside brackets into statements.
    std::string cur;
    int d = 0;
    for (char c : acc) {
      if (c == '[' || c == '(') ++d;
      if (c == ']' || c == ')') --d;
      if ((c == ';' || c == ',') && d == 0) {
        if (!trimCopy(cur).empty()) stmts.push_back({accLine, cur});
        cur.clear();
      } else {
        cur += c;
      }
    }
    if (!trimCopy(cur).empty()) stmts.push_back({accLine, cur});
    acc.clear();
  };

  for (const std::string& raw : textLines) {
    ++lineNo;
    std::string code = raw, comment;
    size_t cm = raw.find_first_of("%#");
    if (cm != std::string::npos) {
      code = raw.substr(0, cm);
      comment = raw.substr(cm + 1);
    }
    // Our own metadata comments.
    if (trimCopy(code).empty() && cm != std::string::npos) {
      std::string c = trimCopy(comment);
      if (c.rfind("System:", 0) == 0) {
        commentTitle = trimCopy(c.substr(7));
      } else if (c.rfind("States (", 0) == 0) {
        section = "States";
      } else if (c.rfind("Inputs (", 0) == 0) {
        section = "Inputs";
      } else if (c.rfind("Outputs (", 0) == 0) {
        section = "Outputs";
      } else if (!section.empty() && !c.empty() && std::isdigit(static_cast<unsigned char>(c[0]))) {
        size_t sp = 0;
        while (sp < c.size() && std::isdigit(static_cast<unsigned char>(c[sp]))) ++sp;
        signals[section].push_back(parseSignalDefinition(c.substr(sp)));
      } else {
        section.clear();
      }
    }
    std::string t = trimCopy(code);
    if (t.empty()) continue;
    if (depth == 0 && acc.empty() && t.rfind("function", 0) == 0 &&
        (t.size() == 8 || t[8] == ' ' || t[8] == '[')) {
      std::string sig = trimCopy(t.substr(8));
      size_t eq = sig.find('=');
      std::string outs = eq == std::string::npos ? std::string() : trimCopy(sig.substr(0, eq));
      functionName = trimCopy(eq == std::string::npos ? sig : sig.substr(eq + 1));
      if (!outs.empty()) {
        if (outs.front() == '[' && outs.back() == ']') outs = outs.substr(1, outs.size() - 2);
        for (auto& c : outs)
          if (c == ',') c = ' ';
        std::istringstream os(outs);
        std::vector<std::string> names;
        std::string n;
        while (os >> n) names.push_back(n);
        if (names.size() != 4) {
          diag.error(
              {fileName, lineNo},
              "expected a function with four outputs '[A,B,C,D]', found " + quoteForMessage(t));
          return std::nullopt;
        }
        outNames = names;
      }
      continue;
    }
    if (depth == 0 && acc.empty() && (t == "end" || t == "end;" || t == "endfunction")) continue;
    size_t cont = code.find("...");
    std::string piece = cont == std::string::npos ? code : code.substr(0, cont);
    if (acc.empty()) accLine = lineNo;
    acc += piece;
    for (char c : piece) {
      if (c == '[') ++depth;
      if (c == ']') --depth;
    }
    if (cont != std::string::npos) {
      acc += ' ';
      continue;
    }
    if (depth > 0) {
      acc += ';';
      continue;
    }
    flush();
  }
  if (depth > 0 || !acc.empty()) {
    diag.error({fileName, accLine}, "unterminated matrix: expected ']' before the end of the file");
    return std::nullopt;
  }

  std::map<std::string, Eigen::MatrixXd> values;
  std::map<std::string, int> lines;
  for (const auto& st : stmts) {
    size_t eq = st.text.find('=');
    SourceLocation at{fileName, st.line};
    if (eq == std::string::npos) {
      diag.error(at, "expected an assignment 'NAME = [ ... ];', found " +
                         quoteForMessage(trimCopy(st.text)));
      ok = false;
      continue;
    }
    std::string name = trimCopy(st.text.substr(0, eq));
    auto m = parseMExpression(st.text.substr(eq + 1), at, diag);
    if (!m) {
      ok = false;
      continue;
    }
    values[name] = *m;
    lines[name] = st.line;
  }
  if (!ok) return std::nullopt;
  for (const auto& n : outNames) {
    if (!values.count(n)) {
      diag.error({fileName, 0}, "matrix '" + n + "' is not assigned in the m-file (expected " +
                                    outNames[0] + ", " + outNames[1] + ", " + outNames[2] +
                                    " and " + outNames[3] + ")");
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  StateSpace s;
  s.A = values[outNames[0]];
  s.B = values[outNames[1]];
  s.C = values[outNames[2]];
  s.D = values[outNames[3]];
  SourceLocation where[4];
  for (int k = 0; k < 4; ++k)
    where[k] = {fileName, lines.count(outNames[k]) ? lines[outNames[k]] : 0};
  if (!sizesFromParts(s.A, s.B, s.C, s.D, where, diag)) return std::nullopt;
  s.title = !titleIn.empty() ? titleIn : !commentTitle.empty() ? commentTitle : functionName;
  if (s.title.empty()) s.title = fs::path(fileName).stem().string();
  s.states = signals["States"];
  s.inputs = signals["Inputs"];
  s.outputs = signals["Outputs"];
  // Signal lists that do not match the sizes (e.g. hand-edited comments) fall back to defaults.
  if (static_cast<long>(s.states.size()) != s.A.rows()) s.states.clear();
  if (static_cast<long>(s.inputs.size()) != s.B.cols()) s.inputs.clear();
  if (static_cast<long>(s.outputs.size()) != s.C.rows()) s.outputs.clear();
  s.validate();
  return s;
}

std::optional<StateSpace> importSystemMFile(const std::string& path, const std::string& title,
                                            Diagnostics& diag) {
  std::string text;
  if (!readText(path, text, diag)) return std::nullopt;
  return parseSystemMFile(text, path, title, diag);
}

const char* formatName(MatlabExportSpec::Format format) {
  switch (format) {
    case MatlabExportSpec::Format::MFile: return "m-file";
    case MatlabExportSpec::Format::Ascii: return "ascii";
    case MatlabExportSpec::Format::Mat5: return "mat5";
  }
  return "?";
}

MatlabExportSpec::Format formatFromExtension(const std::string& path) {
  return fs::path(path).extension() == ".m" ? MatlabExportSpec::Format::MFile
                                            : MatlabExportSpec::Format::Ascii;
}

namespace {
const char* const kSystemParts[] = {"A", "B", "C", "D"};
std::string partPath(const std::string& path, const char* part) {
  const fs::path p(path);
  return (p.parent_path() / (p.stem().string() + "_" + part + p.extension().string())).string();
}
}  // namespace

std::vector<std::string> matlabExportFiles(const MatlabExportSpec& spec) {
  if (spec.item == MatlabExportSpec::Item::System &&
      spec.format == MatlabExportSpec::Format::Ascii) {
    std::vector<std::string> out;
    for (const char* part : kSystemParts) out.push_back(partPath(spec.path, part));
    return out;
  }
  return {spec.path};
}

bool exportToMatlab(const QdrFile& qdr, const MatlabExportSpec& spec, Diagnostics& diag) {
  using Format = MatlabExportSpec::Format;
  const SourceLocation at = spec.nameWhere.known() ? spec.nameWhere : SourceLocation{spec.path, 0};
  const std::string in = spec.source.empty() ? "the systems file" : spec.source;
  if (spec.format == Format::MFile) {
    std::string fn;  // the file name is checked before anything is written
    if (!mFileFunctionName(spec.path, fn, diag, spec.pathWhere)) return false;
  }
  if (spec.item == MatlabExportSpec::Item::System) {
    const StateSpace* s = qdr.findSystem(spec.name);
    if (!s) {
      diag.error(at, "cannot export system " + quotedName(spec.name) +
                         ": no system with this title in " + in + " (" +
                         namesOnOffer(qdr.systemTitles()) + ")");
      return false;
    }
    switch (spec.format) {
      case Format::MFile:
        return exportSystemMFile(*s, spec.path, diag, spec.pathWhere, spec.source);
      case Format::Mat5:
        return exportMat5({{"A", s->A}, {"B", s->B}, {"C", s->C}, {"D", s->D}}, spec.path, diag,
                          spec.pathWhere);
      case Format::Ascii: {
        bool ok = true;
        const Eigen::MatrixXd* m[] = {&s->A, &s->B, &s->C, &s->D};
        for (int k = 0; k < 4; ++k)
          ok = exportMatrixAscii(*m[k], partPath(spec.path, kSystemParts[k]), diag) && ok;
        return ok;
      }
    }
    return false;
  }
  const NamedMatrix* m = qdr.findMatrix(spec.name);
  if (!m) {
    diag.error(at, "cannot export matrix " + quotedName(spec.name) +
                       ": no matrix with this name in " + in + " (" +
                       namesOnOffer(qdr.matrixNames()) + ")");
    return false;
  }
  switch (spec.format) {
    case Format::MFile: return exportMatrixMFile(*m, spec.path, diag, spec.pathWhere, spec.source);
    case Format::Mat5: {
      std::string var = fs::path(spec.path).stem().string();
      if (!isMatlabIdentifier(var)) var = m->name;
      return exportMat5({{var, m->value}}, spec.path, diag, spec.pathWhere);
    }
    case Format::Ascii: return exportMatrixAscii(m->value, spec.path, diag);
  }
  return false;
}

}  // namespace maxq
