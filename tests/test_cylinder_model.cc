// The paper's cylinder model (eq. 2) against its closed form and the
// numbers the paper quotes.
#include <deal.II/base/numbers.h>

#include <gtest/gtest.h>
#include <livebridge/cylinder_model.h>

#include <array>
#include <cmath>
#include <string>

using namespace livebridge;
using dealii::numbers::PI;

namespace
{
  BiologyParameters
  paper_biology()
  {
    return BiologyParameters(); // the defaults are the paper's values
  }
} // namespace

TEST(CylinderModel, ClosedFormAtSeveralParameterSets)
{
  struct Case
  {
    double R0, C, t_d, v_s;
  };
  for (const Case c : {Case{180, 0.3, 18, 20},
                       Case{80, 0.4, 18, 20},
                       Case{120, 0.2, 30, 14},
                       Case{60, 0.35, 16, 25}})
    {
      BiologyParameters bio  = paper_biology();
      bio.doubling_time      = c.t_d;
      bio.spreading_velocity = c.v_s;
      const double        b  = 2 * c.R0 * (1 - c.C);
      const double        V0 = 4.0 / 3.0 * PI * std::pow(c.R0, 3);
      const CylinderModel model(bio, b, V0);
      const double        k    = 42.0 / c.t_d - 2 * 14.0 * c.v_s / b;
      const double        R1_0 = std::sqrt(V0 / (PI * b));
      EXPECT_NEAR(model.initial_radius(), R1_0, 1e-12 * R1_0);
      EXPECT_NEAR(model.k_late(), k, 1e-13);
      for (const double t : {0.0, 7.5, 33.0})
        {
          EXPECT_NEAR(model.radius(t), k * t + R1_0, 1e-10);
          // Volume balance closes: V + V_film = V0 + grown.
          EXPECT_NEAR(model.volume(t) + model.film_volume(t),
                      V0 + model.grown_volume(t),
                      1e-9 * V0);
        }
      if (k < 0)
        EXPECT_NEAR(model.rupture_time(0.0), -R1_0 / k, 1e-9);
      else
        EXPECT_LT(model.rupture_time(0.0), 0.0);
    }
}

TEST(CylinderModel, CriticalGapOfThePaper)
{
  // b_crit = 2 h v_s / (alpha lambda) = 2*14*20/(42/18) = 240 µm.
  EXPECT_NEAR(CylinderModel::critical_gap(paper_biology()), 240.0, 1e-9);
}

TEST(CylinderModel, StableBridgesAtC02NeedR0AtLeast150)
{
  const BiologyParameters bio = paper_biology();
  EXPECT_NEAR(CylinderModel::critical_aggregate_radius(bio, 0.2), 150.0, 1e-9);
  for (const double R0 : {140.0, 149.0, 151.0, 160.0})
    {
      const double        b = 2 * R0 * 0.8;
      const CylinderModel model(bio, b, 4.0 / 3.0 * PI * R0 * R0 * R0);
      EXPECT_EQ(model.k_late() >= 0, R0 >= 150.0) << "R0 = " << R0;
    }
}

TEST(CylinderModel, EarlySpreadingPhaseIsPiecewiseLinear)
{
  BiologyParameters bio        = paper_biology();
  bio.early_phase_duration     = 10.0;
  bio.early_spreading_velocity = 14.0;
  const double        b = 126.0, V0 = 4.0 / 3.0 * PI * std::pow(105.0, 3);
  const CylinderModel model(bio, b, V0);
  const double        k1 = 42.0 / 18 - 2 * 14 * 14.0 / b,
               k2        = 42.0 / 18 - 2 * 14 * 20.0 / b;
  EXPECT_NEAR(model.radius(5) - model.radius(0), 5 * k1, 1e-10);
  EXPECT_NEAR(model.radius(30) - model.radius(10), 20 * k2, 1e-10);
  EXPECT_NEAR(model.volume(30) + model.film_volume(30),
              V0 + model.grown_volume(30),
              1e-9 * V0);
  const double t_r = model.rupture_time(20.0);
  EXPECT_NEAR(model.radius(t_r), 20.0, 1e-9);
}

