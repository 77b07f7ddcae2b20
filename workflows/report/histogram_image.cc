#include "workflows/report/histogram_image.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "twin/atomic_file.h"
#include "common/input_error.h"
#include "twin/render/media_module.h"

namespace twinpick::workflows {
namespace {

// Series colours (BGR), cycled.
const cv::Scalar kColours[] = {{200, 110, 30}, {40, 120, 230}, {60, 170, 60}, {170, 60, 170}, {40, 40, 200},
                               {150, 150, 20}};
const cv::Scalar kInk(40, 40, 40);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// A round tick step giving about `ticks` intervals over range (1, 2 or 5 times a power of ten).
double NiceStep(double range, int ticks) {
  const double raw = range / std::max(1, ticks);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 5.0})
    if (f * p >= raw) return f * p;
  return 10.0 * p;
}

std::string TickText(double v, double step) {
  char buf[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

void Text(cv::Mat& img, const std::string& s, cv::Point at, double scale, int anchor_x = 0, int anchor_y = 0) {
  int base = 0;
  const cv::Size size = cv::getTextSize(s, kFont, scale, 1, &base);
  // anchor_x: 0 left, 1 centre, 2 right; anchor_y: 0 baseline, 1 centre
  at.x -= anchor_x * size.width / 2;
  if (anchor_y == 1) at.y += size.height / 2;
  cv::putText(img, s, at, kFont, scale, kInk, 1, cv::LINE_AA);
}

}  // namespace

void HistogramOptions::Validate() const {
  if (width_px < 320 || width_px > 4096) throw twinpick::InputError("histogram options", "width_px", "must be in [320, 4096]");
  if (height_px < 240 || height_px > 4096)
    throw twinpick::InputError("histogram options", "height_px", "must be in [240, 4096]");
  if (bins < 1 || bins > 500) throw twinpick::InputError("histogram options", "bins", "must be in [1, 500]");
}

std::vector<unsigned char> RenderHistogramPng(const std::vector<HistogramSeries>& series,
                                              const HistogramOptions& options) {
  options.Validate();
  cv::Mat img(options.height_px, options.width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 80, right = 30, top = 50, bottom = 70;
  const cv::Rect plot(left, top, options.width_px - left - right, options.height_px - top - bottom);

  // Shared bins over [0, x_max]; counts per series.
  double x_max = 0.0;
  for (const auto& s : series)
    for (double v : s.values_s) x_max = std::max(x_max, v);
  x_max = x_max > 0.0 ? x_max * 1.05 : 1.0;
  const double bin_w = x_max / options.bins;
  std::vector<std::vector<int>> counts(series.size(), std::vector<int>(static_cast<size_t>(options.bins), 0));
  int y_max = 1;
  for (size_t s = 0; s < series.size(); ++s)
    for (double v : series[s].values_s) {
      const int b = std::clamp(static_cast<int>(std::max(0.0, v) / bin_w), 0, options.bins - 1);
      y_max = std::max(y_max, ++counts[s][static_cast<size_t>(b)]);
    }
  const double y_step = std::max(1.0, NiceStep(y_max, 5));
  const double y_top = std::ceil(y_max / y_step) * y_step;
  const auto X = [&](double v) { return plot.x + static_cast<int>(std::lround(v / x_max * plot.width)); };
  const auto Y = [&](double c) { return plot.y + plot.height - static_cast<int>(std::lround(c / y_top * plot.height)); };

  // Grid and ticks.
  const double x_step = NiceStep(x_max, 8);
  for (double v = 0.0; v <= x_max + 1e-12; v += x_step) {
    cv::line(img, {X(v), plot.y + plot.height}, {X(v), plot.y + plot.height + 6}, kInk, 1);
    Text(img, TickText(v, x_step), {X(v), plot.y + plot.height + 24}, 0.45, 1);
  }
  for (double c = 0.0; c <= y_top + 1e-9; c += y_step) {
    cv::line(img, {plot.x, Y(c)}, {plot.x + plot.width, Y(c)}, cv::Scalar(225, 225, 225), 1);
    cv::line(img, {plot.x - 6, Y(c)}, {plot.x, Y(c)}, kInk, 1);
    Text(img, TickText(c, y_step), {plot.x - 10, Y(c)}, 0.45, 2, 1);
  }

  // Bars: every series filled half-transparent over the others, outlined in its colour.
  for (size_t s = 0; s < series.size(); ++s) {
    const cv::Scalar colour = kColours[s % (sizeof(kColours) / sizeof(kColours[0]))];
    cv::Mat layer = img.clone();
    for (int b = 0; b < options.bins; ++b) {
      const int c = counts[s][static_cast<size_t>(b)];
      if (c == 0) continue;
      const cv::Rect bar(cv::Point(X(b * bin_w) + 1, Y(c)), cv::Point(X((b + 1) * bin_w) - 1, Y(0)));
      cv::rectangle(layer, bar, colour, cv::FILLED);
    }
    cv::addWeighted(layer, 0.55, img, 0.45, 0.0, img);
    for (int b = 0; b < options.bins; ++b) {
      const int c = counts[s][static_cast<size_t>(b)];
      if (c == 0) continue;
      cv::rectangle(img, cv::Rect(cv::Point(X(b * bin_w) + 1, Y(c)), cv::Point(X((b + 1) * bin_w) - 1, Y(0))), colour,
                    1);
    }
  }

  // Axes, labels, title, legend.
  cv::line(img, {plot.x, plot.y}, {plot.x, plot.y + plot.height}, kInk, 1);
  cv::line(img, {plot.x, plot.y + plot.height}, {plot.x + plot.width, plot.y + plot.height}, kInk, 1);
  Text(img, options.x_label, {plot.x + plot.width / 2, options.height_px - 20}, 0.55, 1);
  cv::Mat y_text(30, plot.height, CV_8UC3, cv::Scalar(255, 255, 255));
  Text(y_text, options.y_label, {plot.height / 2, 20}, 0.55, 1);
  cv::rotate(y_text, y_text, cv::ROTATE_90_COUNTERCLOCKWISE);
  y_text.copyTo(img(cv::Rect(8, plot.y, 30, plot.height)));
  Text(img, options.title, {options.width_px / 2, 30}, 0.65, 1);
  for (size_t s = 0; s < series.size(); ++s) {
    const cv::Scalar colour = kColours[s % (sizeof(kColours) / sizeof(kColours[0]))];
    const cv::Point at(plot.x + plot.width - 330, plot.y + 20 + 22 * static_cast<int>(s));
    cv::rectangle(img, cv::Rect(at.x, at.y - 11, 16, 12), colour, cv::FILLED);
    Text(img, series[s].label + " (n = " + std::to_string(series[s].values_s.size()) + ")", {at.x + 24, at.y}, 0.45);
  }

  std::vector<unsigned char> png;
  render::MediaModule().encode(".png", img, &png);
  return png;
}

void WriteHistogramPng(const std::string& path, const std::vector<HistogramSeries>& series,
                       const HistogramOptions& options) {
  const std::vector<unsigned char> png = RenderHistogramPng(series, options);
  twin::WriteFileAtomic(path, std::string(png.begin(), png.end()));
}

}  // namespace twinpick::workflows
