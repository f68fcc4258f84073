// epsilon-convergence tables of docs/verification.md (not part of ctest:
// DISABLED_, several minutes); each asserts that the error shrinks as eps
// does at 4 cells per 2 eps. Run:
//   tests/livebridge_pf_tests --gtest_also_run_disabled_tests
//     --gtest_filter='*Convergence*'
// Sessile drop (45 degrees): contact-angle error against eps and cells per
// 2 eps. Static bridge (R0 = 100, C = 0.3, theta = 60): R1 and r_contact
// against the Young-Laplace bridge of the same enclosed volume, against eps
// and cells per 2 eps.
#include <deal.II/base/numbers.h>

#include <livebridge/observables.h>
#include <livebridge/young_laplace.h>

#include <gtest/gtest.h>

#include "pf_test_tools.h"

#include <cmath>
#include <iomanip>
#include <map>

namespace
{
  double
  sessile_angle(const livebridge::phase_field::Outcome &out, const double eps)
  {
    const double                       zp = -50;
    std::vector<std::array<double, 2>> pts;
    for (const auto &x : out.final_shape.contour)
      if (x[1] > zp + 3 * eps)
        pts.push_back(x);
    const auto n = pts.size();
    for (std::size_t i = 0; i < n; ++i)
      pts.push_back({-pts[i][0], pts[i][1]});
    const auto c = livebridge::fit_circle(pts);
    return std::acos(std::clamp((zp - c.y) / c.radius, -1.0, 1.0)) * 180 /
           dealii::numbers::PI;
  }
} // namespace

TEST(PhaseFieldConvergence, DISABLED_SessileDrop45)
{
  const double             theta = 45;
  std::map<double, double> error_at_4_cells; // eps -> |angle error|
  for (const auto &[eps, cells] : std::vector<std::pair<double, double>>{
         {8, 4}, {4, 4}, {2, 4}, {4, 2}, {4, 8}, {8, 8}, {2, 8}})
    {
      const auto out =
        pf_test::run_scene("sessile_drop.prm",
                           {"Mechanics/Contact angle=45",
                            "Phase field/Interface width=" +
                              std::to_string(eps),
                            "Mesh/Cells per interface=" + std::to_string(cells),
                            "Output/Interval=1e5"},
                           "conv_sessile");
      const double a = sessile_angle(out, eps);
      if (cells == 4)
        error_at_4_cells[eps] = std::abs(a - theta);
      std::cout << "| " << eps << " | " << cells << " | " << std::fixed
                << std::setprecision(2) << a << " | " << a - theta << " | "
                << out.result.steps << " | " << out.n_cells << " | "
                << std::setprecision(1) << out.wall_seconds << " s |"
                << std::defaultfloat << std::setprecision(6) << std::endl;
    }
  EXPECT_LT(error_at_4_cells[2], error_at_4_cells[8]);
}

TEST(PhaseFieldConvergence, DISABLED_StaticBridge60)
{
  const double                         b = 140, theta = 60;
  const livebridge::YoungLaplaceBridge yl(b, theta * dealii::numbers::PI / 180);
  std::map<double, double> error_at_4_cells; // eps -> |R1 error| [µm]
  for (const auto &[eps, cells] : std::vector<std::pair<double, double>>{
         {8, 4}, {4, 4}, {2, 4}, {8, 8}, {4, 8}, {2, 8}})
    {
      const auto out =
        pf_test::run_scene("static_bridge.prm",
                           {"Mechanics/Contact angle=60",
                            "Phase field/Interface width=" +
                              std::to_string(eps),
                            "Mesh/Cells per interface=" + std::to_string(cells),
                            "Output/Interval=1e5"},
                           "conv_bridge");
      const auto &m = out.final_shape;
      ASSERT_TRUE(m.R1 && m.r_contact_top && m.enclosed_volume);
      const auto s = yl.solve_for_volume(*m.enclosed_volume);
      if (cells == 4)
        error_at_4_cells[eps] = std::abs(*m.R1 - s.R1);
      std::cout << "| " << eps << " | " << cells << " | " << std::fixed
                << std::setprecision(3) << *m.R1 << " | " << s.R1 << " | "
                << std::setprecision(2) << 100 * (*m.R1 / s.R1 - 1) << " % | "
                << std::setprecision(3) << *m.r_contact_top << " | "
                << s.contact_radius << " | " << std::setprecision(2)
                << 100 * (*m.r_contact_top / s.contact_radius - 1) << " % | "
                << std::setprecision(4)
                << out.final_volume / *m.enclosed_volume - 1 << " | "
                << out.result.steps << " | " << out.n_cells << " | "
                << std::setprecision(1) << out.wall_seconds << " s |"
                << std::defaultfloat << std::setprecision(6) << std::endl;
    }
  EXPECT_LT(error_at_4_cells[2], error_at_4_cells[8]);
}
