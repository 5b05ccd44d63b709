// bench_cli_process: maxq-cli as users and scripts run it, as whole processes (start-up, dynamic
// loading, parsing, computing and writing included), on a scratch copy of the bundled example.
//
// Each command runs N times (fork + exec, stdout/stderr to /dev/null); the table gives the
// median and the best wall-clock time. Verbs that draw nothing start without Qt; `analyze` and
// `plot` load the render plugin (Qt, QCustomPlot) on first use (app/cli/render_client.hpp), so
// their first-use cost is included. Octave's in-process lsim of the same closed loop comes from
// bench_example_sim in the same tools/bench.sh run.
//
// Usage: bench_cli_process [--reps N] [--out DIR]
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_util.hpp"

namespace fs = std::filesystem;

namespace {

// Wall-clock seconds of one run of argv in cwd, or -1 when it failed to start or exited non-zero.
double runOnce(const std::vector<std::string>& argv, const fs::path& cwd) {
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(cwd.c_str()) != 0) _exit(127);
    std::FILE* devnull = std::fopen("/dev/null", "w");
    if (devnull) {
      dup2(fileno(devnull), 1);
      dup2(fileno(devnull), 2);
    }
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? s : -1.0;
}

struct Timing {
  double median = 0, best = 0;
  bool ok = true;
};

Timing timeIt(int reps, const std::vector<std::vector<std::string>>& commands,
              const fs::path& cwd) {
  std::vector<double> t;
  Timing r;
  for (int k = 0; k < reps; ++k) {
    double sum = 0;
    for (const auto& c : commands) {
      const double s = runOnce(c, cwd);
      if (s < 0) {
        r.ok = false;
        return r;
      }
      sum += s;
    }
    t.push_back(sum);
  }
  std::sort(t.begin(), t.end());
  r.median = t[t.size() / 2];
  r.best = t.front();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 15;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--reps" && i + 1 < argc) reps = std::max(1, std::atoi(argv[++i]));
    if (a == "--out") ++i;
  }
  const std::string cli = MAXQ_CLI_FOR_BENCH;
  const fs::path tmp = fs::temp_directory_path() / ("maxq_bench_cli_" + std::to_string(::getpid()));
  if (!maxq::bench::runExampleBatches(MAXQ_SOURCE_DIR_FOR_BENCH, tmp)) return 1;
  const std::string nominalSim =
      "Nominal 40 sec, 30 ft/s Wind Shear, Attitude Command (-2, 2, 2) deg";
  const std::string failureSim =
      "Engine 9 Failure at 8 sec, 30 ft/s Wind Shear, Attitude Command (-2, 2, 2) deg";
  struct Case {
    const char* name;
    std::vector<std::vector<std::string>> commands;
    int reps;
  };
  const std::vector<Case> cases = {
      {"maxq-cli --help", {{cli, "--help"}}, reps},
      {"maxq-cli list Multi-Eng-RLB.Qdr", {{cli, "list", "Multi-Eng-RLB.Qdr"}}, reps},
      {"maxq-cli batch of both example files",
       {{cli, "batch", "Multi-Eng-RLB.Inp", "--overwrite"},
        {cli, "batch", "Eng-Out-RLB.Inp", "--overwrite"}},
       reps},
      {"maxq-cli simulate, nominal 40 s (8001 rows CSV)",
       {{cli, "simulate", "Multi-Eng-RLB.Inp", "--dataset", nominalSim, "--csv", "nominal.csv"}},
       reps},
      {"maxq-cli simulate, engine-9 failure 40 s",
       {{cli, "simulate", "Eng-Out-RLB.Inp", "--dataset", failureSim, "--csv", "failure.csv"}},
       reps},
      {"maxq-cli analyze, no plots",
       {{cli, "analyze", ".", "--out", "an_noplots", "--no-plots"}},
       std::max(1, reps / 3)},
      {"maxq-cli analyze, PNGs included",
       {{cli, "analyze", ".", "--out", "an"}},
       std::max(1, reps / 3)},
  };
  std::printf("bench_cli_process: whole-process wall-clock times, %s\n", cli.c_str());
  std::printf("  %-50s %10s %10s %5s\n", "command", "median s", "best s", "runs");
  int status = 0;
  for (const auto& c : cases) {
    const Timing t = timeIt(c.reps, c.commands, tmp);
    if (!t.ok) {
      std::printf("  %-50s FAILED (non-zero exit)\n", c.name);
      status = 1;
      continue;
    }
    std::printf("  %-50s %10.4f %10.4f %5d\n", c.name, t.median, t.best, c.reps);
  }
  fs::remove_all(tmp);
  return status;
}
