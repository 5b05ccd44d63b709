// bench_freq: frequency-response and margin timings of core/analysis (see docs/performance.md).
//
//   bench_freq [--out DIR] [--repeats N]
//
// 1. The 100-state, 3x3 oracle system (core/analysis/test_systems.hpp, seed 42) at 25,000 points
//    logspace(-4, 2.5): evaluator construction + response, Schur and Hessenberg engines, all
//    threads and 1 thread. Writes the matrices, the grid and our response to DIR for
//    bench/octave/bench_freq.m, which times Octave freqresp on the same data in the same run and
//    checks agreement.
// 2. Margins of a few loops on 25,000 points.
// 3. Scaling n = 50 .. 800 (3x3, 25,000 points; the Hessenberg engine is timed on 1,000 points
//    and scaled, marked "extrapolated").
// Results go to stdout and to DIR/bench_freq_results.txt as "key = value" lines.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <time.h>

#include "analysis/frequency_response.hpp"
#include "analysis/loops.hpp"
#include "analysis/margins.hpp"
#include "test_systems.hpp"

using namespace maxq;
using Clock = std::chrono::steady_clock;

namespace {

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// CPU time of this process (all threads), seconds: less sensitive than wall time to other
// processes sharing the cores.
double cpuNow() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// min CPU seconds of `repeats` runs of f
double cpuTimeIt(int repeats, const std::function<void()>& f) {
  double best = INFINITY;
  for (int r = 0; r < repeats; ++r) {
    const double a = cpuNow();
    f();
    best = std::min(best, cpuNow() - a);
  }
  return best;
}

// min and median of `repeats` runs of f
std::pair<double, double> timeIt(int repeats, const std::function<void()>& f) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    auto a = Clock::now();
    f();
    t.push_back(seconds(a, Clock::now()));
  }
  std::sort(t.begin(), t.end());
  return {t.front(), t[t.size() / 2]};
}

using maxq::test::writeAsciiMatrix;

void writeBinary(const std::string& path, const std::vector<double>& v) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(v.data()),
            static_cast<std::streamsize>(v.size() * sizeof(double)));
}

double normwiseDiff(const FrequencyResponse& a, const FrequencyResponse& b) {
  double e = 0.0;
  for (size_t k = 0; k < a.size(); ++k)
    e = std::max(e, (a.at(k) - b.at(k)).cwiseAbs().maxCoeff() / b.at(k).cwiseAbs().maxCoeff());
  return e;
}

struct Results {
  std::ofstream file;
  void put(const std::string& key, double v) {
    file << key << " = " << std::setprecision(9) << v << '\n';
    file.flush();
  }
};

StateSpace tfToSs(std::vector<double> num, std::vector<double> den) {
  const double lead = den[0];
  for (auto& c : den) c /= lead;
  for (auto& c : num) c /= lead;
  const int n = static_cast<int>(den.size()) - 1;
  std::vector<double> b(n + 1, 0.0);
  for (size_t i = 0; i < num.size(); ++i) b[n + 1 - num.size() + i] = num[i];
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n), B = Eigen::MatrixXd::Zero(n, 1), C(1, n);
  for (int j = 0; j < n; ++j) A(0, j) = -den[j + 1];
  for (int i = 1; i < n; ++i) A(i, i - 1) = 1.0;
  B(0, 0) = 1.0;
  for (int j = 0; j < n; ++j) C(0, j) = b[j + 1] - b[0] * den[j + 1];
  return makeStateSpace(A, B, C, Eigen::MatrixXd::Constant(1, 1, b[0]));
}

