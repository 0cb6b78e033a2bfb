#include "tools/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <sstream>
#include <string>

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

// The value drawn on the y axis: log10 of y on a log axis (floored, so 0 stays visible), else y.
double AxisY(const LinePlot& plot, double y) {
  return plot.log_y ? std::log10(std::max(y, plot.y_floor)) : y;
}

// The plot area in pixels and what it shows: x linear over [x_min, x_max] with ticks every
// x_step from x_first; y (AxisY of the value) over [y_lo, y_hi] with ticks every y_step.
struct Axes {
  double x_min, x_max, x_step, x_first;
  double y_lo, y_hi, y_step;
  double left, top, plot_w, plot_h;  // pixels

  double Px(double x) const { return left + (x - x_min) / (x_max - x_min) * plot_w; }
  double Py(double v) const { return top + (y_hi - v) / (y_hi - y_lo) * plot_h; }
};

// Ranges of the finite points, in axis units; a unit square when there are none, and a
// two-unit-wide x range when all x are equal.
struct DataRange {
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  double y_min = x_min, y_max = -x_min;
};

DataRange RangeOf(const LinePlot& plot) {
  DataRange r;
  for (const PlotSeries& s : plot.series) {
    for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      r.x_min = std::min(r.x_min, s.x[k]);
      r.x_max = std::max(r.x_max, s.x[k]);
      r.y_min = std::min(r.y_min, AxisY(plot, s.y[k]));
      r.y_max = std::max(r.y_max, AxisY(plot, s.y[k]));
    }
  }
  if (!std::isfinite(r.x_min)) r.x_min = 0.0, r.x_max = 1.0, r.y_min = 0.0, r.y_max = 1.0;
  if (r.x_max - r.x_min < 1e-12) r.x_min -= 1.0, r.x_max += 1.0;
  return r;
}

// Y axis: whole decades on a log axis, 1-2-5 ticks on a linear one; x: 1-2-5 ticks.
Axes AxesFor(const LinePlot& plot) {
  DataRange r = RangeOf(plot);
  Axes a{};
  if (plot.log_y) {
    a.y_lo = std::floor(r.y_min);
    a.y_hi = std::ceil(r.y_max);
    if (a.y_hi - a.y_lo < 1.0) a.y_hi = a.y_lo + 1.0;
    a.y_step = std::ceil((a.y_hi - a.y_lo) / 10.0);
  } else {
    if (r.y_max - r.y_min < 1e-300) r.y_min -= 1.0, r.y_max += 1.0;
    a.y_step = NiceStep(r.y_max - r.y_min, 6);
    a.y_lo = std::floor(r.y_min / a.y_step) * a.y_step;
    a.y_hi = std::ceil(r.y_max / a.y_step) * a.y_step;
  }
  a.x_min = r.x_min;
  a.x_max = r.x_max;
  a.x_step = std::max(NiceStep(r.x_max - r.x_min, 9), 1e-300);
  a.x_first = std::ceil(r.x_min / a.x_step - 1e-9) * a.x_step;
  a.left = kMarginLeft;
  a.top = kMarginTop;
  a.plot_w = plot.width - kMarginLeft - kMarginRight;
  a.plot_h = plot.height - kMarginTop - kMarginBottom;
  return a;
}

// The document's opening tag, white background and title.
void WriteHeader(std::ostream& out, const LinePlot& plot, const Axes& a) {
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << plot.width << "\" height=\""
      << plot.height << "\" viewBox=\"0 0 " << plot.width << " " << plot.height
      << "\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"13\">\n";
  out << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  out << "<text x=\"" << Num(a.left + a.plot_w / 2) << "\" y=\"28\" text-anchor=\"middle\" "
      << "font-size=\"16\" font-weight=\"bold\">" << XmlEscape(plot.title) << "</text>\n";
}

// A horizontal grid line across the plot area at axis value v.
void WriteHorizontalLine(std::ostream& out, const Axes& a, double v) {
  out << "<line x1=\"" << Num(a.left) << "\" y1=\"" << Num(a.Py(v)) << "\" x2=\""
      << Num(a.left + a.plot_w) << "\" y2=\"" << Num(a.Py(v)) << "\"/>\n";
}

// Grid lines at the ticks; on a log axis of at most four decades, fainter minor lines at
// 2..9 x 10^k.
void WriteGrid(std::ostream& out, const LinePlot& plot, const Axes& a) {
  out << "<g stroke=\"#dddddd\" stroke-width=\"1\">\n";
  for (double v = a.y_lo; v <= a.y_hi + 1e-9 * a.y_step; v += a.y_step) {
    WriteHorizontalLine(out, a, v);
  }
  if (plot.log_y && a.y_step == 1.0 && a.y_hi - a.y_lo <= 4.0) {
    out << "</g>\n<g stroke=\"#f0f0f0\" stroke-width=\"1\">\n";
    for (double decade = a.y_lo; decade < a.y_hi; decade += 1.0) {
      for (int m = 2; m <= 9; ++m) {
        WriteHorizontalLine(out, a, decade + std::log10(static_cast<double>(m)));
      }
    }
    out << "</g>\n<g stroke=\"#dddddd\" stroke-width=\"1\">\n";
  }
  for (double v = a.x_first; v <= a.x_max + 1e-9 * a.x_step; v += a.x_step) {
    out << "<line x1=\"" << Num(a.Px(v)) << "\" y1=\"" << Num(a.top) << "\" x2=\"" << Num(a.Px(v))
        << "\" y2=\"" << Num(a.top + a.plot_h) << "\"/>\n";
  }
  out << "</g>\n";
}

