#include "output/plot_gnuplot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "core/error.hpp"
#include "core/text_io.hpp"

namespace densus::analysis {

std::vector<double> logspace(double lo, double hi, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i)
    v[i] = std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * static_cast<double>(i) /
                                       static_cast<double>(n - 1));
  return v;
}

std::vector<double> linspace(double lo, double hi, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i)
    v[i] = lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n - 1);
  return v;
}

namespace {
const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                          "#17becf", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22"};
const int kPoints[] = {6, 4, 8, 10, 12, 14, 1, 2, 3};

std::string quote(const std::string& s) {
  if (s.find('\n') != std::string::npos) {
    // gnuplot breaks lines only in double-quoted strings (\n); escape what they interpret
    std::string o = "\"";
    for (char c : s) {
      if (c == '\n')
        o += "\\n";
      else if (c == '"' || c == '\\')
        o += std::string("\\") + c;
      else
        o += c;
    }
    return o + "\"";
  }
  std::string o = "'";
  for (char c : s) {
    if (c == '\'')
      o += "''";
    else
      o += c;
  }
  return o + "'";
}

std::string style_of(const PlotSeries& s, bool with_err) {
  std::ostringstream o;
  const int k = s.index;
  switch (s.style) {
    case SeriesStyle::homogeneous:
      o << (with_err ? "with yerrorbars" : "with points") << " pt 7 ps " << 0.9 * s.point_scale
        << " lc rgb '#000000'";
      break;
    case SeriesStyle::inhomogeneous:
      o << (with_err ? "with yerrorbars" : "with points") << " pt " << kPoints[k % 9] << " ps "
        << 0.7 * s.point_scale << " lc rgb '" << kColours[k % 10] << "'";
      break;
    case SeriesStyle::fit:
      o << "with lines lw 2 dt " << 1 + k % 4 << " lc rgb '#000000'";
      break;
    case SeriesStyle::prediction:
      o << "with lines lw 2.5 lc rgb '#2ca02c'";
      break;
    case SeriesStyle::band:  // not red: the measured points are
      o << "with lines lw 1.2 dt 2 lc rgb '#2ca02c'";
      break;
    case SeriesStyle::measured:
      o << (with_err ? "with yerrorbars" : "with points") << " pt 7 ps " << 0.6 * s.point_scale
        << " lc rgb '#d62728'";
      break;
    case SeriesStyle::line:
      o << "with linespoints lw 1.5 pt 7 ps 0.4 lc rgb '" << kColours[k % 10] << "'";
      break;
    case SeriesStyle::trace:  // many samples: a thin line without symbols
      o << "with lines lw 0.8 lc rgb '" << kColours[k % 10] << "'";
      break;
  }
  return o.str();
}

bool usable(double x, double y, bool logx, bool logy) {
  return std::isfinite(x) && std::isfinite(y) && (!logx || x > 0) && (!logy || y > 0);
}
// Legends go below the panel, under the x label. gnuplot 5.4's automatic bottom margin
// for `set key below` is too small when the labels use their own fonts, so the legend
// covered the x label: the margin is reserved here, the same in every panel of a row so
// that the panels of a row stay aligned.
struct KeyLayout {
  std::vector<int> columns;   // per panel
  std::vector<int> row_rows;  // per row of panels: the most legend rows of its panels
};

KeyLayout key_layout(const Figure& fig, int cols, int rows) {
  const std::size_t ncols = static_cast<std::size_t>(cols);
  std::vector<int> key_rows(fig.panels.size(), 0);
  KeyLayout k;
  k.columns.assign(fig.panels.size(), 1);
  for (std::size_t i = 0; i < fig.panels.size(); ++i) {
    std::size_t n = 0, longest = 0;
    for (const auto& s : fig.panels[i].series)
      if (!s.title.empty()) {
        ++n;
        longest = std::max(longest, s.title.size());
      }
    if (n == 0) continue;
    // characters of the key font across the panel (conservative), entry = sample + title
    const double across = fig.panel_width * 15.0 - 8.0;
    const int fit = static_cast<int>(across / (static_cast<double>(longest) + 6.0));
    k.columns[i] = std::clamp(fit, 1, 3);
    key_rows[i] = static_cast<int>((n + static_cast<std::size_t>(k.columns[i]) - 1) /
                                   static_cast<std::size_t>(k.columns[i]));
  }
  k.row_rows.assign(static_cast<std::size_t>(rows), 0);
  for (std::size_t i = 0; i < fig.panels.size(); ++i)
    k.row_rows[i / ncols] = std::max(k.row_rows[i / ncols], key_rows[i]);
  return k;
}

// The panel's frame, key, labels, ranges, axes and guide lines.
void write_panel_settings(std::ostream& gp, const Panel& panel, int key_cols, int key_rows) {
  gp << "reset\nset border lw 1.2\nset tics nomirror out scale 0.6\nset mxtics\nset mytics\n"
     << "set key below horizontal Left reverse samplen 1.5 spacing 1.0 @FK nobox maxcols "
     << key_cols << "\n"
     << "set grid xtics ytics lc rgb '#dddddd' lw 0.5\n";
  // bottom margin in characters of the terminal font: tic labels and x label (4), then
  // one line of the (smaller) key font per legend row
  if (key_rows > 0) gp << "set bmargin " << format_number(4.0 + 0.8 * key_rows) << "\n";
  gp << "set title " << quote(panel.title) << " @FL\n";
  gp << "set xlabel " << quote(panel.xlabel) << " @FL\nset ylabel " << quote(panel.ylabel)
     << " @FL\n";
  gp << "set tics @FS\n";
  if (std::isfinite(panel.ymin) && std::isfinite(panel.ymax))
    gp << "set yrange [" << format_number(panel.ymin) << ":" << format_number(panel.ymax) << "]\n";
  if (std::isfinite(panel.xmin) && std::isfinite(panel.xmax))
    gp << "set xrange [" << format_number(panel.xmin) << ":" << format_number(panel.xmax) << "]\n";
  if (std::isfinite(panel.xtics) && panel.xtics > 0 && !panel.logx)
    gp << "set xtics " << format_number(panel.xtics) << "\n";
  if (panel.logx) gp << "set logscale x\nset format x '10^{%T}'\n";
  if (panel.logy) gp << "set logscale y\nset format y '10^{%T}'\n";
  for (double v : panel.vlines) {
    gp << "set arrow from " << format_number(v) << ", graph 0 to " << format_number(v)
       << ", graph 1 nohead dt 2 lc rgb '#888888'\n";
  }
}

// The series' usable points as data blocks (one per series that has any, numbered on from
// `block`) and the plot command that draws them.
void write_panel_plot(std::ostream& gp, std::ostream& data, const Panel& panel,
                      const std::string& dat_name, int& block) {
  std::ostringstream plot;
  bool any = false;
  for (const auto& s : panel.series) {
    std::ostringstream blk;
    std::size_t n = 0;
    const bool with_err = !s.yerr.empty();
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!usable(s.x[i], s.y[i], panel.logx, panel.logy)) continue;
      blk << format_number(s.x[i]) << " " << format_number(s.y[i]);
      if (with_err) {
        double e = std::isfinite(s.yerr[i]) ? s.yerr[i] : 0.0;
        if (panel.logy) e = std::min(e, 0.95 * s.y[i]);  // keep the bar's lower end positive
        blk << " " << format_number(e);
      }
      blk << "\n";
      ++n;
    }
    if (n == 0) continue;
    data << "# " << s.title << "\n" << blk.str() << "\n\n";
    plot << (any ? ", \\\n     " : "plot ") << quote(dat_name) << " index " << block << " using 1:2"
         << (with_err ? ":3" : "") << " " << style_of(s, with_err) << " title "
         << (s.title.empty() ? "''" : quote(s.title)) << " noenhanced";
    ++block;
    any = true;
  }
  if (!any) {
    // gnuplot refuses `plot NaN` ("all points y value undefined"): draw an out-of-range
    // constant on fixed linear axes instead, so that one empty panel (a quantity that is
    // NaN in every bin of a real run) does not cost the whole figure.
    gp << "set label 1 'no data' at graph 0.5, graph 0.5 center\nunset logscale\n"
       << "set format x '%g'\nset format y '%g'\nset xrange [0:1]\nset yrange [0:1]\n"
       << "plot -1 notitle\n";
  } else {
    gp << plot.str() << "\n";
  }
}

