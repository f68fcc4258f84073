// PFHub benchmark 1b scene (spinodal decomposition) on a coarse mesh: the
// linear-solver options give the same trajectory, and the basic invariants
// of the scheme hold (docs/verification.md, PFHub section).
#include <gtest/gtest.h>

#include "pf_test_tools.h"

#include <cmath>

namespace
{
  livebridge::phase_field::Outcome
  run_pfhub(const std::string &reuse, const std::string &tag)
  {
    return pf_test::run_scene("pfhub_bm1b.prm",
                              {"Phase field/Degree=2",
                               "Mesh/Min level=4",
                               "Mesh/Max level=4",
                               "Time/End time=20",
                               "Output/Interval=10",
                               "Phase field/Time stepping/Scheme=bdf2",
                               "Phase field/Time stepping/Tolerance=1e-3",
                               "Phase field/Reuse factorisation=" + reuse},
                              tag);
  }
} // namespace

TEST(PhaseFieldPFHub, ReusedFactorsGiveTheSameTrajectory)
{
  const auto a = run_pfhub("true", "pfhub_reuse");
  const auto b = run_pfhub("false", "pfhub_direct");
  ASSERT_NEAR(a.final_time, 20.0, 1e-9);
  ASSERT_NEAR(b.final_time, 20.0, 1e-9);
  // the benchmark's initial energy (about 319 on resolved meshes)
  EXPECT_NEAR(a.initial_energy, 319.1, 1.0);
  // spinodal decomposition has started and F fell at every step
  EXPECT_LT(a.final_energy, a.initial_energy - 1.0);
  EXPECT_LT(a.max_energy_increase, 0.0);
  // int c is conserved by every linear solve
  EXPECT_LT(std::abs(a.final_volume - a.initial_volume) / a.initial_volume,
            1e-12);
  // GMRES with the reused factors did run (more linear iterations than
  // Newton iterations); without reuse every Newton iteration is one solve
  EXPECT_GT(a.linear_iterations, a.newton_iterations);
  EXPECT_EQ(b.linear_iterations, b.newton_iterations);
  // same trajectory to well below the time-stepping error
  EXPECT_EQ(a.result.steps, b.result.steps);
  EXPECT_NEAR(a.final_energy, b.final_energy, 1e-6 * a.final_energy);
}

namespace
{
  livebridge::phase_field::Outcome
  run_pfhub_scheme(const std::string &scheme,
                   const std::string &tolerance,
                   const std::string &tag)
  {
    return pf_test::run_scene("pfhub_bm1b.prm",
                              {"Phase field/Degree=1",
                               "Mesh/Min level=4",
                               "Mesh/Max level=4",
                               "Time/End time=20",
                               "Output/Interval=10",
                               "Phase field/Time stepping/Scheme=" + scheme,
                               "Phase field/Time stepping/Tolerance=" +
                                 tolerance},
                              tag);
  }
} // namespace

// Variable-step BDF2 (Scheme = bdf2): at the same tolerance it takes fewer
// steps than backward Euler and is far more accurate. Measured on this mesh
// (F(20)): BDF2 232.736 (tol 1e-3, 34 steps) and 232.751 (1e-4, 65 steps);
// backward Euler 232.145 (1e-3, 77 steps), 232.680 (1e-5, 717 steps).
TEST(PhaseFieldPFHub, BDF2IsSecondOrderAndKeepsTheInvariants)
{
  const auto coarse = run_pfhub_scheme("bdf2", "1e-3", "pfhub_bdf2_3");
  const auto fine   = run_pfhub_scheme("bdf2", "1e-4", "pfhub_bdf2_4");
  const auto euler  = run_pfhub_scheme("implicit", "1e-3", "pfhub_be_3");
  ASSERT_NEAR(coarse.final_time, 20.0, 1e-9);
  ASSERT_NEAR(fine.final_time, 20.0, 1e-9);
  ASSERT_NEAR(euler.final_time, 20.0, 1e-9);
  // F fell at every accepted step, and int c is conserved
  EXPECT_LT(coarse.max_energy_increase, 0.0);
  EXPECT_LT(fine.max_energy_increase, 0.0);
  EXPECT_LT(std::abs(coarse.final_volume - coarse.initial_volume) /
              coarse.initial_volume,
            1e-12);
  // the time error of BDF2 at 1e-3 (against 1e-4) is a small fraction of
  // that of backward Euler at the same tolerance
  const double e_bdf2  = std::abs(coarse.final_energy - fine.final_energy);
  const double e_euler = std::abs(euler.final_energy - fine.final_energy);
  EXPECT_LT(e_bdf2, 0.1 * e_euler);
  EXPECT_LT(e_bdf2, 1e-3 * fine.final_energy);
  EXPECT_LT(coarse.result.steps, euler.result.steps);
}