// The tick labels (1e<k> on a log axis), the frame of the plot area and the axis labels.
void WriteAxes(std::ostream& out, const LinePlot& plot, const Axes& a) {
  out << "<g fill=\"#222222\">\n";
  for (double v = a.y_lo; v <= a.y_hi + 1e-9 * a.y_step; v += a.y_step) {
    const std::string label = plot.log_y ? "1e" + TickLabel(std::round(v)) : TickLabel(v);
    out << "<text x=\"" << Num(a.left - 8) << "\" y=\"" << Num(a.Py(v) + 4.5)
        << "\" text-anchor=\"end\">" << XmlEscape(label) << "</text>\n";
  }
  for (double v = a.x_first; v <= a.x_max + 1e-9 * a.x_step; v += a.x_step) {
    out << "<text x=\"" << Num(a.Px(v)) << "\" y=\"" << Num(a.top + a.plot_h + 20)
        << "\" text-anchor=\"middle\">" << TickLabel(v) << "</text>\n";
  }
  out << "</g>\n";
  out << "<rect x=\"" << Num(a.left) << "\" y=\"" << Num(a.top) << "\" width=\"" << Num(a.plot_w)
      << "\" height=\"" << Num(a.plot_h) << "\" fill=\"none\" stroke=\"#444444\"/>\n";
  out << "<text x=\"" << Num(a.left + a.plot_w / 2) << "\" y=\"" << plot.height - 16
      << "\" text-anchor=\"middle\" font-size=\"14\">" << XmlEscape(plot.x_label) << "</text>\n";
  out << "<text transform=\"translate(22," << Num(a.top + a.plot_h / 2)
      << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"14\">" << XmlEscape(plot.y_label)
      << (plot.log_y ? " (log scale)" : "") << "</text>\n";
}

// How series `index` is drawn: its colour (the palette's when it names none), marker shape and
// dash pattern (empty: solid).
struct SeriesStyle {
  std::string color;
  int shape;
  const char* dash;

  // The stroke-dasharray attribute with a leading space, or nothing for a solid line.
  std::string DashAttribute() const {
    return *dash ? std::string(" stroke-dasharray=\"") + dash + "\"" : std::string();
  }
};

SeriesStyle StyleFor(const PlotSeries& s, std::size_t index) {
  return {s.color.empty() ? kPalette[index % std::size(kPalette)] : s.color,
          static_cast<int>(index), kDashes[index % std::size(kDashes)]};
}

// One series: a polyline through its finite points, then a marker on each.
void WriteSeries(std::ostream& out, const LinePlot& plot, const Axes& a, const PlotSeries& s,
                 const SeriesStyle& style) {
  std::ostringstream points, markers;
  for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
    if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
    const double cx = a.Px(s.x[k]), cy = a.Py(AxisY(plot, s.y[k]));
    points << (points.tellp() > 0 ? " " : "") << Num(cx) << "," << Num(cy);
    markers << Marker(style.shape, cx, cy, style.color);
  }
  out << "<polyline fill=\"none\" stroke=\"" << style.color << "\" stroke-width=\"2\""
      << style.DashAttribute() << " points=\"" << points.str() << "\"/>\n"
      << markers.str();
}

// The legend entry of series `index`, right of the plot area: a line sample with its marker,
// then the label.
void WriteLegendEntry(std::ostream& out, const Axes& a, const PlotSeries& s, std::size_t index,
                      const SeriesStyle& style) {
  const double ly = a.top + 14 + 24.0 * static_cast<double>(index);
  const double lx = a.left + a.plot_w + 18;
  out << "<line x1=\"" << Num(lx) << "\" y1=\"" << Num(ly) << "\" x2=\"" << Num(lx + 34)
      << "\" y2=\"" << Num(ly) << "\" stroke=\"" << style.color << "\" stroke-width=\"2\""
      << style.DashAttribute() << "/>\n"
      << Marker(style.shape, lx + 17, ly, style.color) << "<text x=\"" << Num(lx + 42) << "\" y=\""
      << Num(ly + 4.5) << "\">" << XmlEscape(s.label) << "</text>\n";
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
  const Axes axes = AxesFor(*this);
  std::ostringstream out;
  WriteHeader(out, *this, axes);
  WriteGrid(out, *this, axes);
  WriteAxes(out, *this, axes);
  for (std::size_t index = 0; index < series.size(); ++index) {
    const SeriesStyle style = StyleFor(series[index], index);
    WriteSeries(out, *this, axes, series[index], style);
    WriteLegendEntry(out, axes, series[index], index, style);
  }
  out << "</svg>\n";
  return out.str();
}

}  // namespace handeye