// The driver script of one terminal (png: 150 dpi raster, fonts and lines scaled from 72 dpi
// accordingly; svg), for a figure of w x h inches.
std::string terminal_driver(const std::string& term, double w, double h, const std::string& stem) {
  std::ostringstream drv;
  if (term == "png")
    drv << "set terminal pngcairo enhanced size " << static_cast<int>(w * 150) << ","
        << static_cast<int>(h * 150) << " font 'DejaVu Sans,20' linewidth 2.0\n"
        << "FT = \"font ',24'\"; FL = \"font ',20'\"; FK = \"font ',15'\"; FS = \"font ',17'\"\n";
  else
    drv << "set terminal svg enhanced size " << static_cast<int>(w * 96) << ","
        << static_cast<int>(h * 96) << " font 'DejaVu Sans,10' background '#ffffff'\n"
        << "FT = \"font ',12'\"; FL = \"font ',10'\"; FK = \"font ',7.5'\"; FS = \"font "
           "',8.5'\"\n";
  drv << "set output " << quote(stem + "." + term) << "\nload " << quote(stem + ".gp")
      << "\nunset output\n";
  return drv.str();
}

// Writes PREFIX.TERM.gp and runs gnuplot on it in the figure's folder.
void run_gnuplot(const std::string& prefix, const std::string& term, const std::string& driver) {
  const std::filesystem::path p(prefix);
  const std::string dir = p.has_parent_path() ? p.parent_path().string() : ".";
  const std::string stem = p.filename().string();
  const std::string drvfile = prefix + "." + term + ".gp";
  write_text(drvfile, driver);
  const std::string cmd = "cd " + quote(dir) + " && gnuplot " +
                          quote(std::filesystem::path(drvfile).filename().string()) + " > " +
                          quote(stem + "." + term + ".log") + " 2>&1";
  // quote() gives gnuplot-style quotes; they also work for the shell here (no ' in paths)
  if (std::system(cmd.c_str()) != 0)
    throw InputError("gnuplot failed for " + prefix + "." + term + " (see " + prefix + "." + term +
                     ".log; is gnuplot installed with the pngcairo and svg terminals?)");
  std::filesystem::remove(prefix + "." + term + ".log");
}
}  // namespace

