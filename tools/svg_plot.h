// A minimal, dependency-free SVG line plot: series of (x, y) points drawn as polylines with
// markers, a linear x axis and a linear or base-10 logarithmic y axis, axis labels, title and
// legend. Used for the paper-reproduction figures; reusable for any small chart.
#pragma once

#include <string>
#include <vector>

namespace handeye {

struct PlotSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;  // same length as x; non-finite points are skipped
  std::string color;      // CSS colour; empty: taken from the default palette by series index
};

struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_y = true;
  // With log_y, values below this (including 0) are drawn at it, so exact results stay visible.
  double y_floor = 1e-17;
  int width = 820;
  int height = 500;
  std::vector<PlotSeries> series;

  // The complete SVG document (UTF-8), starting with "<svg".
  std::string ToSvg() const;
};

// Escapes &, <, >, " and ' for use in SVG text and attributes.
std::string XmlEscape(const std::string& text);

}  // namespace handeye
