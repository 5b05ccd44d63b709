#include "sim/run_csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "common/text.hpp"

namespace maxq {

namespace {
bool toFiniteNumber(const std::string& s, double& v) {
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, v);
  return ec == std::errc() && ptr == end && std::isfinite(v);
}
}  // namespace

bool parseRunCsv(const std::string& text, const std::string& path, SimResult& run,
                 Diagnostics& diag) {
  const auto lines = splitLines(text);
  const int before = diag.errorCount();
  auto tooMany = [&] { return diag.errorCount() - before >= 20; };
  size_t ncols = 0;
  int headerLine = 0;
  std::vector<std::string> labels;
  std::vector<double> values;  // row-major, ncols per row
  for (size_t k = 0; k < lines.size() && !tooMany(); ++k) {
    const int lineNo = static_cast<int>(k) + 1;
    if (lines[k].find_first_not_of(" \t") == std::string::npos) continue;
    const auto fields = splitTrimmed(lines[k], ',');
    if (!headerLine) {
      headerLine = lineNo;
      double dummy;
      if (toFiniteNumber(fields[0], dummy)) {
        diag.error(
            {path, lineNo},
            "expected the header row 't (s),name (unit),...' of maxq-cli simulate, found numbers");
        return false;
      }
      if (fields.size() < 2) {
        diag.error({path, lineNo}, "the header has no signal column after the time column");
        return false;
      }
      for (size_t j = 1; j < fields.size(); ++j)
        if (fields[j].empty()) {
          diag.error({path, lineNo},
                     "column " + std::to_string(j + 1) + " of the header has no name");
          return false;
        }
      ncols = fields.size();
      labels = fields;
      continue;
    }
    if (fields.size() != ncols) {
      diag.error({path, lineNo}, "expected " + std::to_string(ncols) +
                                     " comma-separated values (as in the header), found " +
                                     std::to_string(fields.size()));
      continue;
    }
    bool ok = true;
    const size_t rowStart = values.size();
    for (size_t j = 0; j < ncols; ++j) {
      double v = 0;
      if (!toFiniteNumber(fields[j], v)) {
        diag.error({path, lineNo}, "column " + std::to_string(j + 1) + " ('" + labels[j] + "'): '" +
                                       fields[j] + "' is not a finite number");
        ok = false;
      }
      values.push_back(v);
    }
    if (ok && rowStart > 0 && values[rowStart] < values[rowStart - ncols]) {
      std::ostringstream msg;
      msg << std::setprecision(17) << "time decreases: t = " << values[rowStart]
          << " follows t = " << values[rowStart - ncols];
      diag.error({path, lineNo}, msg.str());
      ok = false;
    }
    if (!ok) values.resize(rowStart);
  }
  if (tooMany()) diag.note({path, 0}, "too many errors; stopped reading");
  if (!headerLine) {
    diag.error({path, 0},
               "empty file (expected the header row 't (s),name (unit),...' and data rows)");
    return false;
  }
  if (diag.errorCount() > before) return false;
  if (values.empty()) {
    diag.error({path, headerLine}, "the header is not followed by any data row");
    return false;
  }
  run = SimResult{};
  for (size_t j = 1; j < ncols; ++j) {
    // "name (unit)" -> {name, unit}; a label without "(...)" at its end is a name without unit.
    Signal s{labels[j], ""};
    const auto open = labels[j].rfind(" (");
    if (labels[j].back() == ')' && open != std::string::npos && open > 0) {
      s.name = labels[j].substr(0, open);
      s.unit = labels[j].substr(open + 2, labels[j].size() - open - 3);
    }
    run.columns.push_back(s);
  }
  const Eigen::Index n = static_cast<Eigen::Index>(values.size() / ncols),
                     m = static_cast<Eigen::Index>(ncols);
  run.t.resize(n);
  run.y.resize(n, m - 1);
  for (Eigen::Index i = 0; i < n; ++i) {
    run.t(i) = values[static_cast<size_t>(i * m)];
    for (Eigen::Index j = 1; j < m; ++j) run.y(i, j - 1) = values[static_cast<size_t>(i * m + j)];
  }
  return true;
}

bool readRunCsv(const std::string& path, SimResult& run, Diagnostics& diag) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    diag.error({path, 0}, "cannot open simulation CSV '" + path + "'");
    return false;
  }
  std::ostringstream os;
  os << f.rdbuf();
  return parseRunCsv(os.str(), path, run, diag);
}

}  // namespace maxq
