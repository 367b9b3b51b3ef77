// Round trip of the HDF5 helpers: attributes, extendible time series, truncation on resume,
// and clear errors for missing, foreign and truncated files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "h5/h5.hpp"

using namespace densus::h5;

namespace {
std::string tmp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + name))
      .string();  // unique per process: checkouts test side by side
}
}  // namespace

TEST(H5, AttributesRoundTrip) {
  const auto fn = tmp("densus_test_attr.h5");
  {
    File f(fn, File::Mode::create);
    auto g = f.root().create_group("parameters");
    g.set_attr("phi", 0.55);
    g.set_attr("seed", std::int64_t{42});
    g.set_attr("flow", "simple_shear");
    g.set_attr("edges", std::vector<double>{20, 100, 20});
    g.set_attr("names", std::vector<std::string>{"x", "y", "z"});
  }
  File f(fn, File::Mode::read);
  auto g = f.root().open_group("parameters");
  EXPECT_DOUBLE_EQ(g.attr_double("phi"), 0.55);
  EXPECT_EQ(g.attr_int("seed"), 42);
  EXPECT_EQ(g.attr_string("flow"), "simple_shear");
  EXPECT_EQ(g.attr_doubles("edges"), (std::vector<double>{20, 100, 20}));
  EXPECT_THROW(g.attr_double("missing"), Error);
  EXPECT_THROW(g.attr_string("edges"), Error);  // not a string
  EXPECT_THROW(g.attr_string("names"), Error);  // a vector, not a scalar: error, no crash
  EXPECT_EQ(g.attr_strings("names"), (std::vector<std::string>{"x", "y", "z"}));
  EXPECT_EQ(g.attr_strings("flow"), (std::vector<std::string>{"simple_shear"}));
  EXPECT_THROW(g.attr_strings("edges"), Error);  // not a string
  EXPECT_THROW(f.root().open_group("nope"), Error);
  EXPECT_FALSE(f.root().exists("a/b/c"));
}

TEST(H5, TimeSeriesAppendReadTruncate) {
  const auto fn = tmp("densus_test_ts.h5");
  {
    File f(fn, File::Mode::create);
    auto ts = TimeSeries::create(f.root(), "x", {2, 3});
    for (int s = 0; s < 5; ++s) {
      std::vector<double> v(6, s);
      ts.append(s * 10, s * 0.5, v.data());
    }
  }
  {
    File f(fn, File::Mode::read_write);
    auto ts = TimeSeries::open(f.root(), "x");
    EXPECT_EQ(ts.samples(), 5u);
    auto rows = ts.value().read_rows<double>(3, 2);
    ASSERT_EQ(rows.size(), 12u);
    EXPECT_DOUBLE_EQ(rows[0], 3.0);
    EXPECT_DOUBLE_EQ(rows[11], 4.0);
    ts.truncate_after(20);
    EXPECT_EQ(ts.samples(), 3u);
    EXPECT_THROW(ts.value().read_rows<double>(2, 2), Error);
  }
}

TEST(H5, BadFilesGiveErrors) {
  EXPECT_THROW(File(tmp("densus_does_not_exist.h5"), File::Mode::read), Error);
  const auto fn = tmp("densus_not_hdf5.h5");
  std::ofstream(fn) << "this is not an HDF5 file";
  try {
    File f(fn, File::Mode::read);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not an HDF5 file"), std::string::npos);
  }
}

// Chunks are sized in bytes: about 1 MiB, a few frames deep for per-particle rows, split
// along the particle axis when one frame exceeds 1 MiB.
TEST(H5, ChunkShapeBySize) {
  const hsize_t mib = kChunkBytes;
  // N = 1000 positions: 24000 B a frame -> kParticleFrames frames, the whole row.
  EXPECT_EQ(chunk_shape({1000, 3}, 8, kParticleFrames), (Dims{kParticleFrames, 1000, 3}));
  // Scalars and 3x3 tensors (observables): 256 frames deep by default, 2 KiB / 18 KiB.
  EXPECT_EQ(chunk_shape({}, 8, Storage{}.max_frames), (Dims{256}));
  EXPECT_EQ(chunk_shape({3, 3}, 8, Storage{}.max_frames), (Dims{256, 3, 3}));
  // N = 100000 positions (2.4 MB a frame): one frame, split into <= 1 MiB pieces.
  const Dims c = chunk_shape({100000, 3}, 8, kParticleFrames);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0], 1u);
  EXPECT_LE(c[1] * 3 * 8, mib);
  EXPECT_GT(c[1] * 3 * 8, mib / 2);
  EXPECT_LT((100000 + c[1] - 1) / c[1] * c[1] - 100000, 10u);  // equal pieces, no empty tail
  // Every chunk of every N is at most 1 MiB (or one 3x3 row when that is larger).
  for (hsize_t n : {1, 10, 100, 1000, 1365, 1366, 5000, 43690, 43691, 200000, 1000000})
    for (const Dims& row : {Dims{n, 3}, Dims{n, 3, 3}}) {
      const Dims ch = chunk_shape(row, 8, kParticleFrames);
      hsize_t bytes = 8;
      for (auto d : ch) bytes *= d;
      EXPECT_LE(bytes, std::max<hsize_t>(mib, 72)) << "n = " << n;
      EXPECT_LE(ch[0], kParticleFrames);
    }
}

