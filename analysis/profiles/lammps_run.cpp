#include "profiles/lammps_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"
#include "h5/h5.hpp"
#include "params/parameter_table.hpp"
#include "profiles/lammps_dump.hpp"

namespace densus::analysis {

namespace {

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line.substr(0, line.find('#')));
  std::vector<std::string> out;
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

double to_number(const std::string& s, const std::string& where) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  throw InputError(where + ": '" + s + "' is not a number");
}

double wrap(double x, double l) {
  double w = x - l * std::floor(x / l);
  return w >= l ? w - l : w;  // x just below 0 rounds to l
}

// The flow as given, completed by defaults; refuses what is missing, naming the option.
LammpsFlow complete(LammpsFlow f) {
  if (f.flow == "shear") f.flow = "simple_shear";
  if (f.flow == "kolmogorov") f.flow = "sinusoidal";
  if (f.flow.empty())
    throw InputError(
        "LAMMPS dump: the flow is not known: give --lammps-flow simple_shear|sinusoidal (or "
        "--lammps-log with a fix deform xy erate)");
  if (f.flow != "simple_shear" && f.flow != "sinusoidal")
    throw InputError("--lammps-flow " + f.flow +
                     ": allowed simple_shear (shear) or sinusoidal "
                     "(kolmogorov)");
  if (f.flow == "simple_shear" && !std::isfinite(f.shear_rate))
    throw InputError(
        "LAMMPS dump, simple shear: give --shear-rate (or --lammps-log with a fix "
        "deform xy erate)");
  if (f.flow == "sinusoidal" && !std::isfinite(f.kappa))
    throw InputError("LAMMPS dump, sinusoidal flow: give --kappa (amplitude of U_x)");
  if (f.remove_stresslet && f.flow != "simple_shear")
    throw InputError(
        "--lammps-remove-stresslet: only for simple shear (fix deform + "
        "lubricate flagfld 1)");
  if (!std::isfinite(f.eta)) f.eta = 1.0;
  require(f.eta > 0, "eta", f.eta, "> 0");
  if (std::isfinite(f.dt)) require(f.dt > 0, "lammps-dt", f.dt, "> 0");
  if (std::isfinite(f.shear_rate)) require(f.shear_rate != 0, "shear-rate", f.shear_rate, "!= 0");
  return f;
}

// The densus layout the analysis reads (docs/FILE_FORMAT.md), frame by frame.
class RunWriter {
 public:
  RunWriter(const std::string& out, const LammpsFlow& f, const std::string& source,
            const LammpsFrame& first)
      : file_(out, h5::File::Mode::create) {
    const auto root = file_.root();
    root.create_group("h5md").set_attr("version", std::vector<std::int64_t>{1, 1});
    root.open_group("h5md").create_group("creator").set_attr("name",
                                                             "densus-analyze (LAMMPS dump)");
    const std::size_t n = first.size();
    const auto& e = first.box.edges;
    double volume = 0, rmin = first.radius[0], rmax = first.radius[0];
    for (double r : first.radius) {
      volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
      rmin = std::min(rmin, r);
      rmax = std::max(rmax, r);
    }
    const auto p = root.create_group("parameters");
    p.set_attr("flow", f.flow);
    p.set_attr("shear_rate", f.flow == "simple_shear" ? f.shear_rate : 0.0);
    p.set_attr("kappa", f.flow == "sinusoidal" ? f.kappa : 0.0);
    p.set_attr("eta", f.eta);
    if (std::isfinite(f.mu_p)) p.set_attr("mu_p", f.mu_p);
    if (std::isfinite(f.dt)) p.set_attr("dt", f.dt);
    p.set_attr("phi", volume / (e[0] * e[1] * e[2]));
    p.set_attr("radius_small", rmin);
    p.set_attr("radius_large", rmax);
    p.set_attr("n_particles", static_cast<std::int64_t>(n));
    p.set_attr("Lx", e[0]);
    p.set_attr("Ly", e[1]);
    p.set_attr("Lz", e[2]);
    p.set_attr("source", source);
    p.set_attr("source_format", "LAMMPS dump custom");
    for (const auto& name : p.attr_names())  // the names the densus scenes write, no others
      if (!params::lookup(name))
        throw std::logic_error("/parameters@" + name + " is not a declared run parameter");
    const auto all = root.create_group("particles").create_group("all");
    const auto box = all.create_group("box");
    box.set_attr("dimension", std::int64_t{3});
    box.set_attr("boundary", std::vector<std::string>(3, "periodic"));
    box.write("edges", e.data(), {3});
    all.write("radius", first.radius.data(), {n});
    offset_.emplace(h5::TimeSeries::create(box, "lees_edwards_offset", {}));
    position_.emplace(h5::TimeSeries::create(all, "position", {n, 3}));
    velocity_.emplace(h5::TimeSeries::create(all, "velocity", {n, 3}));
    stress_.emplace(h5::TimeSeries::create(all, "stress", {n, 3, 3}));
  }

