// libFuzzer harness for the ASCII matrix reader (Octave `save -ascii` layout).
#include "fuzz_text.hpp"
#include "io/matlab.hpp"

using namespace maxq;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Diagnostics diag;
  auto m = parseAsciiMatrix(fuzz::asText(data, size), "fuzz.mat", diag);
  (void)diag.toString();
  if (m) (void)asciiMatrixText(*m);
  return 0;
}
