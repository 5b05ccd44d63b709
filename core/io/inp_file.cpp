#include "io/inp_file.hpp"

#include "common/limits.hpp"
#include "common/parse_number.hpp"
#include "common/text.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "io/qdr_file.hpp"  // writeFileAtomically

namespace maxq {

// ---------------------------------------------------------------------------------------------
// Text helpers

namespace {

InpLine makeLine(int number, const std::string& text) {
  InpLine l;
  l.line = number;
  l.text = text;
  std::string t = trimCopy(text);
  l.blank = t.empty();
  l.comment = !t.empty() && t[0] == '!';
  if (l.blank || l.comment) {
    l.label = t;
    return l;
  }
  size_t colon = t.rfind(':');
  l.hasColon = colon != std::string::npos;
  if (l.hasColon) {
    l.label = trimCopy(t.substr(0, colon));
    l.valueText = trimCopy(t.substr(colon + 1));
    l.values = splitValues(l.valueText);
  } else {
    l.label = t;
  }
  return l;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

}  // namespace

bool isSeparatorLine(const std::string& line) {
  std::string t = trimCopy(line);
  if (t.size() < 3) return false;
  return std::all_of(t.begin(), t.end(), [](char c) { return c == '-'; });
}

std::string headerKeyword(const std::string& line) {
  size_t dots = line.find("...");
  if (dots == std::string::npos) return {};
  if (line.find(':') != std::string::npos) return {};
  std::string head = line.substr(0, dots);
  bool letter = false;
  for (char c : head) {
    unsigned char u = static_cast<unsigned char>(c);
    if (std::isupper(u)) {
      letter = true;
    } else if (!(std::isdigit(u) || c == ' ' || c == '\t' || c == '/' || c == '-')) {
      return {};
    }
  }
  if (!letter) return {};
  // What follows the dots may only be more dots and blanks.
  for (size_t i = dots; i < line.size(); ++i)
    if (line[i] != '.' && line[i] != ' ' && line[i] != '\t') return {};
  return collapseBlanks(head);
}

bool parseNumber(const std::string& text, double& value) { return parseReal(text, value); }

// ---------------------------------------------------------------------------------------------
// Dataset / InpFile

std::vector<const InpLine*> Dataset::dataLines() const {
  std::vector<const InpLine*> out;
  for (const auto& l : lines)
    if (!l.comment && !l.blank) out.push_back(&l);
  return out;
}

const Dataset* InpFile::find(const std::string& keyword, const std::string& title) const {
  std::string t = trimCopy(title);
  for (const auto& d : datasets)
    if (d.keyword == keyword && d.title == t) return &d;
  return nullptr;
}

const Dataset* InpFile::require(const std::string& keyword, const std::string& title,
                                const SourceLocation& where, Diagnostics& diag) const {
  if (const Dataset* d = find(keyword, title)) return d;
  std::vector<std::string> titles;
  for (const Dataset* d : ofKeyword(keyword)) titles.push_back(d->title);
  diag.error(where, "no " + keyword + " dataset titled " + quotedName(trimCopy(title)) + " in " +
                        path + " (" + namesOnOffer(titles) + ")");
  return nullptr;
}

const Dataset* InpFile::findByTitle(const std::string& title) const {
  std::string t = trimCopy(title);
  for (const auto& d : datasets)
    if (d.title == t) return &d;
  return nullptr;
}

std::vector<const Dataset*> InpFile::allByTitle(const std::string& title) const {
  std::string t = trimCopy(title);
  std::vector<const Dataset*> out;
  for (const auto& d : datasets)
    if (d.title == t) out.push_back(&d);
  return out;
}

std::vector<const Dataset*> InpFile::ofKeyword(const std::string& keyword) const {
  std::vector<const Dataset*> out;
  for (const auto& d : datasets)
    if (d.keyword == keyword) out.push_back(&d);
  return out;
}

InpFile parseInpText(const std::string& text, const std::string& fileName, Diagnostics& diag) {
  InpFile file;
  file.path = fileName;
  std::string normalized = text;
  if (!normalizeTextEncoding(normalized, fileName, diag)) return file;
  std::vector<std::string> lines;
  splitLinesChecked(normalized, fileName, limits::kMaxInpLines, limits::kMaxInpLineLength, diag,
                    lines);
  normalized.clear();
  std::vector<std::string> pending;  // text outside datasets since the last one
  std::map<std::pair<std::string, std::string>, int> seen;  // (keyword, title) -> title line

  size_t i = 0;
  while (i < lines.size()) {
    const std::string kw = headerKeyword(lines[i]);
    if (kw.empty()) {
      pending.push_back(lines[i]);
      ++i;
      continue;
    }
    Dataset d;
    d.keyword = kw;
    d.where = {fileName, static_cast<int>(i + 1)};
    d.preamble = std::move(pending);
    pending.clear();
    d.rawLines.push_back(lines[i]);
    ++i;
    // Title: the line right after the header.
    bool titleOk = false;
    if (i < lines.size()) {
      const std::string& tl = lines[i];
      std::string t = trimCopy(tl);
      if (!t.empty() && t[0] != '!' && !isSeparatorLine(tl) && headerKeyword(tl).empty()) {
        d.title = t;
        d.titleWhere = {fileName, static_cast<int>(i + 1)};
        d.rawLines.push_back(tl);
        ++i;
        titleOk = true;
      }
    }
    if (!titleOk) {
      SourceLocation at{fileName, static_cast<int>(i < lines.size() ? i + 1 : d.where.line)};
      diag.error(at,
                 "missing title: expected the title of the '" + kw +
                     "' dataset on the line after its header (found " +
                     (i < lines.size() ? (trimCopy(lines[i]).empty() ? std::string("a blank line")
                                                                     : quoted(trimCopy(lines[i])))
                                       : std::string("the end of the file")) +
                     ")");
      d.titleWhere = at;
    } else {
      auto key = std::make_pair(d.keyword, d.title);
      auto it = seen.find(key);
      if (it != seen.end()) {
        diag.error(d.titleWhere, "duplicate title '" + d.title + "': a '" + d.keyword +
                                     "' dataset with this title is already defined at line " +
                                     std::to_string(it->second));
      } else {
        seen[key] = d.titleWhere.line;
      }
    }
    // Body up to the separator.
    while (i < lines.size()) {
      const std::string& l = lines[i];
      if (isSeparatorLine(l)) {
        d.rawLines.push_back(l);
        d.terminated = true;
        ++i;
        break;
      }
      if (!headerKeyword(l).empty()) {
        diag.error(
            {fileName, static_cast<int>(i + 1)},
            "dataset '" + d.title + "' (header at line " + std::to_string(d.where.line) +
                ") is not terminated: expected a line of dashes '-----' before the next header");
        break;
      }
      d.lines.push_back(makeLine(static_cast<int>(i + 1), l));
      d.rawLines.push_back(l);
      ++i;
    }
    if (!d.terminated && i >= lines.size()) {
      diag.error(
          d.where,
          "dataset '" + d.title +
              "' is not terminated: expected a line of dashes '-----' before the end of the file");
    }
    file.datasets.push_back(std::move(d));
  }
  file.trailer = std::move(pending);
  return file;
}

InpFile readInpFile(const std::string& path, Diagnostics& diag) {
  std::string text;
  if (!readTextFile(path, text, diag, {}, "input file")) {
    InpFile f;
    f.path = path;
    return f;
  }
  return parseInpText(text, path, diag);
}

std::string inpText(const InpFile& file) {
  std::string out;
  auto put = [&](const std::vector<std::string>& ls) {
    for (const auto& l : ls) {
      out += l;
      out += '\n';
    }
  };
  for (const auto& d : file.datasets) {
    put(d.preamble);
    put(d.rawLines);
  }
  put(file.trailer);
  return out;
}

bool saveInpFile(const InpFile& file, const std::string& path, Diagnostics& diag) {
  return writeFileAtomically(path, inpText(file), diag);
}

// ---------------------------------------------------------------------------------------------
// DatasetReader

DatasetReader::DatasetReader(const Dataset& dataset, Diagnostics& diag)
    : m_dataset(dataset), m_diag(diag), m_lines(dataset.dataLines()) {}

bool DatasetReader::atEnd() const { return m_pos >= m_lines.size(); }

const InpLine* DatasetReader::peek() const { return atEnd() ? nullptr : m_lines[m_pos]; }

const InpLine* DatasetReader::next(const std::string& what) {
  if (atEnd()) {
    m_diag.error(m_dataset.where, "dataset '" + m_dataset.title + "' ends early: expected " + what);
    return nullptr;
  }
  return m_lines[m_pos++];
}

bool DatasetReader::requireColon(const InpLine& line, const std::string& what) {
  if (line.hasColon) return true;
  m_diag.error(at(line),
               "missing ':' in '" + trimCopy(line.text) + "': expected '" + what + " : value(s)'");
  return false;
}

namespace {
bool convertAll(const InpLine& line, const SourceLocation& where, std::vector<double>& out,
                const std::string& what, Diagnostics& diag) {
  out.clear();
  bool ok = true;
  for (size_t k = 0; k < line.values.size(); ++k) {
    double v = 0.0;
    if (!parseNumber(line.values[k], v)) {
      diag.error(where, "expected a number for value " + std::to_string(k + 1) + " of " + what +
                            ", found '" + line.values[k] + "'");
      ok = false;
    }
    out.push_back(v);
  }
  return ok;
}
}  // namespace

bool DatasetReader::numbers(const InpLine& line, int count, std::vector<double>& out,
                            const std::string& what) {
  if (!requireColon(line, what)) return false;
  if (static_cast<int>(line.values.size()) != count) {
    m_diag.error(at(line), "expected " + std::to_string(count) +
                               (count == 1 ? " value (" : " values (") + what +
                               ") after ':', found " + std::to_string(line.values.size()));
    return false;
  }
  return convertAll(line, at(line), out, what, m_diag);
}

bool DatasetReader::numbersAtLeast(const InpLine& line, int minCount, std::vector<double>& out,
                                   const std::string& what) {
  if (!requireColon(line, what)) return false;
  if (static_cast<int>(line.values.size()) < minCount) {
    m_diag.error(at(line), "expected at least " + std::to_string(minCount) + " values (" + what +
                               ") after ':', found " + std::to_string(line.values.size()));
    return false;
  }
  return convertAll(line, at(line), out, what, m_diag);
}

bool DatasetReader::integer(const InpLine& line, int& out, const std::string& what, int minValue,
                            int maxValue) {
  if (!requireColon(line, what)) return false;
  const std::string range =
      "between " + std::to_string(minValue) + " and " + std::to_string(maxValue);
  if (line.values.size() != 1) {
    m_diag.error(at(line), "expected 1 value (" + what + ", an integer " + range +
                               ") after ':', found " + std::to_string(line.values.size()));
    return false;
  }
  long long v = 0;
  if (!parseWholeNumber(line.values[0], minValue, maxValue, v)) {
    m_diag.error(at(line), "expected an integer " + range + " for " + what + ", found " +
                               quoteForMessage(line.values[0]));
    return false;
  }
  out = static_cast<int>(v);  // in [minValue, maxValue]
  return true;
}

bool DatasetReader::word(const InpLine& line, size_t index, const std::vector<std::string>& choices,
                         std::string& out, const std::string& what) {
  if (!requireColon(line, what)) return false;
  std::string list;
  for (size_t k = 0; k < choices.size(); ++k) list += (k ? " / " : "") + choices[k];
  if (index >= line.values.size()) {
    m_diag.error(at(line), "expected " + what + " (" + list + ") as value " +
                               std::to_string(index + 1) + " after ':', found " +
                               std::to_string(line.values.size()) + " values");
    return false;
  }
  for (const auto& c : choices) {
    if (equalsIgnoreCase(c, line.values[index])) {
      out = c;
      return true;
    }
  }
  m_diag.error(at(line),
               "expected " + what + " (" + list + "), found '" + line.values[index] + "'");
  return false;
}

bool DatasetReader::text(const InpLine& line, std::string& out, const std::string& what) {
  if (!requireColon(line, what)) return false;
  if (line.valueText.empty()) {
    m_diag.error(at(line), "expected " + what + " after ':', found nothing");
    return false;
  }
  out = line.valueText;
  return true;
}

}  // namespace maxq
