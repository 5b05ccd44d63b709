#include "fuzz_common.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "project/batch.hpp"
#include "project/sim_processor.hpp"

namespace fs = std::filesystem;

namespace maxq::fuzz {

namespace {
std::string& scratchPath() {
  static std::string path;
  return path;
}
void removeScratch() {
  std::error_code ec;
  if (!scratchPath().empty()) fs::remove_all(scratchPath(), ec);
}
}  // namespace

const std::string& scratchDir() {
  if (scratchPath().empty()) {
    const char* tmp = std::getenv("TMPDIR");
    std::string tmpl = std::string(tmp && *tmp ? tmp : "/tmp") + "/maxq-fuzz-XXXXXX";
    std::vector<char> name(tmpl.begin(), tmpl.end());
    name.push_back('\0');
    if (!mkdtemp(name.data())) {
      std::perror("maxq fuzz: mkdtemp");
      std::abort();
    }
    scratchPath() = fs::path(name.data()).string();
    fs::create_directories(fs::path(scratchPath()) / "work");
    std::atexit(removeScratch);
  }
  static std::string work;
  work = (fs::path(scratchPath()) / "work").string();
  return work;
}

void clearScratch() {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(scratchDir(), ec)) fs::remove_all(e.path(), ec);
}

bool namesPathOutside(const InpFile& inp) {
  for (const auto& ds : inp.datasets)
    for (const auto& l : ds.lines) {
      const std::string label = upperCopy(l.label);
      if (label.find("FILE") == std::string::npos && label.find("TABLE") == std::string::npos)
        continue;
      if (l.valueText.find('/') != std::string::npos || l.valueText.find("..") != std::string::npos)
        return true;
    }
  return false;
}

const std::string& exampleDir() {
  static const std::string dir = [] {
    scratchDir();
    const fs::path d = fs::path(scratchPath()) / "example";
    fs::create_directories(d);
    return d.string();
  }();
  return dir;
}

const QdrFile& exampleQdr() {
  static const QdrFile qdr = [] {
    QdrFile all;
    const fs::path src = fs::path(MAXQ_SOURCE_DIR) / "data" / "examples" / "multi-engine-rlb";
    for (const char* name : {"Multi-Eng-RLB.Inp", "Eng-Out-RLB.Inp"}) {
      const fs::path inpPath = fs::path(exampleDir()) / name;
      fs::copy_file(src / name, inpPath, fs::copy_options::overwrite_existing);
      Diagnostics d;
      const InpFile inp = readInpFile(inpPath.string(), d);
      BatchOptions opt;
      opt.overwrite = true;
      for (const auto& ds : inp.datasets)
        if (ds.keyword != kBatchKeyword && ds.keyword != kSimulationKeyword)
          opt.datasets.push_back(ds.title);
      BatchResult r = runBatch(inpPath.string(), opt);
      if (!r.ok) {
        std::fprintf(stderr, "maxq fuzz: building the example systems failed:\n%s\n",
                     r.diagnostics.toString().c_str());
        std::abort();
      }
      Diagnostics ld;
      const QdrFile one = QdrFile::load(r.qdrPath, ld);
      for (const auto& e : one.entries()) {
        if (const auto* s = std::get_if<StateSpace>(&e)) all.putSystem(*s, false);
        if (const auto* m = std::get_if<NamedMatrix>(&e)) all.putMatrix(*m, false);
      }
    }
    return all;
  }();
  return qdr;
}

RunContext makeContext(const InpFile& inp, QdrFile& qdr, Diagnostics& diag,
                       const std::string& projectDir) {
  RunContext ctx;
  ctx.inp = &inp;
  ctx.qdr = &qdr;
  ctx.qdrPath = (fs::path(projectDir) / "fuzz.Qdr").string();
  ctx.projectDir = projectDir;
  ctx.overwrite = true;
  ctx.diag = &diag;
  return ctx;
}

}  // namespace maxq::fuzz
