// Shared test helpers: paths, temporary folders, matrix comparison, and running Octave.
#pragma once

#include <Eigen/Dense>
#include <gtest/gtest.h>
#include <string>

namespace maxq::test {

// Source tree root and a per-test scratch folder (created empty).
std::string sourceDir();
std::string freshTempDir(const std::string& name);
std::string readFile(const std::string& path);
void writeFile(const std::string& path, const std::string& text);

// max |a - b| / max(1, max|b|): relative to the reference's scale.
double relativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& ref);
::testing::AssertionResult matricesNear(const Eigen::MatrixXd& a, const Eigen::MatrixXd& ref,
                                        double relTol);

// Runs `script` with Octave (control package loaded) in `workDir`, headless; returns its stdout.
// Fails the test (ADD_FAILURE) and returns "" when Octave is missing or exits non-zero.
bool octaveAvailable();
std::string runOctave(const std::string& script, const std::string& workDir, int* exitCode = nullptr);

// Writes / reads a matrix as a plain text file with 17 significant digits (Octave's
// `save -ascii -double` layout; an empty matrix is an empty file).
void writeAsciiMatrix(const std::string& path, const Eigen::MatrixXd& m);
Eigen::MatrixXd readAsciiMatrix(const std::string& path);

}  // namespace maxq::test
