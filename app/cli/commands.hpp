// maxq-cli verbs. Each takes the arguments after the verb and returns the exit status:
// 0 success, 1 input errors (diagnostics already written to err), 2 usage errors.
// Verbs live in cmd_<verb>.cpp; the table in main.cpp lists them.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace maxq::cli {

using Args = std::vector<std::string>;

struct Command {
  const char* name;
  const char* synopsis;  // one line for `maxq-cli --help`
  int (*run)(const Args& args, std::ostream& out, std::ostream& err);
};

// The verb table (main.cpp). Tests may call verbs directly through it.
const std::vector<Command>& commands();
// Runs argv[1..] as `maxq-cli` would; never throws.
int runCli(const Args& argv, std::ostream& out, std::ostream& err);

// Small shared argument helpers (args.cpp).
// Returns the value after `--name`, or `fallback` when absent; sets *present when given.
struct ArgParser {
  explicit ArgParser(const Args& args);
  bool flag(const std::string& name);  // consumes "--name"
  std::string value(const std::string& name, const std::string& fallback = {});
  std::vector<std::string> values(const std::string& name);  // repeated --name v
  bool has(const std::string& name) const;
  std::vector<std::string> positional() const;  // what is not an option
  // Unknown options left after all flag()/value() calls; empty when all were recognised.
  std::vector<std::string> unused() const;

 private:
  Args m_args;
  std::vector<bool> m_used;
};

}  // namespace maxq::cli
