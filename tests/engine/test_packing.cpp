// Random bidisperse packings: overlap-free up to the packer's reach, reproducible by seed.
#include <gtest/gtest.h>

#include "helpers.hpp"

using namespace densus;

TEST(Packing, OverlapFreeAtPhi063AndReproducible) {
  PackingParams pp;
  pp.phi = 0.63;
  pp.seed = 42;
  const Box box = box_for_particles(500, pp, Vec3(1, 2, 1));
  const Packing a = random_packing(box, 500, pp);
  EXPECT_NEAR(a.phi, 0.63, 1e-12);
  EXPECT_GE(a.min_gap, pp.inflate * 1.0 - 1e-12);  // every gap >= inflate * a'
  int small = 0;
  for (int s : a.species) small += s == 0;
  EXPECT_EQ(small, 250);
  const Packing b = random_packing(box, 500, pp);
  ASSERT_EQ(a.x.size(), b.x.size());
  for (std::size_t i = 0; i < a.x.size(); ++i) EXPECT_EQ(a.x[i], b.x[i]);
  pp.seed = 43;
  const Packing c = random_packing(box, 500, pp);
  EXPECT_NE(a.x[0], c.x[0]);
}

TEST(Packing, ParticleCountFromBox) {
  PackingParams pp;
  pp.phi = 0.5;
  const Box box(20, 40, 20);
  const Index n = particles_for_phi(box, pp);
  const double vmean = 0.5 * 4.0 / 3.0 * pi * (1 + 1.4 * 1.4 * 1.4);
  EXPECT_NEAR(static_cast<double>(n) * vmean / box.volume(), 0.5, vmean / box.volume());
}

TEST(Packing, BadInputNamesTheParameter) {
  PackingParams pp;
  pp.phi = 0.7;
  try {
    pp.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("phi = 0.7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("0.635"), std::string::npos) << e.what();
  }
  pp.phi = std::nan("");
  EXPECT_THROW(pp.validate(), InputError);
  pp.phi = 0.5;
  pp.radius_small = -1;
  EXPECT_THROW(pp.validate(), InputError);
}
