// libFuzzer harness for the m-file reader (importSystemMFile's parser: our function m-files and
// plain assignments A = [...];).
#include "fuzz_text.hpp"
#include "io/matlab.hpp"

using namespace maxq;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Diagnostics diag;
  auto s = parseSystemMFile(fuzz::asText(data, size), "fuzz.m", "", diag);
  (void)diag.toString();
  if (s) s->validate();
  return 0;
}
