// Internal invariants, apart from user errors. MAXQ_DEMAND(condition) checks something that no
// input file, option or call sequence of the public API can make false; when it is false anyway
// the program has a bug, so it prints
//     maxq: internal error: core/project/loop_analysis.cpp:123: MAXQ_DEMAND(j.qdr != nullptr) failed
// to stderr and aborts, instead of dressing the bug as an input error (MaxqError is for those).
// Always on (Release included): every use is on a path whose cost is not measurable.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>

namespace maxq::detail {
[[noreturn]] inline void demandFailed(const char* condition, const char* file, int line) {
  // the path inside the source tree, not the build machine's
  for (const char* top : {"/core/", "/app/", "/widgets/", "/tests/", "/bench/"})
    if (const char* at = std::strstr(file, top)) {
      file = at + 1;
      break;
    }
  std::fprintf(stderr, "maxq: internal error: %s:%d: MAXQ_DEMAND(%s) failed\n", file, line,
               condition);
  std::fflush(stderr);
  std::abort();
}
}  // namespace maxq::detail

#define MAXQ_DEMAND(condition)        \
  ((condition) ? static_cast<void>(0) \
               : ::maxq::detail::demandFailed(#condition, __FILE__, __LINE__))
