// Minimal SVG line plots for benchmark reports (no plotting dependency in C++).
#pragma once

#include <string>
#include <vector>

namespace certigeo::cli {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;  ///< same length; non-finite points are skipped
};

struct PlotSpec {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  bool y_log = false;        ///< log10 y axis (values <= 0 are skipped)
};

/// The plot as a standalone SVG document (800x500, axes with ticks, one colour per series,
/// markers at the data points, a legend).
std::string RenderLinePlotSvg(const PlotSpec& spec);

/// Writes RenderLinePlotSvg(spec) to `path`; false with a message if the file cannot be written.
bool WriteLinePlotSvg(const PlotSpec& spec, const std::string& path, std::string* why);

}  // namespace certigeo::cli
