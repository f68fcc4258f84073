#include <deal.II/base/numbers.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/numerics/vector_tools.h>

#include <livebridge/nutrient.h>

namespace livebridge
{
  using namespace dealii;

  void
  NutrientParameters::declare(ParameterHandler &prm)
  {
    prm.enter_subsection("Nutrient");
    prm.add_parameter(
      "Medium diffusivity ratio",
      medium_diffusivity_ratio,
      "[-] Nutrient diffusivity of the medium over that of the tissue. The "
      "culture medium is stirred and well supplied, so a large ratio keeps "
      "c close to 1 at the tissue surface (the cylinder model's assumption); "
      "1 would let a large aggregate deplete the medium around it.",
      Patterns::Double(1.0, 1.0e8));
    prm.leave_subsection();
  }

  template <int dim>
  NutrientSolver<dim>::NutrientSolver(
    const parallel::distributed::Triangulation<dim> &tria,
    const BiologyParameters                         &biology,
    const NutrientParameters                        &parameters,
    const bool                                       axisymmetric,
    const std::set<types::boundary_id>              &far_boundary_ids,
    const unsigned int                               degree)
      : tria(tria)
      , biology(biology)
      , parameters(parameters)
      , axisymmetric(axisymmetric && dim == 2)
      , far_ids(far_boundary_ids)
      , fe(degree)
      , dofs(tria)
  {
  }

  template <int dim>
  void
  NutrientSolver<dim>::setup()
  {
    dofs.distribute_dofs(fe);
    const IndexSet owned = dofs.locally_owned_dofs();
    IndexSet       relevant;
    DoFTools::extract_locally_relevant_dofs(dofs, relevant);
    constraints.clear();
    constraints.reinit(relevant);
    DoFTools::make_hanging_node_constraints(dofs, constraints);
    for (const auto id : far_ids)
      VectorTools::interpolate_boundary_values(
        dofs, id, Functions::ConstantFunction<dim>(1.0), constraints);
    constraints.close();
    DynamicSparsityPattern dsp(relevant);
    DoFTools::make_sparsity_pattern(dofs, dsp, constraints, false);
    SparsityTools::distribute_sparsity_pattern(dsp,
                                               owned,
                                               tria.get_communicator(),
                                               relevant);
    matrix.reinit(owned, owned, dsp, tria.get_communicator());
    rhs.reinit(owned, tria.get_communicator());
    c.reinit(owned, relevant, tria.get_communicator());
  }

