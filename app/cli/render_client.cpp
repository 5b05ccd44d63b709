#include "render_client.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <vector>

namespace fs = std::filesystem;

namespace maxq::cli {

namespace {

using RenderFn = int (*)(const plot::PlotSpec*, const char*, int, int, std::string*);
using AbiFn = const char* (*)();

struct Plugin {
  RenderFn render = nullptr;
  std::string error;  // why it did not load
};

std::string executableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

const Plugin& plugin() {
  static Plugin p;
  static std::once_flag once;
  std::call_once(once, [] {
    std::vector<std::string> candidates;
    if (const char* env = std::getenv("MAXQ_RENDER_PLUGIN"); env && *env) {
      candidates.push_back(env);
    } else {
      if (const std::string dir = executableDir(); !dir.empty())
        candidates.push_back(dir + "/../lib/maxq/plugins/maxq_render_plugin.so");
#ifdef MAXQ_RENDER_PLUGIN_BUILD_PATH
      candidates.push_back(MAXQ_RENDER_PLUGIN_BUILD_PATH);
#endif
    }
    std::string tried;
    for (const auto& path : candidates) {
      std::error_code ec;
      if (!fs::is_regular_file(path, ec)) {
        tried += (tried.empty() ? "" : ", ") + path + " (not found)";
        continue;
      }
      // Never closed: the plugin registers an atexit handler for the QApplication it makes.
      void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!handle) {
        const char* why = dlerror();
        tried += (tried.empty() ? "" : ", ") + path + " (" + (why ? why : "cannot load") + ")";
        continue;
      }
      auto abi = reinterpret_cast<AbiFn>(dlsym(handle, "maxq_render_abi"));
      auto render = reinterpret_cast<RenderFn>(dlsym(handle, "maxq_render_plot"));
      if (!abi || !render) {
        tried += (tried.empty() ? "" : ", ") + path + " (not a MaxQ render plugin)";
        continue;
      }
      if (std::string(abi()) != MAXQ_RENDER_ABI) {
        tried += (tried.empty() ? "" : ", ") + path + " (built for MaxQ " + abi() +
                 ", this maxq-cli is " + MAXQ_RENDER_ABI + ")";
        continue;
      }
      p.render = render;
      return;
    }
    p.error = candidates.empty() ? "no plugin path" : "tried " + tried;
  });
  return p;
}

}  // namespace

bool renderPlot(const plot::PlotSpec& spec, const std::string& path, int width, int height,
                std::string* error) {
  const Plugin& p = plugin();
  if (!p.render) {
    if (error)
      *error = "cannot write '" + path +
               "': plot rendering is not available (this MaxQ was built without the GUI, or the "
               "render plugin is missing: " +
               p.error + ")";
    return false;
  }
  return p.render(&spec, path.c_str(), width, height, error) != 0;
}

}  // namespace maxq::cli
