#include "profiles/profile_sums.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "profiles/profile_steps.hpp"

namespace densus::analysis {

namespace {

constexpr const char* kGroup = "observables/profile_sums";

// The complete samples of a series: a writer killed inside an append leaves its datasets of
// unequal lengths.
std::vector<double> series_times(const h5::Group& g, const std::string& name) {
  const auto ts = h5::TimeSeries::open(g, name);
  return ts.time().read_rows<double>(0, ts.samples());
}

}  // namespace

ProfileSums::ProfileSums(const RunReader& run) : run_(run) {
  if (!run.has_profile_sums()) throw InputError(run.filename() + ": /" + kGroup + " missing");
  const auto g = run.file().root().open_group(kGroup);
  for (const char* a : {"nbins", "delta", "box"})
    if (!g.has_attr(a))
      throw InputError(run.filename() + ": /" + std::string(kGroup) + "@" + a + " missing");
  nbins_ = static_cast<std::size_t>(g.attr_int("nbins"));
  delta_ = g.attr_double("delta");
  const auto b = g.attr_doubles("box");
  if (b.size() != 3 || nbins_ < 1)
    throw InputError(run.filename() + ": /" + std::string(kGroup) + "@box or @nbins invalid");
  std::copy(b.begin(), b.end(), box_.begin());
  for (const char* set : {"spheres", "bodies"})
    if (g.exists(set)) sets_.push_back(set);
  // every series of a sample is appended before the next: the shortest one says how many
  // samples are complete
  times_ = series_times(g, "box_height");
  for (const auto& set : sets_)
    for (const char* s : {"bins", "box", "alone"}) {
      const auto t = series_times(g.open_group(set), s);
      if (t.size() < times_.size()) times_.resize(t.size());
    }
  heights_ = h5::TimeSeries::open(g, "box_height").value().read_rows<double>(0, times_.size());
  if (times_.empty())
    throw InputError(run.filename() + ": /" + std::string(kGroup) + " holds no sample");
}

bool ProfileSums::has_set(const std::string& set) const {
  return std::find(sets_.begin(), sets_.end(), set) != sets_.end();
}

Series ProfileSums::migration_amplitude() const {
  const auto ts =
      h5::TimeSeries::open(run_.file().root().open_group(kGroup), "migration_amplitude");
  const auto n = std::min<std::size_t>(times_.size(), ts.samples());
  return Series{std::vector<double>(times_.begin(), times_.begin() + static_cast<long>(n)),
                ts.value().read_rows<double>(0, n)};
}

void ProfileSums::read(const std::string& set, std::size_t k, std::vector<double>& bins,
                       std::vector<double>& box, double& alone) const {
  const auto g = run_.file().root().open_group(std::string(kGroup) + "/" + set);
  bins = h5::TimeSeries::open(g, "bins").value().read_rows<double>(k, 1);
  box = h5::TimeSeries::open(g, "box").value().read_rows<double>(k, 1);
  alone = h5::TimeSeries::open(g, "alone").value().read_rows<double>(k, 1).at(0);
  if (bins.size() != nbins_ * profile::kBinColumns || box.size() != profile::kBoxColumns)
    throw InputError(run_.filename() + ": /" + std::string(kGroup) + "/" + set +
                     " rows do not match @nbins and the column layout");
}

void merge_bins(std::vector<double>& bins, std::size_t nbins, std::size_t factor) {
  using namespace profile;
  const std::size_t nc = kBinColumns, out = nbins / factor;
  std::vector<double> m(out * nc, 0.0);
  for (std::size_t b = 0; b < nbins; ++b)
    for (std::size_t c = 0; c < nc; ++c) m[(b / factor) * nc + c] += bins[b * nc + c];
  // phi, phi_overlap and sigma are per bin volume: the merged bin's is the mean
  const double f = static_cast<double>(factor);
  for (std::size_t b = 0; b < out; ++b) {
    m[b * nc + kPhi] /= f;
    m[b * nc + kPhiOv] /= f;
    for (std::size_t q = 0; q < 9; ++q) m[b * nc + kSig + q] /= f;
  }
  bins = std::move(m);
}

namespace {

// The bin count asked for must be the stored one or a divisor of it (whole stored bins).
std::size_t merge_factor(const ProfileSums& sums, const ProfileOptions& opt, double ly) {
  const std::size_t want = bins_for_width(opt.bin_width, ly), have = sums.nbins();
  if (want == 0 || have % want != 0)
    throw InputError("--bin-width " + profile_steps::fmt_g(opt.bin_width) + " gives " +
                     std::to_string(want) + " bins, but the in-run sums have " +
                     std::to_string(have) + " bins of width " +
                     profile_steps::fmt_g(ly / static_cast<double>(have)) +
                     " (fixed by --profile-bin-width when the run was made): use a width whose "
                     "bin count divides " +
                     std::to_string(have) + ", or --source snapshots");
  return have / want;
}

}  // namespace

ProfileResult profiles_from_sums(const RunReader& run, const ProfileOptions& opt, ParticleMode mode,
                                 ProfileRunInfo& info) {
  using namespace profile_steps;
  const ProfileSums sums(run);
  require(std::isfinite(opt.delta) && opt.delta > 0 && 2 * opt.delta < sums.box()[1], "delta",
          opt.delta, "0 < delta < Ly/2");
  if (opt.delta_given && std::abs(opt.delta - sums.delta()) > 1e-12 * sums.delta())
    throw InputError("--delta " + fmt_g(opt.delta) +
                     " contradicts the in-run sums, whose du "
                     "window was fixed at delta " +
                     fmt_g(sums.delta()) +
                     " when the run was made (--profile-delta): give --delta " +
                     fmt_g(sums.delta()) + ", or --source snapshots");
  const std::string set = mode == ParticleMode::bodies ? "bodies" : "spheres";
  if (!sums.has_set(set))
    throw InputError(run.filename() + ": the in-run sums hold no " + set + " set");
  StartInputs in;
  in.frames = "the in-run sums";
  in.migration = [&] { return sums.migration_amplitude(); };
  in.box_pressure_mu = [&](std::vector<double>& t, std::vector<double>& pv,
                           std::vector<double>& mv) {
    t = sums.times();
    std::vector<double> bins, box;
    double alone = 0;
    for (std::size_t k = 0; k < sums.samples(); ++k) {
      sums.read("spheres", k, bins, box, alone);
      const double* s = &box[profile::kBoxSig];
      const double P = -(s[0] + s[4] + s[8]) / 3;
      pv.push_back(P);
      mv.push_back(P != 0 ? s[1] / P : 0.0);
    }
  };
  steady_start(run, opt, in, info);
  const auto chosen = window_frames(sums.times(), opt, "in-run sample", info);
  info.n_snapshots_in_file = run.n_snapshots();
  auto box = sums.box();
  if (run.dynamic_box()) {
    // each sample was binned in its own box height (bins: the same fractions of the box)
    double sum = 0;
    for (std::size_t k : chosen) sum += sums.box_height(k);
    box[1] = sum / static_cast<double>(chosen.size());
    info.notes.push_back("pressure-imposed run: box height " + fmt_g(box[1]) +
                         " on average over the window; in-run sums binned in each sample's box");
    info.phi_bar = std::nan("");
  }
  const std::size_t factor = merge_factor(sums, opt, box[1]);
  const SlabGeometry g{box[0], box[1], box[2], sums.nbins() / factor};
  ProfileAccumulator acc(g, sums.delta());
  prepare(acc, run, g, opt);
  std::size_t records = mode == ParticleMode::bodies ? run.n_bodies() : run.n_particles();
  if (mode != ParticleMode::bodies && run.has_walls())  // the sampler skips wall particles
    records -= static_cast<std::size_t>(
        std::count_if(run.wall().begin(), run.wall().end(), [](std::int32_t w) { return w != 0; }));
  std::vector<double> bins, boxrow;
  double alone = 0;
  for (std::size_t k : chosen) {
    sums.read(set, k, bins, boxrow, alone);
    if (factor > 1) merge_bins(bins, sums.nbins(), factor);
    acc.add_sums(bins.data(), boxrow.data(), static_cast<std::size_t>(alone), records);
  }
  auto result = finish(acc, run, info, opt);
  std::vector<double> body_volume;
  if (mode != ParticleMode::spheres && run.n_snapshots() > 0) {
    Frame members;
    run.read(0, ParticleSet::spheres, members);
    std::vector<std::size_t> count;
    body_volume = profile::rod_union_volumes(members.position, run.radius(), run.body(),
                                             run.n_bodies(), run.box(), count);
  }
  const double a = run.parameters().number(params::find("radius_small"));
  result.drag_length = drag_length_of(run, body_volume, a);
  return result;
}

}  // namespace densus::analysis
