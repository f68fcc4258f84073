// The 2-D film on a plate (3D scenes): front speed for round and square
// feet, agreement with the radial film, volume balance with growth and with
// a moving (receding) foot.
#include <deal.II/base/numbers.h>

#include <gtest/gtest.h>
#include <livebridge/film.h>
#include <livebridge/observables.h>
#include <livebridge/plate_film.h>

#include <cmath>

using namespace livebridge;

namespace
{
  constexpr double pi = dealii::numbers::PI;

  PlateFilm::Foot
  disc(const PlateFilm &film, const double R)
  {
    return film.sample_foot(
      [R](double x, double y) { return x * x + y * y <= R * R; });
  }

  /** Distance from the origin along (cos a, sin a) to the curve at
   *  distance W from the square |x|, |y| <= s (bisection). */
  double
  offset_square_radius(const double s, const double W, const double a)
  {
    auto dist = [s](double x, double y) {
      const double dx = std::max(std::abs(x) - s, 0.0);
      const double dy = std::max(std::abs(y) - s, 0.0);
      return std::hypot(dx, dy);
    };
    double lo = 0, hi = 10 * (s + W);
    for (int k = 0; k < 100; ++k)
      {
        const double m = 0.5 * (lo + hi);
        (dist(m * std::cos(a), m * std::sin(a)) < W ? lo : hi) = m;
      }
    return 0.5 * (lo + hi);
  }
} // namespace

// (1) A round foot of fixed radius: the front (mean radius sqrt(A/pi) and
// along rays) advances at v_s within 2 % and agrees with RadialFilm's.
TEST(PlateFilm, RoundFootFrontMatchesTheRadialFilm)
{
  BiologyParameters bio;
  FilmParameters    fp;
  fp.mesh_spacing  = 4;
  const double v_s = bio.spreading_velocity, T = 40;
  for (const double R : {60.0, 180.0})
    {
      const auto inside = [R](double x, double y) {
        return x * x + y * y <= R * R;
      };
      PlateFilm           plate(bio, fp, R + v_s * T + 40, inside);
      RadialFilm          radial(bio, fp, R, R + v_s * T + 40);
      const auto          foot = plate.sample_foot(inside);
      std::vector<double> t, mean, ray0, ray30, radial_front;
      double              max_difference = 0;
      for (double s = 1; s <= T + 1e-12; s += 1)
        {
          plate.advance_to(s, foot);
          radial.advance_to(s, R);
          if (s < 10)
            continue;
          t.push_back(plate.time());
          mean.push_back(plate.front_radius());
          ray0.push_back(plate.front_along(0, 0, 1, 0));
          ray30.push_back(
            plate.front_along(0, 0, std::cos(pi / 6), std::sin(pi / 6)));
          radial_front.push_back(radial.front_radius());
          max_difference =
            std::max(max_difference,
                     std::abs(plate.front_radius() - radial.front_radius()));
        }
      const double v_mean = fitted_slope(t, mean);
      const double v_0 = fitted_slope(t, ray0), v_30 = fitted_slope(t, ray30);
      std::cout << "R_foot = " << R << " um: front speed (mean radius) "
                << v_mean << ", along 0 deg " << v_0 << ", 30 deg " << v_30
                << " um/h (v_s " << v_s << "); radial film "
                << fitted_slope(t, radial_front)
                << " um/h; max |R_plate - R_radial| " << max_difference
                << " um; at " << T << " h R = " << plate.front_radius()
                << " (radial " << radial.front_radius()
                << "), V = " << plate.volume() << " (radial " << radial.volume()
                << ") um^3; balance " << plate.balance_error() << std::endl;
      EXPECT_NEAR(v_mean, v_s, 0.02 * v_s) << "R = " << R;
      EXPECT_NEAR(v_0, v_s, 0.02 * v_s) << "R = " << R;
      EXPECT_NEAR(v_30, v_s, 0.02 * v_s) << "R = " << R;
      // same front within two grid spacings at every hour
      EXPECT_LT(max_difference, 2 * fp.mesh_spacing) << "R = " << R;
      EXPECT_LT(plate.balance_error(), 1e-12);
    }
}

