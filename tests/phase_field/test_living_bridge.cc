// The living bridge, fast variants of the scenes of prm/: the
// coupled film spreads at v_s, tissue is conserved with growth and films,
// the cylinder limit recovers the ODE's k, moving plates conserve volume,
// the small bridge ruptures and the run goes on, bridge.prm lasts 100 h.
// Full runs and figures: postprocess/validation.py, docs/validation.md.
#include <gtest/gtest.h>

#include <livebridge/observables.h>

#include "pf_test_tools.h"

#include <cmath>
#include <string>

namespace
{
  constexpr double alpha = 1 / 18.0, lambda = 42, h = 14, v_s = 20;

  /** Least-squares slope of the finite values of y(t) over t >= t_min. */
  double
  slope(const livebridge::phase_field::Outcome &out,
        std::optional<double> livebridge::ObservableRecord::*member,
        const double                                         t_min)
  {
    std::vector<double> t, y;
    for (const auto &r : out.records)
      if (r.t_h >= t_min && (r.*member))
        {
          t.push_back(r.t_h);
          y.push_back(*(r.*member));
        }
    return livebridge::fitted_slope(t, y);
  }
  /** Both film fronts advance at v_s (2 %) from t_min on, tissue is
   *  conserved (1e-6) and the bridge did not rupture. */
  void
  expect_films_at_v_s_and_books_closed(
    const livebridge::phase_field::Outcome &out,
    const double                            t_min,
    const std::string                      &label)
  {
    const double top =
      slope(out, &livebridge::ObservableRecord::R_film_top_um, t_min);
    const double bottom =
      slope(out, &livebridge::ObservableRecord::R_film_bottom_um, t_min);
    std::cout << label << ": front speed top " << top << ", bottom " << bottom
              << " um/h; mass balance " << out.result.max_mass_balance_error
              << std::endl;
    EXPECT_NEAR(top, v_s, 0.02 * v_s);
    EXPECT_NEAR(bottom, v_s, 0.02 * v_s);
    EXPECT_LT(out.result.max_mass_balance_error, 1e-6);
    EXPECT_FALSE(out.result.ruptured);
  }
} // namespace

// bridge.prm for 6 h: the films on both plates advance at v_s, tissue is
// conserved (bulk + films - grown) and the bridge neither ruptures nor
// leaves the plates.
TEST(LivingBridge, BridgeFilmSpeedAndMassBalance)
{
  const auto out = pf_test::run_prm("bridge.prm",
                                    {"Time/End time=6", "Output/Interval=1"},
                                    "living_bridge");
  ASSERT_EQ(out.records.size(), 7u);
  expect_films_at_v_s_and_books_closed(out, 2, "film");
  const auto &last = out.records.back();
  ASSERT_TRUE(last.V_film_um3 && last.R1_um);
  EXPECT_GT(*last.V_film_um3, 0.0);
  // the film took about 2 x 2 pi r_c h v_s per hour from the bridge
  const double Q = 2 * 2 * M_PI * *last.r_contact_top_um * h * v_s;
  EXPECT_GT(*last.V_film_um3, 0.8 * Q * 5);
  EXPECT_LT(*last.V_film_um3, 1.5 * Q * 6);
}

// bridge.prm at a loose step tolerance: steps long enough to carry the
// interface across cells between two remeshes. The nutrient's AMG
// hierarchy, kept from an earlier matrix of the mesh, is rebuilt when CG
// slows down (before it was, CG stalled in the first hour and the run
// failed); the films still advance at v_s and tissue is conserved.
TEST(LivingBridge, LargeStepsKeepTheQuasiStaticFieldsSolvable)
{
  const auto out =
    pf_test::run_prm("bridge.prm",
                     {"Time/End time=5",
                      "Output/Interval=1",
                      "Phase field/Time stepping/Tolerance=5e-2"},
                     "living_bridge_large_steps");
  ASSERT_EQ(out.records.size(), 6u);
  EXPECT_NEAR(out.final_time, 5.0, 1e-9);
  expect_films_at_v_s_and_books_closed(out, 2, "large steps");
}

