// Contact-line friction (Mechanics/Contact line mobility Gamma_w): the
// dynamic wetting condition kappa d_n phi + f_w'(phi) + Gamma_w^-1 d phi/dt = 0
// tends to the static one as Gamma_w -> infinity. A 45-degree sessile drop
// that starts as a 90-degree cap (prm/verification/sessile_drop.prm) spreads;
// at t = 0.1 h (the static run is then 3/4 of the way from r_c = 50.4 to
// 70.9 µm) its contact radius approaches the static run's monotonically, at
// first order in 1/Gamma_w, and a small Gamma_w spreads more slowly. The
// equilibrium does not depend on Gamma_w.
#include <gtest/gtest.h>

#include "pf_test_tools.h"

#include <cmath>

namespace
{
  livebridge::phase_field::Outcome
  spread(const std::string &gamma, const double t_end)
  {
    return pf_test::run_scene("sessile_drop.prm",
                              {"Mechanics/Contact angle=45",
                               "Phase field/Interface width=4",
                               "Mechanics/Contact line mobility=" + gamma,
                               "Time/End time=" + std::to_string(t_end),
                               "Output/Interval=" + std::to_string(t_end)},
                              "friction_" + gamma + "_" +
                                std::to_string((int)t_end));
  }
  double
  contact_radius(const livebridge::phase_field::Outcome &out)
  {
    EXPECT_TRUE(out.final_shape.r_contact_bottom);
    return out.final_shape.r_contact_bottom.value_or(0.0);
  }
} // namespace

TEST(PhaseFieldFriction, ConvergesToStaticCondition)
{
  const auto          ref = spread("0", 0.1);
  const double        r_s = contact_radius(ref);
  const double        r_0 = *ref.records.front().r_contact_bottom_um;
  std::vector<double> err;
  for (const std::string g : {"1", "10", "100", "1000"})
    {
      const auto   out = spread(g, 0.1);
      const double r   = contact_radius(out);
      err.push_back(r_s - r);
      std::cout << "Gamma_w = " << g << ": r_contact(0.1 h) = " << r
                << " um, static " << r_s << " um (start " << r_0
                << "), difference " << r_s - r << " um" << std::endl;
      EXPECT_LT(std::abs(out.final_volume - out.initial_volume),
                1e-10 * out.initial_volume);
      EXPECT_LE(out.max_energy_increase, 1e-12);
    }
  // the static run has spread a good part of the way
  EXPECT_GT(r_s - r_0, 0.5 * (70.9 - r_0));
  // friction slows spreading: behind the static run, more so for small Gamma_w
  for (std::size_t k = 0; k < err.size(); ++k)
    EXPECT_GT(err[k], 0.0) << "Gamma index " << k;
  for (std::size_t k = 1; k < err.size(); ++k)
    EXPECT_LT(err[k], err[k - 1]) << "Gamma index " << k;
  // Gamma_w = 1: less than a quarter of the static run's progress
  EXPECT_LT(r_s - err[0] - r_0, 0.25 * (r_s - r_0));
  // first order in 1/Gamma_w for large Gamma_w, and close at 1000
  EXPECT_GT(err[2] / err[3], 5.0);
  EXPECT_LT(err[3], 1e-3 * r_s);
}

TEST(PhaseFieldFriction, SameEquilibrium)
{
  const auto   st = spread("0", 1e5);
  const auto   fr = spread("1", 1e5);
  const double rs = contact_radius(st), rf = contact_radius(fr);
  std::cout << "equilibrium r_contact: static " << rs << " um, Gamma_w = 1 "
            << rf << " um" << std::endl;
  EXPECT_NEAR(rf / rs, 1.0, 1e-4);
}