// (2) A square foot: the front is at distance v_s t from the foot within
// two grid spacings along rays at 0, 20, 45 and 70 degrees (the offset
// curve of a square: straight sides joined by quarter circles), and moves
// at v_s.
TEST(PlateFilm, SquareFootFrontIsAtDistanceVsT)
{
  BiologyParameters bio;
  FilmParameters    fp;
  fp.mesh_spacing  = 4;
  const double v_s = bio.spreading_velocity, T = 30, s = 80;
  const auto   inside = [s](double x, double y) {
    return std::abs(x) <= s && std::abs(y) <= s;
  };
  PlateFilm  plate(bio, fp, std::sqrt(2) * s + v_s * T + 40, inside);
  const auto foot = plate.sample_foot(inside);
  for (const double t : {10.0, 20.0, 30.0})
    {
      plate.advance_to(t, foot);
      const double W = v_s * plate.time();
      for (const double degrees : {0.0, 20.0, 45.0, 70.0})
        {
          const double a = degrees * pi / 180;
          const double measured =
            plate.front_along(0, 0, std::cos(a), std::sin(a));
          const double expected = offset_square_radius(s, W, a);
          std::cout << "t = " << plate.time() << " h, " << degrees
                    << " deg: front at " << measured << " um, distance v_s t "
                    << "from the square at " << expected << " um (error "
                    << measured - expected << ")" << std::endl;
          EXPECT_NEAR(measured, expected, 2 * fp.mesh_spacing)
            << "t = " << t << ", " << degrees << " deg";
        }
    }
  EXPECT_LT(plate.balance_error(), 1e-12);
}

// (3) Volume balance with growth (fast doubling) and film diffusion, and
// without growth the root inflow is h v_s (perimeter) t.
TEST(PlateFilm, VolumeBalanceClosesWithGrowth)
{
  BiologyParameters bio;
  bio.doubling_time = 6; // strong growth
  FilmParameters fp;
  fp.mesh_spacing = 4;
  fp.diffusivity  = 2.0;
  const double R = 100, T = 20;
  const auto   inside = [R](double x, double y) {
    return x * x / (1.5 * 1.5) + y * y <= R * R; // an ellipse
  };
  PlateFilm  plate(bio, fp, 1.5 * R + bio.spreading_velocity * T + 40, inside);
  const auto foot = plate.sample_foot(inside);
  for (double t = 1; t <= T; t += 1)
    {
      plate.advance_to(t, foot);
      ASSERT_LT(plate.balance_error(), 1e-10) << "t = " << t;
    }
  std::cout << "growth on: V = " << plate.volume() << " um^3, inflow "
            << plate.root_inflow() << ", grown " << plate.grown()
            << ", balance " << plate.balance_error() << std::endl;
  EXPECT_GT(plate.grown(), 0.0);
  EXPECT_GT(plate.root_inflow(), 0.0);
  // where the film took its volume (the sink's pattern) adds up to the
  // inflow, also across a change of the foot
  plate.clear_taken();
  const double inflow = plate.root_inflow();
  plate.advance_to(T + 1, plate.sample_foot([R](double x, double y) {
    return x * x / (1.4 * 1.4) + y * y <= R * R;
  }));
  double taken = 0;
  for (const auto &[cell, volume] : plate.taken())
    taken += volume;
  EXPECT_NEAR(taken, plate.root_inflow() - inflow, 1e-9 * taken);

  // No growth, no diffusion: the inflow is h v_s 2 pi R t (round foot).
  BiologyParameters plain_bio;
  plain_bio.doubling_time = 1e6;
  FilmParameters plain_fp;
  plain_fp.mesh_spacing = 2;
  PlateFilm plain(plain_bio,
                  plain_fp,
                  R + 20 * 10 + 40,
                  [R](double x, double y) { return x * x + y * y <= R * R; });
  plain.advance_to(10, disc(plain, R));
  const double expected = plain_bio.film_thickness * 2 * pi * R *
                          plain_bio.spreading_velocity * plain.time();
  std::cout << "no growth: root inflow " << plain.root_inflow()
            << " um^3, h v_s 2 pi R t = " << expected << " (ratio "
            << plain.root_inflow() / expected << ")" << std::endl;
  EXPECT_NEAR(plain.root_inflow(), expected, 0.01 * expected);
  EXPECT_LT(plain.balance_error(), 1e-12);
}

