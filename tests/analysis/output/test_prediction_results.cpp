// The prediction's text report: what it says about the uncertainty band.
#include <gtest/gtest.h>

#include "output/prediction_results.hpp"

using namespace densus::analysis;

namespace {
PredictionOutput with_band(bool scatter) {
  PredictionOutput p;
  p.bands.n_requested = 40;
  p.bands.n_ok = 40;
  p.bands.method = "draws";
  p.bands.P_lo = 0.9;
  p.bands.P_hi = 1.1;
  p.bands.with_scatter = scatter;
  return p;
}
}  // namespace

// A band without the closure's scatter (as read back from a prediction file) is reported as a
// band, never as "no band".
TEST(PredictionText, BandWithoutScatterIsStillABand) {
  const std::string t = prediction_text(with_band(false));
  EXPECT_NE(t.find("68 % band from 40 of 40"), std::string::npos) << t;
  EXPECT_EQ(t.find("no band"), std::string::npos) << t;
  EXPECT_EQ(t.find("closure scatter"), std::string::npos) << t;
  EXPECT_NE(prediction_text(with_band(true)).find("closure scatter"), std::string::npos);
}

TEST(PredictionText, FailedReplicasAreNoBand) {
  PredictionOutput p = with_band(false);
  p.bands.n_ok = 1;
  const std::string t = prediction_text(p);
  EXPECT_NE(t.find("no band: 1 of 40 replicas solved"), std::string::npos) << t;
  EXPECT_EQ(t.find("68 % band"), std::string::npos) << t;
}
