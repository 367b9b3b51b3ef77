// Round trip of the HDF5 helpers: attributes, extendible time series, truncation on resume,
// and clear errors for missing, foreign and truncated files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "h5/h5.hpp"

using namespace densus::h5;

namespace {
std::string tmp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / name).string();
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