  template <int dim>
  unsigned int
  NutrientSolver<dim>::solve(const DoFHandler<dim> &phase_dof,
                             const Vector          &phase,
                             const unsigned int     component,
                             const Function<dim>   *source)
  {
    matrix = 0;
    rhs    = 0;
    const QGauss<dim> quadrature(fe.degree + 2);
    FEValues<dim>     fv(fe,
                     quadrature,
                     update_values | update_gradients |
                       update_quadrature_points | update_JxW_values);
    FEValues<dim>     fv_phase(phase_dof.get_fe(), quadrature, update_values);
    const FEValuesExtractors::Scalar     phi_extractor(component);
    const unsigned int                   n = fe.n_dofs_per_cell();
    FullMatrix<double>                   cell_matrix(n, n);
    dealii::Vector<double>               cell_rhs(n);
    std::vector<double>                  phi(quadrature.size());
    std::vector<types::global_dof_index> indices(n);
    const double                         inv_lambda2 =
      1.0 / (biology.proliferation_depth * biology.proliferation_depth);

    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv.reinit(cell);
          const typename DoFHandler<dim>::active_cell_iterator phase_cell(
            &tria, cell->level(), cell->index(), &phase_dof);
          fv_phase.reinit(phase_cell);
          fv_phase[phi_extractor].get_function_values(phase, phi);
          cell_matrix = 0;
          cell_rhs    = 0;
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              const double w = weight(fv.quadrature_point(q)) * fv.JxW(q);
              // Uptake only where there is tissue; phi is clipped to [0, 1].
              const double tissue = std::clamp(phi[q], 0.0, 1.0);
              const double uptake = tissue * inv_lambda2;
              // Harmonic mixture: the interface acts as layers in series
              // for the flux across it.
              const double beta = parameters.medium_diffusivity_ratio;
              const double D    = beta / (beta * tissue + (1 - tissue));
              const double f =
                source ? source->value(fv.quadrature_point(q)) : 0.0;
              for (unsigned int i = 0; i < n; ++i)
                {
                  for (unsigned int j = 0; j < n; ++j)
                    cell_matrix(i, j) +=
                      w *
                      (D * fv.shape_grad(i, q) * fv.shape_grad(j, q) +
                       uptake * fv.shape_value(i, q) * fv.shape_value(j, q));
                  cell_rhs(i) += w * f * fv.shape_value(i, q);
                }
            }
          cell->get_dof_indices(indices);
          constraints.distribute_local_to_global(
            cell_matrix, cell_rhs, indices, matrix, rhs);
        }
    matrix.compress(VectorOperation::add);
    rhs.compress(VectorOperation::add);

    TrilinosWrappers::PreconditionAMG                 amg;
    TrilinosWrappers::PreconditionAMG::AdditionalData data;
    data.elliptic = true;
    amg.initialize(matrix, data);
    Vector x(rhs);
    x = 0;
    SolverControl    control(1000, 1e-12 * rhs.l2_norm() + 1e-14);
    SolverCG<Vector> cg(control);
    cg.solve(matrix, x, rhs, amg);
    constraints.distribute(x);
    c = x;
    return control.last_step();
  }

  template <int dim>
  double
  NutrientSolver<dim>::total_growth_rate(const DoFHandler<dim> &phase_dof,
                                         const Vector          &phase,
                                         const unsigned int     component) const
  {
    const QGauss<dim> quadrature(fe.degree + 2);
    FEValues<dim>     fv(fe,
                     quadrature,
                     update_values | update_quadrature_points |
                       update_JxW_values);
    FEValues<dim>     fv_phase(phase_dof.get_fe(), quadrature, update_values);
    const FEValuesExtractors::Scalar phi_extractor(component);
    std::vector<double> phi(quadrature.size()), conc(quadrature.size());
    double              total = 0;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv.reinit(cell);
          const typename DoFHandler<dim>::active_cell_iterator phase_cell(
            &tria, cell->level(), cell->index(), &phase_dof);
          fv_phase.reinit(phase_cell);
          fv_phase[phi_extractor].get_function_values(phase, phi);
          fv.get_function_values(c, conc);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            total += weight(fv.quadrature_point(q)) * fv.JxW(q) *
                     std::clamp(phi[q], 0.0, 1.0) * conc[q];
        }
    total = Utilities::MPI::sum(total, tria.get_communicator());
    return biology.growth_rate() * total *
           (axisymmetric ? 2.0 * numbers::PI : 1.0);
  }

  template <int dim>
  double
  NutrientSolver<dim>::l2_error(const Function<dim> &exact) const
  {
    const QGauss<dim>   quadrature(fe.degree + 2);
    FEValues<dim>       fv(fe,
                     quadrature,
                     update_values | update_quadrature_points |
                       update_JxW_values);
    std::vector<double> conc(quadrature.size());
    double              sum = 0;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv.reinit(cell);
          fv.get_function_values(c, conc);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              const double e = conc[q] - exact.value(fv.quadrature_point(q));
              sum += weight(fv.quadrature_point(q)) * fv.JxW(q) * e * e;
            }
        }
    return std::sqrt(Utilities::MPI::sum(sum, tria.get_communicator()));
  }

  template class NutrientSolver<2>;
  template class NutrientSolver<3>;
} // namespace livebridge
