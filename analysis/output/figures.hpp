// The report's figures (after the paper's Figs. 1–6), built as gnuplot Figures.
#pragma once

#include <string>
#include <vector>

#include "output/collapse_results.hpp"
#include "output/plot_gnuplot.hpp"
#include "output/prediction_results.hpp"
#include "predict/wall_balance.hpp"
#include "profiles/profiles.hpp"
#include "profiles/run_reader.hpp"

namespace densus::analysis {

Figure figure_profiles(const ProfileResult& r, const ProfileRunInfo& info);          // Figs. 1–2
Figure figure_laws(const std::vector<Point>& pts, const std::vector<LawFit>& fits);  // Figs. 3, 5
Figure figure_collapse(const CollapseOutput& c, bool optimum_weights);               // Figs. 4, 6
Figure figure_quality(const CollapseOutput& c);       // S(weight) scans with paper and optimum
Figure figure_prediction(const PredictionOutput& p);  // Fig. 7
// A run's box-averaged time series (/observables) against strain: mu, J, P and the contact
// number, each with its mean over the steady state (MSER-5 on P and mu, as `profiles`).
Figure figure_rheology(const RunReader& run);
// A wall-bounded run's x-momentum balance (`balance --plot`): sigma_xy across the gap against
// the walls' line tau_bottom - int f dy with the stresses on both walls, and the drag f.
Figure figure_wall_balance(const WallBalance& b);

}  // namespace densus::analysis
