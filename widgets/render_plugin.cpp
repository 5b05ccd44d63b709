// The render plugin: renderPlot (QCustomPlot, offscreen) behind a C entry point, built as a
// loadable module (maxq_render_plugin.so). maxq-cli loads it on first use (app/cli/
// render_client.cpp), so the verbs that draw nothing start without Qt.
//
// The entry points take the C++ PlotSpec by pointer: the plugin and the CLI are built together
// from one tree, and maxq_render_abi() lets the loader refuse a plugin of another build.
#include <string>

#include "plot/render_plot.hpp"

extern "C" {

__attribute__((visibility("default"))) const char* maxq_render_abi() { return MAXQ_RENDER_ABI; }

__attribute__((visibility("default"))) int maxq_render_plot(const maxq::plot::PlotSpec* spec,
                                                            const char* path, int width, int height,
                                                            std::string* error) {
  return maxq::plot::renderPlot(*spec, path, width, height, error) ? 1 : 0;
}

}  // extern "C"
