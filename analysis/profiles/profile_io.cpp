#include "profiles/profile_io.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/text_io.hpp"
#include "h5/h5.hpp"

namespace densus::analysis {

const char* const kNoDragLength =
    "no /@drag_length: the profile file was written before the momentum-balance length was "
    "recorded (rerun `densus-analyze profiles` on the run file to get it)";

namespace {
struct Named {
  const char* name;
  Column ProfileResult::*col;
};
const Named kColumns[] = {{"n", &ProfileResult::n},
                          {"phi", &ProfileResult::phi},
                          {"phi_overlap", &ProfileResult::phi_overlap},
                          {"ux", &ProfileResult::ux},
                          {"gammadot", &ProfileResult::gammadot},
                          {"du", &ProfileResult::du},
                          {"P_local", &ProfileResult::P_local},
                          {"P", &ProfileResult::P},
                          {"mu", &ProfileResult::mu},
                          {"J", &ProfileResult::J},
                          {"Theta_s", &ProfileResult::theta}};
}  // namespace

void write_profiles_h5(const std::string& filename, const ProfileResult& r,
                       const ProfileRunInfo& info) {
  h5::File f(filename, h5::File::Mode::create);
  const auto root = f.root();
  root.set_attr("densus_analysis", "profiles");
  root.set_attr("format_version", std::int64_t{1});
  root.set_attr("source", info.source);
  root.set_attr("flow", info.flow);
  root.set_attr("homogeneous", info.homogeneous);
  root.set_attr("particles", info.particles);
  root.set_attr("stress_binning", info.stress_binning);
  root.set_attr("pressure", r.pressure == PressureMode::uniform ? "uniform" : "local");
  root.set_attr("pressure_region", r.pressure_region);
  root.set_attr("t_start", info.t_start);
  root.set_attr("t_end", info.t_end);
  root.set_attr("t_start_method", info.t_start_method);
  root.set_attr("steady_state_reliable", info.steady_state_reliable);
  root.set_attr("n_frames", static_cast<std::int64_t>(info.n_frames));
  root.set_attr("n_snapshots_in_file", static_cast<std::int64_t>(info.n_snapshots_in_file));
  root.set_attr("frames_from", info.data);
  root.set_attr("bin_width", r.geometry.width());
  root.set_attr("nbins", static_cast<std::int64_t>(r.geometry.nbins));
  root.set_attr("delta", r.delta);
  root.set_attr("Lx", r.geometry.lx);
  root.set_attr("Ly", r.geometry.ly);
  root.set_attr("Lz", r.geometry.lz);
  root.set_attr("eta", r.eta);
  root.set_attr("a", r.a);
  root.set_attr("shear_rate", info.shear_rate);
  root.set_attr("kappa", info.kappa);
  root.set_attr("phi_bar", info.phi_bar);
  root.set_attr("mu_p", info.mu_p);
  root.set_attr("blocking_plateau_everywhere", r.plateau_all);
  if (std::isfinite(r.drag_length)) root.set_attr("drag_length", r.drag_length);
  if (!info.notes.empty()) root.set_attr("notes", info.notes);
  if (!info.averaged_from.empty()) {
    root.set_attr("averaged_from", info.averaged_from);
    root.set_attr("averaged_t_start", info.averaged_t_start);
    root.set_attr("averaged_t_end", info.averaged_t_end);
    root.set_attr("averaged_n_frames", info.averaged_n_frames);
  }

  const auto g = root.create_group("profiles");
  const hsize_t nb = r.geometry.nbins;
  g.write("y", r.y.data(), {nb});
  if (!r.wall_region.empty()) g.write("wall_region", r.wall_region.data(), {nb});
  for (const auto& c : kColumns) {
    g.write(c.name, (r.*c.col).value.data(), {nb});
    g.write(std::string(c.name) + "_err", (r.*c.col).error.data(), {nb});
  }
  g.write("sigma", r.sigma.data(), {nb, 3, 3});
  g.write("sigma_err", r.sigma_err.data(), {nb, 3, 3});
  write_wall_record(root, r.walls);

  const auto s = root.create_group("summary");
  const auto& b = r.box;
  s.set_attr("phi", b.phi);
  s.set_attr("phi_err", b.phi_err);
  s.set_attr("P", b.P);
  s.set_attr("P_err", b.P_err);
  s.set_attr("mu", b.mu);
  s.set_attr("mu_err", b.mu_err);
  s.set_attr("J", b.J);
  s.set_attr("J_err", b.J_err);
  s.set_attr("Theta_s", b.theta);
  s.set_attr("Theta_s_err", b.theta_err);
  s.set_attr("du", b.du);
  s.set_attr("du_err", b.du_err);
  s.set_attr("gammadot", b.gammadot);
  s.set_attr("sigma", std::vector<double>(b.sigma.begin(), b.sigma.end()));
  s.set_attr("sigma_err", std::vector<double>(b.sigma_err.begin(), b.sigma_err.end()));
}

void write_profiles_csv(const std::string& filename, const ProfileResult& r) {
  std::vector<std::string> h{"y"};
  std::vector<std::vector<double>> cols{r.y};
  for (const auto& c : kColumns) {
    h.emplace_back(c.name);
    cols.push_back((r.*c.col).value);
    h.push_back(std::string(c.name) + "_err");
    cols.push_back((r.*c.col).error);
  }
  const char* comp[9] = {"xx", "xy", "xz", "yx", "yy", "yz", "zx", "zy", "zz"};
  for (std::size_t q = 0; q < 9; ++q) {
    std::vector<double> v(r.y.size()), e(r.y.size());
    for (std::size_t b = 0; b < r.y.size(); ++b) {
      v[b] = r.sigma[9 * b + q];
      e[b] = r.sigma_err[9 * b + q];
    }
    h.push_back(std::string("sigma_") + comp[q]);
    cols.push_back(v);
    h.push_back(std::string("sigma_") + comp[q] + "_err");
    cols.push_back(e);
  }
  write_csv(filename, h, cols);
}

bool is_profile_file(const std::string& filename) {
  try {
    h5::File f(filename, h5::File::Mode::read);
    const auto root = f.root();
    return root.has_attr("densus_analysis") && root.attr_string("densus_analysis") == "profiles";
  } catch (const std::exception&) {
    return false;
  }
}

void read_profiles_h5(const std::string& filename, ProfileResult& r, ProfileRunInfo& info) {
  h5::File f(filename, h5::File::Mode::read);
  const auto root = f.root();
  if (!root.has_attr("densus_analysis") || root.attr_string("densus_analysis") != "profiles")
    throw InputError(filename +
                     " is not a profile file written by `densus-analyze profiles` "
                     "(root attribute densus_analysis = \"profiles\" missing)");
  r = ProfileResult{};
  info = ProfileRunInfo{};
  info.source = root.attr_string("source");
  info.flow = root.attr_string("flow");
  info.homogeneous = root.attr_int("homogeneous") != 0;
  info.particles = root.attr_string("particles");
  info.stress_binning = root.attr_string("stress_binning");
  info.t_start = root.attr_double("t_start");
  info.t_end = root.attr_double("t_end");
  info.t_start_method = root.attr_string("t_start_method");
  if (root.has_attr("frames_from")) info.data = root.attr_string("frames_from");
  info.n_frames = static_cast<std::size_t>(root.attr_int("n_frames"));
  info.shear_rate = root.attr_double("shear_rate");
  info.kappa = root.attr_double("kappa");
  info.phi_bar = root.attr_double("phi_bar");
  info.mu_p = root.attr_double("mu_p");
  r.pressure =
      root.attr_string("pressure") == "local" ? PressureMode::local : PressureMode::uniform;
  if (root.has_attr("pressure_region")) r.pressure_region = root.attr_string("pressure_region");
  r.geometry = SlabGeometry{root.attr_double("Lx"), root.attr_double("Ly"), root.attr_double("Lz"),
                            static_cast<std::size_t>(root.attr_int("nbins"))};
  r.delta = root.attr_double("delta");
  r.eta = root.attr_double("eta");
  r.a = root.attr_double("a");
  r.n_frames = info.n_frames;
  const auto g = root.open_group("profiles");
  r.y = g.open_dataset("y").read_all<double>();
  for (const auto& c : kColumns) {
    (r.*c.col).value = g.open_dataset(c.name).read_all<double>();
    (r.*c.col).error = g.open_dataset(std::string(c.name) + "_err").read_all<double>();
    if ((r.*c.col).value.size() != r.y.size())
      throw InputError(filename + ": /profiles/" + c.name + " has the wrong length");
  }
  r.sigma = g.open_dataset("sigma").read_all<double>();
  if (g.exists("wall_region")) {
    const auto wr = g.open_dataset("wall_region").read_all<std::int32_t>();
    r.wall_region.assign(wr.begin(), wr.end());
    if (r.wall_region.size() != r.y.size())
      throw InputError(filename + ": /profiles/wall_region has the wrong length");
  }
  r.sigma_err = g.open_dataset("sigma_err").read_all<double>();
  if (g.exists("wall_region")) {
    r.wall_region = g.open_dataset("wall_region").read_all<int>();
    if (r.wall_region.size() != r.y.size())
      throw InputError(filename + ": /profiles/wall_region has the wrong length");
  }
  r.walls = read_wall_record(root, filename);
  const auto s = root.open_group("summary");
  auto& b = r.box;
  b.phi = s.attr_double("phi");
  if (s.has_attr("phi_err")) b.phi_err = s.attr_double("phi_err");
  b.P = s.attr_double("P");
  b.P_err = s.attr_double("P_err");
  b.mu = s.attr_double("mu");
  b.mu_err = s.attr_double("mu_err");
  b.J = s.attr_double("J");
  b.J_err = s.attr_double("J_err");
  b.theta = s.attr_double("Theta_s");
  b.theta_err = s.attr_double("Theta_s_err");
  b.du = s.attr_double("du");
  b.du_err = s.attr_double("du_err");
  b.gammadot = s.attr_double("gammadot");
  const auto sig = s.attr_doubles("sigma"), sig_err = s.attr_doubles("sigma_err");
  if (sig.size() != 9 || sig_err.size() != 9)
    throw InputError(filename + ": /summary@sigma and @sigma_err must hold 9 values");
  std::copy(sig.begin(), sig.end(), b.sigma.begin());
  std::copy(sig_err.begin(), sig_err.end(), b.sigma_err.begin());
  if (root.has_attr("n_snapshots_in_file"))
    info.n_snapshots_in_file = static_cast<std::size_t>(root.attr_int("n_snapshots_in_file"));
  info.steady_state_reliable =
      !root.has_attr("steady_state_reliable") || root.attr_int("steady_state_reliable") != 0;
  r.plateau_all = !root.has_attr("blocking_plateau_everywhere") ||
                  root.attr_int("blocking_plateau_everywhere") != 0;
  if (root.has_attr("averaged_from")) {  // a seed average: its runs and their windows
    info.averaged_from = root.attr_strings("averaged_from");
    info.averaged_t_start = root.attr_doubles("averaged_t_start");
    info.averaged_t_end = root.attr_doubles("averaged_t_end");
    if (info.averaged_t_start.size() != info.averaged_from.size() ||
        info.averaged_t_end.size() != info.averaged_from.size())
      throw InputError(filename +
                       ": @averaged_t_start and @averaged_t_end need one value per "
                       "run of @averaged_from");
  }
  if (root.has_attr("drag_length"))
    r.drag_length = root.attr_double("drag_length");
  else
    info.notes.push_back(kNoDragLength);
}

}  // namespace densus::analysis
