#include <deal.II/base/numbers.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/numerics/vector_tools.h>

#include <livebridge/scalar_field.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace livebridge
{
  using namespace dealii;

  template <int dim>
  ScalarField<dim>::ScalarField(
    const parallel::distributed::Triangulation<dim> &tria,
    const bool                                       axisymmetric,
    const std::set<types::boundary_id>              &dirichlet_ids,
    const double                                     dirichlet_value,
    const unsigned int                               degree)
      : tria(tria)
      , axisymmetric(axisymmetric && dim == 2)
      , dirichlet_ids(dirichlet_ids)
      , dirichlet_value(dirichlet_value)
      , fe(degree)
      , dofs(tria)
  {
  }

  template <int dim>
  void
  ScalarField<dim>::setup()
  {
    dofs.distribute_dofs(fe);
    const IndexSet owned = dofs.locally_owned_dofs();
    IndexSet       relevant;
    DoFTools::extract_locally_relevant_dofs(dofs, relevant);
    constraints.clear();
    constraints.reinit(relevant);
    DoFTools::make_hanging_node_constraints(dofs, constraints);
    for (const auto id : dirichlet_ids)
      VectorTools::interpolate_boundary_values(dofs,
                                               id,
                                               Functions::ConstantFunction<dim>(
                                                 dirichlet_value),
                                               constraints);
    constraints.close();
    DynamicSparsityPattern dsp(relevant);
    DoFTools::make_sparsity_pattern(dofs, dsp, constraints, false);
    SparsityTools::distribute_sparsity_pattern(dsp,
                                               owned,
                                               tria.get_communicator(),
                                               relevant);
    matrix.reinit(owned, owned, dsp, tria.get_communicator());
    rhs.reinit(owned, tria.get_communicator());
    field.reinit(owned, relevant, tria.get_communicator());
    amg.reset();
  }

  template <int dim>
  unsigned int
  ScalarField<dim>::solve_assembled_system(const bool matrix_assembled)
  {
    if (matrix_assembled)
      matrix.compress(VectorOperation::add);
    rhs.compress(VectorOperation::add);
    // The hierarchy is kept while the matrix changes with phi. A matrix
    // whose coefficients have moved too far from it (an interface that
    // travelled across cells since it was built) shows as slow CG: then it
    // is rebuilt on the current matrix and the solve is repeated.
    const auto build_amg = [this]() {
      TrilinosWrappers::PreconditionAMG::AdditionalData data;
      data.elliptic = true;
      amg           = std::make_unique<TrilinosWrappers::PreconditionAMG>();
      amg->initialize(matrix, data);
    };
    const bool fresh = !amg;
    if (fresh)
      build_amg();
    // from zero, not from the previous field: the nutrient matrix is
    // ill-conditioned (diffusivity ratio up to 1e8), and a solve started
    // from the last field keeps its slow error modes from step to step
    Vector             x(rhs);
    const double       target         = 1e-12 * rhs.l2_norm() + 1e-300;
    const unsigned int max_iterations = 1000;
    const unsigned int kept_limit =
      fresh ? max_iterations
            : std::min(max_iterations, 2 * amg_fresh_iterations + 20);
    SolverControl control(kept_limit, target);
    const auto    cg_from_zero = [&]() {
      try
        {
          x = 0;
          SolverCG<Vector>(control).solve(matrix, x, rhs, *amg);
          return true;
        }
      catch (const SolverControl::NoConvergence &)
        {
          return false;
        }
    };
    bool converged = cg_from_zero();
    bool rebuilt   = fresh;
    if (!converged && !fresh)
      {
        build_amg();
        rebuilt = true;
        control.set_max_steps(max_iterations);
        converged = cg_from_zero();
      }
    if (rebuilt)
      amg_fresh_iterations = control.last_step();
    if (!converged)
      throw std::runtime_error(
        "CG with AMG on a quasi-static field (nutrient or Darcy pressure) "
        "reduced the residual only to " +
        std::to_string(control.last_value()) + " (target " +
        std::to_string(target) + ") in " + std::to_string(control.last_step()) +
        " iterations");
    constraints.distribute(x);
    field = x;
    return control.last_step();
  }

  template <int dim>
  double
  ScalarField<dim>::revolution_factor() const
  {
    return axisymmetric ? 2.0 * numbers::PI : 1.0;
  }

  template <int dim>
  double
  ScalarField<dim>::l2_error(const Function<dim> &exact) const
  {
    const QGauss<dim>   quadrature(fe.degree + 2);
    FEValues<dim>       fv(fe,
                     quadrature,
                     update_values | update_quadrature_points |
                       update_JxW_values);
    std::vector<double> values(quadrature.size());
    double              sum = 0;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv.reinit(cell);
          fv.get_function_values(field, values);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              const double e = values[q] - exact.value(fv.quadrature_point(q));
              sum += weight(fv.quadrature_point(q)) * fv.JxW(q) * e * e;
            }
        }
    return std::sqrt(Utilities::MPI::sum(sum, tria.get_communicator()));
  }

  template class ScalarField<2>;
  template class ScalarField<3>;
} // namespace livebridge
