// Manufactured solution for one convex-splitting step of the r-weighted
// mixed Cahn-Hilliard operator: with phi^n = 1/2 and sources g_phi, g_mu the
// discrete step must reproduce (phi*, mu*) with L2 order p+1 in h.
#include <deal.II/base/function.h>
#include <deal.II/base/numbers.h>

#include <livebridge/phase_field/cahn_hilliard.h>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace
{
  using namespace dealii;
  using livebridge::phase_field::CahnHilliard;
  using livebridge::phase_field::CahnHilliardSettings;
  const double pi = numbers::PI;

  // phi* = 1/2 + 0.3 cos(pi r) cos(pi (z + 1/2)),
  // mu*  = 0.2 cos(2 pi r) cos(pi (z + 1/2)): zero normal derivatives on the
  // whole boundary of [0,1] x [-1/2,1/2] and smooth in r^2 at the axis.
  double
  phi_star(const Point<2> &p)
  {
    return 0.5 + 0.3 * std::cos(pi * p[0]) * std::cos(pi * (p[1] + 0.5));
  }
  double
  mu_star(const Point<2> &p)
  {
    return 0.2 * std::cos(2 * pi * p[0]) * std::cos(pi * (p[1] + 0.5));
  }
  /** Laplacian of cos(k r) cos(pi (z+1/2)) in (r, z) axisymmetric or
   *  cartesian coordinates. */
  double
  laplacian(const Point<2> &p, const double k, const bool axisymmetric)
  {
    const double r = p[0], Z = std::cos(pi * (p[1] + 0.5));
    double v = -k * k * std::cos(k * r) * Z - pi * pi * std::cos(k * r) * Z;
    if (axisymmetric)
      v += -k * std::sin(k * r) / r * Z;
    return v;
  }

  class Exact : public Function<2>
  {
  public:
    explicit Exact(const bool phi)
        : phi(phi)
    {
    }
    double
    value(const Point<2> &p, const unsigned int = 0) const override
    {
      return phi ? phi_star(p) : mu_star(p);
    }
    bool phi;
  };

  std::vector<double>
  errors(const unsigned int degree,
         const unsigned int level,
         const bool         axisymmetric,
         const bool         split)
  {
    CahnHilliardSettings s;
    s.axisymmetric  = axisymmetric;
    s.plate_gap     = 1.0;
    s.domain_radius = 1.0;
    s.min_level = s.max_level = level;
    const double A = 1.0, kappa = 0.1, M = 0.1;
    s.energy = std::make_shared<livebridge::phase_field::GenericDoubleWell>(
      A, kappa, 0, 1);
    s.mobility.constant = M;
    s.degree            = degree;
    s.scheme            = split ? "convex splitting" : "implicit";
    s.newton_tolerance  = 1e-12;
    s.max_newton        = 20;
    CahnHilliard<2> ch(MPI_COMM_WORLD, s);
    ch.make_mesh();
    const double dt = 1.0;
    // cartesian: the slab is [-1,1]; the functions are even in x
    ch.source_phi = [&](const Point<2> &p) {
      return (phi_star(p) - 0.5) / dt -
             M * 0.2 * laplacian(p, 2 * pi, axisymmetric);
    };
    ch.source_mu = [&](const Point<2> &p) {
      const double psi = phi_star(p) - 0.5;
      // split: only the convex part at phi* (phi^n = 1/2 makes the
      // explicit part vanish); implicit: the whole f'(phi*)
      return mu_star(p) - 4 * A * psi * psi * psi + (split ? 0.0 : A * psi) +
             kappa * 0.3 * laplacian(p, pi, axisymmetric);
    };
    ch.set_initial_condition(Functions::ConstantFunction<2>(0.5));
    const auto info = ch.step(dt);
    EXPECT_TRUE(info.converged);
    return {ch.l2_error(Exact(true), 0), ch.l2_error(Exact(false), 1)};
  }

  void
  check_order(const unsigned int degree,
              const bool         axisymmetric,
              const bool         split)
  {
    std::vector<std::vector<double>> e;
    for (unsigned int level = 2; level <= (degree == 1 ? 6u : 5u); ++level)
      e.push_back(errors(degree, level, axisymmetric, split));
    for (unsigned int c = 0; c < 2; ++c)
      {
        const double order = std::log2(e[e.size() - 2][c] / e[e.size() - 1][c]);
        std::cout << "degree " << degree
                  << (axisymmetric ? " axisymmetric" : " cartesian")
                  << (split ? " convex splitting" : " implicit")
                  << (c == 0 ? " phi" : " mu") << ": L2 errors";
        for (const auto &x : e)
          std::cout << ' ' << x[c];
        std::cout << "  order " << order << std::endl;
        EXPECT_GT(order, degree + 1 - 0.15);
        EXPECT_LT(order, degree + 1 + 0.5);
      }
  }
} // namespace

TEST(PhaseFieldMMS, AxisymmetricQ1)
{
  check_order(1, true, false);
}

TEST(PhaseFieldMMS, AxisymmetricQ1ConvexSplitting)
{
  check_order(1, true, true);
}

TEST(PhaseFieldMMS, AxisymmetricQ2)
{
  check_order(2, true, false);
}

TEST(PhaseFieldMMS, CartesianQ1)
{
  check_order(1, false, false);
}
