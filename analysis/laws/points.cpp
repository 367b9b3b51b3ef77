#include "laws/points.hpp"

#include <cmath>
#include <map>

#include "core/error.hpp"
#include "core/text_io.hpp"
#include "profiles/profile_io.hpp"

namespace densus::analysis {

std::vector<Point> PointSet::homogeneous() const {
  std::vector<Point> out;
  for (const auto& p : points)
    if (p.homogeneous) out.push_back(p);
  return out;
}

std::vector<Point> PointSet::inhomogeneous() const {
  std::vector<Point> out;
  for (const auto& p : points)
    if (!p.homogeneous) out.push_back(p);
  return out;
}

namespace {
bool usable(const Point& p) {
  return std::isfinite(p.phi) && std::isfinite(p.J) && std::isfinite(p.mu) &&
         std::isfinite(p.theta) && p.J > 0 && p.theta > 0 && p.mu > 0 && p.phi > 0;
}
bool has_err(const Point& p) {
  return p.J_err > 0 && p.mu_err > 0 && p.theta_err > 0 && p.phi_err > 0 &&
         std::isfinite(p.J_err + p.mu_err + p.theta_err + p.phi_err);
}

bool ends_with(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}
}  // namespace

namespace {

// The points of the inputs as they are read: the usable ones kept (|mu|), the others counted.
struct PointCollector {
  PointSet out;
  std::size_t dropped = 0;
  bool all_err = true;
  int homogeneous_set = -1;  // all homogeneous runs of profile files form one set

  void push(Point p) {
    p.mu = std::abs(p.mu);
    if (!usable(p)) {
      ++dropped;
      return;
    }
    all_err = all_err && has_err(p);
    out.points.push_back(p);
  }

  // the index of the set named label, added where new
  int set_of(std::map<std::string, int>& sets, const std::string& label) {
    auto it = sets.find(label);
    if (it == sets.end()) {
      it = sets.emplace(label, static_cast<int>(out.set_names.size())).first;
      out.set_names.push_back(label);
    }
    return it->second;
  }
};

// The kind column of a CSV row: H or IH.
bool homogeneous_kind(const std::string& file, std::size_t r, const std::string& k) {
  if (k == "H" || k == "h" || k == "homogeneous") return true;
  if (k == "IH" || k == "ih" || k == "inhomogeneous") return false;
  throw InputError(file + ": row " + std::to_string(r + 2) + ": kind '" + k +
                   "' is not one of H, IH, homogeneous, inhomogeneous");
}

void csv_points(const std::string& file, PointCollector& col) {
  const auto t = read_csv(file);
  const int c_phi = t.column("phi"), c_j = t.column("J"), c_mu = t.column("mu"),
            c_th = t.column("Theta_s");
  if (c_phi < 0 || c_j < 0 || c_mu < 0 || c_th < 0)
    throw InputError(file +
                     ": CSV needs columns phi, J, mu, Theta_s (optional: *_err, "
                     "kind, set)");
  const int e_phi = t.column("phi_err"), e_j = t.column("J_err"), e_mu = t.column("mu_err"),
            e_th = t.column("Theta_s_err"), c_kind = t.column("kind"), c_set = t.column("set");
  std::map<std::string, int> sets;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    Point p;
    p.phi = t.number(r, c_phi);
    p.J = t.number(r, c_j);
    p.mu = t.number(r, c_mu);
    p.theta = t.number(r, c_th);
    p.phi_err = e_phi >= 0 ? t.number(r, e_phi) : 0;
    p.J_err = e_j >= 0 ? t.number(r, e_j) : 0;
    p.mu_err = e_mu >= 0 ? t.number(r, e_mu) : 0;
    p.theta_err = e_th >= 0 ? t.number(r, e_th) : 0;
    if (c_kind >= 0)
      p.homogeneous = homogeneous_kind(file, r, t.rows[r][static_cast<std::size_t>(c_kind)]);
    const std::string label = file + ":" +
                              (c_set >= 0 ? t.rows[r][static_cast<std::size_t>(c_set)]
                                          : (p.homogeneous ? std::string("H") : std::string("IH")));
    p.set = col.set_of(sets, label);
    col.push(p);
  }
}

// A homogeneous run: one point, its box averages.
void homogeneous_point(const ProfileResult& r, PointCollector& col) {
  if (col.homogeneous_set < 0) {
    col.homogeneous_set = static_cast<int>(col.out.set_names.size());
    col.out.set_names.push_back("homogeneous");
  }
  Point p;
  p.phi = r.box.phi;
  p.J = r.box.J;
  p.J_err = r.box.J_err;
  p.mu = r.box.mu;
  p.mu_err = r.box.mu_err;
  p.theta = r.box.theta;
  p.theta_err = r.box.theta_err;
  p.homogeneous = true;
  p.set = col.homogeneous_set;
  // phi of a volume-imposed run is exact: give it a tiny error so weighted fits accept
  // it; under pressure control it is measured, with its block-average error
  p.phi_err = r.box.phi_err > 0 ? r.box.phi_err : 1e-6;
  col.push(p);
}

// An inhomogeneous run: one point per bin, a set of its own.
void bin_points(const std::string& file, const ProfileResult& r, PhiEstimator est,
                PointCollector& col) {
  const int set = static_cast<int>(col.out.set_names.size());
  col.out.set_names.push_back(file);
  col.out.drag_length_runs.push_back(file);
  col.out.drag_length.push_back(r.drag_length);
  const Column& phi = est == PhiEstimator::overlap ? r.phi_overlap : r.phi;
  for (std::size_t b = 0; b < r.y.size(); ++b) {
    Point p;
    p.phi = phi.value[b];
    p.phi_err = phi.error[b];
    p.J = r.J.value[b];
    p.J_err = r.J.error[b];
    p.mu = r.mu.value[b];
    p.mu_err = r.mu.error[b];
    p.theta = r.theta.value[b];
    p.theta_err = r.theta.error[b];
    p.homogeneous = false;
    p.set = set;
    p.y = r.y[b];
    col.push(p);
  }
}

}  // namespace

PointSet load_points(const std::vector<std::string>& files, PhiEstimator est,
                     std::size_t* dropped) {
  if (files.empty()) throw InputError("no input files given");
  PointCollector col;
  for (const auto& file : files) {
    if (ends_with(file, ".csv")) {
      csv_points(file, col);
      continue;
    }
    ProfileResult r;
    ProfileRunInfo info;
    read_profiles_h5(file, r, info);
    if (info.homogeneous)
      homogeneous_point(r, col);
    else
      bin_points(file, r, est, col);
  }
  if (col.out.points.empty())
    throw InputError(
        "no usable state points in the inputs (all had J, Theta_s or mu <= 0 "
        "or non-finite)");
  col.out.has_errors = col.all_err;
  if (dropped) *dropped = col.dropped;
  return col.out;
}

void write_points_csv(const std::string& filename, const std::vector<Point>& pts) {
  std::vector<std::vector<double>> c(10);
  for (const auto& p : pts) {
    const double v[10] = {p.phi,
                          p.J,
                          p.mu,
                          p.theta,
                          p.phi_err,
                          p.J_err,
                          p.mu_err,
                          p.theta_err,
                          p.homogeneous ? 1.0 : 0.0,
                          static_cast<double>(p.set)};
    for (std::size_t k = 0; k < 10; ++k) c[k].push_back(v[k]);
  }
  write_csv(filename,
            {"phi", "J", "mu", "Theta_s", "phi_err", "J_err", "mu_err", "Theta_s_err",
             "homogeneous", "set"},
            c);
}

}  // namespace densus::analysis
