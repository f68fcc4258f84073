// The tissue free energies: derivatives against finite differences, the
// convex/concave split, the interface tension and width of the 1-D profile,
// Young's law of the plate energy, and the bulk stiffness of the obstacle
// that keeps tissue out of the medium.
#include <deal.II/base/quadrature_lib.h>

#include <livebridge/phase_field/free_energy.h>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

namespace
{
  using namespace livebridge::phase_field;

  constexpr double sigma = 6, eps = 4, theta = 2.0; // theta in radians

  std::vector<std::shared_ptr<const FreeEnergy>>
  tissue_energies()
  {
    return {std::make_shared<TissueDoubleWell>(sigma, eps, theta),
            std::make_shared<ObstacleTissueEnergy>(sigma, eps, theta, 1e-3)};
  }

  /** Central difference of g at x. */
  template <typename G>
  double
  slope(const G &g, const double x, const double h = 1e-6)
  {
    return (g(x + h) - g(x - h)) / (2 * h);
  }

  /** int_0^1 sqrt(2 kappa f(phi)) dphi: the tension of the 1-D profile. */
  double
  profile_tension(const FreeEnergy &e)
  {
    const dealii::QGauss<1> rule(40);
    double                  s = 0;
    // the obstacle's wells are pieces: integrate over many sub-intervals
    const unsigned int n = 200;
    for (unsigned int k = 0; k < n; ++k)
      for (unsigned int i = 0; i < rule.size(); ++i)
        {
          const double phi = (k + rule.point(i)[0]) / n;
          s += rule.weight(i) / n *
               std::sqrt(2 * e.gradient_coefficient() *
                         std::max(e.bulk(phi), 0.0));
        }
    return s;
  }
} // namespace

TEST(FreeEnergy, DerivativesMatchFiniteDifferences)
{
  auto energies = tissue_energies();
  // the far medium's obstacle: a stiffer medium well
  energies.push_back(
    std::make_shared<ObstacleTissueEnergy>(sigma, eps, theta, 1e-3, 1e-5));
  for (const auto &e : energies)
    for (double phi = -0.2; phi <= 1.2; phi += 0.0137)
      {
        SCOPED_TRACE(e->name() + " at phi = " + std::to_string(phi));
        const double fd1 = slope([&](double x) { return e->bulk(x); }, phi);
        const double fd2 =
          slope([&](double x) { return e->bulk_derivative(x); }, phi);
        const double scale = std::abs(e->bulk_second(phi)) + 1;
        EXPECT_NEAR(e->bulk_derivative(phi), fd1, 1e-5 * scale);
        // f'' of the obstacle jumps at delta and 1 - delta: skip those
        if (std::abs(phi - 1e-3) > 1e-5 && std::abs(phi - 1 + 1e-3) > 1e-5 &&
            std::abs(phi - 1e-5) > 2e-6)
          EXPECT_NEAR(e->bulk_second(phi), fd2, 1e-4 * scale);
        EXPECT_NEAR(e->convex_derivative(phi) + e->concave_derivative(phi),
                    e->bulk_derivative(phi),
                    1e-10 * scale);
        EXPECT_GE(e->convex_second(phi), 0.0);
        EXPECT_LE(slope([&](double x) { return e->concave_derivative(x); },
                        phi),
                  1e-8);
        EXPECT_NEAR(e->wall_derivative(phi),
                    slope([&](double x) { return e->wall(x); }, phi),
                    1e-6 * sigma);
        EXPECT_NEAR(e->wall_second(phi),
                    slope([&](double x) { return e->wall_derivative(x); }, phi),
                    1e-4 * sigma);
        // the stabiliser bounds the wall curvature (convex splitting)
        EXPECT_LE(std::abs(e->wall_second(phi)),
                  e->wall_stabiliser() * (1 + 1e-12));
      }
}

TEST(FreeEnergy, ProfileHasTensionSigmaAndWidthEps)
{
  for (const auto &e : tissue_energies())
    {
      SCOPED_TRACE(e->name());
      // the obstacle's regularisation changes the tension by O(delta)
      EXPECT_NEAR(profile_tension(*e), sigma, 2e-3 * sigma);
      // equipartition: |d phi/dx| = sqrt(2 f / kappa) = 1/(2 eps) at 1/2
      EXPECT_NEAR(std::sqrt(2 * e->bulk(0.5) / e->gradient_coefficient()),
                  0.5 / eps,
                  1e-3 / eps);
      EXPECT_NEAR(e->tissue_profile(0), 0.5, 1e-14);
      EXPECT_NEAR(slope([&](double d) { return e->tissue_profile(d); }, 0),
                  -0.5 / eps,
                  1e-8);
      EXPECT_NEAR(e->bulk(0), 0, 1e-14);
      EXPECT_NEAR(e->bulk(1), 0, 1e-14);
    }
  // the obstacle profile reaches its bulk phases at a finite distance
  const ObstacleTissueEnergy obstacle(sigma, eps, theta, 1e-3);
  EXPECT_EQ(obstacle.tissue_profile(0.5 * M_PI * eps * (1 + 1e-9)), 0.0);
  EXPECT_EQ(obstacle.tissue_profile(-0.5 * M_PI * eps * (1 + 1e-9)), 1.0);
}

