// The input file (.Inp): many datasets in one text file.
//
//   FLIGHT VEHICLE INPUT DATA ......          <- header: keyword, then a run of dots
//   Throttable Multi-Engine Launch Vehicle    <- title: the key other datasets refer to
//   ! a comment                               <- '!' lines are comments
//   Vehicle Mass (slug) : 102567.             <- "label : values"; split at the LAST ':'
//   -----------------------------------       <- a line of dashes ends the dataset
//
// Every line remembers its file and line number, so checks that run later still point at it.
// Text outside datasets and datasets of unknown keywords are kept verbatim when the file is
// rewritten. Reading never stops at the first problem: all diagnostics are collected.
#pragma once

#include <string>
#include <vector>

#include "common/text.hpp"
#include "common/diagnostics.hpp"

namespace maxq {

struct InpLine {
  int line = 0;                     // 1-based line number in the file
  std::string text;                 // the raw line, without end-of-line characters
  bool comment = false;             // starts with '!' (after blanks)
  bool blank = false;               // only blanks
  bool hasColon = false;            // contains ':'
  std::string label;                // text before the last ':' (trimmed), or the whole line
  std::string valueText;            // text after the last ':' (trimmed)
  std::vector<std::string> values;  // valueText split on blanks, tabs and commas
};

struct Dataset {
  std::string keyword;         // canonical upper-case keyword, e.g. "FLIGHT VEHICLE INPUT DATA"
  std::string title;           // trimmed title line
  SourceLocation where;        // the header line
  SourceLocation titleWhere;   // the title line
  std::vector<InpLine> lines;  // lines after the title up to (not including) the separator
  std::vector<std::string> rawLines;  // header..separator verbatim, for rewriting the file
  // Lines between the previous dataset (or the file start) and this header, verbatim: text
  // outside datasets is kept when the file is rewritten.
  std::vector<std::string> preamble;
  bool terminated = false;  // a line of dashes closed the dataset

  SourceLocation at(const InpLine& l) const { return {where.file, l.line}; }
  // Data lines only (no comments, no blanks), in order.
  std::vector<const InpLine*> dataLines() const;
};

struct InpFile {
  std::string path;                  // as given to readInpFile
  std::vector<Dataset> datasets;     // in file order
  std::vector<std::string> trailer;  // lines after the last dataset, verbatim
  // The project's selected modal-data file (the GUI's file selection; not part of the file's
  // text): vehicle datasets whose "Modal Data File" is '*' read it. Empty = none selected.
  std::string selectedModalFile;

  const Dataset* find(const std::string& keyword, const std::string& title) const;
  // find(), or nullptr after the error "no <keyword> dataset titled '<title>' in <path> (it has:
  // 'a', 'b')" (or "(it has none)") at `where`: the one message for a dataset named by another.
  const Dataset* require(const std::string& keyword, const std::string& title,
                         const SourceLocation& where, Diagnostics& diag) const;
  const Dataset* findByTitle(const std::string& title) const;  // first match of any keyword
  std::vector<const Dataset*> allByTitle(const std::string& title) const;  // every keyword
  std::vector<const Dataset*> ofKeyword(const std::string& keyword) const;
};

// Reads and splits a file into datasets. A missing or unreadable file is an error.
InpFile readInpFile(const std::string& path, Diagnostics& diag);
// The same from text; `fileName` is used in diagnostics.
InpFile parseInpText(const std::string& text, const std::string& fileName, Diagnostics& diag);
// Writes the datasets back (rawLines verbatim) and the trailer; atomic (temporary file + rename).
bool saveInpFile(const InpFile& file, const std::string& path, Diagnostics& diag);
std::string inpText(const InpFile& file);

// Header recognition: a line whose text before the first run of 3+ dots is all upper-case words
// (letters, digits, blanks, '/', '-') and has no ':'. Returns the canonical keyword or "".
std::string headerKeyword(const std::string& line);

// Numbers in C locale; accepts Fortran-style exponents "1.0d3" / "1.0D+03". Finite values only
// (no "inf"/"nan"); the whole text (after trimming blanks) must be the number.
bool parseNumber(const std::string& text, double& value);

// A line of 3 or more dashes and nothing else (blanks allowed): ends a dataset.
bool isSeparatorLine(const std::string& line);
// trimCopy, upperCopy, equalsIgnoreCase, ...: common/text.hpp.

// Sequential reader over a dataset's data lines with diagnostics that name the line and what was
// expected. All methods add errors to the Diagnostics passed at construction and return false
// (or nullptr) on failure, so parsing can continue and collect more problems.
class DatasetReader {
 public:
  DatasetReader(const Dataset& dataset, Diagnostics& diag);

  bool atEnd() const;
  // Next data line; at the end of the dataset reports
  // "<file>:<header line>: error: dataset '<title>' ends early: expected <what>".
  const InpLine* next(const std::string& what);
  // Peek without consuming.
  const InpLine* peek() const;

  // Exactly `count` numbers after the ':' ("expected 3 values (Ixx Iyy Izz) after ':', found 2").
  bool numbers(const InpLine& line, int count, std::vector<double>& out, const std::string& what);
  // At least `minCount` numbers; all values must be numbers.
  bool numbersAtLeast(const InpLine& line, int minCount, std::vector<double>& out,
                      const std::string& what);
  bool integer(const InpLine& line, int& out, const std::string& what, int minValue, int maxValue);
  // One word among `choices` (case-insensitive) at value position `index`.
  bool word(const InpLine& line, size_t index, const std::vector<std::string>& choices,
            std::string& out, const std::string& what);
  // The whole (trimmed) text after the ':' must be non-empty ("expected <what> after ':'").
  bool text(const InpLine& line, std::string& out, const std::string& what);
  // The line must have a ':' ("expected '<what> : value'"); used by the helpers above.
  bool requireColon(const InpLine& line, const std::string& what);

  SourceLocation at(const InpLine& line) const { return m_dataset.at(line); }
  const Dataset& dataset() const { return m_dataset; }
  Diagnostics& diagnostics() { return m_diag; }

 private:
  const Dataset& m_dataset;
  Diagnostics& m_diag;
  std::vector<const InpLine*> m_lines;
  size_t m_pos = 0;
};

}  // namespace maxq
