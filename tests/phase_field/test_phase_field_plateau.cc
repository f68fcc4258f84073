// Plateau-Rayleigh between plates at theta = 90 degrees (free contact lines,
// Neumann ends): a cylinder of radius R perturbed by the half-wavelength mode
// R (1 + a sin(pi z/b)) (antisymmetric about the mid-plane) is stable for
// b < pi R and pinches off for b > pi R. Scene prm/verification/
// plateau_rayleigh.prm (R = 50 µm, eps = 1.5 µm, a = 0.05): at b = 0.9 pi R the
// asymmetry r_contact_top - r_contact_bottom decays at every output and the
// bridge stays whole; at b = 1.1 pi R it grows at every output, the bottom
// (narrowed) end thins out and the bridge pinches off there. In both, less
// than 1 % of the tissue lies outside {phi > 1/2}.
#include <gtest/gtest.h>

#include "pf_test_tools.h"

#include <cmath>

namespace
{
  std::vector<double>
  asymmetry(const livebridge::phase_field::Outcome &out)
  {
    std::vector<double> a;
    for (const auto &r : out.records)
      if (r.r_contact_top_um && r.r_contact_bottom_um)
        a.push_back(*r.r_contact_top_um - *r.r_contact_bottom_um);
    return a;
  }
} // namespace

TEST(PhaseFieldPlateau, StableBelowPiR)
{
  const double R = 50;
  const auto   out =
    pf_test::run_scene("plateau_rayleigh.prm",
                       {"Geometry/Plate gap=" + std::to_string(0.9 * M_PI * R),
                        "Time/End time=30",
                        "Output/Interval=3"},
                       "plateau_stable");
  const auto a = asymmetry(out);
  for (std::size_t k = 0; k < a.size(); ++k)
    std::cout << "b = 0.9 pi R, t = " << out.records[k].t_h
              << " h: r_top - r_bottom = " << a[k]
              << " um, R_neck = " << *out.records[k].R_neck_um << std::endl;
  ASSERT_EQ(a.size(), 11u);
  EXPECT_NEAR(a.front(), 2 * 0.05 * R, 0.05);
  for (std::size_t k = 1; k < a.size(); ++k)
    EXPECT_LT(a[k], a[k - 1]) << "at output " << k;
  EXPECT_LT(a.back(), 0.15 * a.front());
  EXPECT_FALSE(out.result.ruptured);
  const auto &m = out.final_shape;
  ASSERT_TRUE(m.R1 && m.R_neck);
  EXPECT_GT(*m.R_neck, 0.97 * *m.R1);
  EXPECT_NEAR(*m.R1 / R, 1.0, 0.03);
  EXPECT_LT(std::abs(out.final_volume - out.initial_volume),
            1e-10 * out.initial_volume);
  EXPECT_LE(out.max_energy_increase, 1e-12);
  EXPECT_LT(out.result.max_bridge_volume_defect, 0.01);
}

TEST(PhaseFieldPlateau, PinchesAbovePiR)
{
  const double R = 50;
  const auto   out =
    pf_test::run_scene("plateau_rayleigh.prm",
                       {"Geometry/Plate gap=" + std::to_string(1.1 * M_PI * R),
                        "Time/End time=40",
                        "Output/Interval=3",
                        "Model/Stop at rupture=true"},
                       "plateau_unstable");
  const auto a = asymmetry(out);
  for (std::size_t k = 0; k < a.size(); ++k)
    std::cout << "b = 1.1 pi R, t = " << out.records[k].t_h
              << " h: r_top - r_bottom = " << a[k]
              << " um, R_neck = " << *out.records[k].R_neck_um << std::endl;
  ASSERT_TRUE(out.result.ruptured);
  EXPECT_LT(out.result.t_rupture, 40.0);
  ASSERT_GE(a.size(), 3u);
  EXPECT_NEAR(a.front(), 2 * 0.05 * R, 0.05);
  for (std::size_t k = 1; k < a.size(); ++k)
    EXPECT_GT(a[k], a[k - 1]) << "at output " << k;
  // the narrowed (bottom) end pinches, the top end takes the volume
  const auto &last = out.records.back();
  ASSERT_TRUE(last.r_contact_top_um && last.R_neck_um);
  EXPECT_LT(*last.R_neck_um, 2 * 1.5);
  EXPECT_GT(*last.r_contact_top_um, 1.2 * R);
  // the run ends at the step where the test fires: t_rupture lies within
  // that last step
  ASSERT_TRUE(last.dt_h);
  EXPECT_GE(last.t_h, out.result.t_rupture);
  EXPECT_LE(last.t_h - out.result.t_rupture, *last.dt_h * (1 + 1e-9));
  EXPECT_LT(std::abs(out.final_volume - out.initial_volume),
            1e-10 * out.initial_volume);
  EXPECT_LE(out.max_energy_increase, 1e-12);
  EXPECT_LT(out.result.max_bridge_volume_defect, 0.01);
}