// A large run (N = 200000, 4.8 MB a frame) writes and reads two frames exactly, with and
// without compression, and the file is not padded to more than a few MiB per dataset.
TEST(H5, LargeFramesRoundTrip) {
  const hsize_t n = 200000;
  for (bool compress : {false, true}) {
    const auto fn = tmp(compress ? "densus_test_big_z.h5" : "densus_test_big.h5");
    std::vector<double> a(3 * n), b(3 * n);
    for (std::size_t i = 0; i < a.size(); ++i) {
      a[i] = 0.001 * static_cast<double>(i % 7919) + 1e-9 * static_cast<double>(i);
      b[i] = -a[i];
    }
    {
      File f(fn, File::Mode::create_live);
      Storage st;
      st.max_frames = kParticleFrames;
      st.compress = compress;
      auto ts = TimeSeries::create(f.root(), "position", {n, 3}, st);
      EXPECT_TRUE(f.start_swmr());
      ts.append(0, 0.0, a.data());
      ts.append(10, 0.5, b.data());
    }
    File f(fn, File::Mode::read);
    auto ts = TimeSeries::open(f.root(), "position");
    ASSERT_EQ(ts.samples(), 2u);
    EXPECT_EQ(ts.value().read_rows<double>(0, 1), a);
    EXPECT_EQ(ts.value().read_rows<double>(1, 1), b);
    EXPECT_EQ(ts.value().compressed(), compress);
    const Dims c = ts.value().chunk();
    ASSERT_EQ(c.size(), 3u);
    EXPECT_EQ(c[0], 1u);
    EXPECT_LE(c[1] * 3 * 8, kChunkBytes);
    // Two frames of 4.8 MB: the file holds them and little else.
    EXPECT_LT(std::filesystem::file_size(fn), 2 * 4.8e6 + 2e6);
  }
}

// Files written before the byte-sized chunks (rows < 4096 values 1024 frames deep, the old
// rule) read the same way: readers go by dataset, not by chunk shape.
TEST(H5, OldChunkLayoutStillReads) {
  const auto fn = tmp("densus_test_oldchunks.h5");
  const hsize_t n = 50;
  {
    File f(fn, File::Mode::create);  // earliest format, as before
    auto g = f.root().create_group("x");
    Handle space(H5Screate_simple(2, Dims{0, n * 3}.data(), Dims{H5S_UNLIMITED, n * 3}.data()),
                 H5Sclose);
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    const Dims old_chunk{1024, n * 3};
    H5Pset_chunk(dcpl.id(), 2, old_chunk.data());
    for (const char* name : {"step", "time"}) {
      Handle s1(H5Screate_simple(1, Dims{0}.data(), Dims{H5S_UNLIMITED}.data()), H5Sclose);
      Handle p1(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
      const hsize_t c1 = 1024;
      H5Pset_chunk(p1.id(), 1, &c1);
      H5Dclose(H5Dcreate2(g.id(), name,
                          std::string(name) == "step" ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE,
                          s1.id(), H5P_DEFAULT, p1.id(), H5P_DEFAULT));
    }
    H5Dclose(H5Dcreate2(g.id(), "value", H5T_NATIVE_DOUBLE, space.id(), H5P_DEFAULT, dcpl.id(),
                        H5P_DEFAULT));
    auto ts = TimeSeries::open(f.root(), "x");
    std::vector<double> v(3 * n);
    for (int s = 0; s < 3; ++s) {
      for (std::size_t i = 0; i < v.size(); ++i) v[i] = s + 0.01 * static_cast<double>(i);
      ts.append(s, s * 0.1, v.data());
    }
  }
  File f(fn, File::Mode::read_write);
  auto ts = TimeSeries::open(f.root(), "x");
  EXPECT_EQ(ts.value().chunk(), (Dims{1024, n * 3}));
  EXPECT_EQ(ts.samples(), 3u);
  EXPECT_DOUBLE_EQ(ts.value().read_rows<double>(2, 1).back(), 2 + 0.01 * (3 * n - 1));
  EXPECT_FALSE(f.start_swmr());  // old format: no SWMR, written and flushed as before
  ts.truncate_after(1);
  EXPECT_EQ(ts.samples(), 2u);
}

// An append interrupted between value and step leaves unequal lengths: only complete
// samples count, and truncation on resume drops the partial one.
TEST(H5, InterruptedAppendCountsCompleteSamples) {
  const auto fn = tmp("densus_test_partial.h5");
  {
    File f(fn, File::Mode::create_live);
    auto ts = TimeSeries::create(f.root(), "x", {2});
    const double v[2] = {1, 2};
    ts.append(0, 0.0, v);
    ts.append(5, 0.5, v);
    ts.value().append(v);  // killed after the value of sample 3
  }
  File f(fn, File::Mode::read_write);
  auto ts = TimeSeries::open(f.root(), "x");
  EXPECT_EQ(ts.value().rows(), 3u);
  EXPECT_EQ(ts.samples(), 2u);
  ts.truncate_after(100);
  EXPECT_EQ(ts.value().rows(), 2u);
}
