// Sessile drops: the equilibrium cap's contact angle equals the Young angle,
// within 2 degrees by a circle fit to the phi = 1/2 contour away from the
// wall layer, and within 1 degree as the angle of the spherical cap with the
// volume of {phi > 1/2} and its contact radius; that volume is the cap's
// tissue 4/3 pi R^3 within 1 %; a cap of radius 5 eps keeps its tissue (the
// quartic well dissolves it); int phi is conserved, the energy never rises.
#include <deal.II/base/numbers.h>

#include <livebridge/observables.h>

#include <gtest/gtest.h>

#include "pf_test_tools.h"

#include <cmath>

namespace
{
  /** The angle of the spherical cap of volume V and contact radius r_c. */
  double
  cap_angle(const double V, const double r_c)
  {
    const auto volume = [r_c](const double theta) {
      const double R = r_c / std::sin(theta), c = std::cos(theta);
      return dealii::numbers::PI * R * R * R * (2 - 3 * c + c * c * c) / 3;
    };
    double lo = 1e-6, hi = dealii::numbers::PI - 1e-6;
    for (int k = 0; k < 100; ++k)
      (volume(0.5 * (lo + hi)) < V ? lo : hi) = 0.5 * (lo + hi);
    return 0.5 * (lo + hi) * 180 / dealii::numbers::PI;
  }

  /** The cap's angle from its {phi > 1/2} region and that region's volume
   *  against the tissue the user set. */
  void
  check_tissue_region(const livebridge::phase_field::Outcome &out,
                      const double                            theta_deg,
                      const double                            cap_radius,
                      const double angle_tolerance  = 1.0,
                      const double volume_tolerance = 1e-2)
  {
    const auto &last = out.records.back();
    ASSERT_TRUE(last.V_bridge_um3 && last.V_tissue_um3 &&
                out.final_shape.r_contact_bottom);
    const double angle =
      cap_angle(*last.V_bridge_um3, *out.final_shape.r_contact_bottom);
    const double V0 = 4.0 / 3.0 * dealii::numbers::PI * std::pow(cap_radius, 3);
    std::cout << "cap radius " << cap_radius << ", Young angle " << theta_deg
              << ": angle of {phi > 1/2} " << angle << " deg, V_bridge/V0 "
              << *last.V_bridge_um3 / V0 << ", V_bridge/V_tissue "
              << *last.V_bridge_um3 / *last.V_tissue_um3 << std::endl;
    EXPECT_NEAR(angle, theta_deg, angle_tolerance);
    EXPECT_NEAR(*last.V_bridge_um3 / V0, 1.0, volume_tolerance);
  }

  void
  check_sessile(const double theta_deg)
  {
    const std::string th = std::to_string((int)theta_deg);
    const double      b = 100, eps = 4;
    const auto        out =
      pf_test::run_scene("sessile_drop.prm",
                         {"Mechanics/Contact angle=" + th,
                          "Initial condition/Cap angle=90",
                          "Phase field/Interface width=" + std::to_string(eps),
                          "Output/Interval=1e5"},
                         "sessile" + th);
    const double                       zp = -b / 2;
    std::vector<std::array<double, 2>> pts;
    for (const auto &x : out.final_shape.contour)
      if (x[1] > zp + 3 * eps)
        pts.push_back(x);
    // mirror to the left half so the fit sees the whole cap
    const auto n = pts.size();
    for (std::size_t i = 0; i < n; ++i)
      pts.push_back({-pts[i][0], pts[i][1]});
    ASSERT_GT(pts.size(), 20u);
    const auto   c = livebridge::fit_circle(pts);
    const double theta =
      std::acos(std::clamp((zp - c.y) / c.radius, -1.0, 1.0)) * 180 /
      dealii::numbers::PI;
    std::cout << "Young angle " << theta_deg << ": measured " << theta
              << " deg, cap radius " << c.radius << " um, steps "
              << out.result.steps << ", cells " << out.n_cells << std::endl;
    EXPECT_NEAR(theta, theta_deg, 2.0);
    EXPECT_LT(std::abs(out.final_volume - out.initial_volume),
              1e-10 * out.initial_volume);
    EXPECT_LE(out.max_energy_increase, 1e-12);
    EXPECT_LT(out.final_energy, out.initial_energy);
    // the automatic Max level is the coarsest with 4 cells across 2 eps
    EXPECT_LE(out.min_cell_size, 2 * eps / 4 * (1 + 1e-12));
    EXPECT_GT(out.min_cell_size, 2 * eps / 8 * (1 + 1e-12));
    check_tissue_region(out, theta_deg, 40);
  }
} // namespace

TEST(PhaseFieldWetting, SessileDrop45)
{
  check_sessile(45);
}
TEST(PhaseFieldWetting, SessileDrop90)
{
  check_sessile(90);
}
TEST(PhaseFieldWetting, SessileDrop135)
{
  check_sessile(135);
}

TEST(PhaseFieldWetting, SmallCapKeepsItsTissue)
{
  // a cap of radius 5 eps (20 µm) at 60 degrees: the obstacle keeps it (the
  // rest of its volume is the O((eps/R)^2) profile asymmetry, measured 2.7 %)
  const auto out = pf_test::run_scene("sessile_drop.prm",
                                      {"Mechanics/Contact angle=60",
                                       "Initial condition/Cap radius=20",
                                       "Phase field/Interface width=4",
                                       "Output/Interval=1e5"},
                                      "sessile_small");
  check_tissue_region(out, 60, 20, 2.0, 5e-2);
  // the quartic well dissolves the same cap into the medium
  const auto quartic = pf_test::run_scene("sessile_drop.prm",
                                          {"Mechanics/Contact angle=60",
                                           "Initial condition/Cap radius=20",
                                           "Phase field/Interface width=4",
                                           "Phase field/Free energy=tissue",
                                           "Phase field/Degree=1",
                                           "Output/Interval=1e5"},
                                          "sessile_small_quartic");
  ASSERT_TRUE(quartic.records.back().V_bridge_um3);
  EXPECT_LT(*quartic.records.back().V_bridge_um3,
            0.1 * 4.0 / 3.0 * dealii::numbers::PI * 20 * 20 * 20);
}

TEST(PhaseFieldWetting, SessileDropDefaultsKeepTheirTissue)
{
  // the scene as shipped (eps = 1.5 µm): the static target for the tissue
  // outside {phi > 1/2} is 0.3 %, for the angle 0.5 degrees, for the cap's
  // volume against the 40 µm sphere's 0.5 %
  const auto out =
    pf_test::run_scene("sessile_drop.prm", {}, "sessile_defaults");
  std::cout << "max_bridge_volume_defect "
            << out.result.max_bridge_volume_defect << std::endl;
  EXPECT_LT(out.result.max_bridge_volume_defect, 3e-3);
  check_tissue_region(out, 90, 40, 0.5, 5e-3);
}
