// Writes the files used by the CLI tests into the directory given as argument:
// sinus.h5 (inhomogeneous), shear.h5 (homogeneous), foreign.h5 (HDF5 without /h5md),
// truncated.h5 (sinus.h5 cut in half), nostress.h5 (no /particles/all/stress), empty.h5.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <random>

#include "core/text_io.hpp"
#include "predict/predict.hpp"
#include "synthetic_run.hpp"

using namespace densus::testing;

namespace {
void write(const std::string& fn, SyntheticRun run, int frames) {
  std::mt19937 gen(1);
  std::normal_distribution<double> g(0, 1);
  const std::size_t n = 600;
  run.radius.assign(n, 0.5);
  SyntheticWriter w(fn, run);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> y(n), x(n), z(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = run.lx * u(gen);
    y[i] = run.ly * u(gen);
    z[i] = run.lz * u(gen);
  }
  for (int k = 0; k < frames; ++k) {
    SyntheticFrame f;
    f.time = k;
    for (std::size_t i = 0; i < n; ++i) {
      const double ux = run.flow == "simple_shear"
                            ? 0.01 * y[i]
                            : 0.1 * std::sin(2 * std::numbers::pi * y[i] / run.ly);
      f.position.insert(f.position.end(), {x[i], y[i], z[i]});
      f.velocity.insert(f.velocity.end(), {ux + 1e-3 * g(gen), 1e-3 * g(gen), 1e-3 * g(gen)});
      const double p = 1 + 0.1 * g(gen), s = 0.3 + 0.05 * g(gen);
      f.stress.insert(f.stress.end(), {-p, s, 0, s, -p, 0, 0, 0, -p});
    }
    w.append_frame(f);
  }
}
// State points for `fit`/`collapse`: homogeneous points on phi = 0.585 - 0.9 J^0.5,
// mu = 0.35 + 1.1 J^0.45, Theta_s = 2 J^0.7; inhomogeneous sets along the closure of
// spheres-like relations with 3% scatter per point and 5% offsets per set.
void write_points(const std::string& fn) {
  using namespace densus::analysis;
  auto law = [](std::string n, std::vector<double> v, std::vector<std::string> f,
                std::vector<double> x) {
    LawFit l;
    l.name = std::move(n);
    l.value = std::move(v);
    l.error.assign(l.value.size(), 0.0);
    l.fixed_names = std::move(f);
    l.fixed = std::move(x);
    return l;
  };
  const std::vector<LawFit> rel = {
      law("F1a_IH", {std::log(0.05), 2.0, 0.645}, {}, {}),
      law("F1b", {std::log(0.5), std::log(100.0), 0.64}, {"e", "s"}, {2.0, 1.0}),
      law("F2", {-2.63, 0.55, 0.5, 0.45}, {"p", "q", "J_hi", "J_lo"}, {1.4, 0.6, 1e-2, 5e-4}),
      law("F3", {std::log(5.0), std::log(100.0), 0.64}, {"r", "k"}, {1.1, 3.0})};
  const Closure cl(rel, System::spheres, ClosureMode::f1a, 0.6);
  std::mt19937 gen(4);
  std::normal_distribution<double> g(0, 1);
  std::vector<std::vector<double>> c(9);
  std::vector<std::string> kind, set;
  auto add = [&](double phi, double J, double mu, double th, double e, bool h, int s) {
    const double v[9] = {phi, J, mu, th, h ? 1e-4 : 2e-3, e * J, e * mu, e * th, 0};
    for (std::size_t k = 0; k < 8; ++k) c[k].push_back(v[k]);
    kind.push_back(h ? "H" : "IH");
    set.push_back(h ? "H" : "run" + std::to_string(s));
  };
  for (int k = 0; k < 12; ++k) {
    const double phi = 0.45 + 0.125 * k / 11.0, J = std::pow((0.585 - phi) / 0.9, 2.0);
    add(phi, J * (1 + 0.02 * g(gen)), (0.35 + 1.1 * std::pow(J, 0.45)) * (1 + 0.01 * g(gen)),
        2 * std::pow(J, 0.7) * (1 + 0.02 * g(gen)), 0.02, true, 0);
  }
  for (int s = 0; s < 4; ++s) {
    const double off = 1 + 0.05 * g(gen);
    for (int k = 0; k < 25; ++k) {
      const double phi = 0.52 + 0.1 * (k + 0.3 * s) / 25.0;
      double J, mu, th;
      if (!cl.eval(phi, J, mu, th)) continue;
      add(phi, J * (1 + 0.03 * g(gen)), mu * off * (1 + 0.03 * g(gen)),
          th / off * (1 + 0.03 * g(gen)), 0.03, false, s);
    }
  }
  std::string out = "phi,J,mu,Theta_s,phi_err,J_err,mu_err,Theta_s_err,kind,set\n";
  for (std::size_t i = 0; i < kind.size(); ++i) {
    for (std::size_t k = 0; k < 8; ++k) out += format_number(c[k][i]) + ",";
    out += kind[i] + "," + set[i] + "\n";
  }
  write_text(fn, out);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_synthetic_run DIR\n";
    return 1;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  SyntheticRun run;
  run.lx = 10;
  run.ly = 20;
  run.lz = 10;
  write((dir / "sinus.h5").string(), run, 40);
  SyntheticRun sh = run;
  sh.flow = "simple_shear";
  sh.shear_rate = 0.01;
  write((dir / "shear.h5").string(), sh, 40);
  SyntheticRun ns = run;
  ns.write_stress = false;
  write((dir / "nostress.h5").string(), ns, 3);
  write((dir / "empty.h5").string(), run, 0);
  {
    densus::h5::File f((dir / "foreign.h5").string(), densus::h5::File::Mode::create);
    f.root().create_group("something").set_attr("x", 1.0);
  }
  write_points((dir / "points.csv").string());
  densus::analysis::write_text((dir / "bad.csv").string(), "a,b\n1,2\n");
  const auto full = std::filesystem::file_size(dir / "sinus.h5");
  std::filesystem::copy_file(dir / "sinus.h5", dir / "truncated.h5",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(dir / "truncated.h5", full / 2);
  std::cout << "wrote synthetic files to " << dir << "\n";
  return 0;
}
