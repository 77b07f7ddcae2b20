#include "workflows/report/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace twinpick::workflows {
namespace {

std::string F(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", x);
  return buf;
}

std::string Tick(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", std::abs(x) < 1e-12 ? 0.0 : x);
  return buf;
}

// A "nice" tick step for a range: 1, 2 or 5 times a power of ten, about n ticks.
double NiceStep(double range, int n) {
  const double raw = range / n;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / p;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
}

}  // namespace

std::string HtmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  return out;
}

std::string RenderSvg(const SvgPlot& plot) {
  const double W = plot.width_px, H = plot.height_px;
  const double left = 58, right = 12, top = 22, bottom = 34;
  const double pw = W - left - right, ph = H - top - bottom;
  // Data range over the series and the lines.
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& s : plot.series)
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  for (const auto& l : plot.hlines)
    if (std::isfinite(l.value)) {
      y0 = std::min(y0, l.value);
      y1 = std::max(y1, l.value);
    }
  if (x0 > x1) x0 = 0, x1 = 1;
  if (y0 > y1) y0 = 0, y1 = 1;
  if (x1 - x0 < 1e-12) x1 = x0 + 1;
  if (y1 - y0 < 1e-12) y0 -= 0.5, y1 += 0.5;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  const auto X = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; };
  const auto Y = [&](double y) { return top + (1.0 - (y - y0) / (y1 - y0)) * ph; };

  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + F(W) + "\" height=\"" + F(H) +
                  "\" viewBox=\"0 0 " + F(W) + " " + F(H) + "\" font-family=\"sans-serif\" font-size=\"10\">";
  s += "<rect x=\"0\" y=\"0\" width=\"" + F(W) + "\" height=\"" + F(H) + "\" fill=\"#ffffff\"/>";
  s += "<text x=\"" + F(left) + "\" y=\"14\" font-size=\"12\" font-weight=\"bold\">" + HtmlEscape(plot.title) + "</text>";
  // Ticks and grid.
  const double xs = NiceStep(x1 - x0, 8), ys = NiceStep(y1 - y0, 4);
  for (double t = std::ceil(x0 / xs) * xs; t <= x1 + 1e-9; t += xs)
    s += "<line x1=\"" + F(X(t)) + "\" y1=\"" + F(top) + "\" x2=\"" + F(X(t)) + "\" y2=\"" + F(top + ph) +
         "\" stroke=\"#eeeeee\"/><text x=\"" + F(X(t)) + "\" y=\"" + F(top + ph + 12) + "\" text-anchor=\"middle\">" +
         Tick(t) + "</text>";
  for (double t = std::ceil(y0 / ys) * ys; t <= y1 + 1e-9; t += ys)
    s += "<line x1=\"" + F(left) + "\" y1=\"" + F(Y(t)) + "\" x2=\"" + F(left + pw) + "\" y2=\"" + F(Y(t)) +
         "\" stroke=\"#eeeeee\"/><text x=\"" + F(left - 4) + "\" y=\"" + F(Y(t) + 3) + "\" text-anchor=\"end\">" +
         Tick(t) + "</text>";
  s += "<rect x=\"" + F(left) + "\" y=\"" + F(top) + "\" width=\"" + F(pw) + "\" height=\"" + F(ph) +
       "\" fill=\"none\" stroke=\"#888888\"/>";
  s += "<text x=\"" + F(left + pw / 2) + "\" y=\"" + F(H - 4) + "\" text-anchor=\"middle\">" + HtmlEscape(plot.x_label) +
       "</text>";
  s += "<text x=\"12\" y=\"" + F(top + ph / 2) + "\" text-anchor=\"middle\" transform=\"rotate(-90 12 " +
       F(top + ph / 2) + ")\">" + HtmlEscape(plot.y_label) + "</text>";
  // Event markers and limit lines.
  for (const auto& l : plot.vlines) {
    if (!std::isfinite(l.value) || l.value < x0 || l.value > x1) continue;
    s += "<line x1=\"" + F(X(l.value)) + "\" y1=\"" + F(top) + "\" x2=\"" + F(X(l.value)) + "\" y2=\"" + F(top + ph) +
         "\" stroke=\"" + l.color + "\" stroke-dasharray=\"2,3\"/><text x=\"" + F(X(l.value) + 2) + "\" y=\"" +
         F(top + 10) + "\" fill=\"" + l.color + "\">" + HtmlEscape(l.label) + "</text>";
  }
  for (const auto& l : plot.hlines) {
    if (!std::isfinite(l.value)) continue;
    s += "<line x1=\"" + F(left) + "\" y1=\"" + F(Y(l.value)) + "\" x2=\"" + F(left + pw) + "\" y2=\"" + F(Y(l.value)) +
         "\" stroke=\"" + l.color + "\" stroke-dasharray=\"6,3\"/><text x=\"" + F(left + pw - 2) + "\" y=\"" +
         F(Y(l.value) - 2) + "\" text-anchor=\"end\" fill=\"" + l.color + "\">" + HtmlEscape(l.label) + "</text>";
  }
  // Series as polylines, legend at the top right.
  double legend_x = left + pw;
  for (size_t k = plot.series.size(); k-- > 0;) {
    const auto& ser = plot.series[k];
    std::string pts;
    for (size_t i = 0; i < ser.x.size() && i < ser.y.size(); ++i)
      if (std::isfinite(ser.x[i]) && std::isfinite(ser.y[i])) pts += F(X(ser.x[i])) + "," + F(Y(ser.y[i])) + " ";
    s += "<polyline fill=\"none\" stroke=\"" + ser.color + "\" stroke-width=\"1.2\" points=\"" + pts + "\"/>";
    legend_x -= 6.0 * static_cast<double>(ser.label.size()) + 18;
    s += "<rect x=\"" + F(legend_x) + "\" y=\"7\" width=\"10\" height=\"3\" fill=\"" + ser.color + "\"/><text x=\"" +
         F(legend_x + 13) + "\" y=\"12\">" + HtmlEscape(ser.label) + "</text>";
  }
  s += "</svg>";
  return s;
}

}  // namespace twinpick::workflows