TEST(CylinderModel, GrowthOffLeavesTheFilmLossAlone)
{
  BiologyParameters bio = paper_biology();
  bio.growth            = false;
  const double        b = 252.0, V0 = 4.0 / 3.0 * PI * std::pow(180.0, 3);
  const CylinderModel model(bio, b, V0);
  const double        k = -2.0 * 14.0 * 20.0 / b;
  EXPECT_EQ(model.k_late(), k);
  EXPECT_EQ(model.k(3.0), k);
  EXPECT_EQ(model.grown_volume(50.0), 0.0);
  for (const double t : {0.0, 10.0, 50.0})
    {
      EXPECT_NEAR(model.radius(t), model.initial_radius() + k * t, 1e-10);
      EXPECT_NEAR(model.volume(t) + model.film_volume(t), V0, 1e-12 * V0);
    }
  // with growth the same bridge does not rupture (b > b_crit); without it
  // R1 vanishes at R1(0) / |k|
  EXPECT_NEAR(model.rupture_time(0.0), model.initial_radius() / -k, 1e-9);
  EXPECT_LT(CylinderModel(paper_biology(), b, V0).rupture_time(0.0), 0.0);
}

TEST(CylinderModel, FilmsOffLeaveTheGrowthAlone)
{
  const BiologyParameters bio = paper_biology();
  const double            b = 96.0, V0 = 4.0 / 3.0 * PI * std::pow(80.0, 3);
  const CylinderModel     model(bio, b, V0, 0.0, false);
  const double            k = bio.growth_rate() * bio.proliferation_depth;
  EXPECT_EQ(model.k_late(), k);
  EXPECT_NEAR(k, 42.0 / 18.0, 1e-15);
  EXPECT_EQ(model.film_volume(40.0), 0.0);
  for (const double t : {0.0, 15.0, 40.0})
    {
      EXPECT_NEAR(model.radius(t), model.initial_radius() + k * t, 1e-10);
      EXPECT_NEAR(model.volume(t), V0 + model.grown_volume(t), 1e-12 * V0);
    }
  // the small bridge (k = -3.5 µm/h with films) now grows
  EXPECT_LT(model.rupture_time(0.0), 0.0);
}

namespace
{
  /** Classical RK4 with n steps over [t0, t1] of y = (V, grown, shed),
   *  dV/dt = growth - loss on the cylinder V = pi R1^2 b(t), with a
   *  constant spreading velocity v_s. */
  std::array<double, 3>
  integrate_cylinder(const BiologyParameters &bio,
                     const double             b0,
                     const double             v,
                     const bool               films,
                     const double             v_s,
                     std::array<double, 3>    y,
                     const double             t0,
                     const double             t1,
                     const unsigned int       n)
  {
    const double alpha_lambda =
      bio.growth ? bio.growth_rate() * bio.proliferation_depth : 0.0;
    const auto rhs = [&](const double t, const std::array<double, 3> &y) {
      const double b = b0 + v * t, R = std::sqrt(y[0] / (PI * b));
      const double growth = alpha_lambda * 2 * PI * R * b;
      const double loss   = films ? 4 * PI * R * bio.film_thickness * v_s : 0;
      return std::array<double, 3>{growth - loss, growth, loss};
    };
    const double dt = (t1 - t0) / n;
    for (unsigned int i = 0; i < n; ++i)
      {
        const double t  = t0 + i * dt;
        const auto   k1 = rhs(t, y);
        auto         y2 = y, y3 = y, y4 = y;
        for (int c = 0; c < 3; ++c)
          y2[c] += 0.5 * dt * k1[c];
        const auto k2 = rhs(t + 0.5 * dt, y2);
        for (int c = 0; c < 3; ++c)
          y3[c] += 0.5 * dt * k2[c];
        const auto k3 = rhs(t + 0.5 * dt, y3);
        for (int c = 0; c < 3; ++c)
          y4[c] += dt * k3[c];
        const auto k4 = rhs(t + dt, y4);
        for (int c = 0; c < 3; ++c)
          y[c] += dt / 6 * (k1[c] + 2 * k2[c] + 2 * k3[c] + k4[c]);
      }
    return y;
  }
} // namespace

