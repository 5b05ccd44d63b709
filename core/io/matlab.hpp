// Matlab / Octave interchange: m-files, ASCII matrix files and MAT v5 binary files.
//
// Export
//   * a system as a function m-file:
//       function [A,B,C,D] = vehicle
//       % System: <title>
//       % Exported by MaxQ from <source>
//       % States (n):
//       %     1  name (unit)
//       % Inputs (m): ...   % Outputs (p): ...
//       A = [ ...rows, 17 significant digits... ];      (empty: A = zeros(0,0);)
//     The file name is the function name, a Matlab identifier (letter, then letters, digits or
//     '_', at most 63 characters). Sizes: A n x n, B n x m, C p x n, D p x m.
//   * a matrix as a function m-file "function K = Kmix" (same rules),
//   * a matrix as an ASCII file (one row per line, 17 significant digits, no header) that
//     `load ThVC.mat -ascii` reads into a variable named after the file; an empty matrix is an
//     empty file,
//   * one or more matrices as a MAT v5 binary file (level 5, double, little endian,
//     uncompressed) that `load('K.mat')` reads in Octave and Matlab.
// Import
//   * a system from four ASCII matrix files (Octave `save -ascii` layout; '%' and '#' start
//     comments; empty files take their size from the other matrices),
//   * a system from an m-file: our own layout (signal names and title restored from the
//     comments) or simple assignments `A = [1 2; 3 4];`, `B = zeros(2,0);`, `D = 0;`
//     with '...' continuations, ',' or blanks between values, ';' or new lines between rows.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/diagnostics.hpp"
#include "io/qdr_file.hpp"
#include "linear/state_space.hpp"

namespace maxq {

// True when `name` is a valid Matlab identifier; otherwise *why says which rule fails.
bool isMatlabIdentifier(const std::string& name, std::string* why = nullptr);
// The function name an m-file path implies ("out/vehicle.m" -> "vehicle"); checks the ".m"
// extension and the identifier rules, reporting at `where`.
bool mFileFunctionName(const std::string& path, std::string& name, Diagnostics& diag,
                       const SourceLocation& where);

// Text of the function m-files (no validation of `functionName`).
std::string systemMFileText(const StateSpace& system, const std::string& functionName,
                            const std::string& source = {});
std::string matrixMFileText(const NamedMatrix& matrix, const std::string& functionName,
                            const std::string& source = {});
// Validate the file name, write atomically; errors at `where` (or at the path).
bool exportSystemMFile(const StateSpace& system, const std::string& path, Diagnostics& diag,
                       const SourceLocation& where = {}, const std::string& source = {});
bool exportMatrixMFile(const NamedMatrix& matrix, const std::string& path, Diagnostics& diag,
                       const SourceLocation& where = {}, const std::string& source = {});

// ASCII matrix files.
std::string asciiMatrixText(const Eigen::MatrixXd& m);
bool exportMatrixAscii(const Eigen::MatrixXd& m, const std::string& path, Diagnostics& diag);
// Parses an ASCII matrix; every row must have the same number of values.
std::optional<Eigen::MatrixXd> parseAsciiMatrix(const std::string& text,
                                                const std::string& fileName, Diagnostics& diag);
std::optional<Eigen::MatrixXd> readAsciiMatrixFile(const std::string& path, Diagnostics& diag);

// MAT v5. Variable names must be Matlab identifiers.
using MatVariable = std::pair<std::string, Eigen::MatrixXd>;
std::string mat5Bytes(const std::vector<MatVariable>& variables);
bool exportMat5(const std::vector<MatVariable>& variables, const std::string& path,
                Diagnostics& diag, const SourceLocation& where = {});

// One export of a system or a matrix of a systems file: the one path that the CONVERT TO
// MATLAB FORMAT dataset, `maxq-cli export` and the GUI's Export to Matlab all call.
//   Item System, Format MFile  : `path` is the function m-file (A n x n, B n x m, C p x n, D p x m)
//   Item System, Format Ascii  : four files <stem>_A<ext> .. <stem>_D<ext> beside `path`
//   Item System, Format Mat5   : one MAT v5 file with variables A, B, C, D
//   Item Matrix, Format MFile  : `path` is the function m-file "function K = <stem>"
//   Item Matrix, Format Ascii  : `path` (one row per line)
//   Item Matrix, Format Mat5   : `path`, the variable named after the file's stem when that is a
//                                Matlab identifier (as `load K.mat -ascii` would), else the matrix name
struct MatlabExportSpec {
  enum class Item { System, Matrix };
  enum class Format { MFile, Ascii, Mat5 };
  Item item = Item::System;
  std::string name;  // the system title or the matrix name in the systems file
  Format format = Format::MFile;
  std::string path;          // the output (see above); resolved by the caller's path policy
  SourceLocation nameWhere;  // where the item is named: "not found" goes here (else: at `path`)
  SourceLocation pathWhere;  // where the file is named: bad m-file names and MAT names go here
  std::string source;        // the systems file's name, written into the m-file's header comment
};
// "m-file", "ascii", "mat5".
const char* formatName(MatlabExportSpec::Format format);
// The format a file name implies: ".m" -> MFile, anything else -> Ascii.
MatlabExportSpec::Format formatFromExtension(const std::string& path);
// The files the export writes, in order (the caller checks each against its output policy and
// asks before replacing one).
std::vector<std::string> matlabExportFiles(const MatlabExportSpec& spec);
// Writes them atomically. False with the reasons in `diag` when the system or matrix is not in
// `qdr` (the message lists what it has), the m-file name is not a Matlab identifier, or a write
// fails; nothing is written when the name or the item is wrong.
bool exportToMatlab(const QdrFile& qdr, const MatlabExportSpec& spec, Diagnostics& diag);

// Import. `title` names the system (for the m-file, "" = the title in its comments, else the
// function name). Sizes are checked against each other; errors name the file and line.
std::optional<StateSpace> importSystemAscii(const std::string& pathA, const std::string& pathB,
                                            const std::string& pathC, const std::string& pathD,
                                            const std::string& title, Diagnostics& diag);
std::optional<StateSpace> importSystemMFile(const std::string& path, const std::string& title,
                                            Diagnostics& diag);
std::optional<StateSpace> parseSystemMFile(const std::string& text, const std::string& fileName,
                                           const std::string& title, Diagnostics& diag);

}  // namespace maxq
