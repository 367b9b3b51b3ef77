// State points (phi, J, mu, Theta_s) gathered from profile files or CSV tables: the input of
// `fit` and `collapse`. A homogeneous run gives one point (its whole-box values); an
// inhomogeneous run gives one point per bin. mu is taken as |sigma_xy|/P (the paper's mu*
// sign convention makes it positive wherever the flow is sheared one way or the other).
#pragma once

#include <string>
#include <vector>

namespace densus::analysis {

enum class PhiEstimator { centre, overlap };

struct Point {
  double phi = 0, J = 0, mu = 0, theta = 0;
  double phi_err = 0, J_err = 0, mu_err = 0, theta_err = 0;
  bool homogeneous = true;
  int set = 0;   // data set (run); homogeneous points of one input share a set
  double y = 0;  // bin centre (inhomogeneous)
};

struct PointSet {
  std::vector<Point> points;
  std::vector<std::string> set_names;
  bool has_errors = false;  // every point carries finite, positive errors
  // the momentum-balance length of each inhomogeneous profile file read (drag_length.hpp),
  // NaN where the file does not record it; CSV tables and homogeneous runs add none
  std::vector<std::string> drag_length_runs;
  std::vector<double> drag_length;
  std::vector<Point> homogeneous() const;
  std::vector<Point> inhomogeneous() const;
};

// CSV columns (header, any order, case-insensitive): phi, J, mu, Theta_s; optional phi_err,
// J_err, mu_err, Theta_s_err, kind (H/IH or homogeneous/inhomogeneous), set (label).
// Profile files: see profile_io.hpp. Points with J <= 0, Theta_s <= 0, mu == 0 or non-finite
// values are dropped (their logs are undefined); `dropped` counts them.
PointSet load_points(const std::vector<std::string>& files, PhiEstimator phi,
                     std::size_t* dropped = nullptr);

void write_points_csv(const std::string& filename, const std::vector<Point>& pts);

}  // namespace densus::analysis
