// The spreading film alone: front speed and volume balance.
#include <deal.II/base/numbers.h>

#include <gtest/gtest.h>
#include <livebridge/film.h>
#include <livebridge/observables.h>

#include <cmath>

using namespace livebridge;

namespace
{
  /** Fitted front speed over [t0, t1] sampled every hour. */
  double
  front_speed(RadialFilm  &film,
              const double t0,
              const double t1,
              const double r_root)
  {
    std::vector<double> t, R;
    for (double s = 0; s <= t1 + 1e-12; s += 1.0)
      {
        film.advance_to(s, r_root);
        if (s >= t0)
          {
            t.push_back(film.time());
            R.push_back(film.front_radius());
          }
      }
    return fitted_slope(t, R);
  }
} // namespace

TEST(Film, FrontAdvancesAtTheSpreadingVelocity)
{
  for (const double D : {0.0, 0.5})
    for (const double r_root : {60.0, 180.0})
      {
        BiologyParameters bio;
        FilmParameters    fp;
        fp.diffusivity = D;
        RadialFilm   film(bio, fp, r_root, r_root + 2000);
        const double v = front_speed(film, 20, 80, r_root);
        EXPECT_NEAR(v, bio.spreading_velocity, 0.02 * bio.spreading_velocity)
          << "D_f = " << D << ", r_root = " << r_root;
        EXPECT_LT(film.balance_error(), 1e-12);
        std::cout << "D_f = " << D << " um^2/h, r_root = " << r_root
                  << " um: edge speed " << v << " um/h, rho(edge) at 80 h "
                  << "R = " << film.front_radius()
                  << " um, rho = 1/2 at R = " << film.half_density_radius()
                  << " um\n";
      }
}

TEST(Film, EarlyPhaseIsSlower)
{
  BiologyParameters bio;
  bio.early_phase_duration = 10;
  FilmParameters fp;
  RadialFilm     film(bio, fp, 180, 2500);
  film.advance_to(10, 180);
  const double R10 = film.front_radius();
  film.advance_to(70, 180);
  // Between 10 h and 70 h the front moves at 20 µm/h; before, at most 14.
  EXPECT_NEAR((film.front_radius() - R10) / (film.time() - 10), 20.0, 0.4);
  EXPECT_LE(R10, 180 + 14 * 10 + fp.mesh_spacing);
}

TEST(Film, VolumeBalanceClosesWithAMovingFoot)
{
  BiologyParameters bio;
  FilmParameters    fp;
  fp.diffusivity = 2.0;
  RadialFilm film(bio, fp, 150, 2500);
  for (double t = 1; t <= 60; t += 1)
    {
      // The foot first spreads, then retracts.
      const double r_root = 150 + 30 * std::sin(t / 10);
      film.advance_to(t, r_root);
      EXPECT_LT(film.balance_error(), 1e-12) << "t = " << t;
    }
  EXPECT_GT(film.grown(), 0.0);
  EXPECT_GT(film.root_inflow(), 0.0);
  // Without growth, the inflow alone makes the film: h 2 pi r_root v_s t.
  bio.doubling_time = 1e4;
  fp.diffusivity    = 0;
  RadialFilm plain(bio, fp, 100, 1500);
  plain.advance_to(30, 100);
  const double expected = bio.film_thickness * 2 * dealii::numbers::PI * 100 *
                          bio.spreading_velocity * plain.time();
  EXPECT_NEAR(plain.root_inflow(), expected, 1e-9 * expected);
}