// (4) A foot that spreads and then recedes, in both receding modes: the
// books close at every step; a receding foot that leaves film hands the
// freed area to the film at density 1.
TEST(PlateFilm, MovingFootKeepsTheBooks)
{
  for (const std::string mode : {"leaves film", "retracts"})
    {
      BiologyParameters bio;
      FilmParameters    fp;
      fp.mesh_spacing  = 4;
      fp.receding_foot = mode;
      fp.diffusivity   = 1.0;
      const double R0  = 150;
      PlateFilm    film(bio,
                     fp,
                     R0 + 30 + bio.spreading_velocity * 24 + 40,
                     [R0](double x, double y) {
                       return x * x + y * y <= R0 * R0;
                     });
      for (double t = 1; t <= 24; t += 1)
        {
          // spreads to about 170 µm, then recedes to about 95 µm
          const double R = R0 + 30 * std::sin(t / 4) - 2 * t;
          film.advance_to(t, disc(film, R));
          ASSERT_LT(film.balance_error(), 1e-10) << mode << ", t = " << t;
        }
      std::cout << mode << ": V = " << film.volume() << " um^3, inflow "
                << film.root_inflow() << ", grown " << film.grown()
                << ", balance " << film.balance_error() << std::endl;
      EXPECT_GT(film.root_inflow(), 0.0);
      // an instant recession to 75 µm: the freed cells become film of
      // density 1 taken from the bridge (leaves film) or bare plate
      const std::size_t cells_before = film.foot_cells();
      const double      inflow = film.root_inflow(), V = film.volume();
      film.advance_to(film.time(), disc(film, 75));
      const double freed = double(cells_before - film.foot_cells()) *
                           fp.mesh_spacing * fp.mesh_spacing *
                           bio.film_thickness;
      const double expected = mode == "leaves film" ? freed : 0.0;
      EXPECT_NEAR(film.root_inflow() - inflow, expected, 1e-9 * freed);
      EXPECT_NEAR(film.volume() - V, expected, 1e-9 * freed);
      EXPECT_LT(film.balance_error(), 1e-10);
    }
}

// A round foot off the axis and two separate feet (two aggregates): the
// front is at R + v_s t from each foot's centre within two grid spacings
// on the sides facing away, and the books close.
TEST(PlateFilm, OffCentreAndTwoFeet)
{
  BiologyParameters bio;
  FilmParameters    fp;
  fp.mesh_spacing  = 4;
  const double v_s = bio.spreading_velocity, R = 60, T = 15;
  // off-centre foot at (150, -80)
  const auto off = [R](double x, double y) {
    return std::hypot(x - 150, y + 80) <= R;
  };
  PlateFilm one(bio, fp, 150 + R + v_s * T + 40, off);
  one.advance_to(T, one.sample_foot(off));
  for (const double degrees : {0.0, 90.0, 200.0, 300.0})
    {
      const double a     = degrees * pi / 180;
      const double front = one.front_along(150, -80, std::cos(a), std::sin(a));
      std::cout << "off-centre foot, " << degrees << " deg: front at " << front
                << " um from its centre, R + v_s t = " << R + v_s * one.time()
                << std::endl;
      EXPECT_NEAR(front, R + v_s * one.time(), 2 * fp.mesh_spacing)
        << degrees << " deg";
    }
  EXPECT_LT(one.balance_error(), 1e-12);
  // two feet at (-120, 0) and (120, 0): outward along the x axis
  const auto two = [R](double x, double y) {
    return std::hypot(x + 120, y) <= R || std::hypot(x - 120, y) <= R;
  };
  PlateFilm pair(bio, fp, 120 + R + v_s * T + 40, two);
  pair.advance_to(T, pair.sample_foot(two));
  const double right = pair.front_along(120, 0, 1, 0);
  const double left  = pair.front_along(-120, 0, -1, 0);
  std::cout << "two feet: fronts at " << right << " and " << left
            << " um from the centres, R + v_s t = " << R + v_s * pair.time()
            << "; covered area " << pair.covered_area() << " um^2" << std::endl;
  EXPECT_NEAR(right, R + v_s * pair.time(), 2 * fp.mesh_spacing);
  EXPECT_NEAR(left, R + v_s * pair.time(), 2 * fp.mesh_spacing);
  // the films met between the feet: the plate between them is covered
  EXPECT_GE(pair.density_at(0, 0), PlateFilm::edge_density);
  EXPECT_LT(pair.balance_error(), 1e-12);
}