// cylinder_limit.prm, coarse and short: the fitted k of R1(t) is within
// 0.1 alpha lambda of alpha lambda - 2 h v_s / b on both sides of b_crit.
TEST(LivingBridge, CylinderLimitRecoversTheOdeSlope)
{
  for (const double b : {203.0, 300.0})
    {
      const auto out =
        pf_test::run_prm("cylinder_limit.prm",
                         {"Geometry/Plate gap=" + std::to_string(b),
                          "Phase field/Interface width=8",
                          "Time/End time=8",
                          "Output/Interval=1"},
                         "cylinder_limit");
      const double k     = slope(out, &livebridge::ObservableRecord::R1_um, 1);
      const double k_ode = alpha * lambda - 2 * h * v_s / b;
      std::cout << "b = " << b << ": k = " << k << " um/h, ODE " << k_ode
                << ", mass balance " << out.result.max_mass_balance_error
                << std::endl;
      EXPECT_NEAR(k, k_ode, 0.1 * alpha * lambda) << "b = " << b;
      EXPECT_LT(out.result.max_mass_balance_error, 1e-6);
    }
}

// A closed static bridge between plates pulled apart at 20 µm/h: the ALE
// step keeps the volume to round-off and the gap follows b + speed t.
TEST(LivingBridge, MovingPlatesConserveVolume)
{
  const auto out =
    pf_test::run_scene("static_bridge.prm",
                       {"Geometry/Plate separation speed=20",
                        "Phase field/Time stepping/Steady state change=0",
                        "Mesh/Coarse levels first=0",
                        "Phase field/Time stepping/Maximum time step=0.05",
                        "Time/End time=1",
                        "Output/Interval=0.25"},
                       "moving_plates");
  std::cout << "volume error "
            << std::abs(out.final_volume - out.initial_volume) /
                 out.initial_volume
            << ", R1 " << out.records.front().R1_um.value_or(-1) << " -> "
            << out.final_shape.R1.value_or(-1) << std::endl;
  EXPECT_LT(std::abs(out.final_volume - out.initial_volume),
            1e-10 * out.initial_volume);
  EXPECT_LT(out.result.max_mass_balance_error, 1e-10);
  EXPECT_FALSE(out.result.ruptured);
  // the bridge got longer and thinner
  ASSERT_TRUE(out.final_shape.R1 && out.records.front().R1_um);
  EXPECT_LT(*out.final_shape.R1, *out.records.front().R1_um);
}

// The 3D living bridge with the planar film (PlateFilm) on both plates: a
// cylinder at theta = 90 deg (no relaxation transient), 0.6 h in
// bridge_3d.prm's cylinder, coarse: the quartic well at eps = 12 µm on
// GridGenerator's five-cell disk. The films' mean front radii advance at
// v_s, the books close, and the films hold about what the feet gave them.
TEST(LivingBridge, PlateFilm3DSpeedAndMassBalance)
{
  const auto out =
    pf_test::run_scene("bridge_3d.prm",
                       {"Phase field/Free energy=tissue",
                        "Phase field/Interface width=12",
                        "Phase field/Linear solver=direct",
                        "Phase field/Reuse factorisation=true",
                        "Phase field/Simplified Newton test=false",
                        "Mesh/Cylinder cells=five-cell disk",
                        "Mesh/Min level=1",
                        "Film/Active=true",
                        "Film/Plate film=planar",
                        "Model/Flow=darcy",
                        "Phase field/Mobility=1",
                        "Phase field/Korteweg mobility=true",
                        "Mechanics/Contact angle=90",
                        "Initial condition/Shape=cylinder",
                        "Time/End time=0.6",
                        "Output/Interval=0.1",
                        "Phase field/Time stepping/Maximum time step=0.05",
                        "Phase field/Time stepping/Steady state change=0",
                        "Phase field/Time stepping/Initial time step=1e-2",
                        "Phase field/Time stepping/Tolerance=1e-2"},
                       "plate_film_3d");
  ASSERT_EQ(out.records.size(), 7u);
  expect_films_at_v_s_and_books_closed(out, 0.2, "3D plate film");
  const auto &last = out.records.back();
  ASSERT_TRUE(last.V_film_um3 && last.r_contact_top_um);
  // at least the feet's edge flux 2 x 2 pi r_c h v_s over 0.5 h (the
  // receding feet add the plate they free)
  const double Q = 2 * 2 * M_PI * *last.r_contact_top_um * h * v_s;
  EXPECT_GT(*last.V_film_um3, 0.8 * Q * 0.5);
  EXPECT_LT(*last.V_film_um3, 1.5 * Q * 0.6);
}

