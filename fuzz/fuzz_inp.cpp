// libFuzzer harness for the .Inp reader: split into datasets, then rewrite. Checked beyond
// "no crash, no sanitizer report": rewriting is a fixed point (the text written for a parsed
// file parses to a file that is written identically), so saving an .Inp never drifts.
#include <cstdio>
#include <cstdlib>

#include "fuzz_text.hpp"
#include "io/inp_file.hpp"

using namespace maxq;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = fuzz::asText(data, size);
  Diagnostics diag;
  const InpFile inp = parseInpText(text, "fuzz.Inp", diag);
  (void)diag.toString();
  // Every data line through the number and integer readers (one reader per dataset).
  for (const Dataset& ds : inp.datasets) {
    Diagnostics d;
    DatasetReader rd(ds, d);
    while (const InpLine* l = rd.atEnd() ? nullptr : rd.next("a line")) {
      std::vector<double> v;
      rd.numbersAtLeast(*l, 0, v, "numbers");
      int k = 0;
      rd.integer(*l, k, "an integer", -1000000, 1000000);
    }
    (void)d.toString();
  }
  const std::string once = inpText(inp);
  Diagnostics d2;
  const InpFile again = parseInpText(once, "fuzz.Inp", d2);
  if (inpText(again) != once) {
    std::fprintf(stderr, "maxq fuzz: rewriting the .Inp is not a fixed point\n");
    std::abort();
  }
  return 0;
}
