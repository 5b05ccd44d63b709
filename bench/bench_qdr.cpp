// Systems-file throughput: write (format + atomic save) and read (load + parse) a .Qdr holding
// 20 systems of 200 states (20 inputs, 20 outputs each). Prints the median of the repeats and
// MB/s of file size. Usage: bench_qdr [folder] [repeats]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "io/qdr_file.hpp"

using namespace maxq;

static double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

int main(int argc, char** argv) {
  // bench_qdr [FOLDER] [REPEATS] or, as tools/bench.sh calls it, bench_qdr --out FOLDER.
  std::vector<std::string> pos;
  std::string dir = std::filesystem::temp_directory_path().string();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc)
      dir = argv[++i];
    else
      pos.push_back(a);
  }
  if (!pos.empty()) dir = pos[0];
  const int repeats = pos.size() > 1 ? std::max(1, std::atoi(pos[1].c_str())) : 5;
  const int nsys = 20, n = 200, m = 20, p = 20;
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g;
  QdrFile q;
  for (int k = 0; k < nsys; ++k) {
    StateSpace s;
    s.title = "Benchmark system " + std::to_string(k + 1);
    s.A = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return g(rng); });
    s.B = Eigen::MatrixXd::NullaryExpr(n, m, [&] { return g(rng); });
    s.C = Eigen::MatrixXd::NullaryExpr(p, n, [&] { return g(rng); });
    s.D = Eigen::MatrixXd::NullaryExpr(p, m, [&] { return g(rng); });
    s.validate();
    q.putSystem(std::move(s), false);
  }
  const std::string path = dir + "/bench_qdr.Qdr";
  std::vector<double> tw, tr;
  size_t bytes = 0;
  for (int r = 0; r < repeats; ++r) {
    Diagnostics d;
    auto t0 = std::chrono::steady_clock::now();
    if (!q.save(path, d)) {
      d.print(std::cerr);
      return 1;
    }
    auto t1 = std::chrono::steady_clock::now();
    QdrFile back = QdrFile::load(path, d);
    auto t2 = std::chrono::steady_clock::now();
    if (d.hasErrors() || back.entries().size() != static_cast<size_t>(nsys)) return 1;
    bytes = std::filesystem::file_size(path);
    tw.push_back(std::chrono::duration<double>(t1 - t0).count());
    tr.push_back(std::chrono::duration<double>(t2 - t1).count());
  }
  std::filesystem::remove(path);
  const double mb = static_cast<double>(bytes) / 1e6;
  std::printf("systems file: %d systems x %d states (%d inputs, %d outputs), %.1f MB, %d repeats\n",
              nsys, n, m, p, mb, repeats);
  std::printf("write (format + fsync + rename): median %.3f s, %.1f MB/s\n", median(tw),
              mb / median(tw));
  std::printf("read  (load + parse):            median %.3f s, %.1f MB/s\n", median(tr),
              mb / median(tr));
  return 0;
}