// small_bridge.prm at eps = 6 um, 3 cells per interface, to 12 h: it
// ruptures (at 10.92 h with R1* = 29.24 um at eps = 4 um, 4 cells per
// interface, docs/validation.md; 10.86 h and 29.72 um at this resolution;
// the rupture radius is 2 eps = 12 um here, above the scene's 10 um), the
// obstacle energy's Newton iteration passes the pinch-off, the run goes on
// after the rupture, the films go on spreading without a foot, and tissue stays
// conserved through it.
TEST(LivingBridge, SmallBridgeRupturesAndTheRunGoesOn)
{
  const auto out = pf_test::run_prm("small_bridge.prm",
                                    {"Phase field/Interface width=6",
                                     "Mesh/Cells per interface=3",
                                     "Time/End time=12"},
                                    "small_bridge");
  std::cout << "ruptured " << out.result.ruptured << " at "
            << out.result.t_rupture << " h; final time " << out.final_time
            << " h; mass balance " << out.result.max_mass_balance_error
            << std::endl;
  ASSERT_TRUE(out.result.ruptured);
  // within 5 % of the full-resolution rupture time
  EXPECT_NEAR(out.result.t_rupture, 10.92, 0.05 * 10.92);
  const auto R1_star =
    livebridge::radius_before_rupture(out.records, out.result, 2.0);
  ASSERT_TRUE(R1_star);
  std::cout << "R1* " << *R1_star << " um" << std::endl;
  EXPECT_NEAR(*R1_star, 29.24, 0.05 * 29.24);
  // Stop at rupture = false: the run reached its end time, and the films,
  // unrooted once the feet have left the plates, kept spreading at v_s
  EXPECT_NEAR(out.final_time, 12.0, 1e-9);
  // t_rupture is located between steps: the first output after it
  const livebridge::ObservableRecord *at_rupture = nullptr;
  for (const auto &r : out.records)
    if (!at_rupture && r.t_h >= out.result.t_rupture)
      at_rupture = &r;
  const auto &last = out.records.back();
  ASSERT_TRUE(at_rupture && at_rupture->R_film_bottom_um &&
              last.R_film_bottom_um && last.R_film_top_um);
  EXPECT_LT(at_rupture->t_h - out.result.t_rupture,
            out.records[1].t_h - out.records[0].t_h + 1e-9);
  const double advance = *last.R_film_bottom_um - *at_rupture->R_film_bottom_um;
  const double expected = v_s * (last.t_h - at_rupture->t_h);
  std::cout << "film front after rupture: +" << advance << " um in "
            << last.t_h - at_rupture->t_h << " h" << std::endl;
  EXPECT_NEAR(advance, expected, 0.05 * expected);
  EXPECT_NEAR(*last.R_film_top_um, *last.R_film_bottom_um, 1.0);
  EXPECT_LT(out.result.max_mass_balance_error, 1e-6);
}

// bridge.prm at eps = 6 um, 3 cells per interface, the full 100 h: the
// bridge does not rupture (the paper's quasi-stable bridge) and thins
// slowly; at the full resolution (eps = 4) R1(100 h) = 153.5 um and
// k = -0.237 um/h (docs/validation.md).
TEST(LivingBridge, BridgeDoesNotRuptureIn100Hours)
{
  const auto out = pf_test::run_prm("bridge.prm",
                                    {"Phase field/Interface width=6",
                                     "Mesh/Cells per interface=3",
                                     "Output/Interval=5"},
                                    "bridge_100h");
  ASSERT_FALSE(out.records.empty());
  const auto &last = out.records.back();
  ASSERT_TRUE(last.R1_um);
  const auto k = livebridge::thinning_velocity(out.records, out.result);
  std::cout << "ruptured " << out.result.ruptured << "; R1(" << last.t_h
            << " h) = " << *last.R1_um << " um; k = " << (k ? *k : 0.0)
            << " um/h; mass balance " << out.result.max_mass_balance_error
            << std::endl;
  EXPECT_FALSE(out.result.ruptured);
  EXPECT_NEAR(out.final_time, 100.0, 1e-9);
  EXPECT_NEAR(*last.R1_um, 153.5, 0.03 * 153.5);
  ASSERT_TRUE(k);
  EXPECT_LT(*k, 0.0);
  EXPECT_GT(*k, -0.5);
  EXPECT_LT(out.result.max_mass_balance_error, 1e-6);
}
