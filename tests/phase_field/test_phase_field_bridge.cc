// Static capillary bridges: the phase-field equilibrium from a compressed
// sphere of radius R0 matches the axisymmetric Young-Laplace bridge of the
// volume the user set, V0 = 4/3 pi R0^3, at the same gap and contact angle:
// R1 and r_contact within 0.5 %, R2 of the right sign; the tissue region
// {phi > 1/2} keeps the tissue (max_bridge_volume_defect below 1 %, 0.3 % at
// R0 = 100 µm); int
// phi conserved to 1e-10 and the energy monotone; V_bridge is V0 at the start
// and the contour's volume at the end.
#include <deal.II/base/numbers.h>

#include <livebridge/young_laplace.h>

#include <gtest/gtest.h>

#include "pf_test_tools.h"

#include <cmath>
#include <string>
#include <vector>

namespace
{
  void
  check_bridge(const double                    R0,
               const double                    C,
               const double                    theta_deg,
               const std::vector<std::string> &more = {})
  {
    const std::string tag = std::to_string((int)R0) + "_" +
                            std::to_string((int)(100 * C)) + "_" +
                            std::to_string((int)theta_deg);
    std::vector<std::string> sets = {
      "Geometry/Aggregate radius=" + std::to_string(R0),
      "Geometry/Compression ratio=" + std::to_string(C),
      "Mechanics/Contact angle=" + std::to_string(theta_deg),
      "Output/Interval=1e5"};
    sets.insert(sets.end(), more.begin(), more.end());
    const auto out =
      pf_test::run_scene("static_bridge.prm",
                         sets,
                         "bridge" + tag + (more.empty() ? "" : "_more"));
    const auto &m = out.final_shape;
    ASSERT_TRUE(m.R1 && m.r_contact_top && m.r_contact_bottom &&
                m.enclosed_volume);
    const double                         b = 2 * R0 * (1 - C);
    const livebridge::YoungLaplaceBridge yl(b,
                                            theta_deg * dealii::numbers::PI /
                                              180);
    const double V0    = 4.0 / 3.0 * dealii::numbers::PI * R0 * R0 * R0;
    const auto   shape = yl.solve_for_volume(V0);
    std::cout << "R0 " << R0 << " C " << C << " theta " << theta_deg
              << ": phase field R1 " << *m.R1 << " r_c " << *m.r_contact_top
              << "/" << *m.r_contact_bottom << " R2 " << (m.R2 ? *m.R2 : 0.0)
              << " | Young-Laplace R1 " << shape.R1 << " r_c "
              << shape.contact_radius << " | V_enclosed " << *m.enclosed_volume
              << " int phi " << out.final_volume << " | steps "
              << out.result.steps << " wall " << out.wall_seconds << " s"
              << std::endl;
    EXPECT_NEAR(*m.R1 / shape.R1, 1.0, 5e-3);
    EXPECT_NEAR(*m.r_contact_top / shape.contact_radius, 1.0, 5e-3);
    EXPECT_NEAR(*m.r_contact_bottom / shape.contact_radius, 1.0, 5e-3);
    // the region {phi > 1/2} holds the tissue: below 1 % in every scene,
    // below 0.3 % at the shipped static scene (R0 = 100 µm)
    EXPECT_LT(out.result.max_bridge_volume_defect, R0 >= 100 ? 3e-3 : 1e-2);
    if (theta_deg < 85)
      {
        ASSERT_TRUE(m.R2);
        EXPECT_LT(*m.R2, 0.0); // concave
      }
    if (theta_deg > 95)
      {
        ASSERT_TRUE(m.R2);
        EXPECT_GT(*m.R2, 0.0); // convex
      }
    EXPECT_LT(std::abs(out.final_volume - out.initial_volume),
              1e-10 * out.initial_volume);
    EXPECT_LE(out.max_energy_increase, 1e-12);
    // V_bridge, the volume of {phi > 1/2}: at t = 0 the aggregate the user
    // set (4/3 pi R0^3), at the end the volume inside the phi = 1/2 contour
    // (two independent measurements); V_tissue is int phi
    const auto &first = out.records.front(), &last = out.records.back();
    ASSERT_TRUE(first.V_bridge_um3 && last.V_bridge_um3 && last.V_tissue_um3);
    EXPECT_NEAR(*first.V_bridge_um3 / V0, 1.0, 5e-3);
    EXPECT_NEAR(*last.V_bridge_um3 / *m.enclosed_volume, 1.0, 5e-3);
    EXPECT_EQ(*last.V_tissue_um3, out.final_volume);
    // the summary's defect is the maximum over the outputs, the last included
    EXPECT_GE(out.result.max_bridge_volume_defect * (1 + 1e-12),
              std::abs(*last.V_bridge_um3 - *last.V_tissue_um3) /
                *last.V_tissue_um3);
  }
} // namespace

