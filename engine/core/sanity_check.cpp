#include "core/sanity_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/errors.hpp"
#include "core/scene.hpp"

namespace densus {

namespace {
bool finite(const Vec3& v) { return v.allFinite(); }

std::string vec(const Vec3& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}
}  // namespace

SanityCheck::SanityCheck(bool check_overlaps, double max_overlap, double stokes_factor)
    : check_overlaps_(check_overlaps), max_overlap_(max_overlap), stokes_factor_(stokes_factor) {
  require(std::isfinite(max_overlap) && max_overlap > 0 && max_overlap < 1, "max_overlap",
          max_overlap, "in (0, 1) (fraction of a')");
  require(std::isfinite(stokes_factor) && stokes_factor > 1, "stokes_factor", stokes_factor,
          "finite and > 1");
}

void SanityCheck::fail(const Scene& scene, const std::string& what,
                       const std::string& cause) const {
  std::ostringstream s;
  const TimeStepLimits lim = scene.time_step_limits();
  s << "blow-up at step " << scene.step() << " (t = " << scene.time() << "): " << what
    << "; likely cause: " << cause << " (dt = " << scene.dt() << ", stable limit " << lim.chosen()
    << ", " << lim.limiting() << "-limited)";
  throw BlowUp(s.str(), scene.step());
}

void SanityCheck::apply(Scene& scene) {
  const Particles& p = scene.particles;
  const Index n = p.size();
  const std::string dt_cause =
      "a time step above the stability limit (leave --dt to the automatic choice) or "
      "parameters outside the model's range";
  // Finite state. A NaN or infinity anywhere makes the sum non-finite, so the common case
  // is one vectorised pass; only then look for the first bad particle to report it.
  double sum = 0;
  for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k)
    sum += p.f[k].sum() + p.t[k].sum() + p.x[k].sum() + p.v[k].sum() + p.w[k].sum();
  if (!std::isfinite(sum))
    for (Index i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const char* bad = !finite(p.f[k])   ? "force"
                        : !finite(p.t[k]) ? "torque"
                        : !finite(p.x[k]) ? "position"
                        : !finite(p.v[k]) ? "velocity"
                        : !finite(p.w[k]) ? "angular velocity"
                                          : nullptr;
      if (bad)
        fail(scene,
             std::string("non-finite ") + bad + " on particle " + std::to_string(p.id[k]) +
                 " (position " + vec(p.x[k]) + ", force " + vec(p.f[k]) + ")",
             dt_cause);
    }
  // Particle Stokes number rho a |u - U| / eta against the nominal one of the flow; the
  // largest slip also bounds how fast any overlap can have grown since the last step.
  // Near jamming the velocity fluctuations grow as gammadot a J^(-1/2) (J = eta gammadot / P):
  // under an imposed stress (pressure control: J is imposed and may be 1e-4) the nominal rate
  // is gammadot max(1, J^(-1/2)) = max(gammadot, sqrt(gammadot P / eta)). The imposed stress,
  // not the step's own: a blowing-up step has a huge stress of its own.
  const double rate = scene.flow().max_shear_rate();
  double imposed = 0;
  for (const auto& e : scene.updaters) imposed = std::max(imposed, e->imposed_stress());
  const double nominal_rate = std::max(rate, std::sqrt(rate * imposed / scene.eta()));
  const double nominal = scene.rho() * nominal_rate / scene.eta();  // a = 1
  const double c = nominal > 0 ? scene.eta() * stokes_factor_ * nominal / scene.rho()
                               : std::numeric_limits<double>::infinity();  // slip x a limit
  double max_slip2 = 0, a_max = 0;
  for (Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double slip2 = (p.v[k] - scene.flow().velocity(p.x[k])).squaredNorm();
    max_slip2 = std::max(max_slip2, slip2);
    a_max = std::max(a_max, p.radius[k]);
    if (slip2 * p.radius[k] * p.radius[k] <= c * c) continue;
    const double st = scene.rho() * p.radius[k] * std::sqrt(slip2) / scene.eta();
    std::ostringstream s;
    s << "particle " << p.id[k] << " has Stokes number " << st << " = " << st / nominal
      << " x the run's St = " << nominal << " (limit " << stokes_factor_ << " x)";
    fail(scene, s.str(),
         "an inertial blow-up: " + dt_cause +
             "; or a shear rate too high for the rate-independent regime (St < 0.01)");
  }
  // Overlaps. The last drift moved two particles apart or together by at most
  // dt (|u_i - U_i| + |u_j - U_j| + |U_i - U_j|) <= dt (2 max slip + 2 a_max max shear rate)
  // (p.v holds the drift velocity): the scene's neighbour list is scanned only once that bound,
  // summed since the last scan (x2 for rigid bodies' rotation), may have used up the
  // smallest distance to the limit then. Exact detection within the step, at a fraction of
  // the cost of a scan every step.
  if (check_overlaps_) {
    budget_ -= 2 * scene.dt() * (2 * std::sqrt(max_slip2) + 2 * a_max * rate);
    if (budget_ <= 0) scan_overlaps(scene, dt_cause);
  }
}

void SanityCheck::scan_overlaps(const Scene& scene, const std::string& dt_cause) {
  const Particles& p = scene.particles;
  const auto& nl = scene.pair_state().list();
  const auto& off = nl.offsets();
  const auto& partners = nl.partners();
  double a_min = std::numeric_limits<double>::infinity();
  for (double a : p.radius) a_min = std::min(a_min, a);
  // Pairs outside the list are farther than the cut-off: their budget exceeds max_overlap a'.
  double budget = max_overlap_ * a_min;
  for (Index i = 0; i + 1 < static_cast<Index>(off.size()); ++i) {
    const auto ii = static_cast<std::size_t>(i);
    const double ai = p.radius[ii];
    for (std::int64_t k = off[ii]; k < off[ii + 1]; ++k) {
      const auto j = static_cast<std::size_t>(partners[static_cast<std::size_t>(k)]);
      Vec3 d = p.x[j] - p.x[ii];
      scene.box.minimum_image(d);
      const double aj = p.radius[j];
      const double ap = std::min(ai, aj);
      const double closest = ai + aj - max_overlap_ * ap;  // > 0: max_overlap < 1
      const double r = d.norm();
      budget = std::min(budget, r - closest);
      if (r >= closest) continue;
      std::ostringstream s;
      s << "pair (" << p.id[static_cast<std::size_t>(i)] << ", "
        << p.id[static_cast<std::size_t>(j)] << ") overlaps by " << (ai + aj - r) / ap
        << " a' (limit " << max_overlap_ << " a')";
      fail(scene, s.str(),
           dt_cause +
               ", or contacts too soft for the stress (raise k_n or lower the "
               "shear rate)");
    }
  }
  budget_ = budget;
  ++scans_;
}

}  // namespace densus
