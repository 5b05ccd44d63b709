// libFuzzer harness for the simulation-CSV reader of `maxq-cli plot --kind time`.
#include "fuzz_text.hpp"
#include "sim/run_csv.hpp"

using namespace maxq;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Diagnostics diag;
  SimResult run;
  parseRunCsv(fuzz::asText(data, size), "fuzz.csv", run, diag);
  (void)diag.toString();
  return 0;
}
