// Darcy flow: manufactured-solution convergence of the r-weighted pressure
// operator with the Korteweg term mu grad phi, and the derived permeability.
#include <deal.II/base/function.h>
#include <deal.II/base/numbers.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/numerics/vector_tools.h>

#include <gtest/gtest.h>
#include <livebridge/darcy.h>

#include <cmath>

using namespace livebridge;
using namespace dealii;

namespace
{
  constexpr double R_d = 100, b = 80, K = 3.0;
  const double     k = 2 * numbers::PI / b;

  /** (phi, mu) = ((r/R)^2, cos(k z)): grad phi radial, mu.n = 0 on plates. */
  class PhaseAndPotential : public Function<2>
  {
  public:
    PhaseAndPotential()
        : Function<2>(2)
    {
    }
    double
    value(const Point<2> &x, const unsigned int c) const override
    {
      return c == 0 ? x[0] * x[0] / (R_d * R_d) : std::cos(k * x[1]);
    }
  };

  /** p = (1 - (r/R)^2) cos(k z): zero on the wall, d_z p = 0 on plates. */
  class ExactPressure : public Function<2>
  {
  public:
    double
    value(const Point<2> &x, const unsigned int = 0) const override
    {
      return (1 - x[0] * x[0] / (R_d * R_d)) * std::cos(k * x[1]);
    }
  };

  /** Gamma = div u = -K (Lap p - div(mu grad phi)), axisymmetric. */
  class Growth : public Function<2>
  {
  public:
    double
    value(const Point<2> &x, const unsigned int = 0) const override
    {
      const double s = x[0] * x[0] / (R_d * R_d), h = std::cos(k * x[1]);
      return K * h * (8 / (R_d * R_d) + k * k * (1 - s));
    }
  };
} // namespace

TEST(Darcy, ManufacturedPressureConvergesAtOrderPPlusOne)
{
  for (const unsigned int degree : {1u, 2u})
    {
      std::vector<double> errors;
      for (unsigned int level = 2; level <= 5; ++level)
        {
          parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
          GridGenerator::subdivided_hyper_rectangle(
            tria, {2, 2}, Point<2>(0, -0.5 * b), Point<2>(R_d, 0.5 * b), true);
          tria.refine_global(level);
          // Phase field (phi, mu) on Q2 x Q2 (phi exact, mu to O(h^3)).
          FESystem<2>   fe(FE_Q<2>(2), 2);
          DoFHandler<2> phase_dof(tria);
          phase_dof.distribute_dofs(fe);
          IndexSet relevant;
          DoFTools::extract_locally_relevant_dofs(phase_dof, relevant);
          TrilinosWrappers::MPI::Vector owned(phase_dof.locally_owned_dofs(),
                                              MPI_COMM_WORLD);
          VectorTools::interpolate(phase_dof, PhaseAndPotential(), owned);
          TrilinosWrappers::MPI::Vector phase(phase_dof.locally_owned_dofs(),
                                              relevant,
                                              MPI_COMM_WORLD);
          phase = owned;
          // colorize: id 1 is the wall r = R (p = 0).
          DarcySolver<2> darcy(tria, K, true, {1}, degree);
          darcy.setup();
          const Growth growth;
          darcy.solve(phase_dof, phase, &growth);
          errors.push_back(darcy.l2_error(ExactPressure()));
        }
      for (unsigned int i = 1; i < errors.size(); ++i)
        {
          const double order = std::log2(errors[i - 1] / errors[i]);
          std::cout << "Q" << degree << ": L2 error " << errors[i] << ", order "
                    << order << '\n';
          if (i >= 2)
            {
              EXPECT_NEAR(order, degree + 1.0, 0.2) << "Q" << degree;
            }
        }
    }
}

TEST(Darcy, DerivedPermeabilityRelaxesInTheViscousTime)
{
  MechanicsParameters mechanics; // eta = 2e5 Pa s, sigma = 6 mN/m
  DarcyParameters     flow;
  const double        K_code = flow.effective_permeability(mechanics);
  const double        R      = flow.reference_radius;
  // Darcy relaxation R^3/(K sigma) [h] against eta R/sigma [s -> h]; the
  // paper's numbers give about 1 h.
  const double t_darcy   = R * R * R / (K_code * mechanics.surface_tension);
  const double t_viscous = mechanics.viscosity * R * 1e-6 /
                           (mechanics.surface_tension * 1e-3) / 3600.0;
  EXPECT_NEAR(t_darcy, t_viscous, 1e-12 * t_viscous);
  EXPECT_NEAR(t_viscous, 0.926, 1e-3);
  flow.permeability = 42;
  EXPECT_EQ(flow.effective_permeability(mechanics), 42);
}
