// The rupture time is located between the checks: where R_neck crosses the
// threshold, interpolated linearly, with the gap at tearing interpolated the
// same way; a vanished neck counts as R_neck = 0.
#include <livebridge/phase_field/cahn_hilliard.h>
#include <livebridge/phase_field/run_output.h>

#include <gtest/gtest.h>

namespace
{
  using livebridge::phase_field::RuptureDetector;
  using livebridge::phase_field::ShapeMeasures;

  ShapeMeasures
  neck(const std::optional<double> R)
  {
    ShapeMeasures m;
    m.R_neck = R;
    return m;
  }
} // namespace

TEST(RuptureDetector, InterpolatesTheCrossing)
{
  // threshold 8 µm, initial gap 100 µm, plates moving
  RuptureDetector d(true, 8.0, 100.0, true);
  d.check(neck(20.0), 1.0, 110.0);
  d.check(neck(12.0), 2.0, 120.0);
  EXPECT_FALSE(d.ruptured());
  d.check(neck(4.0), 3.0, 130.0); // crosses 8 halfway between 2 h and 3 h
  ASSERT_TRUE(d.ruptured());
  EXPECT_NEAR(d.time(), 2.5, 1e-12);
  EXPECT_NEAR(d.tearing_gap_ratio(), 1.25, 1e-12);
  // later checks change nothing
  d.check(neck(0.0), 4.0, 140.0);
  EXPECT_NEAR(d.time(), 2.5, 1e-12);
}

TEST(RuptureDetector, VanishedNeckCountsAsZero)
{
  RuptureDetector d(true, 8.0, 100.0, false);
  d.check(neck(16.0), 1.0, 100.0);
  d.check(neck(std::nullopt), 2.0, 100.0);
  ASSERT_TRUE(d.ruptured());
  EXPECT_NEAR(d.time(), 1.5, 1e-12);
}

TEST(RuptureDetector, NotABridgeNeverRuptures)
{
  RuptureDetector d(false, 8.0, 100.0, false);
  d.check(neck(0.0), 1.0, 100.0);
  EXPECT_FALSE(d.ruptured());
  EXPECT_FALSE(d.watching());
}

TEST(RuptureDetector, RupturedAtTheFirstCheck)
{
  // no earlier check above the threshold: the time of the check itself
  RuptureDetector d(true, 8.0, 100.0, false);
  d.check(neck(2.0), 0.0, 100.0);
  ASSERT_TRUE(d.ruptured());
  EXPECT_EQ(d.time(), 0.0);
}
