// The x-momentum balance of a wall-bounded run against its walls (`balance --plot`).
#include <cmath>

#include "output/figure_parts.hpp"
#include "output/figures.hpp"

namespace densus::analysis {

using namespace figure_parts;

namespace {
// The bins of one wall region only (NaN elsewhere, which gnuplot leaves out).
std::vector<double> only(const std::vector<double>& v, const std::vector<int>& region, bool inner) {
  std::vector<double> out(v.size(), NAN);
  for (std::size_t k = 0; k < v.size(); ++k)
    if ((region[k] == 0) == inner) out[k] = v[k];
  return out;
}
}  // namespace

Figure figure_wall_balance(const WallBalance& b) {
  Figure f;
  f.columns = 2;
  f.panel_width = 4.6;
  f.panel_height = 4.0;
  f.title = "Momentum balance against the walls (" + b.flow +
            "): " + (b.closes ? "closes" : "does not close") + "\nz = " + fmt(b.z_bottom, 2) +
            " (bottom wall), " + fmt(b.z_top, 2) + " (top wall), " + fmt(b.z_drag, 2) +
            " (drag); l_d = " + fmt(b.drag_length, 4);
  Panel s;
  s.title = "(a) σ_{xy}: bins against the walls' τ_{bottom} − ∫ f dy";
  s.xlabel = "y / a";
  s.ylabel = "σ_{xy}";
  s.series.push_back(series("bins, interior", b.y, only(b.sigma_xy, b.region, true),
                            SeriesStyle::measured, 0, b.sigma_xy_err));
  s.series.push_back(series("bins near a wall (not used)", b.y, only(b.sigma_xy, b.region, false),
                            SeriesStyle::inhomogeneous, 2, b.sigma_xy_err));
  s.series.push_back(
      series("τ_bottom − ∫_0^y f dy (walls' observables)", b.y, b.walls_line, SeriesStyle::fit));
  // the stresses the walls took, at their planes: sigma_xy(y_bottom) = tau_bottom,
  // sigma_xy(y_top) = -tau_top
  PlotSeries walls =
      series("walls: τ_bottom, −τ_top", {b.y_bottom, b.y_top},
             {b.tau_bottom_walls.value, -b.tau_top_walls.value}, SeriesStyle::homogeneous, 0,
             {b.tau_bottom_walls.error, b.tau_top_walls.error});
  walls.point_scale = 1.6;
  s.series.push_back(walls);
  s.vlines = {b.y_bottom, b.y_top};
  Panel d;
  d.title = "(b) drag per volume f on the suspension";
  d.xlabel = "y / a";
  d.ylabel = "f";
  d.series.push_back(series("bins", b.y, b.drag, SeriesStyle::measured, 0, b.drag_err));
  d.vlines = s.vlines;
  f.panels = {s, d};
  return f;
}

}  // namespace densus::analysis
