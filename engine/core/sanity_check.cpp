#include "core/sanity_check.hpp"

#include <cmath>
#include <sstream>

#include "core/errors.hpp"
#include "core/scene.hpp"
#include "forces/pair_forces.hpp"

namespace densus {

namespace {
bool finite(const Vec3& v) { return v.allFinite(); }

std::string vec(const Vec3& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}
}  // namespace

SanityCheck::SanityCheck(std::shared_ptr<const PairForces> pairs, double max_overlap,
                         double stokes_factor)
    : pairs_(std::move(pairs)), max_overlap_(max_overlap), stokes_factor_(stokes_factor) {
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
  // Finite state: the first bad particle is reported.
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
           std::string("non-finite ") + bad + " on particle " + std::to_string(i) + " (position " +
               vec(p.x[k]) + ", force " + vec(p.f[k]) + ")",
           dt_cause);
  }
  // Overlaps, over the pair loop's own list (pairs within the cut-off plus skin).
  if (pairs_) {
    const auto& nl = pairs_->neighbours();
    const auto& off = nl.offsets();
    const auto& partners = nl.partners();
    for (Index i = 0; i + 1 < static_cast<Index>(off.size()); ++i)
      for (std::int64_t k = off[static_cast<std::size_t>(i)];
           k < off[static_cast<std::size_t>(i) + 1]; ++k) {
        const auto j = static_cast<std::size_t>(partners[static_cast<std::size_t>(k)]);
        const auto ii = static_cast<std::size_t>(i);
        Vec3 d = p.x[j] - p.x[ii];
        scene.box.minimum_image(d);
        const double ap = std::min(p.radius[ii], p.radius[j]);
        const double overlap = p.radius[ii] + p.radius[j] - d.norm();
        if (overlap > max_overlap_ * ap) {
          std::ostringstream s;
          s << "pair (" << i << ", " << j << ") overlaps by " << overlap / ap << " a' (limit "
            << max_overlap_ << " a')";
          fail(scene, s.str(),
               dt_cause +
                   ", or contacts too soft for the stress (raise k_n or lower the "
                   "shear rate)");
        }
      }
  }
  // Particle Stokes number against the nominal one of the flow.
  const double rate = scene.flow().max_shear_rate();
  const double nominal = scene.rho() * rate / scene.eta();  // a = 1
  if (nominal > 0) {
    const double limit = stokes_factor_ * nominal;
    for (Index i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double slip = (p.v[k] - scene.flow().velocity(p.x[k])).norm();
      const double st = scene.rho() * p.radius[k] * slip / scene.eta();
      if (st > limit) {
        std::ostringstream s;
        s << "particle " << i << " has Stokes number " << st << " = " << st / nominal
          << " x the run's St = " << nominal << " (limit " << stokes_factor_ << " x)";
        fail(scene, s.str(),
             "an inertial blow-up: " + dt_cause +
                 "; or a shear rate too high for the "
                 "rate-independent regime (St < 0.01)");
      }
    }
  }
}

}  // namespace densus