TEST(CylinderModel, MovingPlatesMatchAFineStepIntegration)
{
  struct Case
  {
    double R0, C, v;
    bool   growth, films;
    double early; // early phase duration [h]
  };
  for (const Case c : {Case{160, 0.1, 30, true, true, 0},
                       Case{80, 0.4, 5, true, true, 10},
                       Case{120, 0.3, 60, false, true, 0},
                       Case{120, 0.3, 60, true, false, 0},
                       Case{100, 0.2, 1e-3, true, true, 0}})
    {
      BiologyParameters bio    = paper_biology();
      bio.growth               = c.growth;
      bio.early_phase_duration = c.early;
      const double        b    = 2 * c.R0 * (1 - c.C);
      const double        V0   = 4.0 / 3.0 * PI * std::pow(c.R0, 3);
      const CylinderModel model(bio, b, V0, c.v, c.films);
      // R1 reaches 0 at most once: integrate up to 80 % of that time
      const double t_r     = model.rupture_time(0.0);
      unsigned int checked = 0;
      for (const double t : {c.early > 0 ? 0.5 * c.early : 3.0, 20.0})
        {
          if (t_r >= 0 && t > 0.8 * t_r)
            continue;
          ++checked;
          // RK4 on each piece of constant v_s (early phase, then late)
          const double t_early = std::min(t, c.early);
          auto         y       = integrate_cylinder(bio,
                                      b,
                                      c.v,
                                      c.films,
                                      bio.early_spreading_velocity,
                                      {V0, 0, 0},
                                      0,
                                      t_early,
                                      4000);
          y                    = integrate_cylinder(
            bio, b, c.v, c.films, bio.spreading_velocity, y, t_early, t, 4000);
          const std::array<double, 3> fine = {
            std::sqrt(y[0] / (PI * (b + c.v * t))), y[1], y[2]};
          const std::string what = "R0 " + std::to_string(c.R0) + " v " +
                                   std::to_string(c.v) + " t " +
                                   std::to_string(t);
          EXPECT_NEAR(model.plate_gap(t), b + c.v * t, 1e-12 * b) << what;
          EXPECT_NEAR(model.radius(t), fine[0], 1e-9 * fine[0]) << what;
          EXPECT_NEAR(model.grown_volume(t), fine[1], 1e-9 * V0) << what;
          EXPECT_NEAR(model.film_volume(t), fine[2], 1e-9 * V0) << what;
          // the closed forms balance to round-off
          EXPECT_NEAR(model.volume(t) + model.film_volume(t),
                      V0 + model.grown_volume(t),
                      1e-13 * V0)
            << what;
          // k = dR1/dt
          const double h = 1e-4;
          EXPECT_NEAR(model.k(t),
                      (model.radius(t + h) - model.radius(t - h)) / (2 * h),
                      1e-6)
            << what;
        }
      EXPECT_EQ(checked, 2u) << "R0 " << c.R0;
    }
}

TEST(CylinderModel, MovingPlatesWithoutGrowthAndFilmsKeepTheVolume)
{
  BiologyParameters bio = paper_biology();
  bio.growth            = false;
  const double        b = 200.0, V0 = 4.0 / 3.0 * PI * std::pow(120.0, 3);
  const CylinderModel model(bio, b, V0, 25.0, false);
  for (const double t : {1.0, 10.0, 100.0})
    {
      EXPECT_NEAR(model.volume(t), V0, 1e-13 * V0);
      EXPECT_NEAR(model.radius(t),
                  model.initial_radius() * std::sqrt(b / (b + 25.0 * t)),
                  1e-12 * model.initial_radius());
    }
  EXPECT_LT(model.rupture_time(0.0), 0.0); // thins but never vanishes
  EXPECT_NEAR(model.radius(model.rupture_time(20.0)), 20.0, 1e-9);
}

TEST(CylinderModel, SlowPlatesTendToFixedPlates)
{
  // the closed form has no 1/v cancellation: v = 1e-12 µm/h (b changes by
  // 3e-13 relative over 30 h) is fixed plates to 1e-12, also across an early
  // phase (a form with 1/v would lose 13 digits here)
  BiologyParameters bio    = paper_biology();
  bio.early_phase_duration = 10.0;
  const double        b = 126.0, V0 = 4.0 / 3.0 * PI * std::pow(105.0, 3);
  const CylinderModel fixed(bio, b, V0), slow(bio, b, V0, 1e-12);
  for (const double t : {5.0, 10.0, 30.0})
    {
      EXPECT_NEAR(slow.radius(t), fixed.radius(t), 1e-12 * fixed.radius(t));
      EXPECT_NEAR(slow.film_volume(t), fixed.film_volume(t), 1e-12 * V0);
      EXPECT_NEAR(slow.grown_volume(t), fixed.grown_volume(t), 1e-12 * V0);
    }
  EXPECT_NEAR(slow.rupture_time(20.0), fixed.rupture_time(20.0), 1e-9);
}

TEST(CylinderModel, MovingPlatesRuptureAtTheFirstCrossing)
{
  // Growing and thinning, pulled apart: R1 falls below 40 µm, then the
  // growth term wins again. rupture_time is the first crossing.
  const BiologyParameters bio = paper_biology();
  const double            b = 96.0, V0 = 4.0 / 3.0 * PI * std::pow(80.0, 3);
  const CylinderModel     model(bio, b, V0, 10.0);
  const double            R_r = 40.0;
  const double            t_r = model.rupture_time(R_r);
  ASSERT_GT(t_r, 0.0);
  EXPECT_NEAR(model.radius(t_r), R_r, 1e-9);
  for (double t = 0; t < t_r; t += t_r / 200)
    EXPECT_GT(model.radius(t), R_r) << "t = " << t;
}
