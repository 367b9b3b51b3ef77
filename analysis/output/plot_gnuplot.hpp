// Figures through gnuplot: each Figure becomes <prefix>.dat (data blocks), <prefix>.gp (the
// plotting commands, terminal-independent) and, by running gnuplot, <prefix>.png (pngcairo)
// and <prefix>.svg. Styles are fixed here so that every figure of the report looks alike:
// homogeneous data black filled circles, inhomogeneous data coloured open symbols (one colour
// per run), fitted laws black lines, predictions green lines (their 68 % bands thin dashed
// green), measured profiles red points, time series (traces) thin lines.
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace densus::analysis {

enum class SeriesStyle { homogeneous, inhomogeneous, fit, prediction, band, measured, line, trace };

struct PlotSeries {
  std::string title;
  std::vector<double> x, y, yerr;  // yerr empty: no error bars
  SeriesStyle style = SeriesStyle::line;
  int index = 0;           // colour/symbol index among inhomogeneous sets or lines
  double point_scale = 1;  // symbol size relative to the style's
};

struct Panel {
  std::string title, xlabel, ylabel;
  bool logx = false, logy = false;
  std::vector<PlotSeries> series;
  std::vector<double> vlines;     // vertical guide lines (dashed grey)
  double ymin = NAN, ymax = NAN;  // fixed y range when both finite
  double xmin = NAN, xmax = NAN;  // fixed x range when both finite
  double xtics = NAN;             // x tic step (linear axis); NaN: gnuplot's choice
};

struct Figure {
  std::vector<Panel> panels;
  int columns = 2;
  double panel_width = 4.2, panel_height = 3.2;  // inches
  std::string title;                             // may hold '\n': a title of two lines
};

// Writes the data and script and runs gnuplot; throws InputError if gnuplot fails or is
// missing. Returns the image files written.
std::vector<std::string> render(const Figure& fig, const std::string& prefix);

// Log-spaced and linear grids for drawing curves.
std::vector<double> logspace(double lo, double hi, std::size_t n);
std::vector<double> linspace(double lo, double hi, std::size_t n);

}  // namespace densus::analysis
