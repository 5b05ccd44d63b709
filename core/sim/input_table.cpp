#include "sim/input_table.hpp"

#include <charconv>

#include "common/limits.hpp"
#include "common/parse_number.hpp"
#include "common/text.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <locale>
#include <sstream>

namespace maxq {

namespace {
bool toNumber(const std::string& s, double& v) { return parseReal(s, v); }
}  // namespace

InputTable parseInputTableCsv(const std::string& text, const std::string& fileName,
                              Diagnostics& diag) {
  InputTable table;
  std::string normalized = text;
  std::vector<std::string> lines;
  if (!normalizeTextEncoding(normalized, fileName, diag) ||
      !splitLinesChecked(normalized, fileName, limits::kMaxFileLines, limits::kMaxDataLineLength,
                         diag, lines))
    return table;
  normalized.clear();
  int lineNo = 0;
  bool haveHeader = false;
  size_t ncols = 0;
  std::vector<double> times;
  std::vector<std::vector<double>> rows;
  int headerLine = 0;
  for (const std::string& line : lines) {
    ++lineNo;
    if (trimCopy(line).empty()) continue;
    const auto fields = splitTrimmed(line, ',');
    const SourceLocation at{fileName, lineNo};
    if (!haveHeader) {
      haveHeader = true;
      headerLine = lineNo;
      double dummy;
      if (toNumber(fields[0], dummy)) {
        diag.error(at, "expected a header row (t,u1,...,um) before the data, found numbers");
        return table;
      }
      if (fields.size() < 2) {
        diag.error(at, "header has " + std::to_string(fields.size()) +
                           " column; expected a time column and at least one input column");
        return table;
      }
      ncols = fields.size();
      table.names.assign(fields.begin() + 1, fields.end());
      continue;
    }
    if (fields.size() != ncols) {
      diag.error(at, "expected " + std::to_string(ncols) + " comma-separated values (t and " +
                         std::to_string(ncols - 1) + " inputs, as in the header), found " +
                         std::to_string(fields.size()));
      continue;
    }
    std::vector<double> row(ncols);
    bool ok = true;
    for (size_t j = 0; j < ncols; ++j) {
      if (!toNumber(fields[j], row[j]) || !std::isfinite(row[j])) {
        diag.error(at, "column " + std::to_string(j + 1) + " ('" +
                           (j == 0 ? std::string("t") : table.names[j - 1]) +
                           "'): " + quoteForMessage(fields[j]) + " is not a finite number");
        ok = false;
      }
    }
    if (!ok) continue;
    if (!times.empty() && !(row[0] > times.back())) {
      std::ostringstream os;
      os << std::setprecision(17) << "time must increase strictly: t = " << row[0]
         << " follows t = " << times.back();
      diag.error(at, os.str());
      continue;
    }
    // Closer times cannot be told apart by the integrators (CVODE's output times, the exact
    // stepper's breakpoints use the same tolerance).
    if (!times.empty() && row[0] - times.back() <= 1e-12 * std::max(1.0, std::abs(row[0]))) {
      std::ostringstream os;
      os << std::setprecision(17) << "time t = " << row[0] << " follows t = " << times.back()
         << " by less than 1e-12*max(1,|t|); time points must be at least that far apart";
      diag.error(at, os.str());
      continue;
    }
    times.push_back(row[0]);
    rows.push_back(std::move(row));
  }
  if (!haveHeader) {
    diag.error({fileName, 0},
               "input table is empty (expected a header row t,u1,...,um and data rows)");
    return table;
  }
  if (times.empty() && !diag.hasErrors()) {
    diag.error({fileName, headerLine}, "input table has a header but no data rows");
    return table;
  }
  table.t.resize(static_cast<Eigen::Index>(times.size()));
  table.u.resize(static_cast<Eigen::Index>(times.size()), static_cast<Eigen::Index>(ncols - 1));
  for (size_t i = 0; i < times.size(); ++i) {
    table.t(static_cast<Eigen::Index>(i)) = times[i];
    for (size_t j = 1; j < ncols; ++j)
      table.u(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j - 1)) = rows[i][j];
  }
  return table;
}

InputTable readInputTableCsv(const std::string& path, Diagnostics& diag) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    diag.error({path, 0}, "cannot open input table '" + path + "'");
    return {};
  }
  std::string text;
  if (!readTextFile(path, text, diag, {}, "input table")) return {};
  return parseInputTableCsv(text, path, diag);
}

std::string formatCsv(const std::vector<std::string>& header, const Eigen::VectorXd& t,
                      const Eigen::MatrixXd& values) {
  // Each value in the shortest form that reads back to the same double (std::to_chars without a
  // precision: exact, C locale, about 30 % faster than 17 significant digits and 10x faster than
  // an ostream).
  std::string out;
  for (size_t j = 0; j < header.size(); ++j) (out += j ? "," : "") += header[j];
  out += '\n';
  out.reserve(out.size() +
              static_cast<size_t>(t.size()) * static_cast<size_t>(values.cols() + 1) * 24);
  char buf[40];
  auto put = [&](double v) {
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
  };
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    put(t(i));
    for (Eigen::Index j = 0; j < values.cols(); ++j) {
      out += ',';
      put(values(i, j));
    }
    out += '\n';
  }
  return out;
}

}  // namespace maxq