TEST(PhaseFieldBridge, Theta90)
{
  check_bridge(100, 0.3, 90);
}
TEST(PhaseFieldBridge, Theta120Compressed)
{
  check_bridge(75, 0.2, 120);
}
TEST(PhaseFieldBridge, Theta60Squeezed)
{
  check_bridge(75, 0.4, 60);
}
TEST(PhaseFieldBridge, Theta150)
{
  check_bridge(100, 0.3, 150);
}
TEST(PhaseFieldBridge, Theta90Small)
{
  check_bridge(50, 0.3, 90);
}
// The medium's volume does not matter: sixteen times the shipped medium
// around the smallest bridge (without the far medium's stiffer well its R1
// falls 1.4 % short, its tissue outside {phi > 1/2} reaches 3 %)
TEST(PhaseFieldBridge, Theta90SmallInAWideDomain)
{
  check_bridge(50, 0.3, 90, {"Geometry/Domain radius=1000"});
}

// Initial condition/Perturbation on the compressed sphere: the radius
// Rs (1 + a sin(pi z/b)) seeds the antisymmetric mode (a wider foot on the
// top plate for a > 0) and the aggregate keeps the volume the user set.
TEST(PhaseFieldBridge, PerturbedSphereKeepsV0)
{
  const double R0 = 100, C = 0.3, a = 0.1, b = 2 * R0 * (1 - C);
  const auto   out =
    pf_test::run_scene("static_bridge.prm",
                       {"Geometry/Aggregate radius=100",
                        "Geometry/Compression ratio=0.3",
                        "Initial condition/Perturbation=0.1",
                        "Phase field/Time stepping/Maximum steps=1",
                        // the initial shape on the scene's finest mesh
                        "Mesh/Coarse levels first=0"},
                       "perturbed_sphere");
  const auto &first = out.records.front();
  ASSERT_TRUE(first.V_bridge_um3 && first.r_contact_top_um &&
              first.r_contact_bottom_um);
  const double pi = dealii::numbers::PI;
  const double V0 = 4.0 / 3.0 * pi * R0 * R0 * R0;
  const double Rs =
    std::sqrt((V0 / pi + b * b * b / 12) / (b * (1 + a * a / 2)));
  const double top    = std::sqrt(std::pow(Rs * (1 + a), 2) - b * b / 4);
  const double bottom = std::sqrt(std::pow(Rs * (1 - a), 2) - b * b / 4);
  std::cout << "V_bridge(0)/V0 " << *first.V_bridge_um3 / V0 << "; r_c top "
            << *first.r_contact_top_um << " (" << top << "), bottom "
            << *first.r_contact_bottom_um << " (" << bottom << ")" << std::endl;
  EXPECT_NEAR(*first.V_bridge_um3 / V0, 1.0, 1e-3);
  EXPECT_NEAR(*first.r_contact_top_um / top, 1.0, 1e-3);
  EXPECT_NEAR(*first.r_contact_bottom_um / bottom, 1.0, 1e-3);
}

