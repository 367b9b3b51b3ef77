// The prediction's text report: what it says about the uncertainty band.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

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

// The calibrated closure's parameters and their errors go into the file and the text (one line
// per law, the form the study report reads), and come back from the file.
TEST(PredictionText, CalibratedParametersWithErrors) {
  PredictionOutput p = with_band(false);
  p.flow = "sinusoidal";
  p.result.y = {0.5, 1.5};
  p.result.U = p.result.phi = p.result.J = p.result.mu = p.result.theta = p.result.sign = {1, 1};
  LawFit f1b;
  f1b.name = "F1b";
  f1b.formula = "J/Theta_s^s = ...";
  f1b.names = {"ln_A0", "phi_J^IH"};
  f1b.value = {0.709, 0.6676};
  f1b.error = {0.0669, 0.00157};
  p.calibrated_laws = {f1b};
  const std::string t = prediction_text(p);
  EXPECT_NE(t.find("calibrated closure parameters"), std::string::npos) << t;
  EXPECT_NE(t.find("    F1b: ln_A0 = 0.709 +- 0.0669, phi_J^IH = 0.6676 +- 0.00157\n"),
            std::string::npos)
      << t;
  const auto fn = (std::filesystem::temp_directory_path() /
                   ("densus_test_pred_" + std::to_string(::getpid()) + ".h5"))
                      .string();
  write_prediction_h5(fn, p);
  const PredictionOutput q = read_prediction_h5(fn);
  std::filesystem::remove(fn);
  ASSERT_EQ(q.calibrated_laws.size(), 1u);
  EXPECT_EQ(q.calibrated_laws[0].name, "F1b");
  ASSERT_EQ(q.calibrated_laws[0].error.size(), 2u);
  EXPECT_DOUBLE_EQ(q.calibrated_laws[0].error[1], 0.00157);
  // not calibrated: no such lines, no group
  p.calibrated_laws.clear();
  EXPECT_EQ(prediction_text(p).find("calibrated closure parameters"), std::string::npos);
}
