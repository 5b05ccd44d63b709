// Offscreen rendering of a PlotSpec to a file, with no Qt types in this header, for the CLI
// (`maxq-cli plot`, `maxq-cli analyze`) and for tests. Link target: maxq_render.
//
// The format follows the extension of `path`: .png, .pdf, .svg (QSvgGenerator), .csv (the data,
// see toCsv). If no QApplication exists, one is created for the call with the "offscreen"
// platform unless QT_QPA_PLATFORM is already set, so it works without a display.
// Returns false and sets *error (when given) on an empty or inconsistent spec, an unknown
// extension or a write failure: "cannot write 'out.png': ...".
#pragma once

#include <string>

#include "plot_spec.hpp"

namespace maxq::plot {

bool renderPlot(const PlotSpec& spec, const std::string& path, int width, int height,
                std::string* error = nullptr);

}  // namespace maxq::plot
