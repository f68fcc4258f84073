// Nutrient and growth: manufactured-solution convergence of the
// r-weighted reaction-diffusion operator, and the growth of a cylinder
// against the exact (Bessel) solution and the cylinder model's term.
#include <deal.II/base/function.h>
#include <deal.II/base/numbers.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/numerics/vector_tools.h>

#include <gtest/gtest.h>
#include <livebridge/nutrient.h>

#include <cmath>

using namespace livebridge;
using namespace dealii;

namespace
{
  /** (r, z) slab [0, R] x [-b/2, b/2]: ids 1 bottom, 2 top, 3 wall, 4 axis. */
  void
  make_slab(parallel::distributed::Triangulation<2> &tria,
            const double                             R,
            const double                             b,
            const unsigned int                       nr,
            const unsigned int                       nz)
  {
    GridGenerator::subdivided_hyper_rectangle(
      tria, {nr, nz}, Point<2>(0, -0.5 * b), Point<2>(R, 0.5 * b), true);
    // colorize: 0 x=0, 1 x=R, 2 z=-b/2, 3 z=b/2
    for (const auto &cell : tria.active_cell_iterators())
      for (const auto &face : cell->face_iterators())
        if (face->at_boundary())
          {
            const unsigned int id = face->boundary_id();
            face->set_boundary_id(id == 0 ? 4 : id == 1 ? 3 : id == 2 ? 1 : 2);
          }
  }

  /** Phase field on its own Q1 DoFHandler, ghosted. */
  struct PhaseField
  {
    PhaseField(const parallel::distributed::Triangulation<2> &tria,
               const Function<2>                             &phi,
               const unsigned int                             degree = 1)
        : fe(degree)
        , dofs(tria)
    {
      dofs.distribute_dofs(fe);
      IndexSet relevant;
      DoFTools::extract_locally_relevant_dofs(dofs, relevant);
      TrilinosWrappers::MPI::Vector owned(dofs.locally_owned_dofs(),
                                          tria.get_communicator());
      VectorTools::interpolate(dofs, phi, owned);
      values.reinit(dofs.locally_owned_dofs(),
                    relevant,
                    tria.get_communicator());
      values = owned;
    }
    FE_Q<2>                       fe;
    DoFHandler<2>                 dofs;
    TrilinosWrappers::MPI::Vector values;
  };

  constexpr double R_d = 100, b = 100;

  class TissueProfile : public Function<2>
  {
  public:
    TissueProfile(const double R, const double width)
        : R(R)
        , width(width)
    {
    }
    double
    value(const Point<2> &p, const unsigned int = 0) const override
    {
      return 0.5 * (1 - std::tanh((p[0] - R) / width));
    }
    const double R, width;
  };

  /** c = 1 + (1 - (r/R)^2)^2 cos(2 pi z / b) / 2 */
  class ExactNutrient : public Function<2>
  {
  public:
    double
    value(const Point<2> &p, const unsigned int = 0) const override
    {
      const double u = 1 - p[0] * p[0] / (R_d * R_d);
      return 1 + 0.5 * u * u * std::cos(2 * numbers::PI * p[1] / b);
    }
  };

  /** f = -Lap c + phi c / lambda^2 (axisymmetric Laplacian). */
  class ManufacturedSource : public Function<2>
  {
  public:
    ManufacturedSource(const double lambda)
        : lambda(lambda)
    {
    }
    double
    value(const Point<2> &p, const unsigned int = 0) const override
    {
      const double r = p[0], k = 2 * numbers::PI / b;
      const double u = 1 - r * r / (R_d * R_d), g = u * u;
      const double h = std::cos(k * p[1]);
      const double lap =
        0.5 * h *
        (-8 * u / (R_d * R_d) + 8 * r * r / std::pow(R_d, 4) - k * k * g);
      return -lap + phi.value(p) * c.value(p) / (lambda * lambda);
    }
    const double        lambda;
    const TissueProfile phi{60, 10};
    const ExactNutrient c;
  };
} // namespace

TEST(Nutrient, ManufacturedSolutionConvergesAtOrderPPlusOne)
{
  for (const unsigned int degree : {1u, 2u})
    {
      std::vector<double> errors;
      for (const unsigned int level : {0u, 1u, 2u, 3u})
        {
          parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
          make_slab(tria, R_d, b, 4, 4);
          tria.refine_global(level + 1);
          BiologyParameters bio;
          // The manufactured c solves the tissue-only operator (D = 1).
          NutrientParameters np;
          np.medium_diffusivity_ratio = 1.0;
          PhaseField        phase(tria, TissueProfile(60, 10), degree);
          NutrientSolver<2> nutrient(tria, bio, np, true, {3}, degree);
          nutrient.setup();
          const ManufacturedSource source(bio.proliferation_depth);
          nutrient.solve(phase.dofs, phase.values, 0, &source);
          errors.push_back(nutrient.l2_error(ExactNutrient()));
        }
      for (unsigned int i = 1; i < errors.size(); ++i)
        {
          const double order = std::log2(errors[i - 1] / errors[i]);
          std::cout << "Q" << degree << " level " << i << ": L2 error "
                    << errors[i] << ", order " << order << '\n';
          if (i >= 2)
            {
              EXPECT_NEAR(order, degree + 1.0, 0.25) << "Q" << degree;
            }
        }
    }
}

TEST(Nutrient, GrowthOfAThickCylinderIsTheCylinderModelsTerm)
{
  // R = 20 lambda: the nutrient-rich rim is thin against R.
  BiologyParameters bio;
  const double      lambda = bio.proliferation_depth, R = 20 * lambda;
  const double      height = 252, R_domain = 1.3 * R;
  parallel::distributed::Triangulation<2> tria(MPI_COMM_WORLD);
  make_slab(tria, R_domain, height, 182, 42);
  // Resolve the interface (width 1 µm) with cells of 0.75 µm.
  for (unsigned int step = 0; step < 3; ++step)
    {
      for (const auto &cell : tria.active_cell_iterators())
        if (std::abs(cell->center()[0] - R) < 12.0)
          cell->set_refine_flag();
      tria.execute_coarsening_and_refinement();
    }
  PhaseField         phase(tria, TissueProfile(R, 1.0));
  NutrientParameters np;
  NutrientSolver<2>  nutrient(tria, bio, np, true, {3}, 1);
  nutrient.setup();
  nutrient.solve(phase.dofs, phase.values, 0);
  const double growth = nutrient.total_growth_rate(phase.dofs, phase.values, 0);

  // Sharp-interface solution: c = C I0(r/lambda) inside, 1 + D ln(r/R_d)
  // outside; c and the flux (diffusivity 1 in the tissue, beta in the
  // medium) are continuous at R.
  const double x = R / lambda, beta = np.medium_diffusivity_ratio;
  const double I0 = std::cyl_bessel_i(0.0, x), I1 = std::cyl_bessel_i(1.0, x);
  const double C = 1 / (I0 - x * I1 * std::log(R / R_domain) / beta);
  const double exact =
    bio.growth_rate() * 2 * numbers::PI * height * C * lambda * R * I1;
  const double model =
    bio.growth_rate() * 2 * numbers::PI * R * height * lambda;
  std::cout << "int Gamma: FE " << growth << ", exact " << exact
            << ", cylinder model " << model << " um^3/h\n";
  EXPECT_NEAR(growth, exact, 0.01 * exact);
  EXPECT_NEAR(growth, model, 0.05 * model);
}
