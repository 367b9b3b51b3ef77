#include "io/profile_sums_series.hpp"

#include <cmath>
#include <string>

#include "core/errors.hpp"
#include "core/scene.hpp"

namespace densus {

namespace {
const char* const kSumsGroup = "profile_sums";
const char* const kSetSeries[] = {"bins", "box", "alone"};
}  // namespace

ProfileSumsSeries ProfileSumsSeries::create(const Scene& scene, const ProfileSumsOptions& o,
                                            const h5::Group& og) {
  const Vec3& e = scene.box.edges();
  ProfileSumsSeries s(profile_bins(o.bin_width, e[1]), scene.bodies.size() > 0);
  require(std::isfinite(o.delta) && o.delta > 0 && 2 * o.delta < e[1], "profile_delta", o.delta,
          "in (0, Ly/2) with Ly = " + std::to_string(e[1]));
  auto g = og.create_group(kSumsGroup);
  g.set_attr("every", static_cast<std::int64_t>(o.every));
  g.set_attr("nbins", static_cast<std::int64_t>(s.nbins_));
  g.set_attr("bin_width_requested", o.bin_width);
  g.set_attr("bin_width", e[1] / static_cast<double>(s.nbins_));
  g.set_attr("delta", o.delta);
  g.set_attr("box", std::vector<double>{e[0], e[1], e[2]});
  g.set_attr("stress_binning", "centre");
  g.set_attr("block", std::int64_t{1});  // one row per sample
  g.set_attr("bin_columns", std::vector<std::string>(profile::kBinColumnNames.begin(),
                                                     profile::kBinColumnNames.end()));
  g.set_attr("box_columns", std::vector<std::string>(profile::kBoxColumnNames.begin(),
                                                     profile::kBoxColumnNames.end()));
  std::vector<std::string> sets{"spheres"};
  if (s.bodies_) sets.emplace_back("bodies");
  g.set_attr("particle_sets", sets);
  const auto nbh = static_cast<hsize_t>(s.nbins_);
  // a few samples per chunk: a chunk is allocated whole, and 256 rows of 40 bins are 1.1 MB,
  // more than a short run's sums
  h5::Storage bin_storage;
  bin_storage.max_frames = 8;
  for (const auto& set : sets) {
    auto sg = g.create_group(set);
    s.series_.push_back(
        h5::TimeSeries::create<double>(sg, "bins", {nbh, profile::kBinColumns}, bin_storage));
    s.series_.push_back(h5::TimeSeries::create<double>(sg, "box", {profile::kBoxColumns}));
    s.series_.push_back(h5::TimeSeries::create<double>(sg, "alone", {}));
  }
  s.series_.push_back(h5::TimeSeries::create<double>(g, "migration_amplitude", {}));
  s.series_.push_back(h5::TimeSeries::create<double>(g, "box_height", {}));
  return s;
}

std::optional<ProfileSumsSeries> ProfileSumsSeries::open(const h5::Group& og) {
  if (!og.exists(kSumsGroup)) return std::nullopt;
  const auto g = og.open_group(kSumsGroup);
  ProfileSumsSeries s(static_cast<std::size_t>(g.attr_int("nbins")), g.exists("bodies"));
  for (const char* set : {"spheres", "bodies"}) {
    if (!g.exists(set)) continue;
    const auto sg = g.open_group(set);
    for (const char* name : kSetSeries) s.series_.push_back(h5::TimeSeries::open(sg, name));
  }
  s.series_.push_back(h5::TimeSeries::open(g, "migration_amplitude"));
  s.series_.push_back(h5::TimeSeries::open(g, "box_height"));
  return s;
}

void ProfileSumsSeries::append(Index step, double time, const ProfileSample& sample) const {
  std::size_t k = 0;
  for (const profile::FrameSums* f : {&sample.spheres, &sample.bodies}) {
    if (f == &sample.bodies && !bodies_) break;
    if (f->bins.size() != nbins_ * profile::kBinColumns)
      throw InputError("H5MDWriter: profile sums of " + std::to_string(f->bins.size()) +
                       " values, the file's layout has " +
                       std::to_string(nbins_ * profile::kBinColumns));
    const double alone = static_cast<double>(f->alone);
    series_[k++].append(step, time, f->bins.data());
    series_[k++].append(step, time, f->box.data());
    series_[k++].append(step, time, &alone);
  }
  series_[k++].append(step, time, &sample.migration_amplitude);
  series_[k].append(step, time, &sample.box_height);
}

}  // namespace densus
