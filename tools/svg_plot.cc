#include "tools/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace handeye {
namespace {

constexpr const char* kPalette[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd",
                                    "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
constexpr const char* kDashes[] = {"", "7 4", "2 3", "9 3 2 3"};
constexpr int kMarginLeft = 90;
constexpr int kMarginRight = 210;  // room for the legend
constexpr int kMarginTop = 50;
constexpr int kMarginBottom = 62;

std::string Num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.2f", v);
  return buffer;
}

std::string TickLabel(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buffer;
}

// A 1-2-5 step giving about `target` intervals over `span`.
double NiceStep(double span, int target) {
  const double raw = span / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / magnitude;
  return magnitude * (r < 1.5 ? 1.0 : r < 3.5 ? 2.0 : r < 7.5 ? 5.0 : 10.0);
}

// Marker `shape` centred at (cx, cy), open (stroked, unfilled) so coincident markers stay visible.
std::string Marker(int shape, double cx, double cy, const std::string& color) {
  const double s = 4.5;
  const std::string style =
      "fill=\"white\" fill-opacity=\"0\" stroke=\"" + color + "\" stroke-width=\"1.5\"";
  std::ostringstream out;
  switch (shape % 6) {
    case 0:
      out << "<circle cx=\"" << Num(cx) << "\" cy=\"" << Num(cy) << "\" r=\"" << Num(s) << "\" ";
      break;
    case 1:
      out << "<rect x=\"" << Num(cx - s) << "\" y=\"" << Num(cy - s) << "\" width=\"" << Num(2 * s)
          << "\" height=\"" << Num(2 * s) << "\" ";
      break;
    case 2:
      out << "<polygon points=\"" << Num(cx) << "," << Num(cy - 1.3 * s) << " " << Num(cx - 1.2 * s)
          << "," << Num(cy + s) << " " << Num(cx + 1.2 * s) << "," << Num(cy + s) << "\" ";
      break;
    case 3:
      out << "<polygon points=\"" << Num(cx) << "," << Num(cy - 1.4 * s) << " " << Num(cx + 1.4 * s)
          << "," << Num(cy) << " " << Num(cx) << "," << Num(cy + 1.4 * s) << " "
          << Num(cx - 1.4 * s) << "," << Num(cy) << "\" ";
      break;
    case 4:
      out << "<polygon points=\"" << Num(cx) << "," << Num(cy + 1.3 * s) << " " << Num(cx - 1.2 * s)
          << "," << Num(cy - s) << " " << Num(cx + 1.2 * s) << "," << Num(cy - s) << "\" ";
      break;
    default:
      out << "<path d=\"M" << Num(cx - s) << "," << Num(cy - s) << " L" << Num(cx + s) << ","
          << Num(cy + s) << " M" << Num(cx - s) << "," << Num(cy + s) << " L" << Num(cx + s) << ","
          << Num(cy - s) << "\" ";
      break;
  }
  out << style << "/>\n";
  return out.str();
}

}  // namespace

