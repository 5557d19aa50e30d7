// Minimal SVG plots for benchmark reports and the register-gps top view (no plotting
// dependency in C++).  One function renders a PlotSpec: line and scatter series, optional line
// segments (e.g. residual vectors), linear or log10 axes, equal aspect for maps, and a legend.
//
// Document structure (stable, the CLI tests count on it): every series is one
// <g class="series" data-label="..."> holding at most one <path class="line"> and one element
// with class="point" per drawn data point; every PlotSegments is one <g class="segments"> with
// one <line class="segment"> per drawn segment; the legend is <g class="legend">.  All text is
// XML-escaped, and no coordinate is ever NaN or infinite.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace certigeo::cli {

enum class Marker { Circle, Square, Triangle, Diamond, Cross, None };

struct PlotSeries {
  std::string label;            ///< legend text; empty = not in the legend
  std::vector<double> x{}, y{}; ///< same length; non-finite points (and <= 0 on a log axis) are skipped
  bool line = true;             ///< connect consecutive drawn points (false: scatter)
  bool dashed = false;          ///< dashed line
  Marker marker = Marker::Circle;
  bool filled = true;           ///< false: marker outline only
  std::string colour{};         ///< CSS colour; empty = palette colour of the series index
};

/// Straight segments (x0[i], y0[i]) -> (x1[i], y1[i]), drawn under the series.  Segments with a
/// non-finite (or, on a log axis, non-positive) end are skipped.
struct PlotSegments {
  std::string label;            ///< legend text; empty = not in the legend
  std::vector<double> x0{}, y0{}, x1{}, y1{};
  std::string colour = "#888888";
  bool dashed = false;
};

struct PlotSpec {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  std::vector<PlotSegments> segments;
  bool x_log = false, y_log = false;  ///< log10 axes (ticks at 1, 2, 5 x 10^k or at decades)
  bool equal_aspect = false;          ///< one data unit is as long on x as on y (maps, top views)
  std::optional<double> y_min, y_max; ///< the y range is widened to include these (e.g. 0 and 1)
};

/// The plot as a standalone SVG document (800x500; title, framed axes with ticks and labels,
/// a legend on the right).  Ranges cover every drawn point and segment end, padded by 3%.
std::string RenderLinePlotSvg(const PlotSpec& spec);

/// Writes RenderLinePlotSvg(spec) to `path`; false with a message in *why (if given) when the
/// file cannot be written.
bool WriteLinePlotSvg(const PlotSpec& spec, const std::string& path, std::string* why);

/// The series labelled `label` in `spec`, appended (with default style) if there is none yet.
/// The reference is valid until the next change to spec->series.
PlotSeries& SeriesNamed(PlotSpec* spec, const std::string& label);

/// Reorders the points of every series by increasing x (stable), so lines run left to right.
void SortPointsByX(PlotSpec* spec);

/// Text with &, <, >, " and ' replaced by XML entities (for SVG text and attribute values).
std::string XmlEscape(const std::string& s);

}  // namespace certigeo::cli
