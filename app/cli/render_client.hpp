// Offscreen plot rendering for the CLI, through the render plugin loaded on first use.
//
// maxq-cli itself links no Qt: `--help`, `list`, `show`, `batch`, `sim`, `freq` and the other
// verbs that draw nothing start in a few milliseconds. The verbs that write PNG/PDF/SVG
// (`plot`, `analyze`) call renderPlot below, which loads maxq_render_plugin.so (QCustomPlot, Qt)
// the first time and keeps it loaded until the process exits. The plugin is looked for at
//   1. $MAXQ_RENDER_PLUGIN (a path), when set;
//   2. <folder of the executable>/../lib/maxq/plugins/maxq_render_plugin.so (install and build trees);
//   3. the build tree's plugin (for test programs, which live elsewhere in the build tree).
// Returns false with *error ("plot rendering is not available: ...") when no plugin loads, or
// when the plugin's own renderPlot fails (its message).
#pragma once

#include <string>

#include "plot/plot_spec.hpp"

namespace maxq::cli {

bool renderPlot(const plot::PlotSpec& spec, const std::string& path, int width, int height,
                std::string* error = nullptr);

}  // namespace maxq::cli
