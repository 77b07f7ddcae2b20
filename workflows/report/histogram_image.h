#pragma once
// A histogram image (PNG, OpenCV) of per-trial times: axes with ticks and labels, one colour
// per series (several series overlaid, e.g. both planners after a merge), a legend and a title.
#include <string>
#include <vector>

namespace twinpick::workflows {

struct HistogramSeries {
  std::string label;              // legend entry
  std::vector<double> values_s;   // one value per trial [s]
};

struct HistogramOptions {
  int width_px = 960;
  int height_px = 560;
  int bins = 30;                  // shared bins over [0, the largest value]
  std::string title = "Planning time per trial";
  std::string x_label = "planning time per trial [s]";
  std::string y_label = "trials";
  void Validate() const;          // throws twinpick::InputError("histogram options", field, ...)
};

// The PNG bytes of the histogram (an empty series draws nothing but its legend entry).
std::vector<unsigned char> RenderHistogramPng(const std::vector<HistogramSeries>& series,
                                              const HistogramOptions& options);

// RenderHistogramPng written to path atomically.
void WriteHistogramPng(const std::string& path, const std::vector<HistogramSeries>& series,
                       const HistogramOptions& options);

}  // namespace twinpick::workflows