std::vector<double> conv(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> c(a.size() + b.size() - 1, 0.0);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  std::string outDir = "bench-out";
  int repeats = 5;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--out")
      outDir = argv[++i];
    else if (std::string(argv[i]) == "--repeats")
      repeats = std::max(1, std::atoi(argv[++i]));
  }
  std::filesystem::create_directories(outDir);
  Results res;
  res.file.open(outDir + "/bench_freq_results.txt");
  const unsigned hw = std::thread::hardware_concurrency();
  std::cout << "bench_freq: hardware threads " << hw << ", repeats " << repeats << ", output "
            << outDir << "\n\n";
  res.put("hardware_threads", hw);

  // ---- 1. n = 100, 3x3, 25,000 points ----
  const StateSpace sys = oracleModalSystem(100, 3, 3, 42);
  const std::vector<double> w = logspace(-4, 2.5, 25000);
  writeAsciiMatrix(outDir + "/freq100_A.txt", sys.A);
  writeAsciiMatrix(outDir + "/freq100_B.txt", sys.B);
  writeAsciiMatrix(outDir + "/freq100_C.txt", sys.C);
  writeBinary(outDir + "/freq100_w.bin", w);

  FreqOptions schurAll, schur1, hess1, hessAll;
  schur1.threads = 1;
  hess1.method = hessAll.method = FreqMethod::Hessenberg;
  hess1.threads = 1;
  FrequencyResponse rs, rh;
  auto [sAllMin, sAllMed] = timeIt(repeats, [&] { rs = freqResponse(sys, w, schurAll); });
  auto [s1Min, s1Med] = timeIt(repeats, [&] { rs = freqResponse(sys, w, schur1); });
  auto [setupMin, setupMed] = timeIt(repeats, [&] { FrequencyEvaluator ev(sys, schur1); });
  auto [h1Min, h1Med] = timeIt(std::min(repeats, 3), [&] { rh = freqResponse(sys, w, hess1); });
  auto [hAllMin, hAllMed] =
      timeIt(std::min(repeats, 3), [&] { rh = freqResponse(sys, w, hessAll); });
  const double cpuS1 = cpuTimeIt(repeats, [&] { rs = freqResponse(sys, w, schur1); });
  const double cpuH1 = cpuTimeIt(1, [&] { rh = freqResponse(sys, w, hess1); });
  FreqOptions schur1raw = schur1;  // the cost of the cancellation estimate and refinement
  schur1raw.refineCancellation = false;
  const double cpuS1raw = cpuTimeIt(repeats, [&] { (void)freqResponse(sys, w, schur1raw); });
  const double diffSH = normwiseDiff(rs, rh);
  {
    std::vector<double> flat;  // N rows of [re(G(:)) im(G(:))], column-major vec of 3x3
    flat.reserve(rs.size() * 18);
    for (size_t k = 0; k < rs.size(); ++k) {
      for (int e = 0; e < 9; ++e) flat.push_back(rs.values[k * 9 + e].real());
      for (int e = 0; e < 9; ++e) flat.push_back(rs.values[k * 9 + e].imag());
    }
    writeBinary(outDir + "/freq100_ours.bin", flat);
  }
  std::cout
      << "## n = 100, 3x3, 25,000 points logspace(-4, 2.5) (setup + all points; min / median of runs)\n"
      << "| engine | threads | time s |\n|---|---|---|\n"
      << "| Schur block-diagonal (default) | all (" << hw << ") | " << sAllMin << " / " << sAllMed
      << " |\n"
      << "| Schur block-diagonal | 1 | " << s1Min << " / " << s1Med << " |\n"
      << "| (Schur setup alone: balance, Schur, block split) | 1 | " << setupMin << " / "
      << setupMed << " |\n"
      << "| Hessenberg LU | all | " << hAllMin << " / " << hAllMed << " |\n"
      << "| Hessenberg LU | 1 | " << h1Min << " / " << h1Med << " |\n"
      << "CPU time, 1 thread: Schur " << cpuS1 << " s (" << rs.refinedPoints
      << " points re-solved; without the cancellation check " << cpuS1raw << " s), Hessenberg "
      << cpuH1 << " s\n"
      << "Schur vs Hessenberg max normwise relative difference: " << diffSH << "\n\n";
  res.put("ours_freq100_schur_1_cpu_s", cpuS1);
  res.put("ours_freq100_hess_1_cpu_s", cpuH1);
  res.put("ours_freq100_schur_all_s", sAllMin);
  res.put("ours_freq100_schur_1_s", s1Min);
  res.put("ours_freq100_schur_setup_s", setupMin);
  res.put("ours_freq100_hess_1_s", h1Min);
  res.put("ours_freq100_hess_all_s", hAllMin);
  res.put("ours_freq100_schur_vs_hess", diffSH);

  // ---- 2. margins on 25,000 points ----
  std::cout << "## Margins, 25,000-point grid + refinement (min of runs)\n"
            << "| loop | states | gain / phase crossings | time s |\n|---|---|---|---|\n";
  struct Loop {
    std::string name;
    StateSpace L;
  };
  std::vector<Loop> loops = {
      {"allmargin example 25/(s^3+10s^2+10s+10)", tfToSs({25}, {1, 10, 10, 10})},
      {"aero-unstable rigid body (oracle notes)",
       tfToSs({2000, 4000}, conv(conv({1, 0, -4}, {1, 28, 400}), {0.01, 1}))},
      {"n=100 oracle system channel (1,1)", sisoChannel(sys, 0, 0)},
      {"n=100 loop 1 open, loops 2-3 closed", loopAtATime(sys, 0).L},
  };
  for (size_t i = 0; i < loops.size(); ++i) {
    MarginOptions mo;
    mo.points = 25000;
    MarginReport r;
    auto [mMin, mMed] = timeIt(repeats, [&] { r = margins(loops[i].L, mo); });
    (void)mMed;
    std::cout << "| " << loops[i].name << " | " << loops[i].L.nstates() << " | "
              << r.phaseMargins.size() << " / " << r.gainMargins.size() << " | " << mMin << " |\n";
    res.put("ours_margins_loop" + std::to_string(i) + "_s", mMin);
  }
  std::cout << '\n';

  // ---- 3. scaling ----
  std::cout
      << "## Scaling, 3x3, 25,000 points (min of runs)\n"
      << "| n | Schur setup s | Schur total, all threads s | Schur total, 1 thread s | max block | "
         "Hessenberg 1 thread s (from 1,000 pts, extrapolated) | Schur vs Hessenberg |\n"
      << "|---|---|---|---|---|---|---|\n";
  for (int n : {50, 100, 200, 400, 800}) {
    const StateSpace g = oracleModalSystem(n, 3, 3, 42);
    writeAsciiMatrix(outDir + "/scale" + std::to_string(n) + "_A.txt", g.A);
    writeAsciiMatrix(outDir + "/scale" + std::to_string(n) + "_B.txt", g.B);
    writeAsciiMatrix(outDir + "/scale" + std::to_string(n) + "_C.txt", g.C);
    const int rep = n >= 400 ? std::min(repeats, 2) : repeats;
    FrequencyResponse r;
    auto [setup, setupMd] = timeIt(rep, [&] { FrequencyEvaluator ev(g, schur1); });
    auto [tAll, tAllMd] = timeIt(rep, [&] { r = freqResponse(g, w, schurAll); });
    auto [t1, t1Md] = timeIt(rep, [&] { r = freqResponse(g, w, schur1); });
    (void)setupMd;
    (void)tAllMd;
    (void)t1Md;
    FrequencyEvaluator ev(g, schur1);
    int maxBlock = 0;
    for (int b : ev.blockSizes()) maxBlock = std::max(maxBlock, b);
    std::vector<double> wsub;
    for (size_t k = 0; k < w.size(); k += 25) wsub.push_back(w[k]);
    FrequencyEvaluator eh(g, hess1);
    FrequencyResponse rhs;
    auto [th, thMd] = timeIt(1, [&] { rhs = freqResponse(eh, wsub, hess1); });
    (void)thMd;
    FrequencyResponse rss = freqResponse(ev, wsub, schur1);
    const double thExtrap = th * 25000.0 / wsub.size();
    const double d = normwiseDiff(rss, rhs);
    std::cout << "| " << n << " | " << setup << " | " << tAll << " | " << t1 << " | " << maxBlock
              << " | " << thExtrap << " | " << d << " |\n";
    const std::string k = "ours_scale" + std::to_string(n);
    res.put(k + "_schur_setup_s", setup);
    res.put(k + "_schur_all_s", tAll);
    res.put(k + "_schur_1_s", t1);
    res.put(k + "_hess_1_extrapolated_s", thExtrap);
    res.put(k + "_schur_vs_hess", d);
  }
  std::cout << "\nresults: " << outDir << "/bench_freq_results.txt\n";
  return 0;
}
