// The paper's cylinder model (eq. 2) against its closed form and the
// numbers the paper quotes.
#include <deal.II/base/numbers.h>

#include <gtest/gtest.h>
#include <livebridge/cylinder_model.h>

#include <cmath>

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