std::vector<std::string> render(const Figure& fig, const std::string& prefix) {
  if (fig.panels.empty()) throw InputError("figure without panels: " + prefix);
  if (prefix.find('\'') != std::string::npos)
    throw InputError("figure path may not contain a single quote: " + prefix);
  const std::filesystem::path p(prefix);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  const std::string dat = prefix + ".dat", body = prefix + ".gp";
  const std::string dat_name = std::filesystem::path(dat).filename().string();
  std::ostringstream data, gp;
  int block = 0;
  const int cols = std::max(1, fig.columns);
  const int rows = static_cast<int>((fig.panels.size() + static_cast<std::size_t>(cols) - 1) /
                                    static_cast<std::size_t>(cols));
  gp << "# densus-analyze figure; data in " << dat_name << "\nset encoding utf8\n";
  gp << "set multiplot layout " << rows << "," << cols;
  // the font macros @FT, @FL, @FK, @FS are defined by the terminal driver script
  if (!fig.title.empty()) gp << " title " << quote(fig.title) << " @FT noenhanced";
  gp << "\n";
  const KeyLayout keys = key_layout(fig, cols, rows);
  for (std::size_t pi = 0; pi < fig.panels.size(); ++pi) {
    write_panel_settings(gp, fig.panels[pi], keys.columns[pi],
                         keys.row_rows[pi / static_cast<std::size_t>(cols)]);
    write_panel_plot(gp, data, fig.panels[pi], dat_name, block);
  }
  gp << "unset multiplot\n";
  write_text(dat, data.str());
  write_text(body, gp.str());
  const double w = fig.panel_width * cols, h = fig.panel_height * rows;
  std::vector<std::string> out;
  for (const char* term : {"png", "svg"}) {
    run_gnuplot(prefix, term, terminal_driver(term, w, h, p.filename().string()));
    out.push_back(prefix + "." + term);
  }
  return out;
}

}  // namespace densus::analysis