  void append(std::int64_t step, double time, double offset, const std::vector<double>& x,
              const std::vector<double>& v, const std::vector<double>& s) {
    offset_->append(step, time, &offset);
    position_->append(step, time, x.data());
    velocity_->append(step, time, v.data());
    stress_->append(step, time, s.data());
  }

 private:
  h5::File file_;
  std::optional<h5::TimeSeries> offset_, position_, velocity_, stress_;
};

}  // namespace

void read_lammps_log(const std::string& log, LammpsFlow& flow) {
  std::ifstream in(log);
  if (!in) throw InputError(log + ": cannot open the LAMMPS log (--lammps-log)");
  double rate = NAN, dt = NAN, eta = NAN;
  std::size_t no = 0;
  for (std::string line; std::getline(in, line);) {
    ++no;
    if (line.find('$') != std::string::npos) continue;
    const auto w = words(line);
    const std::string where = log + ":" + std::to_string(no);
    if (w.size() >= 4 && w[0] == "fix" && w[3] == "deform") {
      for (std::size_t k = 4; k + 2 < w.size(); ++k)
        if (w[k] == "xy" && w[k + 1] == "erate") rate = to_number(w[k + 2], where);
    } else if (w.size() == 2 && w[0] == "timestep") {
      dt = to_number(w[1], where);
    } else if (!w.empty() && w[0] == "pair_style") {
      for (std::size_t k = 1; k + 1 < w.size(); ++k)
        if (w[k] == "lubricate" || w[k] == "lubricate/poly") eta = to_number(w[k + 1], where);
    }
  }
  if (std::isfinite(rate)) {
    if (flow.flow.empty()) flow.flow = "simple_shear";
    if (!std::isfinite(flow.shear_rate)) flow.shear_rate = rate;
  }
  if (!std::isfinite(flow.dt)) flow.dt = dt;
  if (!std::isfinite(flow.eta)) flow.eta = eta;
}

