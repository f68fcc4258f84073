#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>

#include <livebridge/nutrient.h>
#include <livebridge/scene_parameters.h>
#include <livebridge/serialization.h>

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
      : ScalarField<dim>(tria, axisymmetric, far_boundary_ids, 1.0, degree)
      , biology(biology)
      , parameters(parameters)
  {
  }

  template <int dim>
  unsigned int
  NutrientSolver<dim>::solve(const DoFHandler<dim> &phase_dof,
                             const Vector          &phase,
                             const unsigned int     component,
                             const Function<dim>   *source)
  {
    this->matrix = 0;
    this->rhs    = 0;
    const QGauss<dim> quadrature(this->fe.degree + 2);
    FEValues<dim>     fv(this->fe,
                     quadrature,
                     update_values | update_gradients |
                       update_quadrature_points | update_JxW_values);
    FEValues<dim>     fv_phase(phase_dof.get_fe(), quadrature, update_values);
    const FEValuesExtractors::Scalar     phi_extractor(component);
    const unsigned int                   n = this->fe.n_dofs_per_cell();
    FullMatrix<double>                   cell_matrix(n, n);
    dealii::Vector<double>               cell_rhs(n);
    std::vector<double>                  phi(quadrature.size());
    std::vector<types::global_dof_index> indices(n);
    const double                         inv_lambda2 =
      1.0 / (biology.proliferation_depth * biology.proliferation_depth);
    const double beta = parameters.medium_diffusivity_ratio;

    for (const auto &cell : this->dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv.reinit(cell);
          fv_phase.reinit(this->matching_cell(cell, phase_dof));
          fv_phase[phi_extractor].get_function_values(phase, phi);
          cell_matrix = 0;
          cell_rhs    = 0;
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              const double w = this->weight(fv.quadrature_point(q)) * fv.JxW(q);
              // Uptake only where there is tissue; phi is clipped to [0, 1].
              // Harmonic mixture of the diffusivities: the interface acts as
              // layers in series for the flux across it.
              const double tissue = std::clamp(phi[q], 0.0, 1.0);
              const double uptake = tissue * inv_lambda2;
              const double D      = beta / (beta * tissue + (1 - tissue));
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
          this->constraints.distribute_local_to_global(
            cell_matrix, cell_rhs, indices, this->matrix, this->rhs);
        }
    return this->solve_assembled_system();
  }

  template <int dim>
  double
  NutrientSolver<dim>::total_growth_rate(const DoFHandler<dim> &phase_dof,
                                         const Vector          &phase,
                                         const unsigned int     component) const
  {
    const QGauss<dim> quadrature(this->fe.degree + 2);
    FEValues<dim>     fv(this->fe,
                     quadrature,
                     update_values | update_quadrature_points |
                       update_JxW_values);
    FEValues<dim>     fv_phase(phase_dof.get_fe(), quadrature, update_values);
    const FEValuesExtractors::Scalar phi_extractor(component);
    std::vector<double> phi(quadrature.size()), conc(quadrature.size());
    double              total = 0;
    for (const auto &cell : this->dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv.reinit(cell);
          fv_phase.reinit(this->matching_cell(cell, phase_dof));
          fv_phase[phi_extractor].get_function_values(phase, phi);
          fv.get_function_values(this->field, conc);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            total += this->weight(fv.quadrature_point(q)) * fv.JxW(q) *
                     growth_density(biology.growth_rate(), phi[q], conc[q]);
        }
    total = Utilities::MPI::sum(total, this->tria.get_communicator());
    return total * this->revolution_factor();
  }

  template <int dim>
  double
  NutrientSolver<dim>::growth_density(const double alpha,
                                      const double phi,
                                      const double c)
  {
    // tissue indicator s^2 (3 - 2 s) instead of phi itself: the same
    // sharp-interface limit, but the O(eps/R) trace of phi that
    // Cahn-Hilliard leaves in the medium does not grow (with phi it grows
    // like e^{alpha t} everywhere)
    const double s = std::clamp(phi, 0.0, 1.0);
    return alpha * s * s * (3 - 2 * s) * std::max(c, 0.0);
  }

  template <int dim>
  void
  NutrientSolver<dim>::growth_at(const DoFHandler<dim> &phase_dof,
                                 const Vector          &phase,
                                 const Quadrature<dim> &quadrature,
                                 std::vector<double>   &growth) const
  {
    const unsigned int nq = quadrature.size();
    growth.assign(std::size_t(this->tria.n_active_cells()) * nq, 0.0);
    FEValues<dim>       fv(phase_dof.get_fe(), quadrature, update_values);
    FEValues<dim>       fv_c(this->fe, quadrature, update_values);
    std::vector<double> phi(nq), c(nq);
    const double        alpha = biology.growth_rate();
    for (const auto &cell : phase_dof.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fv.reinit(cell);
          fv_c.reinit(typename DoFHandler<dim>::active_cell_iterator(
            &this->tria, cell->level(), cell->index(), &this->dofs));
          fv[FEValuesExtractors::Scalar(0)].get_function_values(phase, phi);
          fv_c.get_function_values(this->field, c);
          const std::size_t first = cell->active_cell_index() * nq;
          for (unsigned int k = 0; k < nq; ++k)
            growth[first + k] = growth_density(alpha, phi[k], c[k]);
        }
  }

  template <int dim>
  NutrientGrowth<dim>::NutrientGrowth(const SceneParameters          &p,
                                      phase_field::CahnHilliard<dim> &ch)
      : ch(ch)
      , nutrient(ch.get_triangulation(),
                 p.biology,
                 p.nutrient,
                 p.geometry.axisymmetric(),
                 {phase_field::boundary::outer_wall},
                 ch.get_dof_handler().get_fe().degree)
  {
  }

  template <int dim>
  std::vector<double>
  NutrientGrowth<dim>::solve_growth()
  {
    if (needs_setup)
      {
        nutrient.setup();
        needs_setup = false;
      }
    const auto &dofs  = ch.get_dof_handler();
    const auto &phase = ch.current_solution();
    nutrient.solve(dofs, phase, 0);
    std::vector<double> growth;
    nutrient.growth_at(dofs, phase, ch.cell_quadrature(), growth);
    return growth;
  }

  template <int dim>
  void
  NutrientGrowth<dim>::prepare(StepContext<dim> &step)
  {
    std::vector<double> growth = solve_growth();
    pending                    = step.dt * ch.integrate_source(growth);
    if (step.for_output)
      output_growth = growth;
    auto &source = step.source();
    for (std::size_t k = 0; k < growth.size(); ++k)
      source[k] += growth[k];
  }

  template <int dim>
  void
  NutrientGrowth<dim>::accept()
  {
    grown += pending;
    pending = 0;
  }

  template <int dim>
  void
  NutrientGrowth<dim>::reject()
  {
    pending = 0;
  }

  template class NutrientSolver<2>;
  template class NutrientSolver<3>;
  template <int dim>
  void
  NutrientGrowth<dim>::add_output(DataOut<dim> &data_out,
                                  const StepContext<dim> &)
  {
    // c and Gamma as prepare() solved them on phi^n for the output
    cell_growth = cell_means(ch, output_growth);
    data_out.add_data_vector(nutrient.dof_handler(),
                             nutrient.solution(),
                             "nutrient_c");
    data_out.add_data_vector(cell_growth,
                             "growth_rate_per_h",
                             DataOut<dim>::type_cell_data);
  }

  template <int dim>
  void
  NutrientGrowth<dim>::save(CheckpointOut &ar) const
  {
    ar << grown << pending;
  }

  template <int dim>
  void
  NutrientGrowth<dim>::load(CheckpointIn &ar)
  {
    ar >> grown >> pending;
    needs_setup = true;
  }

  template class NutrientGrowth<2>;
  template class NutrientGrowth<3>;
} // namespace livebridge
