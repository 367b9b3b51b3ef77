// Bad, truncated or foreign files, missing groups and bad options give clear errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "profiles/profiles.hpp"
#include "profiles/run_reader.hpp"
#include "synthetic_run.hpp"

using namespace densus::analysis;
using densus::testing::SyntheticFrame;
using densus::testing::SyntheticRun;
using densus::testing::SyntheticWriter;

namespace {
// per process: other checkouts on the same machine run these tests at the same time, and a
// shared name let one test read another's half-written file (seen as a flaky failure)
std::string tmp(const std::string& n) {
  return (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + n)).string();
}
std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}
void write_small(const std::string& fn, SyntheticRun run, int frames) {
  run.radius.assign(4, 1.0);
  SyntheticWriter w(fn, run);
  for (int k = 0; k < frames; ++k) {
    SyntheticFrame f;
    f.time = k;
    for (int i = 0; i < 4; ++i) {
      f.position.insert(f.position.end(), {1.0, 2.0 * i + 0.5, 1.0});
      f.velocity.insert(f.velocity.end(), {0.0, 0.0, 0.0});
      f.stress.insert(f.stress.end(), {-1, 0, 0, 0, -1, 0, 0, 0, -1});
    }
    w.append_frame(f);
  }
}
#define EXPECT_MESSAGE(stmt, text)                                            \
  do {                                                                        \
    const std::string msg_ = message_of([&] { stmt; });                       \
    EXPECT_NE(msg_.find(text), std::string::npos) << "message was: " << msg_; \
  } while (0)
}  // namespace

TEST(Errors, MissingForeignTruncatedFiles) {
  EXPECT_MESSAGE(RunReader r(tmp("densus_does_not_exist.h5")), "file not found");
  const auto txt = tmp("densus_an_text.h5");
  std::ofstream(txt) << "this is not HDF5\n";
  EXPECT_MESSAGE(RunReader r(txt), "not an HDF5 file");
  const auto foreign = tmp("densus_an_foreign.h5");
  {
    densus::h5::File f(foreign, densus::h5::File::Mode::create);
    f.root().create_group("data");
  }
  EXPECT_MESSAGE(RunReader r(foreign), "not an H5MD run file");
  const auto good = tmp("densus_an_good.h5"), cut = tmp("densus_an_cut.h5");
  write_small(good, SyntheticRun{}, 5);
  std::filesystem::copy_file(good, cut, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(cut, std::filesystem::file_size(good) / 2);
  const std::string m = message_of([&] { RunReader r(cut); });
  EXPECT_TRUE(m.find("truncated") != std::string::npos || m.find("damaged") != std::string::npos)
      << m;
  std::filesystem::resize_file(cut, 0);
  EXPECT_MESSAGE(RunReader r(cut), "not an HDF5 file");
}

TEST(Errors, MissingGroupsAndEmptyRuns) {
  SyntheticRun run;
  run.write_stress = false;
  const auto fn = tmp("densus_an_nostress.h5");
  write_small(fn, run, 2);
  EXPECT_MESSAGE(RunReader r(fn), "/particles/all/stress missing");
  const auto empty = tmp("densus_an_empty.h5");
  write_small(empty, SyntheticRun{}, 0);
  RunReader r(empty);
  ProfileRunInfo info;
  EXPECT_MESSAGE(compute_profiles(r, ProfileOptions{}, info), "no complete snapshot");
  const auto fine = tmp("densus_an_fine.h5");
  write_small(fine, SyntheticRun{}, 3);
  RunReader rf(fine);
  ProfileOptions o;
  o.particles = ParticleMode::bodies;
  EXPECT_MESSAGE(compute_profiles(rf, o, info), "no /particles/bodies");
}

TEST(Errors, BadOptionsNameParameterAndRange) {
  const auto fn = tmp("densus_an_opts.h5");
  write_small(fn, SyntheticRun{}, 3);
  RunReader r(fn);
  ProfileRunInfo info;
  ProfileOptions o;
  o.bin_width = 0;
  EXPECT_MESSAGE(compute_profiles(r, o, info),
                 "bin_width = 0 is out of range; allowed: 0 < bin_width <= Ly");
  o.bin_width = 11;
  EXPECT_MESSAGE(compute_profiles(r, o, info), "bin_width = 11");
  o.bin_width = 1;
  o.delta = 6;
  EXPECT_MESSAGE(compute_profiles(r, o, info),
                 "delta = 6 is out of range; allowed: 0 < delta < Ly/2");
  o.delta = 0.1;
  o.t_start = 100.0;
  EXPECT_MESSAGE(compute_profiles(r, o, info), "holds no snapshot");
}

TEST(Errors, VectorAttributesInParametersAreSkipped) {
  // the engine stores e.g. the list of engines as a string vector in /parameters
  const auto fn = tmp("densus_an_vecattr.h5");
  write_small(fn, SyntheticRun{}, 2);
  {
    densus::h5::File f(fn, densus::h5::File::Mode::read_write);
    f.root()
        .open_group("parameters")
        .set_attr("engines",
                  std::vector<std::string>{"PairForces", "StokesDrag", "VelocityVerlet"});
  }
  RunReader r(fn);
  EXPECT_EQ(r.parameters().flow(), "sinusoidal");
  EXPECT_EQ(r.parameters().strings.count("engines"), 0u);
}