std::vector<std::string> convert_lammps_dump(const std::string& dump, const LammpsFlow& given,
                                             const std::string& out) {
  const LammpsFlow f = complete(given);
  LammpsDumpReader reader(dump, f.stress_compute);
  LammpsFrame frame;
  if (!reader.next(frame)) throw InputError(dump + ": the dump holds no frame");
  const std::size_t n = frame.size();
  const auto box0 = frame.box;
  const std::vector<std::int64_t> ids = frame.id;
  const std::vector<double> radius = frame.radius;
  const double ly = box0.edges[1];
  const double shift = std::isfinite(f.velocity_shift) ? f.velocity_shift
                       : f.flow == "simple_shear"      ? -0.5 * f.shear_rate * ly
                                                       : 0.0;
  RunWriter w(out, f, dump, frame);
  std::vector<double> x(3 * n), v(3 * n), s(9 * n);
  std::size_t frames = 0;
  do {
    const auto& b = frame.box;
    const std::string at = dump + ", step " + std::to_string(frame.step) + ": ";
    if (frame.size() != n || frame.id != ids)
      throw InputError(at +
                       "the atoms differ from the first frame's (a dump of a fixed set of "
                       "atoms is needed)");
    for (std::size_t d = 0; d < 3; ++d)
      if (std::abs(b.edges[d] - box0.edges[d]) > 1e-12 * box0.edges[d])
        throw InputError(at + "box edge " + std::to_string(d) +
                         " changed from the first "
                         "frame's: only a box of fixed size (xy tilt may change) is supported");
    if (frame.radius != radius) throw InputError(at + "radii differ from the first frame's");
    double time = 0;
    if (frame.time)
      time = *frame.time;
    else if (std::isfinite(f.dt))
      time = static_cast<double>(frame.step) * f.dt;
    else
      throw InputError(dump +
                       ": no ITEM: TIME in the dump (dump_modify time yes): give "
                       "--lammps-dt (or --lammps-log with the timestep)");
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t d = 0; d < 3; ++d) {
        x[3 * i + d] = wrap(frame.position[3 * i + d] - b.lo[d], b.edges[d]);
        v[3 * i + d] = frame.velocity[3 * i + d];
      }
      v[3 * i] += shift;
      const double* c = &frame.stress[6 * i];  // xx yy zz xy xz yz
      double* t = &s[9 * i];
      t[0] = c[0];
      t[4] = c[1];
      t[8] = c[2];
      t[1] = t[3] = c[3];
      t[2] = t[6] = c[4];
      t[5] = t[7] = c[5];
      if (f.remove_stresslet) {
        // (20/3) pi eta a^3 E_xy with E_xy = rate / 2 (LAMMPS lubricate, flagfld 1)
        const double a = frame.radius[i];
        const double one_body = 10.0 / 3.0 * std::numbers::pi * f.eta * f.shear_rate * a * a * a;
        t[1] -= one_body;
        t[3] -= one_body;
      }
    }
    w.append(frame.step, time, b.xy - b.edges[0] * std::round(b.xy / b.edges[0]), x, v, s);
    ++frames;
  } while (reader.next(frame));

  std::vector<std::string> notes;
  std::ostringstream o;
  o << "converted from the LAMMPS dump " << dump << " (" << frames << " frames, " << n << " atoms; "
    << f.flow
    << (f.flow == "simple_shear" ? ", shear rate " + std::to_string(f.shear_rate)
                                 : ", kappa " + std::to_string(f.kappa))
    << ", u_x shifted by " << shift << ")";
  notes.push_back(o.str());
  notes.push_back(
      "LAMMPS stress/atom is symmetric (xx yy zz xy xz yz): sigma_yx, sigma_zx, sigma_zy taken "
      "equal to sigma_xy, sigma_xz, sigma_yz");
  if (f.remove_stresslet)
    notes.push_back("one-body stresslet (10/3) pi eta rate a^3 removed from each atom's xy stress");
  return notes;
}

AnalysisRun::AnalysisRun(const std::string& path, bool force_lammps, const LammpsFlow& flow,
                         const std::string& keep_as)
    : path_(path) {
  if (force_lammps || looks_like_lammps_dump(path)) {
    if (keep_as.empty()) {
      static std::atomic<int> count{0};
      converted_ =
          (std::filesystem::temp_directory_path() /
           ("densus-lammps-" + std::to_string(::getpid()) + "-" + std::to_string(count++) + ".h5"))
              .string();
      temporary_ = true;
    } else {
      converted_ = keep_as;
    }
    try {
      notes_ = convert_lammps_dump(path, flow, converted_);
    } catch (...) {
      std::error_code ec;
      std::filesystem::remove(converted_, ec);
      throw;
    }
    reader_ = std::make_unique<RunReader>(converted_);
  } else {
    reader_ = std::make_unique<RunReader>(path);
    // a densus run file carries its flow in /parameters: say so rather than ignore silently
    const bool given = !flow.flow.empty() || std::isfinite(flow.shear_rate) ||
                       std::isfinite(flow.kappa) || std::isfinite(flow.eta) ||
                       std::isfinite(flow.mu_p) || std::isfinite(flow.dt) ||
                       std::isfinite(flow.velocity_shift) || flow.remove_stresslet ||
                       !flow.stress_compute.empty() || !keep_as.empty();
    if (given)
      notes_.push_back(path + " is a densus run file: the options for LAMMPS dumps are ignored");
  }
}

AnalysisRun::~AnalysisRun() {
  reader_.reset();  // closes the file before it is removed
  if (temporary_) {
    std::error_code ec;
    std::filesystem::remove(converted_, ec);
  }
}

void AnalysisRun::annotate(ProfileRunInfo& info) const {
  if (!from_lammps()) {
    info.notes.insert(info.notes.end(), notes_.begin(), notes_.end());
    return;
  }
  info.source = path_;
  info.notes.insert(info.notes.begin(), notes_.begin(), notes_.end());
  if (!temporary_) info.notes.push_back("densus run file of the dump kept as " + converted_);
}

}  // namespace densus::analysis