std::string XmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string LinePlot::ToSvg() const {
  // Data ranges over the finite (and, for a log axis, floored) points.
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  double y_min = x_min, y_max = -x_min;
  auto y_value = [&](double y) { return log_y ? std::log10(std::max(y, y_floor)) : y; };
  for (const PlotSeries& s : series) {
    for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      x_min = std::min(x_min, s.x[k]);
      x_max = std::max(x_max, s.x[k]);
      y_min = std::min(y_min, y_value(s.y[k]));
      y_max = std::max(y_max, y_value(s.y[k]));
    }
  }
  if (!std::isfinite(x_min)) x_min = 0.0, x_max = 1.0, y_min = 0.0, y_max = 1.0;
  if (x_max - x_min < 1e-12) x_min -= 1.0, x_max += 1.0;

  // Y axis: whole decades on a log axis, 1-2-5 ticks on a linear one.
  double y_lo, y_hi, y_step;
  if (log_y) {
    y_lo = std::floor(y_min);
    y_hi = std::ceil(y_max);
    if (y_hi - y_lo < 1.0) y_hi = y_lo + 1.0;
    y_step = std::ceil((y_hi - y_lo) / 10.0);
  } else {
    if (y_max - y_min < 1e-300) y_min -= 1.0, y_max += 1.0;
    y_step = NiceStep(y_max - y_min, 6);
    y_lo = std::floor(y_min / y_step) * y_step;
    y_hi = std::ceil(y_max / y_step) * y_step;
  }
  const double x_step = std::max(NiceStep(x_max - x_min, 9), 1e-300);

  const double left = kMarginLeft, top = kMarginTop;
  const double plot_w = width - kMarginLeft - kMarginRight;
  const double plot_h = height - kMarginTop - kMarginBottom;
  auto px = [&](double x) { return left + (x - x_min) / (x_max - x_min) * plot_w; };
  auto py = [&](double v) { return top + (y_hi - v) / (y_hi - y_lo) * plot_h; };

  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << width << " " << height
      << "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"13\">\n";
  out << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  out << "<text x=\"" << Num(left + plot_w / 2) << "\" y=\"28\" text-anchor=\"middle\" "
      << "font-size=\"16\" font-weight=\"bold\">" << XmlEscape(title) << "</text>\n";

  // Grid, ticks and tick labels.
  out << "<g stroke=\"#dddddd\" stroke-width=\"1\">\n";
  for (double v = y_lo; v <= y_hi + 1e-9 * y_step; v += y_step) {
    out << "<line x1=\"" << Num(left) << "\" y1=\"" << Num(py(v)) << "\" x2=\""
        << Num(left + plot_w) << "\" y2=\"" << Num(py(v)) << "\"/>\n";
  }
  if (log_y && y_step == 1.0 && y_hi - y_lo <= 4.0) {  // minor lines at 2..9 x 10^k
    out << "</g>\n<g stroke=\"#f0f0f0\" stroke-width=\"1\">\n";
    for (double decade = y_lo; decade < y_hi; decade += 1.0) {
      for (int m = 2; m <= 9; ++m) {
        const double v = decade + std::log10(static_cast<double>(m));
        out << "<line x1=\"" << Num(left) << "\" y1=\"" << Num(py(v)) << "\" x2=\""
            << Num(left + plot_w) << "\" y2=\"" << Num(py(v)) << "\"/>\n";
      }
    }
    out << "</g>\n<g stroke=\"#dddddd\" stroke-width=\"1\">\n";
  }
  const double x_first = std::ceil(x_min / x_step - 1e-9) * x_step;
  for (double v = x_first; v <= x_max + 1e-9 * x_step; v += x_step) {
    out << "<line x1=\"" << Num(px(v)) << "\" y1=\"" << Num(top) << "\" x2=\"" << Num(px(v))
        << "\" y2=\"" << Num(top + plot_h) << "\"/>\n";
  }
  out << "</g>\n<g fill=\"#222222\">\n";
  for (double v = y_lo; v <= y_hi + 1e-9 * y_step; v += y_step) {
    const std::string label = log_y ? "1e" + TickLabel(std::round(v)) : TickLabel(v);
    out << "<text x=\"" << Num(left - 8) << "\" y=\"" << Num(py(v) + 4.5)
        << "\" text-anchor=\"end\">" << XmlEscape(label) << "</text>\n";
  }
  for (double v = x_first; v <= x_max + 1e-9 * x_step; v += x_step) {
    out << "<text x=\"" << Num(px(v)) << "\" y=\"" << Num(top + plot_h + 20)
        << "\" text-anchor=\"middle\">" << TickLabel(v) << "</text>\n";
  }
  out << "</g>\n";
  out << "<rect x=\"" << Num(left) << "\" y=\"" << Num(top) << "\" width=\"" << Num(plot_w)
      << "\" height=\"" << Num(plot_h) << "\" fill=\"none\" stroke=\"#444444\"/>\n";
  out << "<text x=\"" << Num(left + plot_w / 2) << "\" y=\"" << height - 16
      << "\" text-anchor=\"middle\" font-size=\"14\">" << XmlEscape(x_label) << "</text>\n";
  out << "<text transform=\"translate(22," << Num(top + plot_h / 2)
      << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"14\">" << XmlEscape(y_label)
      << (log_y ? " (log scale)" : "") << "</text>\n";

  // Series: one polyline each, then markers, then the legend entry.
  for (std::size_t index = 0; index < series.size(); ++index) {
    const PlotSeries& s = series[index];
    const std::string color = s.color.empty() ? kPalette[index % std::size(kPalette)] : s.color;
    const int shape = static_cast<int>(index);
    const char* dash = kDashes[index % std::size(kDashes)];
    std::ostringstream points, markers;
    for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      const double cx = px(s.x[k]), cy = py(y_value(s.y[k]));
      points << (points.tellp() > 0 ? " " : "") << Num(cx) << "," << Num(cy);
      markers << Marker(shape, cx, cy, color);
    }
    out << "<polyline fill=\"none\" stroke=\"" << color << "\" stroke-width=\"2\""
        << (*dash ? std::string(" stroke-dasharray=\"") + dash + "\"" : std::string())
        << " points=\"" << points.str() << "\"/>\n"
        << markers.str();
    const double ly = top + 14 + 24.0 * static_cast<double>(index);
    const double lx = left + plot_w + 18;
    out << "<line x1=\"" << Num(lx) << "\" y1=\"" << Num(ly) << "\" x2=\"" << Num(lx + 34)
        << "\" y2=\"" << Num(ly) << "\" stroke=\"" << color << "\" stroke-width=\"2\""
        << (*dash ? std::string(" stroke-dasharray=\"") + dash + "\"" : std::string()) << "/>\n"
        << Marker(shape, lx + 17, ly, color) << "<text x=\"" << Num(lx + 42) << "\" y=\""
        << Num(ly + 4.5) << "\">" << XmlEscape(s.label) << "</text>\n";
  }
  out << "</svg>\n";
  return out.str();
}

}  // namespace handeye
