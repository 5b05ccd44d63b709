// InputTable: a piecewise-linear input u(t) read from a CSV file.
//
//   t,u1,u2          <- header row: column names (the first names time; any text)
//   0,0,1            <- one row per time point: t, then m input values
//   0.5,1e-3,1
//
// Comma separated, C locale numbers, blank lines ignored. Checked: the header exists, every row
// has 1 + m fields (m = header columns - 1 >= 1), all values are finite numbers, and time
// increases strictly. Every problem is reported as "file:line: error: ..." and the reader
// continues to collect more. Between rows the input is linear (first-order hold).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "common/diagnostics.hpp"

namespace maxq {

struct InputTable {
  std::vector<std::string> names;  // m input column names (header without the time column)
  Eigen::VectorXd t;               // N time points, strictly increasing
  Eigen::MatrixXd u;               // N x m values
  int ninputs() const { return static_cast<int>(u.cols()); }
  int npoints() const { return static_cast<int>(t.size()); }
};

// Reads a table; on errors returns what parsed and leaves the messages in `diag`.
InputTable readInputTableCsv(const std::string& path, Diagnostics& diag);
InputTable parseInputTableCsv(const std::string& text, const std::string& fileName,
                              Diagnostics& diag);

// Writes `t` and the columns of `values` (N x k) as CSV with a header row; each value in its shortest exact form
// (std::to_chars round-trip: reads back to the same double).
std::string formatCsv(const std::vector<std::string>& header, const Eigen::VectorXd& t,
                      const Eigen::MatrixXd& values);

}  // namespace maxq
