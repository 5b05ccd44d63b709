// libFuzzer harness for the .Qdr reader. Checked beyond "no crash, no sanitizer report": what
// parsed saves and loads back without an error to the same text (17-digit round trip), so a
// systems file the reader accepted is never lost or changed by a save.
#include <cstdio>
#include <cstdlib>

#include "fuzz_text.hpp"
#include "io/qdr_file.hpp"

using namespace maxq;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Diagnostics diag;
  const QdrFile qdr = QdrFile::parseText(fuzz::asText(data, size), "fuzz.Qdr", diag);
  (void)diag.toString();
  const std::string once = qdr.toText();
  Diagnostics d2;
  const QdrFile again = QdrFile::parseText(once, "fuzz.Qdr", d2);
  if (d2.hasErrors() || again.toText() != once) {
    std::fprintf(stderr, "maxq fuzz: the saved .Qdr does not load back identically:\n%s\n",
                 d2.toString().c_str());
    std::abort();
  }
  return 0;
}