TEST(FreeEnergy, PlateEnergyGivesYoungsLaw)
{
  for (const auto &e : tissue_energies())
    {
      SCOPED_TRACE(e->name());
      EXPECT_NEAR(e->wall(1) - e->wall(0), -sigma * std::cos(theta), 1e-12);
      EXPECT_NEAR(e->wall_derivative(0), 0, 1e-14);
      EXPECT_NEAR(e->wall_derivative(1), 0, 1e-14);
      // the plate condition kappa d phi/dn = -f_w' matches the 1-D profile,
      // kappa |grad phi| = sqrt(2 kappa f), times cos(theta) at phi = 1/2
      for (const double phi : {0.3, 0.5, 0.7})
        EXPECT_NEAR(-e->wall_derivative(phi),
                    std::cos(theta) *
                      std::sqrt(2 * e->gradient_coefficient() * e->bulk(phi)),
                    0.01 * sigma);
    }
}

TEST(FreeEnergy, ObstacleWellsAreStiff)
{
  // the bulk phases move by mu / f''(well): 1/delta times less than the
  // interior curvature 2W, against 12 sigma/eps for the quartic well
  for (const double delta : {1e-2, 1e-3, 1e-4})
    {
      const ObstacleTissueEnergy e(sigma, eps, theta, delta);
      const double               W = 4 * sigma / (M_PI * eps);
      EXPECT_NEAR(e.bulk_second(0), W / delta - 2 * W, 1e-9 * W / delta);
      EXPECT_NEAR(e.bulk_second(1), W / delta - 2 * W, 1e-9 * W / delta);
      EXPECT_NEAR(e.bulk_second(0.5), -2 * W, 1e-12 * W);
      // under mu = sigma * 0.05/µm (a 40 µm sphere) the medium's phi
      const double mu    = sigma * 0.05;
      const double shift = mu / e.bulk_second(0);
      EXPECT_NEAR(e.bulk_derivative(shift), mu, 1e-9 * mu);
      const TissueDoubleWell quartic(sigma, eps, theta);
      EXPECT_LT(shift, 10 * delta * mu / quartic.bulk_second(0));
    }
}

TEST(FreeEnergy, FarMediumWellIsStifferAndKeepsTheInterface)
{
  // delta_medium regularises only the medium's well: the medium's phi moves
  // 100 times less under the same mu, the tissue's well and the interface
  // (f' on [delta, 1 - delta]) stay those of the one-delta obstacle, and f
  // differs from it there by a constant (a linear term c phi would move mu
  // by c: here f(1) = W (delta - delta_medium)/2 is that term's trace)
  const ObstacleTissueEnergy one(sigma, eps, theta, 1e-3);
  const ObstacleTissueEnergy far(sigma, eps, theta, 1e-3, 1e-5);
  const double               W = 4 * sigma / (M_PI * eps);
  EXPECT_DOUBLE_EQ(far.regularisation(), 1e-3);
  EXPECT_DOUBLE_EQ(far.medium_regularisation(), 1e-5);
  EXPECT_DOUBLE_EQ(one.medium_regularisation(), 1e-3);
  EXPECT_NEAR(far.bulk_second(0), W / 1e-5 - 2 * W, 1e-9 * W / 1e-5);
  EXPECT_NEAR(far.bulk_second(1), one.bulk_second(1), 1e-12 * W / 1e-3);
  const double mu = sigma * 0.05;
  EXPECT_NEAR(mu / far.bulk_second(0),
              1e-2 * mu / one.bulk_second(0),
              1e-4 * mu / one.bulk_second(0));
  for (double phi = 2e-3; phi < 1 - 1e-3; phi += 0.0137)
    {
      EXPECT_NEAR(far.bulk_derivative(phi),
                  one.bulk_derivative(phi),
                  1e-12 * W);
      EXPECT_NEAR(far.bulk(phi) - one.bulk(phi),
                  0.5 * W * (1e-3 - 1e-5),
                  1e-12 * W);
    }
  EXPECT_NEAR(far.bulk(1), 0.5 * W * (1e-3 - 1e-5), 1e-12 * W);
  EXPECT_EQ(far.bulk(0), 0.0);
}
