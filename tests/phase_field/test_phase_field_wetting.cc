// Sessile drops: the equilibrium cap's contact angle, measured by a circle
// fit to the phi = 1/2 contour away from the wall layer, equals the Young
// angle within 2 degrees; volume is conserved and the energy never rises.
#include <deal.II/base/numbers.h>

#include <livebridge/observables.h>

#include <gtest/gtest.h>

#include "pf_test_tools.h"

#include <cmath>

namespace
{
  void
  check_sessile(const double theta_deg)
  {
    const std::string th  = std::to_string((int)theta_deg);
    const auto        out = pf_test::run_scene("sessile_drop.prm",
                                        {"Mechanics/Contact angle=" + th,
                                                "Initial condition/Cap angle=90",
                                                "Output/Interval=1e5"},
                                        "sessile" + th);
    const double      b = 100, eps = 4;
    const double      zp = -b / 2;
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