// Mesh/Coarse levels first: the transient on interface cells two levels
// coarser, then refined and settled again, ends at the equilibrium of the
// full resolution (the same mesh level, R1 and r_c to 1e-4) with the
// tissue budget exact.
TEST(PhaseFieldBridge, NestedIterationSettlesAtTheSameEquilibrium)
{
  // the scene's Q2 (at Q1 the direct run stalls with a pinned contact
  // line, r_c 2 % below R1 at 90 degrees, and the nested one does not)
  const std::vector<std::string> sets        = {"Output/Interval=1e5",
                                                "Mesh/Coarse levels first=0"};
  auto                           nested_sets = sets;
  nested_sets.back()                         = "Mesh/Coarse levels first=2";
  const auto direct = pf_test::run_scene("static_bridge.prm", sets, "direct");
  const auto nested =
    pf_test::run_scene("static_bridge.prm", nested_sets, "nested");
  const auto &a = direct.final_shape, &b = nested.final_shape;
  ASSERT_TRUE(a.R1 && a.r_contact_bottom && b.R1 && b.r_contact_bottom);
  std::cout << "direct: R1 " << *a.R1 << " r_c " << *a.r_contact_bottom
            << " steps " << direct.result.steps << " Newton "
            << direct.newton_iterations << " | nested: R1 " << *b.R1 << " r_c "
            << *b.r_contact_bottom << " steps " << nested.result.steps
            << " Newton " << nested.newton_iterations << std::endl;
  EXPECT_EQ(nested.max_level, direct.max_level);
  EXPECT_DOUBLE_EQ(nested.min_cell_size, direct.min_cell_size);
  EXPECT_NEAR(*b.R1 / *a.R1, 1.0, 1e-4);
  EXPECT_NEAR(*b.r_contact_bottom / *a.r_contact_bottom, 1.0, 1e-4);
  EXPECT_NEAR(nested.n_dofs, direct.n_dofs, 0.02 * direct.n_dofs);
  EXPECT_LT(std::abs(nested.final_volume - nested.initial_volume),
            1e-10 * nested.initial_volume);
}

TEST(PhaseFieldBridge, SimplifiedNewtonTestKeepsTheEquilibrium)
{
  // The scene sets the test; with it off every update is a full Newton
  // update. The obstacle's Newton is exact once its active set has settled,
  // so the accepted updates are at round-off: the same steps, the same
  // Newton iterations and the same equilibrium, with triangular solves in
  // place of the confirming factorisations.
  const std::vector<std::string> sets      = {"Phase field/Interface width=8",
                                              "Output/Interval=1e5"};
  auto                           full_sets = sets;
  full_sets.push_back("Phase field/Simplified Newton test=false");
  const auto simplified =
    pf_test::run_scene("static_bridge.prm", sets, "simplified_newton");
  const auto full =
    pf_test::run_scene("static_bridge.prm", full_sets, "full_newton");
  const auto &a = full.final_shape, &b = simplified.final_shape;
  ASSERT_TRUE(a.R1 && a.r_contact_bottom && b.R1 && b.r_contact_bottom);
  std::cout << "full: R1 " << *a.R1 << " steps " << full.result.steps
            << " Newton " << full.newton_iterations << " solves "
            << full.linear_iterations << " | simplified: R1 " << *b.R1
            << " steps " << simplified.result.steps << " Newton "
            << simplified.newton_iterations << " solves "
            << simplified.linear_iterations << " accepted with the stored "
            << "factors " << simplified.simplified_updates << std::endl;
  EXPECT_EQ(simplified.result.steps, full.result.steps);
  EXPECT_EQ(simplified.newton_iterations, full.newton_iterations);
  EXPECT_GT(simplified.linear_iterations, full.linear_iterations);
  EXPECT_EQ(full.simplified_updates, 0u);
  EXPECT_GT(simplified.simplified_updates, 0u);
  EXPECT_NEAR(*b.R1 / *a.R1, 1.0, 1e-9);
  EXPECT_NEAR(*b.r_contact_bottom / *a.r_contact_bottom, 1.0, 1e-9);
  EXPECT_LT(std::abs(simplified.final_volume - simplified.initial_volume),
            1e-10 * simplified.initial_volume);
}
