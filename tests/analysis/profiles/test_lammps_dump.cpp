// LAMMPS dump reader and conversion on tiny hand-written dumps: box conventions, column
// handling, errors naming the line, and the densus run file the profiles read.
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "h5/h5.hpp"
#include "profiles/lammps_dump.hpp"
#include "profiles/lammps_run.hpp"
#include "profiles/run_reader.hpp"

using namespace densus::analysis;

namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("densus_test_lammps_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string write(const std::string& name, const std::string& text) {
  const auto p = temp_path(name);
  std::ofstream(p) << text;
  return p;
}

// Two frames of three atoms, triclinic (xy tilt -1.5 at step 0, +2 at step 100), rows out of
// id order, diameter instead of radius, an extra compute column and the TIME item.
const char* kDump =
    "ITEM: TIME\n"
    "0\n"
    "ITEM: TIMESTEP\n"
    "0\n"
    "ITEM: NUMBER OF ATOMS\n"
    "3\n"
    "ITEM: BOX BOUNDS xy xz yz pp pp pp\n"
    "-1.5 10 -1.5\n"
    "0 8 0\n"
    "0 6 0\n"
    "ITEM: ATOMS id type diameter x y z vx vy vz c_s[1] c_s[2] c_s[3] c_s[4] c_s[5] c_s[6] "
    "c_n\n"
    "3 2 2.8 9.5 7.9 1 0.5 0.01 0.02 -1 -2 -3 0.4 0.5 0.6 2\n"
    "1 1 2 -0.5 0.1 5.5 0.1 0 0 -1 -1 -1 0.1 0 0 1\n"
    "2 1 2 4 4 3 0.3 0 0 -2 -2 -2 0.2 0 0 0\n"
    "ITEM: TIME\n"
    "0.02\n"
    "ITEM: TIMESTEP\n"
    "100\n"
    "ITEM: NUMBER OF ATOMS\n"
    "3\n"
    "ITEM: BOX BOUNDS xy xz yz pp pp pp\n"
    "0 12 2\n"
    "0 8 0\n"
    "0 6 0\n"
    "ITEM: ATOMS id type diameter x y z vx vy vz c_s[1] c_s[2] c_s[3] c_s[4] c_s[5] c_s[6] "
    "c_n\n"
    "1 1 2 1 1 1 0.1 0 0 -1 -1 -1 0.1 0 0 1\n"
    "2 1 2 2 2 2 0.3 0 0 -2 -2 -2 0.2 0 0 0\n"
    "3 2 2.8 3 3 3 0.5 0.01 0.02 -1 -2 -3 0.4 0.5 0.6 2\n";

