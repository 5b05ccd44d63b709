// Shared pieces of the libFuzzer harnesses (fuzz/fuzz_*.cpp; docs/reliability.md).
//
// Every harness writes only inside its scratch folder: a fresh mkdtemp() folder under $TMPDIR,
// made on first use and removed at exit. Inputs with a file-naming line (label containing "file"
// or "table") whose value contains '/' or ".." are not run through processors that open or write
// the files they name, so a mutated "Output File : ../x" or "M-File : /dev/zero" can never leave
// the scratch folder or block on a device (the path policy of the input files is tested by the
// project tests, not here).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "io/inp_file.hpp"
#include "io/qdr_file.hpp"
#include "fuzz_text.hpp"
#include "project/run_context.hpp"

namespace maxq::fuzz {

// The scratch folder of this process (created on first call, removed at exit).
const std::string& scratchDir();
// Removes everything inside scratchDir() (keeps the folder).
void clearScratch();
// True when a data line of any dataset has a label containing "file" or "table"
// (case-insensitive) and a value containing '/' or "..": such inputs are skipped by the
// harnesses whose processors open or write the paths an input names.
bool namesPathOutside(const InpFile& inp);

// The systems of the Flixan Multi-Engine First-Stage Liquid Booster example (both input files of
// data/examples/multi-engine-rlb, every dataset except SIMULATION), built once into a folder of
// the scratch area that also holds their Matlab exports (exampleDir()).
const QdrFile& exampleQdr();
const std::string& exampleDir();

// A RunContext over `qdr` and `inp`, exporting into `projectDir`, overwrite on, no log.
RunContext makeContext(const InpFile& inp, QdrFile& qdr, Diagnostics& diag,
                       const std::string& projectDir);

}  // namespace maxq::fuzz
