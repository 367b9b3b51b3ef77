// Writes the files used by the CLI tests into the directory given as argument:
// sinus.h5 (inhomogeneous), shear.h5 (homogeneous), foreign.h5 (HDF5 without /h5md),
// truncated.h5 (sinus.h5 cut in half), nostress.h5 (no /particles/all/stress), empty.h5.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <random>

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
      const double ux = run.flow == "simple_shear" ? 0.01 * y[i]
                                                   : 0.1 * std::sin(2 * std::numbers::pi * y[i] / run.ly);
      f.position.insert(f.position.end(), {x[i], y[i], z[i]});
      f.velocity.insert(f.velocity.end(), {ux + 1e-3 * g(gen), 1e-3 * g(gen), 1e-3 * g(gen)});
      const double p = 1 + 0.1 * g(gen), s = 0.3 + 0.05 * g(gen);
      f.stress.insert(f.stress.end(), {-p, s, 0, s, -p, 0, 0, 0, -p});
    }
    w.append_frame(f);
  }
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
  const auto full = std::filesystem::file_size(dir / "sinus.h5");
  std::filesystem::copy_file(dir / "sinus.h5", dir / "truncated.h5",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(dir / "truncated.h5", full / 2);
  std::cout << "wrote synthetic files to " << dir << "\n";
  return 0;
}