LammpsFlow shear(double rate) {
  LammpsFlow f;
  f.flow = "simple_shear";
  f.shear_rate = rate;
  return f;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(LammpsDump, TriclinicBoxAndSortedRows) {
  const auto p = write("tri.dump", kDump);
  EXPECT_TRUE(looks_like_lammps_dump(p));
  LammpsDumpReader r(p);
  LammpsFrame f;
  ASSERT_TRUE(r.next(f));
  EXPECT_EQ(f.step, 0);
  ASSERT_TRUE(f.time);
  EXPECT_EQ(*f.time, 0.0);
  // bounds -1.5..10 with xy = -1.5: xlo = -1.5 - min(0, -1.5) = 0, xhi = 10 - max(0, -1.5) = 10
  EXPECT_TRUE(f.box.triclinic);
  EXPECT_DOUBLE_EQ(f.box.lo[0], 0.0);
  EXPECT_DOUBLE_EQ(f.box.edges[0], 10.0);
  EXPECT_DOUBLE_EQ(f.box.edges[1], 8.0);
  EXPECT_DOUBLE_EQ(f.box.edges[2], 6.0);
  EXPECT_DOUBLE_EQ(f.box.xy, -1.5);
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f.id, (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(f.radius[0], 1.0);
  EXPECT_DOUBLE_EQ(f.radius[2], 1.4);
  EXPECT_DOUBLE_EQ(f.position[3 * 2 + 1], 7.9);
  EXPECT_DOUBLE_EQ(f.stress[6 * 2 + 3], 0.4);  // c_s[4] = xy of id 3
  ASSERT_TRUE(r.next(f));
  EXPECT_EQ(f.step, 100);
  // bounds 0..12 with xy = 2: xlo = 0, xhi = 12 - 2 = 10
  EXPECT_DOUBLE_EQ(f.box.lo[0], 0.0);
  EXPECT_DOUBLE_EQ(f.box.edges[0], 10.0);
  EXPECT_DOUBLE_EQ(f.box.xy, 2.0);
  EXPECT_FALSE(r.next(f));
}

TEST(LammpsDump, OrthogonalBoxGzipAndUnwrapped) {
  const std::string text =
      "ITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n-5 5\n-2 2\n"
      "0 3\nITEM: ATOMS id radius xu yu zu vx vy vz c_a[1] c_a[2] c_a[3] c_a[4] c_a[5] "
      "c_a[6]\n1 1 12 -3 1 0 0 0 1 2 3 4 5 6\n";
  const auto p = temp_path("orth.dump.gz");
  gzFile g = gzopen(p.c_str(), "wb");
  ASSERT_NE(g, nullptr);
  gzputs(g, text.c_str());
  gzclose(g);
  EXPECT_TRUE(looks_like_lammps_dump(p));
  LammpsDumpReader r(p);
  LammpsFrame f;
  ASSERT_TRUE(r.next(f));
  EXPECT_FALSE(f.box.triclinic);
  EXPECT_FALSE(f.time);
  EXPECT_DOUBLE_EQ(f.box.lo[0], -5);
  EXPECT_DOUBLE_EQ(f.box.edges[1], 4);
  EXPECT_DOUBLE_EQ(f.position[0], 12);  // as dumped; the conversion wraps

  // conversion: no TIME item, so time = step x dt; unwrapped positions wrapped into [0, L)
  const auto out = temp_path("orth.h5");
  auto flow = shear(0.5);
  EXPECT_NE(error_of([&] { convert_lammps_dump(p, flow, out); }).find("--lammps-dt"),
            std::string::npos);
  flow.dt = 0.01;
  convert_lammps_dump(p, flow, out);
  RunReader run(out);
  EXPECT_DOUBLE_EQ(run.snapshot_times()[0], 0.07);
  Frame fr;
  run.read(0, ParticleSet::spheres, fr);
  EXPECT_NEAR(fr.position[0], 7.0, 1e-12);  // 12 - (-5) = 17 -> 7 in [0, 10)
  EXPECT_NEAR(fr.position[1], 3.0, 1e-12);  // -3 - (-2) = -1 -> 3 in [0, 4)
  EXPECT_NEAR(fr.position[2], 1.0, 1e-12);
  EXPECT_NEAR(fr.velocity[0], -0.5 * 0.5 * 4, 1e-15);  // shift -rate Ly / 2
  std::filesystem::remove(out);
}

TEST(LammpsDump, ConversionToDensusRun) {
  const auto p = write("conv.dump", kDump);
  const auto out = temp_path("conv.h5");
  auto flow = shear(0.1);
  flow.remove_stresslet = true;
  flow.mu_p = 0.2;
  const auto notes = convert_lammps_dump(p, flow, out);
  EXPECT_FALSE(notes.empty());
  RunReader run(out);
  EXPECT_EQ(run.parameters().flow(), "simple_shear");
  EXPECT_DOUBLE_EQ(run.parameters().number("shear_rate", 0), 0.1);
  EXPECT_DOUBLE_EQ(run.parameters().number("mu_p", 0), 0.2);
  EXPECT_DOUBLE_EQ(run.parameters().number("radius_small", 0), 1.0);
  const double vol = (2 * 4.0 / 3.0 + 4.0 / 3.0 * 1.4 * 1.4 * 1.4) * std::numbers::pi;
  EXPECT_NEAR(run.parameters().number("phi", 0), vol / (10 * 8 * 6), 1e-15);
  EXPECT_EQ(run.box(), (std::array<double, 3>{10, 8, 6}));
  ASSERT_EQ(run.n_snapshots(), 2u);
  EXPECT_DOUBLE_EQ(run.snapshot_times()[1], 0.02);
  Frame f;
  run.read(0, ParticleSet::spheres, f);
  EXPECT_NEAR(f.position[0], 9.5, 1e-12);  // x = -0.5 wrapped into [0, 10)
  EXPECT_NEAR(f.position[2], 5.5, 1e-12);
  EXPECT_NEAR(f.velocity[0], 0.1 - 0.1 * 8 / 2, 1e-15);
  // id 3: xy = 0.4 less the stresslet (10/3) pi eta rate a^3, symmetric tensor
  const double* s = &f.stress[9 * 2];
  const double one_body = 10.0 / 3.0 * std::numbers::pi * 0.1 * 1.4 * 1.4 * 1.4;
  EXPECT_DOUBLE_EQ(s[0], -1);
  EXPECT_DOUBLE_EQ(s[4], -2);
  EXPECT_DOUBLE_EQ(s[8], -3);
  EXPECT_NEAR(s[1], 0.4 - one_body, 1e-15);
  EXPECT_NEAR(s[3], 0.4 - one_body, 1e-15);
  EXPECT_DOUBLE_EQ(s[2], 0.5);
  EXPECT_DOUBLE_EQ(s[6], 0.5);
  EXPECT_DOUBLE_EQ(s[5], 0.6);
  EXPECT_DOUBLE_EQ(s[7], 0.6);
  {  // Lees-Edwards offset = the xy tilt of each frame
    densus::h5::File h(out, densus::h5::File::Mode::read);
    const auto ts = densus::h5::TimeSeries::open(h.root().open_group("particles/all/box"),
                                                 "lees_edwards_offset");
    EXPECT_EQ(ts.value().read_all<double>(), (std::vector<double>{-1.5, 2.0}));
  }
  std::filesystem::remove(out);
}

TEST(LammpsDump, ErrorsNameTheLine) {
  auto first_error = [](const std::string& name, const std::string& text,
                        const std::string& compute = "") {
    const auto p = write(name, text);
    return error_of([&] {
      LammpsDumpReader r(p, compute);
      LammpsFrame f;
      while (r.next(f)) {
      }
    });
  };
  const std::string head =
      "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 4\n0 4\n"
      "0 4\n";
  const std::string cols =
      "ITEM: ATOMS id radius x y z vx vy vz c_s[1] c_s[2] c_s[3] c_s[4] c_s[5] c_s[6]\n";
  const std::string atom = "1 1 1 1 1 0 0 0 1 2 3 4 5 6\n";
  // a missing column: the header line, and what is needed
  EXPECT_NE(first_error("novx.dump", head + "ITEM: ATOMS id radius x y z vy vz\n")
                .find("novx.dump:9: ITEM: ATOMS has no column 'vx'"),
            std::string::npos);
  // a bad number on line 11
  EXPECT_NE(first_error("nan.dump", head + cols + atom + "2 1 2 2 zwei 0 0 0 1 2 3 4 5 6\n")
                .find("nan.dump:11: column 'z': 'zwei' is not a number"),
            std::string::npos);
  // a frame cut short (killed run)
  EXPECT_NE(
      first_error("cut.dump", head + cols + atom).find("cut.dump:10: file ends after 1 of the 2"),
      std::string::npos);
  // too few values
  EXPECT_NE(
      first_error("short.dump", head + cols + "1 1 1 1\n").find("short.dump:10: atom line has 4"),
      std::string::npos);
  // duplicate ids
  EXPECT_NE(first_error("dup.dump", head + cols + atom + atom).find("atom id 1 appears twice"),
            std::string::npos);
  // non-periodic y
  EXPECT_NE(first_error("fixed.dump",
                        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\n"
                        "ITEM: BOX BOUNDS pp ff pp\n")
                .find("fixed.dump:5: boundary 'ff' is not periodic"),
            std::string::npos);
  // xz tilt
  EXPECT_NE(first_error("xz.dump",
                        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\n"
                        "ITEM: BOX BOUNDS xy xz yz pp pp pp\n0 4 0\n0 4 1\n0 4 0\n")
                .find("xz.dump:8: box tilt xz = 1"),
            std::string::npos);
  // two stress-like computes: choose one; a named one that is absent
  const std::string two =
      "ITEM: ATOMS id radius x y z vx vy vz c_a[1] c_a[2] c_a[3] c_a[4] "
      "c_a[5] c_a[6] c_b[1] c_b[2] c_b[3] c_b[4] c_b[5] c_b[6]\n";
  EXPECT_NE(first_error("two.dump", head + two).find("--lammps-stress ID"), std::string::npos);
  EXPECT_NE(
      first_error("named.dump", head + cols, "pa").find("c_pa[1]..c_pa[6] (--lammps-stress pa)"),
      std::string::npos);
  EXPECT_NE(first_error("junk.dump", "hello\n").find("junk.dump:1: expected an 'ITEM: ...' line"),
            std::string::npos);
  EXPECT_FALSE(looks_like_lammps_dump(write("notdump.txt", "# hello\n")));
}

TEST(LammpsDump, FlowFromOptionsOrLog) {
  const auto p = write("flow.dump", kDump);
  const auto out = temp_path("flow.h5");
  EXPECT_NE(error_of([&] { convert_lammps_dump(p, LammpsFlow{}, out); }).find("--lammps-flow"),
            std::string::npos);
  LammpsFlow f;
  f.flow = "shear";
  EXPECT_NE(error_of([&] { convert_lammps_dump(p, f, out); }).find("--shear-rate"),
            std::string::npos);
  f.flow = "kolmogorov";
  EXPECT_NE(error_of([&] { convert_lammps_dump(p, f, out); }).find("--kappa"), std::string::npos);
  f.kappa = 0.3;
  convert_lammps_dump(p, f, out);
  {
    RunReader run(out);
    EXPECT_EQ(run.parameters().flow(), "sinusoidal");
    EXPECT_DOUBLE_EQ(run.parameters().number("kappa", 0), 0.3);
    Frame fr;
    run.read(0, ParticleSet::spheres, fr);
    EXPECT_DOUBLE_EQ(fr.velocity[0], 0.1);  // no shift for the sinusoidal flow
  }
  // the log: substituted echo lines count, lines with ${...} are skipped
  const auto log = write("log.lammps",
                         "fix shear all deform 1 xy erate ${rate} remap v\n"
                         "fix shear all deform 1 xy erate 0.025 remap v flip yes\n"
                         "pair_style hybrid/overlay gran/hooke/history 7000 7000 0 0 0.2 0 "
                         "lubricate/poly 2.5 0 1 2.001 3.5 1 0\n"
                         "timestep 1e-6\ntimestep 2e-4 # production\n");
  LammpsFlow g;
  read_lammps_log(log, g);
  EXPECT_EQ(g.flow, "simple_shear");
  EXPECT_DOUBLE_EQ(g.shear_rate, 0.025);
  EXPECT_DOUBLE_EQ(g.dt, 2e-4);
  EXPECT_DOUBLE_EQ(g.eta, 2.5);
  LammpsFlow h;  // options win over the log
  h.shear_rate = 0.5;
  read_lammps_log(log, h);
  EXPECT_DOUBLE_EQ(h.shear_rate, 0.5);
  EXPECT_NE(error_of([&] { read_lammps_log(temp_path("nolog"), h); }).find("--lammps-log"),
            std::string::npos);
  std::filesystem::remove(out);
}

TEST(LammpsDump, AnalysisRunDetectsTheDump) {
  const auto p = write("detect.dump", kDump);
  std::string converted;
  {
    AnalysisRun run(p, false, shear(0.1));
    EXPECT_TRUE(run.from_lammps());
    EXPECT_EQ(run.reader().n_snapshots(), 2u);
    converted = run.reader().filename();
    EXPECT_TRUE(std::filesystem::exists(converted));
    ProfileRunInfo info;
    run.annotate(info);
    EXPECT_EQ(info.source, p);
  }
  EXPECT_FALSE(std::filesystem::exists(converted));  // the temporary file is removed
}
