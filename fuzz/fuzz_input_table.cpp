// libFuzzer harness for the CSV input-table reader of SIMULATION's "Input Table" lines.
#include "fuzz_text.hpp"
#include "sim/input_table.hpp"

using namespace maxq;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Diagnostics diag;
  const InputTable t = parseInputTableCsv(fuzz::asText(data, size), "fuzz.csv", diag);
  (void)diag.toString();
  if (!diag.hasErrors()) (void)formatCsv(t.names, t.t, t.u);
  return 0;
}
