// Writes synthetic densus run files following docs/FILE_FORMAT.md, for the analysis tests,
// the CLI tests and the benchmark.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "h5/h5.hpp"

namespace densus::testing {

struct SyntheticFrame {
  double time = 0;
  std::vector<double> position, velocity, stress;  // [N][3], [N][3], [N][9]
};

struct SyntheticRun {
  std::string flow = "sinusoidal";
  double lx = 4, ly = 10, lz = 4;
  double shear_rate = 0.0, kappa = 0.1, phi = 0.5, eta = 1.0;
  std::vector<double> radius;
  std::vector<std::int32_t> body;             // empty: no rods
  std::vector<SyntheticFrame> bodies_frames;  // rods: body position/velocity/stress per frame
  bool observables = true;
  bool write_stress = true;  // false: leave /particles/all/stress out (missing-group tests)
  // a run with walls (docs/walls.md): each particle's wall (0 suspension, 1 bottom, 2 top)
  // and the wall planes; empty: no walls
  std::vector<std::int32_t> wall;
  double y_bottom = 0, y_top = 0;
  double wall_speed = 0.1, u_max = 0.1;  // Couette walls at -+wall_speed; channel centre speed
};

// Writes the header (h5md, parameters, box, radius) and returns the file; frames are then
// appended with append_frame (streamed, so large benchmark files need little memory).
class SyntheticWriter {
 public:
  SyntheticWriter(const std::string& filename, const SyntheticRun& run)
      : run_(run), file_(filename, h5::File::Mode::create) {
    const auto root = file_.root();
    const auto h = root.create_group("h5md");
    h.set_attr("version", std::vector<std::int64_t>{1, 1});
    h.create_group("author").set_attr("name", "densus tests");
    h.create_group("creator").set_attr("name", "densus");
    const auto p = root.create_group("parameters");
    p.set_attr("flow", run.flow);
    p.set_attr("shear_rate", run.shear_rate);
    p.set_attr("kappa", run.kappa);
    p.set_attr("phi", run.phi);
    p.set_attr("mu_p", 0.1);
    p.set_attr("eta", run.eta);
    p.set_attr("rho", 1.0);
    p.set_attr("radius_small", 1.0);
    p.set_attr("radius_large", 1.4);
    p.set_attr("n_particles", static_cast<std::int64_t>(run.radius.size()));
    p.set_attr("Lx", run.lx);
    p.set_attr("Ly", run.ly);
    p.set_attr("Lz", run.lz);
    const auto all = root.create_group("particles").create_group("all");
    const auto box = all.create_group("box");
    box.set_attr("dimension", std::int64_t{3});
    box.set_attr("boundary", std::vector<std::string>{"periodic", "periodic", "periodic"});
    const double e[3] = {run.lx, run.ly, run.lz};
    box.write("edges", e, {3});
    const hsize_t n = run.radius.size();
    all.write("radius", run.radius.data(), {n});
    std::vector<std::int32_t> species(n, 0);
    all.write("species", species.data(), {n});
    if (!run.wall.empty()) {
      all.write("wall", run.wall.data(), {n});
      p.set_attr("walls", run.flow);
      p.set_attr("y_bottom", run.y_bottom);
      p.set_attr("y_top", run.y_top);
      p.set_attr("wall_speed", run.flow == "couette" ? run.wall_speed : 0.0);
      p.set_attr("u_max", run.flow == "channel" ? run.u_max : 0.0);
    }
    pos_ = h5::TimeSeries::create(all, "position", {n, 3});
    vel_ = h5::TimeSeries::create(all, "velocity", {n, 3});
    if (run.write_stress) str_ = h5::TimeSeries::create(all, "stress", {n, 3, 3});
    if (!run.body.empty()) {
      all.write("body", run.body.data(), {n});
      std::int32_t nb = 0;
      for (auto b : run.body) nb = std::max(nb, b + 1);
      const auto bodies = root.open_group("particles").create_group("bodies");
      const hsize_t m = static_cast<hsize_t>(nb);
      bpos_ = h5::TimeSeries::create(bodies, "position", {m, 3});
      bvel_ = h5::TimeSeries::create(bodies, "velocity", {m, 3});
      bstr_ = h5::TimeSeries::create(bodies, "stress", {m, 3, 3});
    }
    if (run.observables) {
      const auto obs = root.create_group("observables");
      P_ = h5::TimeSeries::create(obs, "pressure", {});
      mu_ = h5::TimeSeries::create(obs, "mu", {});
    }
  }

  void append_frame(const SyntheticFrame& f, const SyntheticFrame* body_frame = nullptr) {
    const auto step = static_cast<std::int64_t>(count_++);
    pos_->append(step, f.time, f.position.data());
    vel_->append(step, f.time, f.velocity.data());
    if (str_) str_->append(step, f.time, f.stress.data());
    if (body_frame && bpos_) {
      bpos_->append(step, f.time, body_frame->position.data());
      bvel_->append(step, f.time, body_frame->velocity.data());
      bstr_->append(step, f.time, body_frame->stress.data());
    }
    if (P_) {
      double s[9] = {};
      for (std::size_t i = 0; i < f.stress.size() / 9; ++i)
        for (std::size_t q = 0; q < 9; ++q) s[q] += f.stress[9 * i + q];
      const double V = run_.lx * run_.ly * run_.lz;
      const double P = -(s[0] + s[4] + s[8]) / (3 * V), mu = s[1] / V / P;
      P_->append(step, f.time, &P);
      mu_->append(step, f.time, &mu);
    }
  }

 private:
  SyntheticRun run_;
  h5::File file_;
  std::optional<h5::TimeSeries> pos_, vel_, str_, bpos_, bvel_, bstr_, P_, mu_;
  std::size_t count_ = 0;
};

}  // namespace densus::testing
