// Runs `maxq-cli` in process (cli::runCli) and keeps its exit code and both streams; for the
// tests of programs that link maxq_cli_lib.
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"

namespace maxq::test {

struct CliRun {
  int code = -1;
  std::string out, err;
};

inline CliRun runCli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = maxq::cli::runCli(args, out, err);
  return {code, out.str(), err.str()};
}

}  // namespace maxq::test
