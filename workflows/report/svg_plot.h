#pragma once
// Small self-contained SVG line plots for the HTML reports: series over time, horizontal
// limit lines, vertical event markers, axes with ticks. No scripts, no external resources.
#include <string>
#include <vector>

namespace twinpick::workflows {

struct SvgSeries {
  std::string label;
  std::string color = "#1f77b4";
  std::vector<double> x, y;
};

struct SvgLine {
  double value = 0.0;
  std::string label;
  std::string color = "#d62728";
};

struct SvgPlot {
  std::string title, x_label, y_label;
  int width_px = 560, height_px = 200;
  std::vector<SvgSeries> series;
  std::vector<SvgLine> hlines;  // at y = value (limits)
  std::vector<SvgLine> vlines;  // at x = value (events)
};

// The plot as an <svg> element. Non-finite points are skipped; an empty plot draws its frame.
std::string RenderSvg(const SvgPlot& plot);

// Escape &, <, >, " and ' for HTML text and attributes.
std::string HtmlEscape(const std::string& text);

}  // namespace twinpick::workflows
